// The output on its background (compose.hpp): the paper texture, the band's ink opacity, and the
// image in 8 or 16 bits.
#include "ss/synth/compose.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/rng.hpp"

namespace ss::synth {

namespace {

constexpr double kDefaultFloor = 0.05;  // the grain floor a0 without a paper sample
constexpr int kBandReach = 16;          // atlas px beyond the rim a corner sample keeps off (band + window + patch)

bool parse_hex(std::string_view s, cv::Vec3b& out) {
  if (s.size() != 7 || s[0] != '#') return false;
  for (std::size_t i = 1; i < 7; ++i) {
    if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
  }
  for (int c = 0; c < 3; ++c) out[c] = static_cast<std::uint8_t>(std::stoi(std::string(s.substr(1 + 2 * c, 2)), nullptr, 16));
  return true;
}

// "R,G,B", three whole numbers 0 to 255 (written as numbers: "10", "10.0").
bool parse_triple(std::string_view s, cv::Vec3b& out) {
  std::vector<std::string> items(1);
  for (const char ch : s) {
    if (ch == ',') {
      items.emplace_back();
    } else {
      items.back().push_back(ch);
    }
  }
  if (items.size() != 3) return false;
  for (int c = 0; c < 3; ++c) {
    const std::string& item = items[static_cast<std::size_t>(c)];
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      return false;
    }
    if (used != item.size() || !(v >= 0 && v <= 255) || v != std::floor(v)) return false;
    out[c] = static_cast<std::uint8_t>(v);
  }
  return true;
}

// The 95th percentile of the sample's ink opacities against the paper colour (no floor).
double grain_floor(const cv::Mat& sample, const cv::Vec3d& paper) {
  if (sample.empty()) return kDefaultFloor;
  std::vector<double> a;
  a.reserve(sample.total());
  for (int y = 0; y < sample.rows; ++y) {
    const auto* row = sample.ptr<cv::Vec3b>(y);
    for (int x = 0; x < sample.cols; ++x) a.push_back(ink_opacity(cv::Vec3d(row[x]), paper, 0));
  }
  const auto at = a.begin() + static_cast<std::ptrdiff_t>(0.95 * (a.size() - 1));
  std::nth_element(a.begin(), at, a.end());
  return std::clamp(*at, 0.01, 0.5);
}

}  // namespace

void Background::check() const {
  check_arg(bit_depth == 8 || bit_depth == 16, "bit_depth", bit_depth, "8 or 16");
}

Background parse_background(std::string_view s, std::string_view field) {
  Background b;
  if (s == "paper") return b;
  if (s == "paper-flat") {
    b.kind = Background::Kind::PaperFlat;
    return b;
  }
  if (s == "transparent") {
    b.kind = Background::Kind::Transparent;
    return b;
  }
  std::string_view colour = s;
  for (const std::string_view prefix : {"color:", "colour:"}) {
    if (s.substr(0, prefix.size()) == prefix) colour = s.substr(prefix.size());
  }
  b.kind = Background::Kind::Colour;
  if (parse_hex(colour, b.colour) || parse_triple(colour, b.colour)) return b;
  fail_arg(field, to_display(s), "paper, paper-flat, transparent or color:#rrggbb (also #rrggbb or R,G,B, 0 to 255)");
}

std::string to_string(const Background& b) {
  switch (b.kind) {
    case Background::Kind::Paper: return "paper";
    case Background::Kind::PaperFlat: return "paper-flat";
    case Background::Kind::Transparent: return "transparent";
    case Background::Kind::Colour: break;
  }
  char hex[16];
  std::snprintf(hex, sizeof hex, "color:#%02x%02x%02x", b.colour[0], b.colour[1], b.colour[2]);
  return hex;
}

