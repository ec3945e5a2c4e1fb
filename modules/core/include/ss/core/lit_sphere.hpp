// The Lit Sphere (environment-map) image: every object pixel takes the atlas colour at its
// normal, bilinearly interpolated (Sloan et al. 2001; the paper's initialisation, section 3.2).
#pragma once

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"

namespace ss {

// CV_8UC3: object pixels from the atlas at normal_to_pixel(n, inset), others `background`; rows
// in bands on `threads` threads (the same bytes at any count).
cv::Mat lit_sphere(const StyleAtlas& atlas, const GBuffer& gb, double inset, cv::Vec3b background, int threads = 1);

}  // namespace ss
