// Search::Coherent: the targeted search with a finished-half neighbourhood, a tone guide and
// Ashikhmin coherence candidates (see the synth README, "Beyond the paper").
//
// Exact definitions:
//  * Tone guide of the atlas G_a: the atlas luminance (0..255) blurred by a Gaussian of
//    `tone_sigma` px inside the disc only (normalised convolution with the disc mask, so the paper
//    around the sphere does not bleed in). G_f: the same with `feedback_sigma`. The window and the
//    position weight use c_q = normal_to_pixel(n_q, inset); the tone is read where the normal lies
//    on the drawn sphere, bilinearly at c'_q = normal_to_pixel(n_q, tone_inset): g_q = G_a(c'_q).
//  * Rim anchor (rim_anchor > 0): e_q = the squared Euclidean distance (an integer) from q to the
//    nearest pixel of the image outside the object (1 beside one; none beyond the image's
//    border). Where e_q <= K = floor(rim_anchor^2) (in double), in double: d = sqrt(e_q),
//    s = hypot(n_x, n_y), r_n = inset * radius * s, r_a = radius - (d - 0.5), g = r_a - r_n,
//    reach = (1 - inset) * radius + 2. If s > 0 and 0 < g <= reach: f = min(1, (reach - g) / 2)
//    * min(1, rim_anchor - d), r = r_a when f >= 1, else r_n + g * f, and c_q = centre + r *
//    (n_x / s, -(n_y / s)). Screen-space marks at a silhouette (a wash's pooled edge, a contour
//    inside the outline) lie as many px inside the atlas's rim as inside the target's edge. On a
//    target larger than the sphere c_q moves less than 1 atlas px per px (0.43 on the benchmark
//    sphere) and stops (1 - inset) * radius short of the rim, so without the anchor such marks
//    came out lighter and smeared. The fades keep c_q continuous where the anchor ends (on a
//    target smaller than the atlas g grows with d). A mask edge that is not a silhouette (g above
//    reach) keeps its c_q. c'_q is not moved: on meshes, whose silhouette normals are not
//    grazing, moving it read the tone from the rim. The speed v_q below is of the unmoved c_q.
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
//    for the window. T(k) = tone_weight * (G_a(k) - tau_q)^2 + position_weight * |k - c_q|^2
//    + tone_feedback * F(k)^2, summed in that order, tau_q the target tone (the tone balance,
//    below; g_q without it). In pass 0, F(k) = (float(S - G_f(c'_q) (M + 1)) + Y_a(k) + s) *
//    float(1 / (M + 1)) over the feedback box: the drawn object pixels in rows y-R..y-1, columns
//    x-R..x+R, and row y left of x (R = feedback_radius; M of them, S the double sum of their Y_o);
//    F = 0 in later passes. N(k) = sum_o w'(o) (Y_a(k + o) + s
//    - Y_o(q + o))^2 over the compared offsets, w'(o) = float(w(o)) * (1 / W) with W the float sum
//    of the compared float(w(o)) in decreasing weight, then row-major, order; s the tone shift
//    (below). N is summed in 8 lanes, as the AVX2 code does: the patch row dy = -P..P is laid
//    out in lanes dx = -P..P (P the half size), padded with zero weights to a multiple of 8; lane l
//    accumulates
//    acc_l += w' * (d * d) over the rows top to bottom, then the row's 8-lane chunks left to right;
//    then N = ((acc_0 + acc_4) + (acc_2 + acc_6)) + ((acc_1 + acc_5) + (acc_3 + acc_7)).
//    w as in the targeted search; Y_a beyond the atlas edge is the paper's luminance. The first
//    candidate is the first best; another replaces it only when E(k) < best / f, and best = E * f.
//  * Tone balance (pass 0, tone_balance b > 0): each drawn object pixel p keeps its copy's tone
//    error by the guide, r_p = (1 - t_p) * (G_a(k_p) - g_p) in float (k_p its source, t_p as in the
//    tone shift below; r_p = 0 when no candidate was inside the disc), rounded half away to 1/4096
//    levels (integers: exact sums in any order). The shifted share t_p is left out: it takes tau_p,
//    which the balance set, and counting it would feed the balance back on itself (gain t b).
//    tau_q = float(g_q - b * (sum r_p / (4096 M))) over the feedback box, in double (tau_q = g_q
//    when M = 0). In scan-line order a chunk grows right and down from its start, and
//    on a target larger than the sphere its source runs ahead of c_q (1 atlas px per px against
//    less), so its tone drifts one way; the balance takes the box's mean drift off the target.
//  * The tone shift s = -t_q * (G_a(k) - tau_q) in float, added to Y_a in N(k) and F(k) and to
//    each channel of the copied colour (rounded, saturated). t_q = tone_shift + (1 - tone_shift) *
//    clamp((v_q - shift_speed) / shift_speed_span, 0, 1) in double, then float (t_q = tone_shift
//    when shift_speed is 0), v_q the speed of c_q: the larger singular value of the 2x2 Jacobian
//    J = [j_x j_y] = d c_q / d(x, y), in double: each column the difference of k (n_x, -n_y),
//    k = inset * radius, central (halved) over the two neighbours along x (y) when both are object
//    pixels, one-sided when one is, 0 when neither; F = (j_x0^2 + j_x1^2) + (j_y0^2 + j_y1^2),
//    v = sqrt((F + sqrt(max(0, F^2 - 4 det(J)^2))) / 2).
//    Where the target sweeps the atlas faster than a copied chunk does (1 atlas px per px, as on
//    small or bumpy features), a chunk would carry the tone of a different normal: the shift gives
//    it q's tone.
//  * After each sweep the silhouette band is drawn as the targeted search draws it (complete
//    neighbourhood over the current output, window around the silhouette start, the start first
//    and replaced only by a strictly smaller score), the sums sum_o w(o) (Y_a(k + o) - Y_o(q + o))^2
//    (weights not normalised) taken in the lanes of N(k), plus, with band_guide g > 0, the band
//    guide float(g) * (e * e), e = B_a(k) - b_q in float: b_q = gb.band_distance at q, B_a(k) the
//    distance from k to the nearest disc pixel (hypot in double <= radius), float(sqrt) of the
//    integer squared distance: 0 inside the disc, and beyond reach = band + ceil(sqrt(2) (window -
//    1) / 2) + 3 px (where no candidate lies), reach + 1. An outline drawn in screen space (ink a few px wide just outside the silhouette)
//    lies at the same distance outside both; the paper's pass copies it up to a window's half
//    width inward or outward (the 800 px sphere's outline came out 0.2 px wider, with gaps), and
//    the guide holds each copy to its own distance.
#include "coherent.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/core/bilinear.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/round.hpp"
#include "coherent_kernels.hpp"
#include "edge_distance.hpp"
#include "object_rows.hpp"
#include "plane.hpp"
#include "sweep_setup.hpp"
#include "tone_box.hpp"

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

