// Search::Coherent: the targeted search with a finished-half neighbourhood, a tone guide and
// Ashikhmin coherence candidates (see the synth README, "Beyond the paper").
//
// Exact definitions:
//  * Tone guide of the atlas G_a: the atlas luminance (0..255) blurred by a Gaussian of
//    `tone_sigma` px inside the disc only (normalised convolution with the disc mask, so the paper
//    around the sphere does not bleed in). The target's tone at object pixel q is G_a read
//    bilinearly at c_q = normal_to_pixel(n_q, inset).
//  * Pass 0 reads the finished half of the `patch` x `patch` neighbourhood: offsets o with
//    o.y < 0, or o.y = 0 and o.x < 0, whose pixel q + o is an object pixel already drawn. Later
//    passes read every offset but the centre (all object pixels are drawn by then). Pixels
//    outside the object are not compared.
//  * Candidates, in this order: with `coherence`, for each compared neighbour q + o (offsets in
//    decreasing weight, then row-major) the pixel source(q + o) - o (Ashikhmin); then the
//    `window` x `window` atlas pixels around the atlas pixel nearest c_q (moved inward to stay
//    inside the atlas, as in the targeted search), row-major. A candidate is kept once (first
//    occurrence), and only if it lies inside the atlas image and within radius - 0.5 of the disc
//    centre (object pixels never copy an outline drawn outside the rim).
//  * Score E(k) = [T(k) + N(k)] * f in float, f = coherence_factor for coherence candidates and 1
//    for the window. T(k) = tone_weight * (G_a(k) - G_a(c_q))^2 + position_weight * |k - c_q|^2
//    + tone_feedback * F(k)^2 (F below), summed in that order. N(k) = sum_o w'(o) (Y_a(k + o) + s
//    - Y_o(q + o))^2 over the compared offsets, w'(o) = float(w(o)) * (1 / W) with W the float sum
//    of the compared float(w(o)) in decreasing weight, then row-major, order; s the tone shift. N is summed in 8
//    lanes, as the AVX2 code does: the patch row dy = -P..P is laid out in lanes dx = -P..P (P the
//    half size), padded with zero weights to a multiple of 8; lane l accumulates
//    acc_l += w' * (d * d) over the rows top to bottom, then the row's 8-lane chunks left to right;
//    then N = ((acc_0 + acc_4) + (acc_2 + acc_6)) + ((acc_1 + acc_5) + (acc_3 + acc_7)).
//    w as in the targeted search; Y_a beyond the atlas edge is the paper's luminance. The first
//    candidate is the first best; another replaces it only when E(k) < best / f, and best = E * f.
//  * After each sweep the silhouette band is drawn as the targeted search draws it (complete
//    neighbourhood over the current output, window around the silhouette start, the start first
//    and replaced only by a strictly smaller sum), the sums sum_o w(o) (Y_a(k + o) - Y_o(q + o))^2
//    (weights not normalised) taken in the lanes of N(k).
#include "coherent.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/core/cancel.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/round.hpp"
#include "ss/synth/synth.hpp"
#include "simd.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SS_COHERENT_X86 1
#endif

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

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// One float per pixel, padded by `pad` on every side with `fill`, and `kLanes` more floats at the
// end: the lane sums read a patch row in whole 8-lane chunks, up to 7 floats past its last pixel.
constexpr int kLanes = 8;
struct Padded {
  int w = 0, h = 0, pad = 0;
  std::vector<float> v;
  Padded(int w_, int h_, int pad_, float fill)
      : w(w_), h(h_), pad(pad_), v(static_cast<std::size_t>(w_ + 2 * pad_) * (h_ + 2 * pad_) + kLanes, fill) {}
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y + pad) * (w + 2 * pad) + (x + pad); }
  float& at(int x, int y) { return v[static_cast<std::size_t>(y + pad) * (w + 2 * pad) + (x + pad)]; }
  float at(int x, int y) const { return v[static_cast<std::size_t>(y + pad) * (w + 2 * pad) + (x + pad)]; }
};

struct Offset {
  int dx, dy;
  double w;
};

