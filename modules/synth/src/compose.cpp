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
#include "ss/core/row_bands.hpp"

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

// compose()'s pixels into rows first to end - 1 of `out` (T: 8 or 16-bit samples; 3 channels over
// `sheet`, 4 with alpha over the paper colour when `sheet` is empty). The object and the pixels
// without ink are copies of whole levels (times 257 in 16 bits), so they skip the band's arithmetic
// and give its bytes.
template <class T>
void compose_rows(const Result& res, const cv::Mat& object, const cv::Vec3d& paper, double floor, const cv::Mat& sheet,
                  cv::Mat& out, int first, int end) {
  const bool transparent = sheet.empty();
  const int channels = transparent ? 4 : 3;
  constexpr int kScale = sizeof(T) == 2 ? 257 : 1;  // 65535 / 255
  constexpr int kOpaque = 255 * kScale;
  const cv::Vec3b paper_levels(static_cast<std::uint8_t>(paper[0]), static_cast<std::uint8_t>(paper[1]),
                               static_cast<std::uint8_t>(paper[2]));
  for (int y = first; y < end; ++y) {
    const auto* c = res.rgb.ptr<cv::Vec3b>(y);
    const auto* drawn = res.coverage.ptr<std::uint8_t>(y);
    const auto* in = object.ptr<std::uint8_t>(y);
    const auto* under_row = transparent ? nullptr : sheet.ptr<cv::Vec3b>(y);
    T* o = out.ptr<T>(y);
    for (int x = 0; x < out.cols; ++x, o += channels) {
      const cv::Vec3b& under = transparent ? paper_levels : under_row[x];
      if (drawn[x] && in[x]) {  // the object: opaque
        for (int k = 0; k < 3; ++k) o[k] = static_cast<T>(c[x][k] * kScale);
        if (transparent) o[3] = static_cast<T>(kOpaque);
        continue;
      }
      const double a = drawn[x] ? ink_opacity(cv::Vec3d(c[x]), paper, floor) : 0.0;
      if (a <= 0) {
        for (int k = 0; k < 3; ++k) o[k] = static_cast<T>(under[k] * kScale);
        if (transparent) o[3] = 0;
        continue;
      }
      // The ink whose layer of opacity a over the paper makes c (clamped where a is below the least).
      cv::Vec3d ink = paper + (cv::Vec3d(c[x]) - paper) * (1.0 / a);
      for (int k = 0; k < 3; ++k) ink[k] = std::clamp(ink[k], 0.0, 255.0);
      const cv::Vec3d v = transparent ? ink : a * ink + (1 - a) * cv::Vec3d(under);
      for (int k = 0; k < 3; ++k) o[k] = static_cast<T>(std::lround(std::clamp(v[k], 0.0, 255.0) * kScale));
      if (transparent) o[3] = static_cast<T>(std::lround(255.0 * a * kScale));
    }
  }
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
  const cv::Scalar mean = cv::mean(sample);
  const int w = sample.cols, h = sample.rows;
  const auto taper = [](int i, int n) {
    const double border = std::max(2.0, n / 8.0), d = std::min(i + 0.5, n - i - 0.5);
    return d >= border ? 1.0 : 0.5 - 0.5 * std::cos(3.141592653589793 * d / border);
  };
  // Real transforms in single precision (packed CCS spectra), over the least fast size that holds
  // the image, so the texture has no period within it.
  const int W = cv::getOptimalDFTSize(std::max(size.width, w)), H = cv::getOptimalDFTSize(std::max(size.height, h));
  cv::Mat taper_weights(h, w, CV_64FC1);
  double energy = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double t = taper(x, w) * taper(y, h);
      energy += t * t;
      taper_weights.at<double>(y, x) = t;
    }
  }
  const double norm = 1.0 / std::sqrt(std::max(energy, 1e-12));
  // One field of white noise for the three channels keeps the sample's colour correlations. It is
  // uniform of variance 1, not normal: the spectrum (the texture's look) is the same for any white
  // noise of that variance, and each texture pixel sums the noise under the whole spot, so it is
  // Gaussian all the same (the central limit), at a fiftieth of the cost of normal deviates.
  cv::Mat noise(H, W, CV_32FC1);
  Rng rng(seed);
  constexpr float kUnitVariance = 3.4641016f;  // sqrt(12): uniform on [-1/2, 1/2] scaled to variance 1
  for (int y = 0; y < H; ++y) {
    auto* row = noise.ptr<float>(y);
    for (int x = 0; x < W; x += 2) {
      const std::uint64_t bits = rng.next_u64();
      row[x] = (static_cast<float>(static_cast<std::uint32_t>(bits)) * 0x1p-32f - 0.5f) * kUnitVariance;
      if (x + 1 < W) row[x + 1] = (static_cast<float>(static_cast<std::uint32_t>(bits >> 32)) * 0x1p-32f - 0.5f) * kUnitVariance;
    }
  }
  cv::Mat noise_f;
  cv::dft(noise, noise_f, 0);
  // One channel at a time through the same buffers (each a few MB: their pages are most of the
  // texture's memory); the noise's own buffer takes the field.
  cv::Mat spot(H, W, CV_32FC1, cv::Scalar(0)), spot_f, product;
  cv::Mat& field = noise;
  cv::Mat out(size, CV_8UC3);
  for (int c = 0; c < 3; ++c) {
    for (int y = 0; y < h; ++y) {
      const auto* in = sample.ptr<cv::Vec3b>(y);
      const auto* t = taper_weights.ptr<double>(y);
      auto* row = spot.ptr<float>(y);
      for (int x = 0; x < w; ++x) row[x] = static_cast<float>((in[x][c] - mean[c]) * t[x]);
    }
    cv::dft(spot, spot_f, 0, h);  // only the spot's rows are not 0
    cv::mulSpectrums(spot_f, noise_f, product, 0);
    cv::dft(product, field, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT, size.height);  // the rows kept
    const float m = static_cast<float>(mean[c]), k = static_cast<float>(norm);
    for (int y = 0; y < size.height; ++y) {
      const auto* in = field.ptr<float>(y);
      auto* o = out.ptr<cv::Vec3b>(y);
      for (int x = 0; x < size.width; ++x) o[x][c] = cv::saturate_cast<std::uint8_t>(m + k * in[x]);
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

cv::Mat compose(const Result& res, const cv::Mat& object, const StyleAtlas& atlas, const Background& bg, int threads) {
  return compose(res, object, atlas, bg, background_sheet(atlas, bg, res.rgb.size()), threads);
}

cv::Mat compose(const Result& res, const cv::Mat& object, const StyleAtlas& atlas, const Background& bg,
                const cv::Mat& sheet, int threads) {
  bg.check();
  thread_count(threads);  // refuses a negative count before any work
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
  cv::Mat out(res.rgb.size(), CV_MAKETYPE(bg.bit_depth == 16 ? CV_16U : CV_8U, transparent ? 4 : 3));
  const cv::Mat under = transparent ? cv::Mat() : sheet;
  const auto rows = [&](int first, int end) {
    if (bg.bit_depth == 16) {
      compose_rows<std::uint16_t>(res, object, paper, floor, under, out, first, end);
    } else {
      compose_rows<std::uint8_t>(res, object, paper, floor, under, out, first, end);
    }
  };
  // Bands of rows at once on the caller's threads (the write stage waits for this): each pixel is
  // its own, so the bytes are one thread's, and compose_rows throws nothing.
  for_index_bands(out.rows, threads, [&](int, int first, int end) { rows(first, end); });
  return out;
}

}  // namespace ss::synth
