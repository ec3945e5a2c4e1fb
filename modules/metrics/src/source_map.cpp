#include "ss/metrics/source_map.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/image_io.hpp"
#include "ss/metrics/region.hpp"

namespace ss::metrics {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
bool valid(const cv::Vec2i& s) { return s[0] >= 0 && s[1] >= 0; }
}  // namespace

SourceStats source_stats(const cv::Mat& source, const cv::Mat& rgb, const cv::Mat& region,
                         const cv::Mat& atlas_domain) {
  check_image(source, "source", CV_32SC2);
  const cv::Mat luma = luminance255(rgb, "rgb");
  check_arg(source.size() == rgb.size(), "source size", source.size(), "the image's size");
  check_region(region, "region", rgb.size());
  if (!atlas_domain.empty()) check_image(atlas_domain, "atlas_domain", CV_8UC1);

  SourceStats s;
  std::int64_t runs = 0;
  double coherent_sum = 0, seam_sum = 0;
  cv::Mat used;
  if (!atlas_domain.empty()) used = cv::Mat(atlas_domain.size(), CV_8UC1, cv::Scalar(0));
  std::int64_t used_count = 0;

  auto has = [&](int x, int y) {
    return region.at<std::uint8_t>(y, x) != 0 && valid(source.at<cv::Vec2i>(y, x));
  };
  auto pair = [&](int x0, int y0, int x1, int y1) {
    const cv::Vec2i a = source.at<cv::Vec2i>(y0, x0), b = source.at<cv::Vec2i>(y1, x1);
    const double jump = std::abs(double(luma.at<float>(y0, x0)) - double(luma.at<float>(y1, x1)));
    if (std::abs(a[0] - b[0]) <= 1 && std::abs(a[1] - b[1]) <= 1) {
      ++s.coherent_pairs;
      coherent_sum += jump;
    } else {
      ++s.seam_pairs;
      seam_sum += jump;
    }
  };

  for (int y = 0; y < source.rows; ++y) {
    for (int x = 0; x < source.cols; ++x) {
      if (!has(x, y)) continue;
      const cv::Vec2i p = source.at<cv::Vec2i>(y, x);
      ++s.pixels;
      // A run starts here unless the left neighbour continues into this pixel.
      const bool continues = x > 0 && has(x - 1, y) && source.at<cv::Vec2i>(y, x - 1) + cv::Vec2i(1, 0) == p;
      if (!continues) ++runs;
      if (x + 1 < source.cols && has(x + 1, y)) pair(x, y, x + 1, y);
      if (y + 1 < source.rows && has(x, y + 1)) pair(x, y, x, y + 1);
      if (!used.empty() && p[0] < used.cols && p[1] < used.rows && atlas_domain.at<std::uint8_t>(p[1], p[0])) {
        std::uint8_t& u = used.at<std::uint8_t>(p[1], p[0]);
        if (!u) { u = 1; ++used_count; }
      }
    }
  }
  s.mean_run_length = runs ? double(s.pixels) / double(runs) : kNaN;
  if (atlas_domain.empty()) {
    s.atlas_share = kNaN;
  } else {
    const int domain = cv::countNonZero(atlas_domain);
    s.atlas_share = domain ? double(used_count) / double(domain) : kNaN;
  }
  s.coherent_jump = s.coherent_pairs ? coherent_sum / double(s.coherent_pairs) : kNaN;
  s.seam_jump = s.seam_pairs ? seam_sum / double(s.seam_pairs) : kNaN;
  if (s.coherent_pairs == 0 || s.seam_pairs == 0) {
    s.seam_contrast = kNaN;
  } else if (s.coherent_jump == 0) {
    s.seam_contrast = s.seam_jump > 0 ? std::numeric_limits<double>::infinity() : kNaN;
  } else {
    s.seam_contrast = s.seam_jump / s.coherent_jump;
  }
  return s;
}

cv::Mat atlas_domain(const StyleAtlas& atlas) {
  atlas.check();
  cv::Mat d(atlas.rgb.size(), CV_8UC1, cv::Scalar(0));
  const double reach = atlas.radius + atlas.margin;
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      if (std::hypot(x - atlas.center.x, y - atlas.center.y) <= reach) d.at<std::uint8_t>(y, x) = 255;
    }
  }
  return d;
}

cv::Mat encode_source_map(const cv::Mat& source) {
  check_image(source, "source", CV_32SC2);
  cv::Mat out(source.size(), CV_16UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < source.rows; ++y) {
    const auto* s = source.ptr<cv::Vec2i>(y);
    auto* o = out.ptr<cv::Vec3w>(y);
    for (int x = 0; x < source.cols; ++x) {
      if (!valid(s[x])) continue;
      if (s[x][0] > 65535 || s[x][1] > 65535) {
        fail_arg("source at (" + std::to_string(x) + ", " + std::to_string(y) + ")",
                 to_display(s[x]), "atlas coordinates up to 65535");
      }
      o[x] = {std::uint16_t(s[x][0]), std::uint16_t(s[x][1]), 65535};
    }
  }
  return out;
}

cv::Mat decode_source_map(const cv::Mat& rgb16) {
  check_image(rgb16, "source map", CV_16UC3);
  cv::Mat out(rgb16.size(), CV_32SC2);
  for (int y = 0; y < rgb16.rows; ++y) {
    const auto* s = rgb16.ptr<cv::Vec3w>(y);
    auto* o = out.ptr<cv::Vec2i>(y);
    for (int x = 0; x < rgb16.cols; ++x) {
      if (s[x][2] == 65535) {
        o[x] = {int(s[x][0]), int(s[x][1])};
      } else if (s[x] == cv::Vec3w(0, 0, 0)) {
        o[x] = {-1, -1};
      } else {
        fail_arg("source map at (" + std::to_string(x) + ", " + std::to_string(y) + ")", to_display(s[x]),
                 "(x, y, 65535) for a copied pixel or (0, 0, 0) for none");
      }
    }
  }
  return out;
}

void save_source_map(const std::string& path, const cv::Mat& source) {
  write_image(path, encode_source_map(source));
}

cv::Mat load_source_map(const std::string& path) {
  cv::Mat alpha;
  const cv::Mat f = load_rgb32f(path, &alpha);  // 16-bit PNG values v come back as v / 65535 exactly enough to round
  if (!alpha.empty()) fail_input("source map", path, "has an alpha channel; expected 16-bit RGB (R = x, G = y, B = 65535)");
  cv::Mat w(f.size(), CV_16UC3);
  for (int y = 0; y < f.rows; ++y) {
    const auto* p = f.ptr<cv::Vec3f>(y);
    auto* o = w.ptr<cv::Vec3w>(y);
    for (int x = 0; x < f.cols; ++x) {
      for (int c = 0; c < 3; ++c) o[x][c] = std::uint16_t(std::lround(double(p[x][c]) * 65535.0));
    }
  }
  try {
    return decode_source_map(w);
  } catch (const std::invalid_argument& e) {
    fail_input("source map", path, e.what());
  }
}

}  // namespace ss::metrics
