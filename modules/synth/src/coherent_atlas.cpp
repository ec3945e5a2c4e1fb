#include "coherent_atlas.hpp"

#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/core/image.hpp"
#include "edge_distance.hpp"

namespace ss::synth::detail {

cv::Mat tone_guide(const StyleAtlas& atlas, double sigma) {
  cv::Mat y(atlas.rgb.size(), CV_32F), m(atlas.rgb.size(), CV_32F);
  for (int r = 0; r < y.rows; ++r) {
    for (int c = 0; c < y.cols; ++c) {
      const double d = std::hypot(c - atlas.center.x, r - atlas.center.y);
      const bool in = d <= atlas.radius;
      m.at<float>(r, c) = in ? 1.f : 0.f;
      y.at<float>(r, c) = in ? luminance(atlas.rgb.at<cv::Vec3b>(r, c)) : 0.f;
    }
  }
  cv::Mat by, bm;
  cv::GaussianBlur(y, by, cv::Size(), sigma, sigma, cv::BORDER_CONSTANT);
  cv::GaussianBlur(m, bm, cv::Size(), sigma, sigma, cv::BORDER_CONSTANT);
  cv::Mat g(y.size(), CV_32F);
  for (int r = 0; r < y.rows; ++r) {
    for (int c = 0; c < y.cols; ++c) {
      const float mm = bm.at<float>(r, c);
      g.at<float>(r, c) = mm > 1e-4f ? by.at<float>(r, c) / mm : 0.f;
    }
  }
  return g;
}

AtlasTables::AtlasTables(const StyleAtlas& atlas, const Options& o, bool band_guide, Make)
    : luminance(atlas.rgb.cols, atlas.rgb.rows, o.patch / 2, ss::luminance(atlas.background)),
      tone(tone_guide(atlas, o.tone_sigma)),
      feedback_tone(o.tone_feedback > 0 && o.feedback_sigma != o.tone_sigma ? tone_guide(atlas, o.feedback_sigma) : tone),
      tone_and_luminance(2 * luminance.data.size(), 0.f), stride(static_cast<std::ptrdiff_t>(luminance.row)),
      origin(static_cast<std::ptrdiff_t>(luminance.index(0, 0))) {
  for (int y = 0; y < atlas.rgb.rows; ++y) {
    for (int x = 0; x < atlas.rgb.cols; ++x) {
      *luminance.at(x, y) = ss::luminance(atlas.rgb.at<cv::Vec3b>(y, x));
      const float pair[2] = {tone.at<float>(y, x), *luminance.at(x, y)};
      std::memcpy(&tone_and_luminance[2 * luminance.index(x, y)], pair, sizeof pair);
    }
  }
  if (band_guide) {
    // Candidates lie within the band + sqrt(2) (window - 1) / 2 + 1.6 px of the disc: never at far.
    band_distance = distance_outside_disc(atlas, o.band + static_cast<int>(std::ceil(std::sqrt(2.0) * (o.window / 2))) + 3);
  }
}

namespace {

// What the tables are made from: the atlas (its pixels compared whole, so that another atlas at
// the same address is not taken for it) and the options they read.
struct TablesKey {
  cv::Mat rgb;
  cv::Point2d center;
  double radius;
  cv::Vec3b background;
  int patch, band, window;
  double tone_sigma, feedback_sigma;
  bool band_guide;

  TablesKey(const StyleAtlas& atlas, const Options& o, bool guide)
      : rgb(atlas.rgb), center(atlas.center), radius(atlas.radius), background(atlas.background), patch(o.patch),
        band(guide ? o.band : 0), window(guide ? o.window : 0), tone_sigma(o.tone_sigma),
        feedback_sigma(o.tone_feedback > 0 ? o.feedback_sigma : o.tone_sigma), band_guide(guide) {}

  bool operator==(const TablesKey& k) const {
    if (center != k.center || radius != k.radius || background != k.background || patch != k.patch ||
        band != k.band || window != k.window || tone_sigma != k.tone_sigma || feedback_sigma != k.feedback_sigma ||
        band_guide != k.band_guide || rgb.size() != k.rgb.size() || rgb.type() != k.rgb.type()) {
      return false;
    }
    if (rgb.data == k.rgb.data) return true;  // the same pixels: the key holds its own, which nobody writes
    for (int y = 0; y < rgb.rows; ++y) {
      if (std::memcmp(rgb.ptr(y), k.rgb.ptr(y), rgb.cols * rgb.elemSize()) != 0) return false;
    }
    return true;
  }
};

// The tables of the atlases drawn last (a sequence's frames, a batch's renders, the one the app
// prepared while the G-buffer loaded), a few at most.
struct TablesCache {
  std::mutex mutex;
  std::vector<std::pair<TablesKey, std::shared_ptr<const AtlasTables>>> entries;
  static constexpr std::size_t kEntries = 2;
};

TablesCache& tables_cache() {
  static TablesCache cache;
  return cache;
}

}  // namespace

std::shared_ptr<const AtlasTables> atlas_tables(const StyleAtlas& atlas, const Options& o, bool band_guide) {
  TablesKey key(atlas, o, band_guide);
  TablesCache& cache = tables_cache();
  const std::lock_guard<std::mutex> lock(cache.mutex);  // held while making: a second caller waits for the first
  for (const auto& [k, tables] : cache.entries) {
    if (k == key) return tables;
  }
  auto tables = std::make_shared<const AtlasTables>(atlas, o, band_guide, AtlasTables::Make{});
  key.rgb = atlas.rgb.clone();  // its own pixels: the caller's may change after this call
  if (cache.entries.size() == TablesCache::kEntries) cache.entries.erase(cache.entries.begin());
  cache.entries.emplace_back(std::move(key), tables);
  return tables;
}

AtlasTables::AtlasTables(const StyleAtlas& atlas, const Options& o, bool band_guide)
    : AtlasTables(*atlas_tables(atlas, o, band_guide)) {}

CandidateStamps::CandidateStamps(const StyleAtlas& atlas, const Plane& luminance, int window)
    : stamps_(luminance.data.size(), kOutside), window_inside_(luminance.data.size(), 0) {
  const double rr = atlas.radius - 0.5, max_r2 = rr * rr;
  for (int y = 0; y < atlas.rgb.rows; ++y) {
    for (int x = 0; x < atlas.rgb.cols; ++x) {
      const double dx = x - atlas.center.x, dy = y - atlas.center.y;
      if (dx * dx + dy * dy <= max_r2) stamps_[luminance.index(x, y)] = 0;
    }
  }
  // The test above is monotonic in |dx| and in |dy| (each rounding is), so a row's pixels inside
  // form one run and so do a column's: a window lies inside when its four corners do.
  const int last = window - 1;
  auto in = [&](int x, int y) { return stamps_[luminance.index(x, y)] != kOutside; };
  for (int y = 0; y + last < atlas.rgb.rows; ++y) {
    for (int x = 0; x + last < atlas.rgb.cols; ++x) {
      window_inside_[luminance.index(x, y)] = in(x, y) && in(x + last, y) && in(x, y + last) && in(x + last, y + last);
    }
  }
}

void CandidateStamps::restart() {
  for (std::uint32_t& s : stamps_) s = s == kOutside ? kOutside : 0u;
  tick_ = 1;
}

}  // namespace ss::synth::detail
