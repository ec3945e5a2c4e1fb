// Style Spheres' comparison run: the atlas's normal map : the atlas :: the target's normal map : B'.
#include <cmath>

#include "ss/analogy/analogy.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"

namespace ss::analogy {

cv::Mat sphere_normal_map(const StyleAtlas& atlas, double inset) {
  atlas.check();
  check_arg(std::isfinite(inset) && inset > 0.0 && inset <= 1.0, "inset", inset, "a factor in (0, 1]");
  cv::Mat n(atlas.rgb.size(), CV_32FC3, cv::Scalar(0, 0, 0));
  const double s = inset * atlas.radius;
  for (int y = 0; y < n.rows; ++y) {
    auto* row = n.ptr<cv::Vec3f>(y);
    for (int x = 0; x < n.cols; ++x) {
      const double u = (x - atlas.center.x) / s, v = (y - atlas.center.y) / s;
      if (u * u + v * v < 1.0) row[x] = cv::Vec3f(atlas.pixel_to_normal({double(x), double(y)}, inset));
    }
  }
  return n;
}

synth::Result synthesize(const StyleAtlas& atlas, const GBuffer& gbuffer, const synth::Options& so,
                         const Options& ao, const ProgressFn& progress, Stats* stats) {
  atlas.check();
  gbuffer.check();
  check_arg(std::isfinite(so.inset) && so.inset > 0.0 && so.inset <= 1.0, "inset", so.inset, "a factor in (0, 1]");
  check_arg(so.band >= 0 && so.band <= 256, "band", so.band, "0 to 256 px");
  ao.check();

  GBuffer gb = gbuffer;
  if (so.silhouette && (gb.nearest.empty() || gb.band < so.band)) compute_silhouette_band(gb, so.band);

  // What is drawn: the object, and with the silhouette the band around it.
  cv::Mat coverage = gb.mask.clone();
  std::int64_t band_pixels = 0;
  if (so.silhouette) {
    for (int y = 0; y < coverage.rows; ++y) {
      auto* c = coverage.ptr<std::uint8_t>(y);
      const auto* d = gb.band_distance.ptr<float>(y);
      const auto* m = gb.mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < coverage.cols; ++x) {
        if (!m[x] && gb.in_band(x, y) && d[x] <= so.band) {
          c[x] = 255;
          ++band_pixels;
        }
      }
    }
  }

  Problem p;
  p.a = sphere_normal_map(atlas, so.inset);
  p.a_prime = atlas.rgb;
  p.b = cv::Mat(gb.size(), CV_32FC3, cv::Scalar(0, 0, 0));
  gb.normals.copyTo(p.b, gb.mask);  // the background is (0, 0, 0) in both normal maps
  p.b_mask = coverage;
  p.fill = atlas.background;
  const cv::Mat lit = lit_sphere(atlas, gb, so.inset, atlas.background);
  if (ao.remap_luminance) luminance(lit).convertTo(p.b_luminance, CV_32FC1, 1.0 / 255);

  Output o = image_analogy(p, so, ao, progress);

  synth::Result r;
  r.rgb = o.rgb;
  r.initial = lit;
  r.source = o.source;
  r.coverage = coverage;
  r.init_ms = o.index_ms;
  r.synthesis_ms = o.search_ms;
  r.silhouette_ms = 0;
  r.object_pixels = cv::countNonZero(gb.mask);
  r.band_pixels = band_pixels;
  if (stats) *stats = o.stats;
  return r;
}

}  // namespace ss::analogy