struct Offset {
  int dx, dy;
  double w;
};

class Coherent {
 public:
  Coherent(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, Result& res, const std::vector<cv::Point>& band)
      : atlas_(atlas), gb_(gb), o_(o), res_(res), ph_(o.patch / 2), wh_(o.window / 2),
        paper_(luminance(atlas.background)), ya_(atlas.rgb.cols, atlas.rgb.rows, o.patch / 2, 1, &paper_),
        yo_(gb.size().width, gb.size().height, o.patch / 2, 1, &paper_),
        guide_(tone_guide(atlas, o.tone_sigma)),
        fguide_(o.tone_feedback > 0 && o.feedback_sigma != o.tone_sigma ? tone_guide(atlas, o.feedback_sigma) : guide_),
        stamp_(ya_.data.size(), kOutside),
        drawn_(static_cast<std::size_t>(gb.mask.cols) * gb.mask.rows + kLanes, 0),
        sk_(static_cast<std::size_t>(gb.mask.cols) * gb.mask.rows, 0) {
    for (int y = 0; y < atlas.rgb.rows; ++y) {
      for (int x = 0; x < atlas.rgb.cols; ++x) *ya_.at(x, y) = luminance(atlas.rgb.at<cv::Vec3b>(y, x));
    }
    rows_x_ = object_rows(gb.mask);
    // Y_o starts as the paper's luminance (the initial image outside the object and the band) and
    // the band's initial colours; object pixels are only read once drawn, which sets them.
    for (const cv::Point& q : band) *yo_.at(q.x, q.y) = luminance(res.rgb.at<cv::Vec3b>(q));
    const double rr = atlas.radius - 0.5;
    max_r2_ = rr * rr;
    for (int dy = -ph_; dy <= ph_; ++dy) {
      for (int dx = -ph_; dx <= ph_; ++dx) {
        const double w = patch_weight(o, dx, dy);
        full_.push_back({dx, dy, w});
        if (dy < 0 || (dy == 0 && dx < 0)) causal_.push_back({dx, dy, w});
      }
    }
    auto by_weight = [](const Offset& a, const Offset& b) { return a.w > b.w; };
    std::stable_sort(causal_.begin(), causal_.end(), by_weight);
    nb_.resize(full_.size());
    all_.resize(full_.size());
    for (std::size_t i = 0; i < all_.size(); ++i) all_[i] = static_cast<int>(i);
    chunks_ = (o.patch + kLanes - 1) / kLanes;
    lw_.assign(static_cast<std::size_t>(o.patch) * chunks_ * kLanes, 0.f);
    // Room for every candidate tried (coherence and window), rounded up to whole 8-lane blocks.
    const std::size_t max_candidates = full_.size() + static_cast<std::size_t>(o.window) * o.window + kLanes;
    ck_.resize(max_candidates);
    coff_.resize(max_candidates, 0);
    for (auto* v : {&csh_, &ce_, &cn_}) v->resize(max_candidates);
    cgy_.resize(2 * max_candidates, 0.f);
    // stamp_ and gy_ in Y_a's padded layout, so that one index serves a candidate's test and
    // reads; pixels outside radius - 0.5 (coherence candidates lie up to P px outside the atlas)
    // keep the stamp kOutside, which no tick reaches, so that one test rejects them and repeats.
    gy_.assign(2 * ya_.data.size(), 0.f);
    for (int y = 0; y < atlas.rgb.rows; ++y) {
      for (int x = 0; x < atlas.rgb.cols; ++x) {
        const double dx = x - atlas.center.x, dy = y - atlas.center.y;
        if (dx * dx + dy * dy <= max_r2_) stamp_[ya_.index(x, y)] = 0;
        const float pair[2] = {guide_.at<float>(y, x), *ya_.at(x, y)};
        std::memcpy(&gy_[2 * ya_.index(x, y)], pair, sizeof pair);
      }
    }
    shift_fractions();
    // The rim anchor's e_q: no object pixel is nearer than 1 to an outside one.
    if (o.rim_anchor >= 1) rim_edges_.emplace(gb.mask, rows_x_, static_cast<int>(std::floor(o.rim_anchor)), rim_k_);
    if (o.silhouette && o.band_guide > 0 && !band.empty()) {
      // Candidates lie within the band + sqrt(2) (window - 1) / 2 + 1.6 px of the disc: never at far.
      atlas_band_ = distance_outside_disc(atlas, o.band + static_cast<int>(std::ceil(std::sqrt(2.0) * wh_)) + 3);
    }
  }