// N(k) of the definition for `n` candidates: candidate i's Y_a window starts at a + off[i] (Y_a at
// (k.x - P, k.y - P)), rows `stride` apart; `t` = the output's neighbourhood Y_o(q - P .. q + P),
// read in place (rows `tstride` apart, each row's 8-lane chunks left to right: the lanes past the
// patch and those not compared carry weight 0, so any finite value there adds exactly +0); `w` = the
// weights w' in `rows` x `chunks` chunks of 8 lanes; sh[i] the candidate's shift. Writes out[i].
using LaneSumsFn = void (*)(const float* a, std::ptrdiff_t stride, const std::ptrdiff_t* off, const float* sh,
                            int n, const float* t, std::ptrdiff_t tstride, const float* w, int rows, int chunks,
                            float* out);

void lane_sums_scalar(const float* a, std::ptrdiff_t stride, const std::ptrdiff_t* off, const float* sh, int n,
                      const float* t, std::ptrdiff_t tstride, const float* w, int rows, int chunks, float* out) {
  for (int i = 0; i < n; ++i) {
    float acc[kLanes] = {};
    for (int r = 0; r < rows; ++r) {
      for (int j = 0; j < chunks; ++j) {
        const float* ar = a + off[i] + r * stride + j * kLanes;
        const float* tr = t + r * tstride + j * kLanes;
        const int c = (r * chunks + j) * kLanes;
        for (int l = 0; l < kLanes; ++l) {
          const float d = (ar[l] + sh[i]) - tr[l];
          acc[l] = acc[l] + w[c + l] * (d * d);
        }
      }
    }
    out[i] = ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]));
  }
}

#ifdef SS_COHERENT_X86
// ROWS > 0: one chunk per row and ROWS rows known at compile time (patches up to 7, unrolled);
// ROWS = 0: any `rows` x `chunks`.
template <int ROWS>
__attribute__((target("avx2"))) void lane_sums_avx2(const float* a, std::ptrdiff_t stride, const std::ptrdiff_t* off,
                                                    const float* sh, int n, const float* t, std::ptrdiff_t tstride,
                                                    const float* w, int rows, int chunks, float* out) {
  constexpr bool kFixed = ROWS > 0;
  const int R = kFixed ? ROWS : rows, C = kFixed ? 1 : chunks;
  for (int i = 0; i < n; ++i) {
    __m256 acc = _mm256_setzero_ps();
    const __m256 shv = _mm256_set1_ps(sh[i]);
    const float* ai = a + off[i];
    for (int r = 0; r < R; ++r) {
      for (int j = 0; j < C; ++j) {
        const int c = (r * C + j) * kLanes;
        const __m256 d = _mm256_sub_ps(_mm256_add_ps(_mm256_loadu_ps(ai + r * stride + j * kLanes), shv),
                                       _mm256_loadu_ps(t + r * tstride + j * kLanes));
        acc = _mm256_add_ps(acc, _mm256_mul_ps(_mm256_loadu_ps(w + c), _mm256_mul_ps(d, d)));
      }
    }
    // ((0 + 4) + (2 + 6)) + ((1 + 5) + (3 + 7)), as lane_sums_scalar.
    const __m128 s = _mm_add_ps(_mm256_castps256_ps128(acc), _mm256_extractf128_ps(acc, 1));
    const __m128 u = _mm_add_ps(s, _mm_movehl_ps(s, s));
    out[i] = _mm_cvtss_f32(_mm_add_ss(u, _mm_shuffle_ps(u, u, 1)));
  }
}
#endif

// The lane sums for `rows` x `chunks` (rows of one chunk, up to 7, get an unrolled kernel).
LaneSumsFn pick_lane_sums(int rows, int chunks) {
#ifdef SS_COHERENT_X86
  if (pick_simd() != Simd::Scalar) {
    if (chunks == 1) {
      switch (rows) {
        case 1: return &lane_sums_avx2<1>;
        case 2: return &lane_sums_avx2<2>;
        case 3: return &lane_sums_avx2<3>;
        case 4: return &lane_sums_avx2<4>;
        case 5: return &lane_sums_avx2<5>;
        case 6: return &lane_sums_avx2<6>;
        case 7: return &lane_sums_avx2<7>;
        default: break;
      }
    }
    return &lane_sums_avx2<0>;
  }
#endif
  (void)rows;
  (void)chunks;
  return &lane_sums_scalar;
}

