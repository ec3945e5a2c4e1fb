// Synthetic inputs for the synth tests: analytic shapes as G-buffers and atlases from images.
#pragma once

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/rng.hpp"

namespace ss::synth::testing {

// Sets an environment variable for one scope (SS_SYNTH_SIMD, SS_SYNTH_EARLY: the matchers read them
// at every synthesize call).
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ~ScopedEnv() { unsetenv(name_.c_str()); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
};

// Normals of an ellipsoid with semi-axes (a, b, c) (screen x, screen y, depth) centred at (cx, cy)
// in a W x H image; the mask is the ellipse's pixel centres inside.
inline GBuffer ellipsoid(int W, int H, double cx, double cy, double a, double b, double c, int band = 10) {
  cv::Mat normals(H, W, CV_32FC3, cv::Scalar(0, 0, 0)), mask(H, W, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const double X = (x - cx) / a, Y = -(y - cy) / b, rr = X * X + Y * Y;
      if (rr >= 1.0) continue;
      const double Z = std::sqrt(1.0 - rr);
      cv::Vec3d n(X / a, Y / b, Z / c);
      n /= cv::norm(n);
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(n);
      mask.at<uchar>(y, x) = 255;
    }
  }
  return gbuffer_from_normals(normals, mask, band);
}

inline GBuffer sphere(int W, int H, double cx, double cy, double r, int band = 10) {
  return ellipsoid(W, H, cx, cy, r, r, r, band);
}

// An atlas of size (2 (r + margin) + 1)^2 whose every pixel is colour_at(x, y, normal, inside):
// the normal is the sphere's at that pixel (the rim normal beyond the disc).
inline StyleAtlas atlas_from(int r, int margin, cv::Vec3b background,
                             const std::function<cv::Vec3b(int, int, cv::Vec3d, bool)>& colour_at) {
  const int S = 2 * (r + margin) + 1;
  StyleAtlas a;
  a.rgb = cv::Mat(S, S, CV_8UC3);
  a.center = {double(r + margin), double(r + margin)};
  a.radius = r;
  a.margin = margin;
  a.background = background;
  for (int y = 0; y < S; ++y) {
    for (int x = 0; x < S; ++x) {
      const cv::Vec3d n = a.pixel_to_normal({double(x), double(y)});
      const bool inside = std::hypot(x - a.center.x, y - a.center.y) < r;
      a.rgb.at<cv::Vec3b>(y, x) = colour_at(x, y, n, inside);
    }
  }
  a.check();
  return a;
}

// Random pixels of `levels` grey levels per channel; with block > 1, constant in block x block
// squares (then many candidates have the very same neighbourhood: exact ties everywhere).
inline StyleAtlas random_atlas(std::uint64_t seed, int r, int margin, int levels, int block = 1) {
  Rng rng(seed);
  const int S = 2 * (r + margin) + 1, nb = (S + block - 1) / block;
  std::vector<cv::Vec3b> blocks(static_cast<std::size_t>(nb * nb));
  for (cv::Vec3b& p : blocks)
    for (int c = 0; c < 3; ++c) p[c] = static_cast<uchar>(rng.below(levels) * (255 / (levels - 1)));
  return atlas_from(r, margin, {240, 235, 220}, [&](int x, int y, cv::Vec3d, bool) {
    return blocks[static_cast<std::size_t>((y / block) * nb + x / block)];
  });
}

// A random ellipsoid near the image's centre (band 4) with jittered normals, so that the mapping
// to the atlas is irregular.
inline GBuffer random_shape(std::uint64_t seed, int W, int H) {
  Rng rng(seed);
  const double a = rng.uniform(6, W / 2.0 - 3), b = rng.uniform(6, H / 2.0 - 3);
  const double cx = rng.uniform(W / 2.0 - 3, W / 2.0 + 3), cy = rng.uniform(H / 2.0 - 3, H / 2.0 + 3);
  const double c = rng.uniform(5, 20);
  GBuffer gb = ellipsoid(W, H, cx, cy, a, b, c, 4);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!gb.mask.at<uchar>(y, x)) continue;
      cv::Vec3f& n = gb.normals.at<cv::Vec3f>(y, x);
      const float jx = float(rng.uniform(-0.15, 0.15));
      n += cv::Vec3f(jx, float(rng.uniform(-0.15, 0.15)), 0.f);
      if (n[2] < 0.05f) n[2] = 0.05f;
      n /= float(cv::norm(n));
    }
  return gb;
}

// A random object: a few ellipses (some reaching past the image's edges), with round holes,
// one-pixel slits and specks punched out and specks added.
inline cv::Mat random_mask(Rng& rng, int W, int H) {
  cv::Mat m(H, W, CV_8UC1, cv::Scalar(0));
  const int blobs = 1 + static_cast<int>(rng.below(3));
  for (int i = 0; i < blobs; ++i) {
    const cv::Point c(static_cast<int>(rng.below(W)), static_cast<int>(rng.below(H)));
    const cv::Size axes(3 + static_cast<int>(rng.below(W / 2)), 3 + static_cast<int>(rng.below(H / 2)));
    cv::ellipse(m, c, axes, rng.uniform(0, 180), 0, 360, cv::Scalar(255), cv::FILLED);
  }
  for (int i = 0; i < 3; ++i) {
    cv::circle(m, {static_cast<int>(rng.below(W)), static_cast<int>(rng.below(H))},
               static_cast<int>(rng.below(4)), cv::Scalar(0), cv::FILLED);
  }
  const int sx = static_cast<int>(rng.below(W));
  for (int y = static_cast<int>(rng.below(H)), n = 0; y < H && n < 12; ++y, ++n) m.at<uchar>(y, sx) = 0;
  for (int i = 0; i < 6; ++i) {
    m.at<uchar>(static_cast<int>(rng.below(H)), static_cast<int>(rng.below(W))) = i % 2 ? 255 : 0;
  }
  return m;
}

// A slow reference of a band pixel's silhouette start, written from the paper: from the nearest
// object pixel s, the atlas point radius - 0.5 along s's normal (or along s -> q where the normal has
// no x, y part), moved by q - s.
inline cv::Point2d silhouette_start(const StyleAtlas& A, const GBuffer& gb, int x, int y) {
  const cv::Vec2i s = gb.nearest.at<cv::Vec2i>(y, x);
  const cv::Vec3f n = gb.normals.at<cv::Vec3f>(s[1], s[0]);
  double dx = n[0], dy = -n[1];
  if (std::hypot(dx, dy) < 1e-6) {
    dx = x - s[0];
    dy = y - s[1];
  }
  const double len = std::hypot(dx, dy);
  return {A.center.x + (A.radius - 0.5) * dx / len + (x - s[0]), A.center.y + (A.radius - 0.5) * dy / len + (y - s[1])};
}

}  // namespace ss::synth::testing
