// A plain, slow reference of the paper's whole algorithm, written from the paper and synth.hpp:
// the lit sphere, the band's initial image from its silhouette starts, then each pass's scan-line
// sweep of BESTMATCH over the object and the band (every candidate's weighted sum in row-major
// offset order; the centre first, replaced only when strictly closer).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "fixtures.hpp"
#include "ss/core/atlas.hpp"
#include "ss/core/bilinear.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth::testing {

inline cv::Vec3b pixel_or(const cv::Mat& img, int x, int y, cv::Vec3b outside) {
  if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) return outside;
  return img.at<cv::Vec3b>(y, x);
}

inline float reference_distance(const StyleAtlas& A, const cv::Mat& out, cv::Point k, cv::Point q, const Options& o) {
  const int h = o.patch / 2;
  float sum = 0.f;
  for (int dy = -h; dy <= h; ++dy) {
    for (int dx = -h; dx <= h; ++dx) {
      const float w = o.weighting == Weighting::Uniform
                          ? 1.f
                          : static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2.0 * o.sigma * o.sigma)));
      const cv::Vec3b s = pixel_or(A.rgb, k.x + dx, k.y + dy, A.background);
      const cv::Vec3b t = pixel_or(out, q.x + dx, q.y + dy, A.background);
      if (o.feature == Feature::Luminance) {
        const float d = luminance(s) - luminance(t);
        sum += w * (d * d);
      } else {
        const float d0 = float(s[0]) - float(t[0]), d1 = float(s[1]) - float(t[1]), d2 = float(s[2]) - float(t[2]);
        sum += w * (d0 * d0 + d1 * d1 + d2 * d2);
      }
    }
  }
  return sum;
}

inline cv::Point reference_bestmatch(const StyleAtlas& A, const cv::Mat& out, cv::Point q, cv::Point2d p,
                                     const Options& o) {
  const int wh = o.window / 2;
  const cv::Point c(std::clamp<int>(int(std::lround(p.x)), wh, A.rgb.cols - 1 - wh),
                    std::clamp<int>(int(std::lround(p.y)), wh, A.rgb.rows - 1 - wh));
  cv::Point b = c;
  float best = reference_distance(A, out, c, q, o);
  for (int dy = -wh; dy <= wh; ++dy) {
    for (int dx = -wh; dx <= wh; ++dx) {
      const float d = reference_distance(A, out, c + cv::Point(dx, dy), q, o);
      if (d < best) {
        best = d;
        b = c + cv::Point(dx, dy);
      }
    }
  }
  return b;
}

// The output image and its source map (the atlas pixel each drawn pixel copies; (-1, -1) elsewhere):
// tied candidates often have the same colour, so a choice shows in the sources, not the image.
struct ReferenceResult {
  cv::Mat rgb, source;
};

inline ReferenceResult reference_synthesize(const StyleAtlas& A, const GBuffer& gb, const Options& o) {
  ReferenceResult r;
  cv::Mat& out = r.rgb;
  out = lit_sphere(A, gb, o.inset, A.background);
  r.source = cv::Mat(out.size(), CV_32SC2, cv::Scalar(-1, -1));
  std::vector<cv::Point> band;
  for (int y = 0; y < gb.mask.rows; ++y)
    for (int x = 0; x < gb.mask.cols; ++x)
      if (o.silhouette && gb.in_band(x, y)) band.emplace_back(x, y);
  std::stable_sort(band.begin(), band.end(), [&](cv::Point a, cv::Point b) {
    return gb.band_distance.at<float>(a) < gb.band_distance.at<float>(b);
  });
  for (cv::Point q : band) out.at<cv::Vec3b>(q) = sample_bilinear(A.rgb, silhouette_start(A, gb, q.x, q.y));
  auto copy = [&](cv::Point q, cv::Point k) {
    out.at<cv::Vec3b>(q) = A.rgb.at<cv::Vec3b>(k);
    r.source.at<cv::Vec2i>(q) = {k.x, k.y};
  };
  for (int pass = 0; pass < o.passes; ++pass) {
    for (int y = 0; y < out.rows; ++y) {
      for (int x = 0; x < out.cols; ++x) {
        if (!gb.mask.at<uchar>(y, x)) continue;
        const cv::Point2d p = A.normal_to_pixel(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), o.inset);
        copy({x, y}, reference_bestmatch(A, out, {x, y}, p, o));
      }
    }
    for (cv::Point q : band) copy(q, reference_bestmatch(A, out, q, silhouette_start(A, gb, q.x, q.y), o));
  }
  return r;
}

}  // namespace ss::synth::testing