class Coherent {
 public:
  Coherent(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, Result& res, const std::vector<cv::Point>& band)
      : atlas_(atlas), gb_(gb), o_(o), res_(res), ph_(o.patch / 2), wh_(o.window / 2),
        ya_(atlas.rgb.cols, atlas.rgb.rows, o.patch / 2, luminance(atlas.background)),
        yo_(gb.size().width, gb.size().height, o.patch / 2, luminance(atlas.background)),
        guide_(tone_guide(atlas, o.tone_sigma)),
        fguide_(o.tone_feedback > 0 && o.feedback_sigma != o.tone_sigma ? tone_guide(atlas, o.feedback_sigma) : guide_),
        stamp_(ya_.v.size(), 0),
        drawn_(gb.size(), CV_8U, cv::Scalar(0)) {
    for (int y = 0; y < atlas.rgb.rows; ++y) {
      for (int x = 0; x < atlas.rgb.cols; ++x) ya_.at(x, y) = luminance(atlas.rgb.at<cv::Vec3b>(y, x));
    }
    // Y_o starts as the paper's luminance (the initial image outside the object and the band) and
    // the band's initial colours; object pixels are only read once drawn, which sets them.
    for (const cv::Point& q : band) yo_.at(q.x, q.y) = luminance(res.rgb.at<cv::Vec3b>(q));
    const double rr = atlas.radius - 0.5;
    max_r2_ = rr * rr;
    for (int dy = -ph_; dy <= ph_; ++dy) {
      for (int dx = -ph_; dx <= ph_; ++dx) {
        const double w = o.weighting == Weighting::Uniform ? 1.0 : std::exp(-(dx * dx + dy * dy) / (2.0 * o.sigma * o.sigma));
        full_.push_back({dx, dy, w});
        if (dy < 0 || (dy == 0 && dx < 0)) causal_.push_back({dx, dy, w});
      }
    }
    auto by_weight = [](const Offset& a, const Offset& b) { return a.w > b.w; };
    std::stable_sort(causal_.begin(), causal_.end(), by_weight);
    nb_.resize(full_.size());
    chunks_ = (o.patch + kLanes - 1) / kLanes;
    lw_.assign(static_cast<std::size_t>(o.patch) * chunks_ * kLanes, 0.f);
    const std::size_t max_candidates = full_.size() + static_cast<std::size_t>(o.window) * o.window;
    ck_.resize(max_candidates);
    coff_.resize(max_candidates);
    for (auto* v : {&csh_, &cf_, &ce_, &cn_}) v->resize(max_candidates);
    // inside_ and guide_p_ in Y_a's padded layout, so that one index serves a candidate's tests
    // and reads (coherence candidates lie up to P px outside the atlas: inside_ is 0 there).
    inside_.assign(ya_.v.size(), 0);
    guide_p_.assign(ya_.v.size(), 0.f);
    for (int y = 0; y < atlas.rgb.rows; ++y) {
      for (int x = 0; x < atlas.rgb.cols; ++x) {
        const double dx = x - atlas.center.x, dy = y - atlas.center.y;
        inside_[ya_.index(x, y)] = dx * dx + dy * dy <= max_r2_ ? 1 : 0;
        guide_p_[ya_.index(x, y)] = guide_.at<float>(y, x);
      }
    }
  }