  [[gnu::noinline]] void sweep(int pass) {
    const std::vector<Offset>& offs = pass == 0 ? causal_ : without_centre();
    rows_ = pass == 0 ? ph_ + 1 : o_.patch;  // the finished half has no rows below q
    kernels_ = pick_kernels(rows_, chunks_, true);
    kernels_unshifted_ = pick_kernels(rows_, chunks_, false);  // for the pixels whose t_q is 0
    {
      const int L = chunks_ * kLanes;
      float wsum = 0;
      for (const Offset& of : offs) wsum += static_cast<float>(of.w);
      lw_all_.assign(lw_.size(), 0.f);
      for (const Offset& of : offs) lw_all_[(of.dy + ph_) * L + of.dx + ph_] = static_cast<float>(of.w) * (1.f / wsum);
    }
    const int W = gb_.mask.cols, H = gb_.mask.rows, R = o_.feedback_radius;
    const std::ptrdiff_t astride = static_cast<std::ptrdiff_t>(ya_.row);
    taps_.clear();
    for (const Offset& of : offs) {
      taps_.push_back({of.dx, of.dy, static_cast<float>(of.w), (of.dy + ph_) * chunks_ * kLanes + of.dx + ph_,
                       static_cast<std::ptrdiff_t>(of.dy) * W + of.dx,
                       static_cast<std::ptrdiff_t>(of.dy) * astride + of.dx});
    }
    tap_dmap_.clear();
    tap_kstep_.clear();
    for (const Tap& t : taps_) {
      tap_dmap_.push_back(t.dmap);
      tap_kstep_.push_back(t.kstep);
    }
    // The drawn_ spans that hold every offset of the sweep (pass 0: the rows above q and q's left;
    // later: the whole patch, q included, drawn since pass 0): all drawn => every offset compared.
    spans_.clear();
    for (int dy = -ph_; dy <= (pass == 0 ? 0 : ph_); ++dy) {
      const int len = pass == 0 && dy == 0 ? ph_ : o_.patch;
      if (len == 0) continue;
      Span s{static_cast<std::ptrdiff_t>(dy) * W - ph_, len, 0};
      if (len <= 8) {
        std::uint8_t ones[8] = {};
        std::fill_n(ones, len, std::uint8_t{1});
        std::memcpy(&s.ones, ones, 8);
      }
      spans_.push_back(s);
    }
    feedback_ = pass == 0 && o_.tone_feedback > 0;
    balance_ = pass == 0 && o_.tone_balance > 0;
    box_.reset();
    if (feedback_ || balance_) box_.emplace(W, R, balance_);
    // A row of the output as the box reads it (none above the image).
    auto drawn_row = [&](int r) {
      if (r < 0) return ToneBox::Row{};
      return ToneBox::Row{drawn_.data() + static_cast<std::size_t>(r) * W, yo_.at(0, r), rows_x_[r]};
    };
    for (int y = 0; y < H; ++y) {
      throw_if_cancelled();
      const int rlo = rows_x_[y].first, rhi = rows_x_[y].last;
      rim_row_ = rim_edges_ ? rim_edges_->row(y) : nullptr;
      const auto* m = gb_.mask.ptr<std::uint8_t>(y);
      if (box_) {
        box_->begin_row(y, rows_x_[y], drawn_row(y - 1), drawn_row(y - 1 - R));
        for (int x = rlo; x <= rhi; ++x) {
          if (m[x]) draw_object(x, y);  // writes r_q to box_->errors() with the balance
          box_->step(x, m[x] != 0, *yo_.at(x, y));
        }
      } else {
        for (int x = rlo; x <= rhi; ++x) {
          if (m[x]) draw_object(x, y);
        }
      }
    }
  }

