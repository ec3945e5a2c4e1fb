#include "ss/metrics/patch_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/check.hpp"
#include "ss/core/rng.hpp"
#include "ss/metrics/region.hpp"

namespace ss::metrics {

void PatchDistanceOptions::check() const {
  check_arg(patch >= 1 && patch <= 15 && patch % 2 == 1, "patch", patch, "an odd side from 1 to 15 px");
  check_arg(projections >= 1 && projections <= 4096, "projections", projections, "1 to 4096 directions");
  check_arg(max_patches >= 16, "max_patches", max_patches, "at least 16 patches");
}

namespace {

// Row-major patch vectors (patch*patch floats each) at the region's pixels, a seeded sample of
// max_patches of them when there are more. The sample depends only on the count and the seed.
std::vector<float> collect_patches(const cv::Mat& luma, const cv::Mat& region, const PatchDistanceOptions& o,
                                   std::size_t& n_out) {
  std::vector<cv::Point> centres;
  for (int y = 0; y < region.rows; ++y) {
    const auto* r = region.ptr<std::uint8_t>(y);
    for (int x = 0; x < region.cols; ++x) if (r[x]) centres.emplace_back(x, y);
  }
  if (centres.size() > std::size_t(o.max_patches)) {
    Rng rng = Rng::derived(o.seed, 1);
    // Partial Fisher-Yates: the first max_patches entries become a uniform sample.
    for (std::size_t i = 0; i < std::size_t(o.max_patches); ++i) {
      std::swap(centres[i], centres[i + rng.below(centres.size() - i)]);
    }
    centres.resize(o.max_patches);
  }
  const int h = o.patch / 2, d = o.patch * o.patch;
  std::vector<float> out(centres.size() * d);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    float* p = &out[i * d];
    for (int dy = -h; dy <= h; ++dy) {
      const int y = std::clamp(centres[i].y + dy, 0, luma.rows - 1);
      const float* row = luma.ptr<float>(y);
      for (int dx = -h; dx <= h; ++dx) *p++ = row[std::clamp(centres[i].x + dx, 0, luma.cols - 1)];
    }
  }
  n_out = centres.size();
  return out;
}

}  // namespace

double sliced_wasserstein(const cv::Mat& a, const cv::Mat& region_a, const cv::Mat& b,
                          const cv::Mat& region_b, const PatchDistanceOptions& options) {
  options.check();
  const cv::Mat ya = luminance255(a, "a"), yb = luminance255(b, "b");
  check_region(region_a, "region_a", a.size());
  check_region(region_b, "region_b", b.size());
  std::size_t na = 0, nb = 0;
  const std::vector<float> pa = collect_patches(ya, region_a, options, na);
  const std::vector<float> pb = collect_patches(yb, region_b, options, nb);
  if (na == 0 || nb == 0) return std::numeric_limits<double>::quiet_NaN();

  const int d = options.patch * options.patch;
  Rng rng = Rng::derived(options.seed, 2);
  std::vector<double> dir(d), qa(na), qb(nb);
  const std::size_t m = std::max(na, nb);
  double total = 0;
  for (int k = 0; k < options.projections; ++k) {
    double len = 0;
    do {
      len = 0;
      for (double& v : dir) { v = rng.normal(); len += v * v; }
    } while (len == 0);
    len = std::sqrt(len);
    for (double& v : dir) v /= len;
    auto project = [&](const std::vector<float>& p, std::vector<double>& q) {
      for (std::size_t i = 0; i < q.size(); ++i) {
        const float* v = &p[i * d];
        double s = 0;
        for (int j = 0; j < d; ++j) s += dir[j] * v[j];
        q[i] = s;
      }
      std::sort(q.begin(), q.end());
    };
    project(pa, qa);
    project(pb, qb);
    // W2^2 between the empirical quantile functions, evaluated at m mid-point quantiles (exact
    // when the counts are equal or one divides the other).
    double w2 = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const double t = (double(i) + 0.5) / double(m);
      const double diff = qa[std::size_t(t * double(na))] - qb[std::size_t(t * double(nb))];
      w2 += diff * diff;
    }
    total += w2 / double(m);
  }
  return std::sqrt(total / options.projections);
}

}  // namespace ss::metrics
