#include "ss/core/gbuffer.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/image_io.hpp"
#include "ss/core/row_bands.hpp"

namespace ss {

namespace {

std::string pixel_name(int x, int y) { return "(" + std::to_string(x) + ", " + std::to_string(y) + ")"; }

struct Offset {
  int dx, dy;
  float dist;
};

// Offsets within a disc of radius band, nearest first (stable order for equal distances).
std::vector<Offset> offsets_by_distance(int band) {
  std::vector<Offset> off;
  for (int dy = -band; dy <= band; ++dy) {
    for (int dx = -band; dx <= band; ++dx) {
      const float d = std::sqrt(static_cast<float>(dx * dx + dy * dy));
      if (d <= band + 1e-4f && (dx != 0 || dy != 0)) off.push_back({dx, dy, d});
    }
  }
  std::stable_sort(off.begin(), off.end(), [](const Offset& a, const Offset& b) { return a.dist < b.dist; });
  return off;
}

}  // namespace

void ensure_exclusive(cv::Mat& m, int rows, int cols, int type) {
  // A buffer nobody else holds (refcount 1, our own allocation, whole and continuous) is reused:
  // writing into it cannot change anything another Mat sees, and fresh pages cost time.
  const bool reusable = !m.empty() && m.rows == rows && m.cols == cols && m.type() == type && m.u != nullptr &&
                        m.u->refcount == 1 && m.isContinuous() && m.data == m.datastart;
  if (!reusable) m = cv::Mat(rows, cols, type);
}

void GBuffer::check() const {
  check_image(mask, "gbuffer.mask", CV_8UC1);
  check_image(normals, "gbuffer.normals", CV_32FC3);
  check_arg(normals.size() == mask.size(), "gbuffer.normals size", normals.size(), "the mask's size");
  if (!depth.empty()) check_arg(depth.size() == mask.size() && depth.type() == CV_32FC1, "gbuffer.depth", depth.size(), "CV_32FC1 of the mask's size");
  check_arg(cv::countNonZero(mask) > 0, "gbuffer.mask", "empty", "at least one object pixel");
  if (!nearest.empty()) {
    check_arg(nearest.size() == mask.size() && nearest.type() == CV_32SC2, "gbuffer.nearest", nearest.size(), "CV_32SC2 of the mask's size");
    check_arg(band_distance.size() == mask.size() && band_distance.type() == CV_32FC1, "gbuffer.band_distance", band_distance.size(), "CV_32FC1 of the mask's size");
  }
  constexpr double kLow = 1.0 - 1e-3 * (1.0 - 1e-9), kHigh = 1.0 + 1e-3 * (1.0 - 1e-9);  // safely inside
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<std::uint8_t>(y);
    const auto* n = normals.ptr<cv::Vec3f>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (!m[x]) continue;
      // |len - 1| <= 1e-3 as squares (no square root per pixel); the length only for the message.
      const double l2 = double(n[x][0]) * n[x][0] + double(n[x][1]) * n[x][1] + double(n[x][2]) * n[x][2];
      if (l2 >= kLow * kLow && l2 <= kHigh * kHigh) continue;  // false for NaN
      const double len = cv::norm(cv::Vec3d(n[x]));
      if (!std::isfinite(len) || std::abs(len - 1.0) > 1e-3) {
        fail_arg("gbuffer.normals at " + pixel_name(x, y), std::to_string(len) + " long", "a finite unit normal inside the mask");
      }
    }
  }
}