  // The targeted search's silhouette pass: complete neighbourhood, window around the start; the
  // sums sum_o w(o) (Y_a(k + o) - Y_o(q + o))^2 (weights not normalised) in the lanes of N(k),
  // plus the band guide (see the top).
  [[gnu::noinline]] void silhouette(const std::vector<cv::Point>& band, const std::vector<cv::Point2d>& starts) {
    const int L = chunks_ * kLanes;
    const LaneSumsFn sums = pick_kernels(o_.patch, chunks_, false).sums;
    std::vector<float> w(static_cast<std::size_t>(o_.patch) * L, 0.f);
    for (const Offset& of : full_) w[(of.dy + ph_) * L + of.dx + ph_] = static_cast<float>(of.w);
    const auto astride = static_cast<std::ptrdiff_t>(ya_.row), ostride = static_cast<std::ptrdiff_t>(yo_.row);
    const auto a00 = static_cast<std::ptrdiff_t>(ya_.index(-ph_, -ph_));
    for (std::size_t i = 0; i < band.size(); ++i) {
      if (i % 4096 == 0) throw_if_cancelled();
      const cv::Point q = band[i];
      const cv::Point c = clamp_centre(starts[i], wh_, atlas_.rgb.size());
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
      const Lanes lanes{yo_.at(q.x - ph_, q.y - ph_), ostride, w.data(), o_.patch, chunks_};
      sums(ya_.data.data(), astride, coff_.data(), csh_.data(), nk, lanes, cn_.data());
      if (!atlas_band_.empty()) {  // the band guide
        const float bq = gb_.band_distance.at<float>(q.y, q.x), g = static_cast<float>(o_.band_guide);
        for (int j = 0; j < nk; ++j) {
          const float e = atlas_band_.at<float>(ck_[j].y, ck_[j].x) - bq;
          cn_[j] += g * (e * e);
        }
      }
      int b = 0;
      for (int j = 1; j < nk; ++j) {
        if (cn_[j] < cn_[b]) b = j;
      }
      put(q.x, q.y, ck_[b]);
    }
  }

