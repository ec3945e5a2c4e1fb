// Tone error: how far the output's tone is from the reference's once strokes and grain are
// integrated away, as a viewer at a distance sees it.
#pragma once

#include <opencv2/core.hpp>

namespace ss::metrics {

struct ToneOptions {
  double sigma = 2.0;  // Gaussian blur sigma in px applied to the luminance before comparing (> 0, <= 64)

  void check() const;
};

// Mean absolute difference of blurred luminance (0..255 units) over the region. The blur is a
// normalised convolution inside the region (blur(y * m) / blur(m)), so that the background next
// to the object does not leak into the object's tone and vice versa. NaN for an empty region.
double tone_error(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region, const ToneOptions& options = {});

// How much darker `out` is than `reference` once blurred as above: the mean over the region of
// max(0, B(y_reference) - B(y_out)), 0..255 units. A cast shadow copied into a band shows here
// whatever the band's texture; NaN for an empty region.
double darkening(const cv::Mat& out, const cv::Mat& reference, const cv::Mat& region, const ToneOptions& options = {});

// The blurred luminance used above (CV_32FC1, 0 outside the region), for plots.
cv::Mat region_blur(const cv::Mat& luma, const cv::Mat& region, double sigma);

}  // namespace ss::metrics
