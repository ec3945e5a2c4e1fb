// Quality: a procedural style (toon shading, screen-space hatching in the shadows, paper grain, and
// a variant with a red outline drawn just outside the rim) drawn on a sphere makes the atlas and
// drawn on an ellipsoid makes the ground truth. Style Spheres, rendering the ellipsoid from the
// sphere, must come closer to the ground truth's fine texture and patches than the lit-sphere image
// does, at a tone no worse than its (the default mode), and must put the outline just outside the
// ellipsoid's silhouette.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/imgproc.hpp>

#include "fixtures.hpp"
#include "ss/core/image.hpp"
#include "ss/core/image_io.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/metrics/patch_distance.hpp"
#include "ss/metrics/region.hpp"
#include "ss/metrics/tone.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {
namespace {

constexpr int kOutline = 3;                       // outline width, px beyond the rim / silhouette
const cv::Vec3b kRed(90, 0, 0);  // luminance 27, darker than any shading

double grain(int x, int y) {  // screen-space paper grain in [-18, 18], a fixed hash of the pixel
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return (h % 1000) / 999.0 * 36.0 - 18.0;
}

cv::Vec3b style(int x, int y, const cv::Vec3d& n, bool inside) {
  double v;
  if (inside) {
    const cv::Vec3d L = cv::normalize(cv::Vec3d(-0.4, 0.5, 0.77));
    const double t = n.dot(L);
    v = t > 0.7 ? 235 : t > 0.3 ? 165 : 120;
    if (v < 200 && (x + y) % 6 < 2) v *= 0.55;  // diagonal hatching in the darker tones
  } else {
    v = 240;
  }
  const auto g = static_cast<uchar>(std::clamp(std::lround(v + grain(x, y)), 0l, 255l));
  return {g, g, g};
}

bool is_red(const cv::Vec3b& p) { return p[0] > p[1] + 60; }

StyleAtlas make_atlas(bool outline) {
  const int r = 64;
  StyleAtlas a = testing::atlas_from(r, 16, {240, 240, 240}, [&](int x, int y, cv::Vec3d n, bool inside) {
    return style(x, y, n, inside);
  });
  if (outline) {
    for (int y = 0; y < a.rgb.rows; ++y)
      for (int x = 0; x < a.rgb.cols; ++x) {
        const double d = std::hypot(x - a.center.x, y - a.center.y);
        if (d >= r && d < r + kOutline) a.rgb.at<cv::Vec3b>(y, x) = kRed;
      }
  }
  return a;
}

GBuffer shape() { return testing::ellipsoid(260, 200, 130, 100, 105, 75, 60); }

cv::Mat ground_truth(const GBuffer& gb, bool outline) {
  cv::Mat img(gb.size(), CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const bool in = gb.mask.at<uchar>(y, x) != 0;
      img.at<cv::Vec3b>(y, x) = style(x, y, cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), in);
      if (outline && !in && gb.band_distance.at<float>(y, x) <= kOutline) img.at<cv::Vec3b>(y, x) = kRed;
    }
  return img;
}

// Mean square of the luminance's band-pass in three octaves (about 1, 2 and 4 px: the image minus
// its Gaussian blur at sigma 1, then blur(1) - blur(2), blur(2) - blur(4)) over the object shrunk
// by 8 px, so that the silhouette does not count.
std::array<double, 3> octave_energy(const cv::Mat& rgb, const cv::Mat& mask) {
  const cv::Mat y = luminance(rgb);
  cv::Mat inner;
  cv::erode(mask, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(17, 17)));
  std::array<double, 3> e{};
  cv::Mat finer = y;
  for (int k = 0; k < 3; ++k) {
    cv::Mat coarser;
    cv::GaussianBlur(y, coarser, cv::Size(0, 0), double(1 << k));
    const cv::Mat d = finer - coarser;
    e[k] = cv::mean(d.mul(d), inner)[0];
    finer = coarser;
  }
  return e;
}

// Sum over the octaves of |ln(E / E_truth)|: 0 when every scale carries the truth's energy.
double log_error(const std::array<double, 3>& e, const std::array<double, 3>& truth) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += std::abs(std::log(e[k] / truth[k]));
  return s;
}

void maybe_dump(const std::string& name, const cv::Mat& img) {
  if (const char* dir = std::getenv("SS_TEST_DUMP")) write_image(std::string(dir) + "/" + name + ".png", img);
}