 private:
  // t_q of the definition per object pixel (shift_), or the constant tone_shift (shift_ empty)
  // when shift_speed is 0 or no pixel's c_q moves faster than shift_speed.
  void shift_fractions() {
    const double t0 = o_.tone_shift;
    if (o_.shift_speed <= 0) return;
    const int W = gb_.mask.cols, H = gb_.mask.rows;
    const double k = n2p_;  // c_q = centre + k (n_x, -n_y)
    auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H && gb_.mask.at<std::uint8_t>(y, x) != 0; };
    auto c = [&](int x, int y) {
      const cv::Vec3f n = gb_.normals.at<cv::Vec3f>(y, x);
      return cv::Vec2d(k * n[0], -k * n[1]);
    };
    // d c_q along (dx, dy): central where both neighbours are object pixels, one-sided, or 0.
    auto diff = [&](int x, int y, int dx, int dy) {
      const bool p = in(x + dx, y + dy), m = in(x - dx, y - dy);
      if (p && m) return 0.5 * (c(x + dx, y + dy) - c(x - dx, y - dy));
      if (p) return c(x + dx, y + dy) - c(x, y);
      if (m) return c(x, y) - c(x - dx, y - dy);
      return cv::Vec2d(0, 0);
    };
    const double slow2 = o_.shift_speed * o_.shift_speed * (1.0 - 1e-9);  // below shift_speed^2, safely
    for (int y = 0; y < H; ++y) {
      const auto* m = gb_.mask.ptr<std::uint8_t>(y);
      for (int x = rows_x_[y].first; x <= rows_x_[y].last; ++x) {
        if (!m[x]) continue;
        const cv::Vec2d jx = diff(x, y, 1, 0), jy = diff(x, y, 0, 1);
        // The larger singular value of [jx jy]: sqrt((F + sqrt(F^2 - 4 det^2)) / 2), F = |J|^2.
        const double f = jx.dot(jx) + jy.dot(jy), det = jx[0] * jy[1] - jy[0] * jx[1];
        if (f < slow2) continue;  // v^2 <= F < shift_speed^2: r = 0 (the square roots skipped)
        const double v = std::sqrt(0.5 * (f + std::sqrt(std::max(0.0, f * f - 4.0 * det * det))));
        const double r = std::clamp((v - o_.shift_speed) / o_.shift_speed_span, 0.0, 1.0);
        if (r > 0) {
          if (shift_.empty()) shift_.assign(static_cast<std::size_t>(W) * H, static_cast<float>(t0));
          shift_[static_cast<std::size_t>(y) * W + x] = static_cast<float>(t0 + (1.0 - t0) * r);
        }
      }
    }
  }

  const std::vector<Offset>& without_centre() {
    if (others_.empty()) {
      for (const Offset& of : full_) {
        if (of.dx != 0 || of.dy != 0) others_.push_back(of);
      }
      std::stable_sort(others_.begin(), others_.end(), [](const Offset& a, const Offset& b) { return a.w > b.w; });
    }
    return others_;
  }

  void put(int x, int y, cv::Point k, float shift = 0.f) {
    cv::Vec3b p = atlas_.rgb.at<cv::Vec3b>(k.y, k.x);
    if (shift != 0.f) {
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(p[c] + shift);
    }
    res_.rgb.at<cv::Vec3b>(y, x) = p;
    res_.source.at<cv::Vec2i>(y, x) = {k.x, k.y};
    *yo_.at(x, y) = luminance(p);
  }

  // Every span of the sweep drawn at q (interior q only: the spans stay inside the image).
  bool all_drawn(const std::uint8_t* dq) const {
    for (const Span& s : spans_) {
      const std::uint8_t* p = dq + s.off;
      if (s.len <= 8) {  // drawn_ holds 0 or 1 (and kLanes bytes of slack at its end)
        std::uint64_t v;
        std::memcpy(&v, p, 8);
        if ((v & s.ones) != s.ones) return false;
      } else {
        for (int i = 0; i < s.len; ++i) {
          if (!p[i]) return false;
        }
      }
    }
    return true;
  }

  // c_q: normal_to_pixel(n_q, inset), moved out to the atlas rim by the rim anchor (see the top).
  cv::Point2d window_centre(int x, const cv::Vec3f& nq) const {  // x in the sweep's row
    const cv::Point2d c(atlas_.center.x + n2p_ * nq[0], atlas_.center.y - n2p_ * nq[1]);
    if (!rim_row_ || rim_row_[x] > rim_k_) return c;
    const double d = std::sqrt(static_cast<double>(rim_row_[x]));
    const double s = std::hypot(static_cast<double>(nq[0]), static_cast<double>(nq[1]));
    const double rn = n2p_ * s, ra = atlas_.radius - (d - 0.5), g = ra - rn;
    if (s <= 0 || g <= 0 || g > rim_reach_) return c;
    const double f = std::min(1.0, (rim_reach_ - g) / 2.0) * std::min(1.0, o_.rim_anchor - d);
    const double r = f >= 1.0 ? ra : rn + g * f;
    return {atlas_.center.x + r * (nq[0] / s), atlas_.center.y - r * (nq[1] / s)};
  }

  void draw_object(int x, int y) {
    const cv::Vec3f nq = gb_.normals.at<cv::Vec3f>(y, x);
    const cv::Point2d cq = window_centre(x, nq);
    // The tone is read where the normal lies on the drawn sphere (tone_inset), not inset as the window.
    const cv::Point2d ct(atlas_.center.x + n2t_ * nq[0], atlas_.center.y - n2t_ * nq[1]);
    const Bilinear at_ct(guide_.cols, guide_.rows, ct);
    const float gq = at_ct.read_float(guide_);
    float tq = gq;  // the target tone: G_a(ct), less the box's mean tone error with tone_balance
    // The compared neighbours: as a list in `offs` order (decreasing weight) for the coherence
    // candidates, and their weights as lanes (lw_: row dy + P, lane dx + P; offsets not compared
    // weigh 0) for the sums, which read Y_o in place. Inside the object every offset is compared
    // (all_, lw_all_); the test per offset runs only where a span is not drawn.
    const int W = gb_.mask.cols, H = gb_.mask.rows, T = static_cast<int>(taps_.size());
    const std::size_t qi = static_cast<std::size_t>(y) * W + x;
    const std::uint8_t* dq = drawn_.data() + qi;
    const bool interior = x >= ph_ && y >= ph_ && x + ph_ < W && y + ph_ < H;
    const Tap* taps = taps_.data();
    const int* nb = all_.data();
    int n = T;
    const float* lw = lw_all_.data();
    if (!interior || !all_drawn(dq)) {
      int* nbw = nb_.data();
      n = 0;
      for (int j = 0; j < T; ++j) {
        const Tap& t = taps[j];
        if (!interior) {
          const int nx = x + t.dx, ny = y + t.dy;
          if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
        }
        if (!dq[t.dmap]) continue;
        nbw[n++] = j;
      }
      nb = nbw;
      if (n != T) {
        const int nl = rows_ * chunks_ * kLanes;
        std::fill_n(lw_.begin(), nl, 0.f);
        float wsum = 0;
        for (int i = 0; i < n; ++i) wsum += taps[nb[i]].w;
        const float inv = wsum > 0 ? 1.f / wsum : 0.f;
        for (int i = 0; i < n; ++i) lw_[taps[nb[i]].lane] = taps[nb[i]].w * inv;
        lw = lw_.data();
      }
    }
    if (++tick_ == kOutside) {  // 2^32 - 1 pixels drawn (100 MP x 43 passes): start the stamps again
      for (std::uint32_t& s : stamp_) s = s == kOutside ? kOutside : 0u;
      tick_ = 1;
    }
    // Tone feedback: the finished output's mean over the box (2R+1 wide, R rows above, the row's
    // left part) with the candidate added, against G_f(c'_q): fb * ((A + Y_a(k)) inv)^2.
    float fb = 0.f, fa = 0.f, finv = 0.f;
    if (box_) {
      const double N = box_->count(x);  // counts: exact in int
      if (feedback_) {
        const double S = box_->luminance_sum(x);
        fb = static_cast<float>(o_.tone_feedback);
        fa = static_cast<float>(S - static_cast<double>(at_ct.read_float(fguide_)) * (N + 1.0));
        finv = static_cast<float>(1.0 / (N + 1.0));
      }
      if (balance_ && N > 0) {  // tone balance: take back the box's mean tone error
        const std::int64_t Sr = box_->error_sum(x);
        tq = static_cast<float>(static_cast<double>(gq) - o_.tone_balance * (static_cast<double>(Sr) / (ToneBox::kErrorUnit * N)));
      }
    }
    // The candidates in order (first occurrence, inside the disc) as Y_a indices: the coherence
    // candidates first (nc of them), then the window. Locals for what the loops read and write (the
    // stores through the members would otherwise make the compiler reload them after each one).
    const std::ptrdiff_t astride = static_cast<std::ptrdiff_t>(ya_.row);
    const std::ptrdiff_t pad = static_cast<std::ptrdiff_t>(ph_) * astride + ph_;  // Y_a index of (0, 0)
    std::uint32_t* stamp = stamp_.data();
    const std::uint32_t tick = tick_;
    std::ptrdiff_t* ck = coff_.data();
    const float* gy = gy_.data();
    float* cgy = cgy_.data();
    int nk = 0;
    auto add = [&](std::ptrdiff_t ki) {  // ki within P px of the atlas
      // Kept unless outside the disc (kOutside) or taken already; without a branch (unpredictable).
      const std::uint32_t st = stamp[ki];
      stamp[ki] = std::max(st, tick);
      ck[nk] = ki;
      std::memcpy(cgy + 2 * nk, gy + 2 * ki, 2 * sizeof(float));  // one 64-bit move
      nk += st < tick ? 1 : 0;
    };
    if (o_.coherence) {
      const std::uint32_t* sq = sk_.data() + qi;
      const std::ptrdiff_t *dmap = tap_dmap_.data(), *kstep = tap_kstep_.data();
      if (n == T) {  // every tap
        for (int j = 0; j < T; ++j) add(static_cast<std::ptrdiff_t>(sq[dmap[j]]) - kstep[j]);  // source(q + o) - o
      } else {
        for (int i = 0; i < n; ++i) add(static_cast<std::ptrdiff_t>(sq[dmap[nb[i]]]) - kstep[nb[i]]);
      }
    }
    const int nc = nk;
    const cv::Point c = clamp_centre(cq, wh_, atlas_.rgb.size());
    const int wh = wh_;
    const std::ptrdiff_t c0 = (c.y - wh) * astride + (c.x - wh) + pad;
    for (int dy = 0; dy <= 2 * wh; ++dy) {
      for (int dx = 0; dx <= 2 * wh; ++dx) add(c0 + dy * astride + dx);
    }
    // T(k) of each candidate and its shift.
    const float ts = shift_.empty() ? static_cast<float>(o_.tone_shift) : shift_[qi];
    const Kernels& kn = ts != 0.f ? kernels_ : kernels_unshifted_;  // t_q = 0: every shift is +-0
    const float tw = static_cast<float>(o_.tone_weight), pw = static_cast<float>(o_.position_weight);
    const float cqx = static_cast<float>(cq.x), cqy = static_cast<float>(cq.y);
    const float* ya = ya_.data.data();
    const float* cp = cgy;  // (G_a(k), Y_a(k)) of candidate i at 2i
    float *csh = csh_.data(), *ce = ce_.data();
    if (pw == 0.f) {
      kn.tone(ToneTerms{tq, ts, tw, fb, fa, finv}, cp, nk, ce, csh);
    } else {
      for (int i = 0; i < nk; ++i) {
        const std::ptrdiff_t ki = ck[i];
        const float g = cp[2 * i] - tq;
        const float sh = -ts * g;  // the copied luminance's shift toward q's tone
        const float f = (fa + cp[2 * i + 1] + sh) * finv;
        const float px = static_cast<float>(ki % astride - ph_) - cqx, py = static_cast<float>(ki / astride - ph_) - cqy;
        ce[i] = tw * g * g + pw * (px * px + py * py) + fb * (f * f);
        csh[i] = sh;
      }
    }
    const float cf = static_cast<float>(o_.coherence_factor);
    const Candidates pk{ya, astride, pad, ck, csh, ce, nk, nc, cf, cn_.data()};
    const Lanes lanes{yo_.at(x - ph_, y - ph_), static_cast<std::ptrdiff_t>(yo_.row), lw, rows_, chunks_};
    const int b = kn.pick(pk, lanes);
    // The winner's Y_a index goes to sk_ and, without a shift, its Y_a to Y_o, so that the next
    // pixels' reads do not wait for the division that finds its atlas pixel.
    const std::ptrdiff_t ki = b < 0 ? c.y * astride + c.x + pad : ck[b];  // b < 0: every candidate outside
    const float shift = b < 0 ? 0.f : csh[b];                               // the disc (tiny atlases): c
    sk_[qi] = static_cast<std::uint32_t>(ki);
    put(x, y, {static_cast<int>(ki % astride - ph_), static_cast<int>(ki / astride - ph_)}, shift);
    if (balance_) {  // r_q = (1 - t_q) (G_a(k) - G_a(ct)), in 1/kErrorUnit levels; 0 without a candidate
      const float r = b < 0 ? 0.f : (1.f - ts) * (cp[2 * b] - gq);
      box_->errors()[x] = static_cast<std::int32_t>(round_half_away(static_cast<double>(r) * ToneBox::kErrorUnit));
    }
    if (shift == 0.f) *yo_.at(x, y) = ya[ki];  // = luminance of the atlas pixel, as put() wrote
    drawn_[qi] = 1;
  }

  const StyleAtlas& atlas_;
  const GBuffer& gb_;
  const Options& o_;
  Result& res_;
  int ph_, wh_;
  float paper_;  // the paper's luminance
  Plane ya_, yo_;
  cv::Mat guide_, fguide_;
  // In Y_a's padded layout: the pixel (tick) that last took each atlas pixel as a candidate, or
  // kOutside beyond radius - 0.5 of the disc centre.
  static constexpr std::uint32_t kOutside = 0xffffffffu;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t tick_ = 0;
  std::vector<std::uint8_t> drawn_;  // W x H, 1 once drawn, and kLanes bytes of slack
  std::vector<std::uint32_t> sk_;    // W x H: Y_a index of source(q), for the object pixels drawn
  double max_r2_ = 0;
  double n2p_ = o_.inset * atlas_.radius;  // StyleAtlas::normal_to_pixel's scale
  cv::Mat atlas_band_;  // band guide: B_a, CV_32F, the atlas's size (empty when off)
  std::optional<ObjectEdgeDistance> rim_edges_;  // rim anchor: e_q row by row (rim_anchor >= 1)
  const int* rim_row_ = nullptr;                  // the sweep's row's e_q (kFar beyond K)
  int rim_k_ = static_cast<int>(std::floor(o_.rim_anchor * o_.rim_anchor));  // K (rim_anchor <= 16)
  double rim_reach_ = (1 - o_.inset) * atlas_.radius + 2.0;  // the anchor moves c_q out this far at most
  double n2t_ = o_.tone_inset * atlas_.radius;  // the same for the tone's place
  // The sweep's offsets in `offs` order, with their lane and their steps in the output maps.
  struct Tap {
    int dx, dy;
    float w;               // float(w(o))
    int lane;              // (dy + P) * lanes per row + dx + P
    std::ptrdiff_t dmap;   // dy * W + dx: drawn_ and sk_ (W x H)
    std::ptrdiff_t kstep;  // dy * (Y_a's stride) + dx: Y_a index of source(q + o) - o = sk_[q + o] - kstep
  };
  struct Span {
    std::ptrdiff_t off;  // from q in drawn_
    int len;
    std::uint64_t ones;  // len <= 8: bytes 1 over the span, as read from memory
  };
  std::vector<Offset> full_, causal_, others_;
  std::vector<Tap> taps_;
  std::vector<std::ptrdiff_t> tap_dmap_, tap_kstep_;  // the taps' dmap and kstep, contiguous
  std::vector<Span> spans_;
  std::vector<int> nb_, all_;      // the compared taps of the current pixel; 0, 1, ... (all compared)
  Kernels kernels_{}, kernels_unshifted_{};  // for the current sweep's rows and chunks, with and without shifts
  int rows_ = 0, chunks_ = 0;      // the lanes of the current sweep: patch rows, 8-lane chunks per row
  std::vector<float> lw_;          // w'(o) of the compared neighbourhood, as lanes
  std::vector<float> lw_all_;      // w'(o) when every offset of the sweep is compared
  std::vector<cv::Point> ck_;      // the silhouette's candidates: atlas pixel,
  std::vector<std::ptrdiff_t> coff_;  // Y_a index of (k.x - P, k.y - P) (object candidates: of k),
  std::vector<float> csh_, ce_, cn_;  // shift, T(k), N(k)
  std::vector<float> gy_;     // (G_a, Y_a) pairs in Y_a's padded layout (0 beyond the atlas)
  std::vector<float> cgy_;    // those of the candidates
  std::vector<float> shift_;         // t_q per output pixel (W x H), empty when it is tone_shift everywhere
  bool feedback_ = false, balance_ = false;  // this sweep's terms
  std::optional<ToneBox> box_;               // their box sums (either term on)
  std::vector<RowSpan> rows_x_;  // per row: first and last object column
};

}  // namespace