  [[gnu::noinline]] void sweep(int pass) {
    const std::vector<Offset>& offs = pass == 0 ? causal_ : without_centre();
    rows_ = pass == 0 ? ph_ + 1 : o_.patch;  // the finished half has no rows below q
    lane_sums_ = pick_lane_sums(rows_, chunks_);
    {
      const int L = chunks_ * kLanes;
      float wsum = 0;
      for (const Offset& of : offs) wsum += static_cast<float>(of.w);
      lw_all_.assign(lw_.size(), 0.f);
      for (const Offset& of : offs) lw_all_[(of.dy + ph_) * L + of.dx + ph_] = static_cast<float>(of.w) * (1.f / wsum);
    }
    const int W = gb_.mask.cols, H = gb_.mask.rows, R = o_.feedback_radius;
    taps_.clear();
    for (const Offset& of : offs) {
      taps_.push_back({of.dx, of.dy, static_cast<float>(of.w), (of.dy + ph_) * chunks_ * kLanes + of.dx + ph_,
                       static_cast<std::ptrdiff_t>(of.dy) * W + of.dx});
    }
    feedback_ = pass == 0 && o_.tone_feedback > 0;
    if (feedback_) {
      colsum_.assign(W, 0.0);
      colcnt_.assign(W, 0.0);
      cp_.assign(W + 1, 0.0);
      cc_.assign(W + 1, 0.0);
      rp_.assign(W + 1, 0.0);
      rc_.assign(W + 1, 0.0);
    }
    for (int y = 0; y < H; ++y) {
      throw_if_cancelled();
      if (feedback_) {
        // colsum_ / colcnt_: drawn object luminance and count in rows y-R .. y-1, per column.
        auto add_row = [&](int r, double sign) {
          if (r < 0) return;
          const auto* d = drawn_.ptr<std::uint8_t>(r);
          for (int x = 0; x < W; ++x) {
            if (d[x]) {
              colsum_[x] += sign * yo_.at(x, r);
              colcnt_[x] += sign;
            }
          }
        };
        add_row(y - 1, 1.0);
        add_row(y - 1 - R, -1.0);
        for (int x = 0; x < W; ++x) {
          cp_[x + 1] = cp_[x] + colsum_[x];
          cc_[x + 1] = cc_[x] + colcnt_[x];
        }
      }
      const auto* m = gb_.mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < W; ++x) {
        if (m[x]) draw_object(x, y);
        if (feedback_) {
          const bool d = m[x] != 0;
          rp_[x + 1] = rp_[x] + (d ? yo_.at(x, y) : 0.0);
          rc_[x + 1] = rc_[x] + (d ? 1.0 : 0.0);
        }
      }
    }
  }

  // The targeted search's silhouette pass: complete neighbourhood, window around the start; the
  // sums sum_o w(o) (Y_a(k + o) - Y_o(q + o))^2 (weights not normalised) in the lanes of N(k).
  [[gnu::noinline]] void silhouette(const std::vector<cv::Point>& band, const std::vector<cv::Point2d>& starts) {
    const int L = chunks_ * kLanes;
    const LaneSumsFn sums = pick_lane_sums(o_.patch, chunks_);
    std::vector<float> w(static_cast<std::size_t>(o_.patch) * L, 0.f);
    for (const Offset& of : full_) w[(of.dy + ph_) * L + of.dx + ph_] = static_cast<float>(of.w);
    const std::ptrdiff_t astride = ya_.w + 2 * ph_, ostride = yo_.w + 2 * ph_;
    const std::ptrdiff_t a00 = &ya_.at(-ph_, -ph_) - ya_.v.data();
    for (std::size_t i = 0; i < band.size(); ++i) {
      if (i % 4096 == 0) throw_if_cancelled();
      const cv::Point q = band[i];
      const cv::Point c = clamp_centre(starts[i]);
      // The centre first, then the window row-major.
      int nk = 0;
      ck_[nk++] = c;
      for (int dy = -wh_; dy <= wh_; ++dy) {
        for (int dx = -wh_; dx <= wh_; ++dx) {
          if (dx != 0 || dy != 0) ck_[nk++] = {c.x + dx, c.y + dy};
        }
      }
      for (int j = 0; j < nk; ++j) {
        coff_[j] = a00 + ck_[j].y * astride + ck_[j].x;
        csh_[j] = 0.f;
      }
      sums(ya_.v.data(), astride, coff_.data(), csh_.data(), nk, &yo_.at(q.x - ph_, q.y - ph_), ostride, w.data(),
           o_.patch, chunks_, cn_.data());
      int b = 0;
      for (int j = 1; j < nk; ++j) {
        if (cn_[j] < cn_[b]) b = j;
      }
      put(q.x, q.y, ck_[b]);
    }
  }

 private:
  const std::vector<Offset>& without_centre() {
    if (others_.empty()) {
      for (const Offset& of : full_) {
        if (of.dx != 0 || of.dy != 0) others_.push_back(of);
      }
      std::stable_sort(others_.begin(), others_.end(), [](const Offset& a, const Offset& b) { return a.w > b.w; });
    }
    return others_;
  }

  cv::Point clamp_centre(cv::Point2d p) const {
    const long x = round_half_away(p.x), y = round_half_away(p.y);
    return {static_cast<int>(std::clamp<long>(x, wh_, atlas_.rgb.cols - 1 - wh_)),
            static_cast<int>(std::clamp<long>(y, wh_, atlas_.rgb.rows - 1 - wh_))};
  }

  void put(int x, int y, cv::Point k, float shift = 0.f) {
    cv::Vec3b p = atlas_.rgb.at<cv::Vec3b>(k.y, k.x);
    if (shift != 0.f) {
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(p[c] + shift);
    }
    res_.rgb.at<cv::Vec3b>(y, x) = p;
    res_.source.at<cv::Vec2i>(y, x) = {k.x, k.y};
    yo_.at(x, y) = luminance(p);
  }

  void draw_object(int x, int y) {
    const cv::Vec3f nq = gb_.normals.at<cv::Vec3f>(y, x);
    const cv::Point2d cq(atlas_.center.x + n2p_ * nq[0], atlas_.center.y - n2p_ * nq[1]);  // normal_to_pixel
    const Bilinear at_cq(guide_.cols, guide_.rows, cq);
    const float tq = at_cq.of(guide_);
    // The compared neighbours: their weights as lanes (lw_: row dy + P, lane dx + P; offsets not
    // compared weigh 0) for the sums, which read Y_o in place, and as a list in `offs` order
    // (decreasing weight) for the coherence candidates.
    const int L = chunks_ * kLanes, nl = rows_ * L, W = gb_.mask.cols, H = gb_.mask.rows;
    const std::size_t qi = static_cast<std::size_t>(y) * W + x;
    const float* yq = &yo_.at(x, y);
    const std::uint8_t* dq = drawn_.ptr<std::uint8_t>() + qi;
    const bool interior = x >= ph_ && y >= ph_ && x + ph_ < W && y + ph_ < H;
    std::size_t n = 0;
    for (std::size_t j = 0; j < taps_.size(); ++j) {
      const Tap& t = taps_[j];
      if (!interior) {
        const int nx = x + t.dx, ny = y + t.dy;
        if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
      }
      if (!dq[t.dmap]) continue;
      nb_[n++] = static_cast<int>(j);
    }
    // Inside the object every offset is compared and the weights are the sweep's (lw_all_).
    const float* lw = lw_all_.data();
    if (n != taps_.size()) {
      std::fill_n(lw_.begin(), nl, 0.f);
      float wsum = 0;
      for (std::size_t i = 0; i < n; ++i) wsum += taps_[nb_[i]].w;
      const float inv = wsum > 0 ? 1.f / wsum : 0.f;
      for (std::size_t i = 0; i < n; ++i) lw_[taps_[nb_[i]].lane] = taps_[nb_[i]].w * inv;
      lw = lw_.data();
    }
    if (++tick_ == 0) {  // 2^32 pixels drawn (100 MP x 43 passes): start the stamps again
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      tick_ = 1;
    }
    const float ts = static_cast<float>(o_.tone_shift);
    const float tw = static_cast<float>(o_.tone_weight), pw = static_cast<float>(o_.position_weight);
    const float cqx = static_cast<float>(cq.x), cqy = static_cast<float>(cq.y);
    // Tone feedback: the finished output's mean over the box (2R+1 wide, R rows above, the row's
    // left part) with the candidate added, against the tone guide at q: fb * ((A + Y_a(k)) inv)^2.
    float fb = 0.f, fa = 0.f, finv = 0.f;
    if (feedback_) {
      const int R = o_.feedback_radius, W = gb_.mask.cols;
      const int x0 = std::max(0, x - R), x1 = std::min(W - 1, x + R);
      const double S = cp_[x1 + 1] - cp_[x0] + rp_[x] - rp_[x0];
      const double N = cc_[x1 + 1] - cc_[x0] + rc_[x] - rc_[x0];
      fb = static_cast<float>(o_.tone_feedback);
      fa = static_cast<float>(S - static_cast<double>(at_cq.of(fguide_)) * (N + 1.0));
      finv = static_cast<float>(1.0 / (N + 1.0));
    }
    // The candidates in order (first occurrence, inside the disc), each with T(k), its shift and
    // factor; then N(k) for all of them in one call of the lane sums.
    // Locals for what the candidate loop reads and writes (the stores through ck_ and stamp_ would
    // otherwise make the compiler reload the members after each one).
    int nk = 0;
    const std::ptrdiff_t astride = ya_.w + 2 * ph_;
    const std::ptrdiff_t pad = static_cast<std::ptrdiff_t>(ph_) * astride + ph_;  // Y_a index of (0, 0)
    const std::uint8_t* inside = inside_.data();
    std::uint32_t* stamp = stamp_.data();
    const std::uint32_t tick = tick_;
    const float *guide = guide_p_.data(), *ya = ya_.v.data();
    cv::Point* ck = ck_.data();
    std::ptrdiff_t* coff = coff_.data();
    float *csh = csh_.data(), *cfs = cf_.data(), *ce = ce_.data();
    auto add = [&](int kx, int ky, float factor) {  // kx, ky within P px of the atlas
      const std::ptrdiff_t ki = ky * astride + kx + pad;
      if (!inside[ki] || stamp[ki] == tick) return;
      stamp[ki] = tick;
      const float g = guide[ki] - tq;
      const float px = static_cast<float>(kx) - cqx, py = static_cast<float>(ky) - cqy;
      const float sh = -ts * g;  // the copied luminance's shift toward q's tone
      const float f = (fa + ya[ki] + sh) * finv;
      ck[nk] = {kx, ky};
      coff[nk] = ki - pad;
      csh[nk] = sh;
      cfs[nk] = factor;
      ce[nk] = tw * g * g + pw * (px * px + py * py) + fb * (f * f);
      ++nk;
    };
    const float cf = static_cast<float>(o_.coherence_factor);
    if (o_.coherence) {
      const cv::Vec2i* sq = res_.source.ptr<cv::Vec2i>() + qi;
      for (std::size_t i = 0; i < n; ++i) {
        const Tap& t = taps_[nb_[i]];
        const cv::Vec2i src = sq[t.dmap];
        add(src[0] - t.dx, src[1] - t.dy, cf);
      }
    }
    const cv::Point c = clamp_centre(cq);
    const int wh = wh_;
    for (int dy = -wh; dy <= wh; ++dy) {
      for (int dx = -wh; dx <= wh; ++dx) add(c.x + dx, c.y + dy, 1.f);
    }
    float* cn = cn_.data();
    lane_sums_(ya, astride, coff, csh, nk, yq - ph_ * (yo_.w + 2 * ph_) - ph_, yo_.w + 2 * ph_, lw, rows_, chunks_, cn);
    // E(k) < best / f, with best / f kept for the two factors there are (1 and coherence_factor)
    // so that the division runs only when best changes.
    float best = std::numeric_limits<float>::infinity(), lim1 = best, limc = best;
    cv::Point b(-1, -1);
    float bshift = 0.f;
    for (int i = 0; i < nk; ++i) {
      const float e = ce[i] + cn[i];
      if (e < (cfs[i] == 1.f ? lim1 : limc)) {
        best = e * cfs[i];
        lim1 = best;
        limc = best / cf;
        b = ck[i];
        bshift = csh[i];
      }
    }
    if (b.x < 0) b = c;  // every candidate outside the disc (tiny atlases): the targeted centre
    put(x, y, b, bshift);
    drawn_.at<std::uint8_t>(y, x) = 1;
  }

  const StyleAtlas& atlas_;
  const GBuffer& gb_;
  const Options& o_;
  Result& res_;
  int ph_, wh_;
  Padded ya_, yo_;
  cv::Mat guide_, fguide_;
  std::vector<std::uint32_t> stamp_;  // the pixel (tick) that last took each atlas pixel as a candidate
  std::uint32_t tick_ = 0;
  cv::Mat drawn_;
  double max_r2_ = 0;
  double n2p_ = o_.inset * atlas_.radius;  // StyleAtlas::normal_to_pixel's scale
  // The sweep's offsets in `offs` order, with their lane and their steps in the output maps.
  struct Tap {
    int dx, dy;
    float w;             // float(w(o))
    int lane;            // (dy + P) * lanes per row + dx + P
    std::ptrdiff_t dmap; // dy * W + dx: drawn_ and res_.source (continuous W x H)
  };
  std::vector<Offset> full_, causal_, others_;
  std::vector<Tap> taps_;
  std::vector<int> nb_;  // the compared taps of the current pixel
  LaneSumsFn lane_sums_ = nullptr;  // for the current sweep's rows and chunks
  int rows_ = 0, chunks_ = 0;      // the lanes of the current sweep: patch rows, 8-lane chunks per row
  std::vector<float> lw_;          // w'(o) of the compared neighbourhood, as lanes
  std::vector<float> lw_all_;      // w'(o) when every offset of the sweep is compared
  std::vector<cv::Point> ck_;      // the candidates of one pixel: atlas pixel,
  std::vector<std::ptrdiff_t> coff_;  // Y_a index of (k.x - P, k.y - P),
  std::vector<float> csh_, cf_, ce_, cn_;  // shift, factor, T(k), N(k)
  std::vector<std::uint8_t> inside_;  // in Y_a's padded layout: 1 within radius - 0.5 of the centre
  std::vector<float> guide_p_;         // G_a in Y_a's padded layout
  bool feedback_ = false;
  std::vector<double> colsum_, colcnt_, cp_, cc_, rp_, rc_;
};

}  // namespace

