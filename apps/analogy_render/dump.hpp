// What --dump writes into a folder: the G-buffer and the synthesis's maps of one render (a still,
// or each frame of a sequence), beside the motion EXRs written where the motion is known.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/gbuffer.hpp"
#include "ss/synth/synth.hpp"

namespace ss::apps {

// The images of a dump folder: normals.png (16-bit, the input encoding), mask.png, envmap.png (the
// lit-sphere image before the search), source.png (encode_source).
inline constexpr const char* kDumpFiles[] = {"normals.png", "mask.png", "envmap.png", "source.png"};
// The motion of a frame, float EXR (ss::motion::write_motion): to the next frame, to the previous.
inline constexpr const char* kMotionNextFile = "motion_next.exr";
inline constexpr const char* kMotionPreviousFile = "motion_prev.exr";

// Source map as 16-bit RGB: R = atlas x, G = atlas y, B = 65535 where the pixel was copied, else all 0.
cv::Mat encode_source(const cv::Mat& source);

// Writes kDumpFiles into `folder` (made if missing) and returns their paths, in that order.
std::vector<std::string> write_dump(const std::string& folder, const GBuffer& gb, const synth::Result& res);

}  // namespace ss::apps