void compute_silhouette_band(GBuffer& gb, int band) {
  check_image(gb.mask, "gbuffer.mask", CV_8UC1);
  check_arg(band >= 0 && band <= 256, "band", band, "0 to 256 px");
  const int W = gb.mask.cols, H = gb.mask.rows;
  gb.band = band;
  ensure_exclusive(gb.nearest, H, W, CV_32SC2);
  ensure_exclusive(gb.band_distance, H, W, CV_32FC1);
  gb.nearest.setTo(cv::Scalar(-1, -1));
  gb.band_distance.setTo(std::numeric_limits<float>::infinity());
  // The exact Euclidean distance transform (Felzenszwalb's algorithm with DIST_MASK_PRECISE) says
  // how far each background pixel is from the object. Pixels beyond the band are skipped, and the
  // search over offsets, nearest first, starts just short of that distance; the first object pixel
  // it meets is the same one a search from the first offset would meet, so the result is identical
  // to the plain search (the core tests compare them), only without scanning the empty disc.
  if (band == 0 || cv::countNonZero(gb.mask) == 0) {
    gb.band_distance.setTo(0.f, gb.mask);
    return;
  }
  // Only the object's bounding box grown by the band (and a pixel) holds band pixels, and the
  // nearest object pixel of each of its pixels lies inside it: the distance transform of that box
  // is the whole image's there.
  const cv::Rect box = (cv::boundingRect(gb.mask) + cv::Size(2 * band + 2, 2 * band + 2) - cv::Point(band + 1, band + 1)) &
                       cv::Rect(0, 0, W, H);
  cv::Mat background = gb.mask(box) == 0, object_distance;
  cv::distanceTransform(background, object_distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const std::vector<Offset> off = offsets_by_distance(band);
  const float slack = 0.5f;  // far more than the float rounding of either distance
  const std::uint8_t* mask = gb.mask.data;
  const std::size_t step = gb.mask.step[0];
  for (int y = box.y; y < box.y + box.height; ++y) {
    const auto* m = gb.mask.ptr<std::uint8_t>(y);
    const float* od = object_distance.ptr<float>(y - box.y);  // from column box.x
    auto* near = gb.nearest.ptr<cv::Vec2i>(y);
    auto* dist = gb.band_distance.ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (m[x]) {
        dist[x] = 0.f;
        continue;
      }
      const float d = od[x - box.x];
      if (d > band + slack) continue;
      const float from = d - slack;
      auto o = std::lower_bound(off.begin(), off.end(), from, [](const Offset& a, float v) { return a.dist < v; });
      for (; o != off.end(); ++o) {
        const int sx = x + o->dx, sy = y + o->dy;
        if (sx < 0 || sy < 0 || sx >= W || sy >= H) continue;
        if (mask[std::size_t(sy) * step + std::size_t(sx)]) {
          near[x] = {sx, sy};
          dist[x] = o->dist;
          break;
        }
      }
    }
  }
}

namespace {

// The object of a mask image: 255 where it is not 0, else 0.
cv::Mat object_of(const cv::Mat& mask) {
  cv::Mat object(mask.size(), CV_8UC1);
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<std::uint8_t>(y);
    auto* out = object.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) out[x] = m[x] ? 255 : 0;
  }
  return object;
}

// A mask file's object and its silhouette band (compute_silhouette_band, whose error, if any, is
// kept to be thrown where gbuffer_in_place would throw it): what load_gbuffer makes beside the
// normal map's decoding, as it reads the mask alone.
struct BandedMask {
  cv::Mat mask;  // as the file holds it
  GBuffer band;  // mask (the object), band, band_distance, nearest
  std::exception_ptr error;
};

BandedMask banded_mask(const std::string& mask_path, int band) {
  BandedMask b;
  b.mask = load_gray8(mask_path);
  b.band.mask = object_of(b.mask);
  try {
    compute_silhouette_band(b.band, band);
  } catch (const std::invalid_argument&) {
    b.error = std::current_exception();
  }
  return b;
}

// Each object pixel's normal of `normals` inside `mask` checked and divided by its length, in
// place, 0 outside (with `from_unit_range`, first n = 2 v - 1 per channel, as a PNG stores n * 0.5 +
// 0.5); with kWriteObject, the object (255 inside, 0 outside) written to `object` in the same pass.
template <bool kWriteObject>
void normalise_inside(cv::Mat& normals, const cv::Mat& mask, bool from_unit_range, cv::Mat& object) {
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<std::uint8_t>(y);
    [[maybe_unused]] std::uint8_t* out = kWriteObject ? object.ptr<std::uint8_t>(y) : nullptr;
    auto* row = normals.ptr<cv::Vec3f>(y);
    for (int x = 0; x < mask.cols; ++x) {
      const bool in = m[x] != 0;
      if constexpr (kWriteObject) out[x] = in ? 255 : 0;
      if (!in) {
        row[x] = cv::Vec3f(0.f, 0.f, 0.f);
        continue;
      }
      cv::Vec3f n = row[x];
      if (from_unit_range) n = cv::Vec3f(n[0] * 2.f - 1.f, n[1] * 2.f - 1.f, n[2] * 2.f - 1.f);  // exact: 2 v is
      const float len = std::sqrt(n.dot(n));
      if (!std::isfinite(len)) fail_arg("normal at " + pixel_name(x, y), "not finite", "finite values");
      if (len < 0.8f || len > 1.2f) {
        fail_arg("normal at " + pixel_name(x, y), std::to_string(len) + " long", "a unit normal (length 0.8 to 1.2 is renormalised)");
      }
      row[x] = n / len;
    }
  }
}

