// Per-pixel fidelity to a reference, where one is meaningful (a procedural style with known ground
// truth): PSNR and SSIM, each averaged over a region only.
#pragma once

#include <opencv2/core.hpp>

namespace ss::metrics {

// 10 log10(255^2 / MSE) with the MSE over the region's pixels and the three RGB channels (0..255
// units; float images are scaled by 255). +inf for identical regions, NaN for an empty one.
double psnr(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region);

struct SsimOptions {
  double sigma = 1.5;  // Gaussian window sigma in px (Wang et al. 2004); the window is 11 px for 1.5 (> 0, <= 16)
  double k1 = 0.01;    // stabilisers C1 = (k1 * 255)^2, C2 = (k2 * 255)^2 (> 0)
  double k2 = 0.03;

  void check() const;
};

// The SSIM map of the luminance (CV_32FC1), windows reflected at the image border.
cv::Mat ssim_map(const cv::Mat& a, const cv::Mat& b, const SsimOptions& options = {});
// Mean of the SSIM map over the region: 1 for identical images, lower for a blurred one. NaN for
// an empty region.
double ssim(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region, const SsimOptions& options = {});

}  // namespace ss::metrics