Result synthesize_coherent(const StyleAtlas& atlas, const GBuffer& gb_in, const Options& o) {
  const auto t_init = Clock::now();
  GBuffer gb_local;
  const GBuffer* gbp = &gb_in;
  if (o.silhouette && (gb_in.nearest.empty() || gb_in.band != o.band)) {
    gb_local = gb_in;
    compute_silhouette_band(gb_local, o.band);
    gbp = &gb_local;
  }
  const GBuffer& gb = *gbp;
  Result res;
  res.object_pixels = cv::countNonZero(gb.mask);
  const std::vector<cv::Point> band = o.silhouette ? band_order(gb) : std::vector<cv::Point>{};
  const cv::Vec3b bg = atlas.background;
  // The initial image only feeds the band's neighbourhoods (the object's own search reads finished
  // pixels): the lit sphere on the object, the atlas at the silhouette start on the band.
  res.initial = lit_sphere(atlas, gb, o.inset, bg);
  std::vector<cv::Point2d> starts(band.size());  // silhouette starts, computed once
  for (std::size_t i = 0; i < band.size(); ++i) {
    starts[i] = silhouette_start(atlas, gb, band[i].x, band[i].y);
    res.initial.at<cv::Vec3b>(band[i]) = sample_bilinear(atlas.rgb, starts[i]);
  }
  res.coverage = gb.mask.clone();
  for (const cv::Point& q : band) res.coverage.at<std::uint8_t>(q) = 255;
  res.source = cv::Mat(gb.size(), CV_32SC2, cv::Scalar(-1, -1));
  res.rgb = res.initial.clone();
  Coherent run(atlas, gb, o, res, band);
  res.init_ms = ms_since(t_init);
  for (int pass = 0; pass < o.passes; ++pass) {
    auto t0 = Clock::now();
    run.sweep(pass);
    res.synthesis_ms += ms_since(t0);
    if (o.silhouette) {
      t0 = Clock::now();
      run.silhouette(band, starts);
      res.band_pixels = static_cast<std::int64_t>(band.size());
      res.silhouette_ms += ms_since(t0);
    }
  }
  return res;
}

}  // namespace ss::synth::detail