namespace {

bool is_background(std::string_view s) {
  try {
    parse_background(s);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

constexpr std::array<std::string_view, 4> kBackgroundForms{"paper", "paper-flat", "transparent", "color:#rrggbb"};

constexpr std::array kOutputFields{
    ss::fields::field<&OutputOptions::background>(
        {.name = "background", .group = kOutputGroup,
         .help = "paper (the drawing's own paper, a texture from the atlas's sample), paper-flat (its colour), "
                 "transparent (RGBA, the band's alpha its ink opacity), or a colour (#rrggbb and R,G,B are taken "
                 "too); the band lies on it by its ink opacity",
         .expected = "paper, paper-flat, transparent or color:#rrggbb (also #rrggbb or R,G,B, 0 to 255)",
         .choices = kBackgroundForms, .accepts = is_background}),
    ss::fields::field<&OutputOptions::bit_depth>({.name = "bit_depth", .group = kOutputGroup,
                                                  .help = "bits per channel of a PNG output", .expected = "8 or 16",
                                                  .range = {.min = 8, .max = 16, .multiple = 8}}),
};

}  // namespace

std::span<const ss::fields::Field<OutputOptions>> output_fields() { return kOutputFields; }

void OutputOptions::check() const { ss::fields::check(output_fields(), *this); }

Background background_of(const OutputOptions& o, std::uint64_t seed) {
  o.check();
  Background b = parse_background(o.background);
  b.bit_depth = o.bit_depth;
  b.seed = seed;
  return b;
}

double ink_opacity(const cv::Vec3d& c, const cv::Vec3d& paper, double floor) {
  double a = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = c[k] - paper[k];
    a = std::max(a, d < 0 ? -d / std::max(1.0, paper[k]) : d / std::max(1.0, 255.0 - paper[k]));
  }
  a = std::min(1.0, a);
  if (floor > 0) a *= std::clamp((a - floor) / floor, 0.0, 1.0);
  return a;
}

cv::Mat paper_texture(const cv::Mat& sample, cv::Size size, std::uint64_t seed) {
  check_image(sample, "paper sample", CV_8UC3);
  check_arg(size.width >= 1 && size.height >= 1, "size", size, "at least 1 x 1 px");
  // The sample's deviation from its mean, tapered to 0 over its outer eighth (a raised cosine), so
  // that its borders add no edges to the spectrum, and scaled so the texture keeps its variance.
  cv::Mat f;
  sample.convertTo(f, CV_64FC3);
  const cv::Scalar mean = cv::mean(f);
  const int w = f.cols, h = f.rows;
  const auto taper = [](int i, int n) {
    const double border = std::max(2.0, n / 8.0), d = std::min(i + 0.5, n - i - 0.5);
    return d >= border ? 1.0 : 0.5 - 0.5 * std::cos(3.141592653589793 * d / border);
  };
  double energy = 0;
  const int W = cv::getOptimalDFTSize(std::max(size.width, w)), H = cv::getOptimalDFTSize(std::max(size.height, h));
  std::vector<cv::Mat> spot(3);
  for (auto& s : spot) s = cv::Mat(H, W, CV_64FC1, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double t = taper(x, w) * taper(y, h);
      energy += t * t;
      const cv::Vec3d v = f.at<cv::Vec3d>(y, x);
      for (int c = 0; c < 3; ++c) spot[static_cast<std::size_t>(c)].at<double>(y, x) = (v[c] - mean[c]) * t;
    }
  }
  const double norm = 1.0 / std::sqrt(std::max(energy, 1e-12));
  // One field of white noise for the three channels keeps the sample's colour correlations.
  cv::Mat noise(H, W, CV_64FC1);
  Rng rng(seed);
  for (int y = 0; y < H; ++y) {
    auto* row = noise.ptr<double>(y);
    for (int x = 0; x < W; ++x) row[x] = rng.normal();
  }
  cv::Mat noise_f;
  cv::dft(noise, noise_f, cv::DFT_COMPLEX_OUTPUT);
  cv::Mat out(size, CV_8UC3);
  for (int c = 0; c < 3; ++c) {
    cv::Mat spot_f, product, field;
    cv::dft(spot[static_cast<std::size_t>(c)], spot_f, cv::DFT_COMPLEX_OUTPUT);
    cv::mulSpectrums(spot_f, noise_f, product, 0);
    cv::dft(product, field, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
    for (int y = 0; y < size.height; ++y) {
      const auto* in = field.ptr<double>(y);
      auto* o = out.ptr<cv::Vec3b>(y);
      for (int x = 0; x < size.width; ++x) o[x][c] = cv::saturate_cast<std::uint8_t>(mean[c] + norm * in[x]);
    }
  }
  return out;
}

cv::Mat paper_sample(const StyleAtlas& atlas) {
  if (!atlas.paper.empty()) return atlas.paper;
  // The largest corner squares whose inner corner lies kBandReach px beyond the rim.
  const double reach = atlas.radius + kBandReach;
  const int n = static_cast<int>(std::floor(std::min({atlas.center.x, atlas.center.y, atlas.rgb.cols - 1 - atlas.center.x,
                                                     atlas.rgb.rows - 1 - atlas.center.y}) -
                                            reach / std::sqrt(2.0)));
  if (n < 8) return {};
  const cv::Vec3d paper(atlas.background);
  double best = 1e300;
  cv::Mat pick;
  for (const cv::Point corner : {cv::Point(0, 0), cv::Point(atlas.rgb.cols - n, 0), cv::Point(0, atlas.rgb.rows - n),
                                 cv::Point(atlas.rgb.cols - n, atlas.rgb.rows - n)}) {
    const cv::Rect r(corner, cv::Size(n, n));
    const cv::Point2d mid(r.x + 0.5 * n, r.y + 0.5 * n);
    if (atlas.surroundings.known()) {  // only at a clean angle
      const double angle = std::atan2(-(mid.y - atlas.center.y), mid.x - atlas.center.x) * 180 / 3.141592653589793;
      if (!atlas.surroundings.clean(atlas.surroundings.sector_of(angle))) continue;
    }
    cv::Scalar mean, dev;
    cv::meanStdDev(atlas.rgb(r), mean, dev);
    const double score = cv::norm(cv::Vec3d(mean[0], mean[1], mean[2]) - paper) + 0.5 * (dev[0] + dev[1] + dev[2]) / 3;
    if (score < best) best = score, pick = atlas.rgb(r);
  }
  return pick.empty() ? pick : pick.clone();
}

cv::Mat background_sheet(const StyleAtlas& atlas, const Background& bg, cv::Size size) {
  bg.check();
  if (bg.kind == Background::Kind::Transparent) return {};
  if (bg.kind == Background::Kind::Paper) {
    const cv::Mat sample = paper_sample(atlas);
    if (!sample.empty()) return paper_texture(sample, size, bg.seed);
  }
  const cv::Vec3b c = bg.kind == Background::Kind::Colour ? bg.colour : atlas.background;
  return cv::Mat(size, CV_8UC3, cv::Scalar(c[0], c[1], c[2]));
}

cv::Mat compose(const Result& res, const cv::Mat& object, const StyleAtlas& atlas, const Background& bg) {
  return compose(res, object, atlas, bg, background_sheet(atlas, bg, res.rgb.size()));
}

cv::Mat compose(const Result& res, const cv::Mat& object, const StyleAtlas& atlas, const Background& bg,
                const cv::Mat& sheet) {
  bg.check();
  check_image(res.rgb, "result.rgb", CV_8UC3);
  check_image(object, "object", CV_8UC1);
  check_arg(res.coverage.size() == res.rgb.size() && object.size() == res.rgb.size(), "object size", object.size(),
            "the result's size");
  const cv::Vec3d paper(atlas.background);
  const cv::Mat sample = paper_sample(atlas);
  const double floor = grain_floor(sample, paper);
  const bool transparent = bg.kind == Background::Kind::Transparent;
  if (!transparent) {
    check_arg(sheet.type() == CV_8UC3 && sheet.size() == res.rgb.size(), "sheet size", sheet.size(),
              "background_sheet() of the result's size");
  }
  const int channels = transparent ? 4 : 3;
  const double scale = bg.bit_depth == 16 ? 65535.0 / 255.0 : 1.0;
  cv::Mat out(res.rgb.size(), CV_MAKETYPE(bg.bit_depth == 16 ? CV_16U : CV_8U, channels));
  const auto put = [&](int y, int x, const cv::Vec3d& rgb, double alpha) {
    double v[4] = {rgb[0], rgb[1], rgb[2], 255.0 * alpha};
    for (int c = 0; c < channels; ++c) {
      const double s = std::clamp(v[c], 0.0, 255.0) * scale;
      if (bg.bit_depth == 16) {
        out.ptr<std::uint16_t>(y)[x * channels + c] = static_cast<std::uint16_t>(std::lround(s));
      } else {
        out.ptr<std::uint8_t>(y)[x * channels + c] = static_cast<std::uint8_t>(std::lround(s));
      }
    }
  };
  for (int y = 0; y < out.rows; ++y) {
    const auto* c = res.rgb.ptr<cv::Vec3b>(y);
    const auto* drawn = res.coverage.ptr<std::uint8_t>(y);
    const auto* in = object.ptr<std::uint8_t>(y);
    for (int x = 0; x < out.cols; ++x) {
      const cv::Vec3d under = transparent ? paper : cv::Vec3d(sheet.at<cv::Vec3b>(y, x));
      if (drawn[x] && in[x]) {  // the object: opaque
        put(y, x, cv::Vec3d(c[x]), 1.0);
        continue;
      }
      const double a = drawn[x] ? ink_opacity(cv::Vec3d(c[x]), paper, floor) : 0.0;
      if (a <= 0) {
        put(y, x, under, 0.0);
        continue;
      }
      // The ink whose layer of opacity a over the paper makes c (clamped where a is below the least).
      cv::Vec3d ink = paper + (cv::Vec3d(c[x]) - paper) * (1.0 / a);
      for (int k = 0; k < 3; ++k) ink[k] = std::clamp(ink[k], 0.0, 255.0);
      put(y, x, transparent ? ink : a * ink + (1 - a) * under, a);
    }
  }
  return out;
}

}  // namespace ss::synth
