// Where a measure is taken: the object (the G-buffer's mask) and the silhouette band (background
// pixels within gb.band px of the object, where the outline is drawn). Every measure in ss::metrics
// takes a region as a CV_8UC1 mask (non-zero = inside) of the images' size, so that the two are
// measured separately and never mixed.
#pragma once

#include <opencv2/core.hpp>

#include "ss/core/gbuffer.hpp"

namespace ss::metrics {

// CV_8UC1, 255 inside the object.
cv::Mat object_region(const GBuffer& gb);
// CV_8UC1, 255 on background pixels within the band (gb.nearest != (-1, -1)). Throws
// std::invalid_argument when the band has not been computed (see ss::compute_silhouette_band).
cv::Mat band_region(const GBuffer& gb);

// A G-buffer with only a mask (non-zero = inside, CV_8UC1) and its silhouette band, for measuring
// images that come without normals (ss_imgdiff, Python's metrics.compare with a mask).
GBuffer gbuffer_from_mask(const cv::Mat& mask, int band = kDefaultBand);

// Throws naming `name` unless `region` is a CV_8UC1 mask of the given size.
void check_region(const cv::Mat& region, const char* name, cv::Size size);

// Luminance (ss::luminance) in 0..255 units of an RGB image: CV_8UC3, or CV_32FC3 in [0, 1]
// (scaled by 255), so that every measure reads 8-bit and float images alike.
cv::Mat luminance255(const cv::Mat& rgb, const char* name);

}  // namespace ss::metrics