Result synthesize_coherent(const StyleAtlas& atlas, const GBuffer& gb_in, const Options& o) {
  const Stopwatch init;
  // The sweep keeps sources as Y_a indices in 32 bits: refuse before anything is allocated.
  const std::size_t padded = Plane::floats(atlas.rgb.cols, atlas.rgb.rows, o.patch / 2, 1);  // Y_a's size
  check_arg(padded < (std::size_t{1} << 32), "atlas size", static_cast<double>(padded),
            "fewer than 2^32 pixels padded by patch / 2");
  Result res;
  // The initial image only feeds the band's neighbourhoods (the object's own search reads finished
  // pixels): the lit sphere on the object, the atlas at the silhouette start on the band.
  const SweepSetup setup = set_up_sweep(atlas, gb_in, o, o.silhouette, Init::Envmap, res);
  Coherent run(atlas, setup.gb(), o, res, setup.band);
  res.init_ms = init.ms();
  for (int pass = 0; pass < o.passes; ++pass) {
    const Stopwatch sweep;
    run.sweep(pass);
    res.synthesis_ms += sweep.ms();
    if (o.silhouette) {
      const Stopwatch band;
      run.silhouette(setup.band, setup.starts);
      res.band_pixels = static_cast<std::int64_t>(setup.band.size());
      res.silhouette_ms += band.ms();
    }
  }
  return res;
}

}  // namespace ss::synth::detail