// The G-buffer of `normals` (CV_32FC3, this function's to overwrite) inside `mask`: one pass over
// the image (a normal map is the largest thing a render reads). The object mask and the silhouette
// band are `banded`'s when given (made from the same mask beside the decode), else made here.
GBuffer gbuffer_in_place(cv::Mat normals, const cv::Mat& mask, bool from_unit_range, int band,
                         BandedMask* banded = nullptr) {
  GBuffer gb;
  if (banded) {
    gb.mask = banded->band.mask;  // object_of(mask)
    normalise_inside<false>(normals, mask, from_unit_range, gb.mask);
  } else {
    gb.mask = cv::Mat(mask.size(), CV_8UC1);
    normalise_inside<true>(normals, mask, from_unit_range, gb.mask);
  }
  gb.normals = std::move(normals);
  check_arg(cv::countNonZero(gb.mask) > 0, "mask", "empty", "at least one object pixel");
  if (!banded) {
    compute_silhouette_band(gb, band);
    return gb;
  }
  if (banded->error) std::rethrow_exception(banded->error);
  gb.band = banded->band.band;
  gb.band_distance = std::move(banded->band.band_distance);
  gb.nearest = std::move(banded->band.nearest);
  return gb;
}

}  // namespace

GBuffer gbuffer_from_normals(const cv::Mat& normals, const cv::Mat& mask, int band) {
  check_image(normals, "normals", CV_32FC3);
  check_image(mask, "mask", CV_8UC1);
  check_arg(mask.size() == normals.size(), "mask size", mask.size(), "the normal map's size " + to_display(normals.size()));
  return gbuffer_in_place(normals.clone(), mask, false, band);
}

GBuffer load_gbuffer(const std::string& normals_path, const std::string& mask_path, int band, int threads) {
  const std::launch policy = launch_policy(threads);  // refuses a negative count first
  // A mask file and its silhouette band are made on a thread of their own while the normal map
  // decodes (a third of the work, on the other core) when the caller gives more than one thread,
  // else after it on this one; the errors are thrown in the same order either way, the normal
  // map's first (the mask's work is waited for, or run, either way).
  std::future<BandedMask> banding;
  if (!mask_path.empty()) banding = std::async(policy, banded_mask, mask_path, band);
  cv::Mat alpha;
  cv::Mat stored = load_rgb32f(normals_path, &alpha);  // [0,1] for PNG, raw for EXR
  const bool is_float_file = [&] {
    const std::string ext = normals_path.substr(normals_path.find_last_of('.') + 1);
    return ext == "exr" || ext == "EXR";
  }();
  cv::Mat mask;
  std::optional<BandedMask> banded;
  if (!mask_path.empty()) {
    banded.emplace(banding.get());
    mask = banded->mask;
    if (mask.size() != stored.size()) {
      fail_input("mask", mask_path, "is " + to_display(mask.size()) + " but the normal map is " + to_display(stored.size()));
    }
  } else if (!alpha.empty()) {
    mask = alpha;
  } else {
    mask = cv::Mat(stored.size(), CV_8UC1);
    for (int y = 0; y < stored.rows; ++y) {
      for (int x = 0; x < stored.cols; ++x) {
        const cv::Vec3f v = stored.at<cv::Vec3f>(y, x);
        mask.at<std::uint8_t>(y, x) = (v[0] != 0.f || v[1] != 0.f || v[2] != 0.f) ? 255 : 0;
      }
    }
  }
  try {
    // stored: CV_32FC3, ours
    return gbuffer_in_place(std::move(stored), mask, !is_float_file, band, banded ? &*banded : nullptr);
  } catch (const std::invalid_argument& e) {
    fail_input("normal map", normals_path,
               std::string(e.what()) + (mask_path.empty() ? std::string() : " (with mask '" + mask_path + "')"));
  }
}

cv::Mat encode_normals(const GBuffer& gb, int depth) {
  check_arg(depth == CV_8U || depth == CV_16U, "depth", depth, "CV_8U or CV_16U");
  const double scale = depth == CV_8U ? 255.0 : 65535.0;
  cv::Mat out(gb.normals.size(), CV_MAKETYPE(depth, 3), cv::Scalar(0, 0, 0));
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      if (!gb.mask.at<std::uint8_t>(y, x)) continue;
      const cv::Vec3f n = gb.normals.at<cv::Vec3f>(y, x);
      for (int c = 0; c < 3; ++c) {
        const double v = std::clamp(std::round((n[c] * 0.5 + 0.5) * scale), 0.0, scale);
        if (depth == CV_8U) out.at<cv::Vec3b>(y, x)[c] = static_cast<std::uint8_t>(v);
        else out.at<cv::Vec3w>(y, x)[c] = static_cast<std::uint16_t>(v);
      }
    }
  }
  return out;
}

}  // namespace ss