TEST(Quality, FineTextureComesCloserToTheGroundTruthThanTheLitSphere) {
  const StyleAtlas atlas = make_atlas(false);
  const GBuffer gb = shape();
  const cv::Mat truth = ground_truth(gb, false);
  const auto e_truth = octave_energy(truth, gb.mask);
  maybe_dump("quality_truth", truth);
  // The paper's search and the default mode.
  for (const char* name : {"paper", "coherent"}) {
    SCOPED_TRACE(name);
    const Result res = synthesize(atlas, gb, preset(name));
    const auto e_synth = octave_energy(res.rgb, gb.mask);
    const auto e_lit = octave_energy(res.initial, gb.mask);
    maybe_dump(std::string("quality_synth_") + name, res.rgb);
    maybe_dump("quality_lit", res.initial);
    for (int k = 0; k < 3; ++k) {
      std::printf("%s: octave %d px: energy truth %.1f  synth %.1f  lit sphere %.1f\n", name, 1 << k, e_truth[k],
                  e_synth[k], e_lit[k]);
    }
    const double err_synth = log_error(e_synth, e_truth), err_lit = log_error(e_lit, e_truth);
    // Any texture with the truth's spectrum would pass the spectrum's checks; the patches themselves
    // (the distribution of 7 x 7 patches, sliced Wasserstein) and the tone (blurred luminance) are
    // compared with the truth too (ss::metrics, in the object).
    const cv::Mat object = metrics::object_region(gb);
    const double patch_synth = metrics::sliced_wasserstein(res.rgb, object, truth, object);
    const double patch_lit = metrics::sliced_wasserstein(res.initial, object, truth, object);
    const double tone_synth = metrics::tone_error(res.rgb, truth, object);
    const double tone_lit = metrics::tone_error(res.initial, truth, object);
    std::printf("%s: log error over octaves: synth %.3f  lit sphere %.3f; patch distance %.2f  %.2f; tone error "
                "%.2f  %.2f\n", name, err_synth, err_lit, patch_synth, patch_lit, tone_synth, tone_lit);
    EXPECT_LT(err_synth, 0.7 * err_lit);
    // The finest octave (paper grain, thin hatching) is where the lit sphere's blur loses most.
    EXPECT_LT(std::abs(std::log(e_synth[0] / e_truth[0])), 0.6 * std::abs(std::log(e_lit[0] / e_truth[0])));
    EXPECT_LE(patch_synth, patch_lit);  // measured: paper 7.87, default 2.77, lit sphere 8.45
    // The tone: the default mode's guides hold it no worse than the lit sphere's (3.79 against
    // 4.06); the paper's search lets copied chunks drift in tone (4.86, 1.20x), which they are for.
    if (std::string(name) == "coherent") {
      EXPECT_LE(tone_synth, tone_lit);
    } else {
      EXPECT_LE(tone_synth, 1.3 * tone_lit);
    }
  }
}

TEST(Quality, OutlineDrawnJustOutsideTheRimComesOutJustOutsideTheSilhouette) {
  const StyleAtlas atlas = make_atlas(true);
  const GBuffer gb = shape();
  maybe_dump("outline_truth", ground_truth(gb, true));
  // The paper's silhouette pass, and the default (coherent) mode's, which adds the band guide.
  for (const char* name : {"paper", "coherent"}) {
  SCOPED_TRACE(name);
  Options o = preset(name);
  const Result res = synthesize(atlas, gb, o);
  maybe_dump("outline_synth", res.rgb);
  int near = 0, near_red = 0, far = 0, far_red = 0, object = 0, object_red = 0;
  for (int y = 0; y < gb.mask.rows; ++y)
    for (int x = 0; x < gb.mask.cols; ++x) {
      const bool red = is_red(res.rgb.at<cv::Vec3b>(y, x));
      const float d = gb.band_distance.at<float>(y, x);
      if (gb.mask.at<uchar>(y, x)) {
        ++object;
        object_red += red;
      } else if (d <= kOutline - 0.5f) {
        ++near;
        near_red += red;
      } else if (d >= kOutline + 2 && d <= o.band) {
        ++far;
        far_red += red;
      }
    }
  std::printf("outline (%s): red in band d<=2.5 %d/%d, d>=5 %d/%d, inside %d/%d\n", name, near_red, near, far_red,
              far, object_red, object);
  EXPECT_GT(near_red, 0.9 * near);    // the outline is there, just outside the silhouette
  EXPECT_LT(far_red, 0.02 * far);     // and not beyond it
  EXPECT_LT(object_red, 0.002 * object);  // nor inside the object
  // Without the silhouette pass, the band stays paper.
  o.silhouette = false;
  const Result off = synthesize(atlas, gb, o);
  int off_red = 0;
  for (int y = 0; y < gb.mask.rows; ++y)
    for (int x = 0; x < gb.mask.cols; ++x) off_red += is_red(off.rgb.at<cv::Vec3b>(y, x));
  EXPECT_LT(off_red, 0.002 * object);
  }
}

}  // namespace
}  // namespace ss::synth
