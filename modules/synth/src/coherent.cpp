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
//  * Score E(k) = [tone_weight * (G_a(k) - G_a(c_q))^2 + position_weight * |k - c_q|^2
//                  + sum_o w(o) / sum w * (Y_a(k + o) - Y_o(q + o))^2] * f, in float, summed in
//    that order (neighbours by decreasing weight, stopping once the best cannot be beaten); f is
//    coherence_factor for coherence candidates, 1 for the window. w as in the targeted search;
//    Y_a beyond the atlas edge is the paper's luminance. The first candidate is the first best;
//    another replaces it only when strictly smaller.
//  * After each sweep the silhouette band is drawn exactly as the targeted search draws it
//    (complete neighbourhood over the current output, window around the silhouette start).
#include "coherent.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/core/cancel.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth::detail {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// One float per pixel, padded by `pad` on every side with `fill`.
struct Padded {
  int w = 0, h = 0, pad = 0;
  std::vector<float> v;
  Padded(int w_, int h_, int pad_, float fill)
      : w(w_), h(h_), pad(pad_), v(static_cast<std::size_t>(w_ + 2 * pad_) * (h_ + 2 * pad_), fill) {}
  float& at(int x, int y) { return v[static_cast<std::size_t>(y + pad) * (w + 2 * pad) + (x + pad)]; }
  float at(int x, int y) const { return v[static_cast<std::size_t>(y + pad) * (w + 2 * pad) + (x + pad)]; }
};

struct Offset {
  int dx, dy;
  double w;
};

// The atlas luminance blurred inside the disc (normalised convolution with the disc mask).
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

float bilinear(const cv::Mat& f, cv::Point2d p) {
  const double x = std::clamp(p.x, 0.0, f.cols - 1.0), y = std::clamp(p.y, 0.0, f.rows - 1.0);
  const int x0 = std::min(static_cast<int>(x), f.cols - 2 < 0 ? 0 : f.cols - 2);
  const int y0 = std::min(static_cast<int>(y), f.rows - 2 < 0 ? 0 : f.rows - 2);
  const int x1 = std::min(x0 + 1, f.cols - 1), y1 = std::min(y0 + 1, f.rows - 1);
  const double ax = x - x0, ay = y - y0;
  const double top = (1 - ax) * f.at<float>(y0, x0) + ax * f.at<float>(y0, x1);
  const double bot = (1 - ax) * f.at<float>(y1, x0) + ax * f.at<float>(y1, x1);
  return static_cast<float>((1 - ay) * top + ay * bot);
}

class Coherent {
 public:
  Coherent(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, Result& res)
      : atlas_(atlas), gb_(gb), o_(o), res_(res), ph_(o.patch / 2), wh_(o.window / 2),
        ya_(atlas.rgb.cols, atlas.rgb.rows, o.patch / 2, luminance(atlas.background)),
        yo_(gb.size().width, gb.size().height, o.patch / 2, luminance(atlas.background)),
        guide_(tone_guide(atlas, o.tone_sigma)),
        fguide_(o.tone_feedback > 0 && o.feedback_sigma != o.tone_sigma ? tone_guide(atlas, o.feedback_sigma) : guide_),
        stamp_(static_cast<std::size_t>(atlas.rgb.total()), -1),
        drawn_(gb.size(), CV_8U, cv::Scalar(0)) {
    for (int y = 0; y < atlas.rgb.rows; ++y) {
      for (int x = 0; x < atlas.rgb.cols; ++x) ya_.at(x, y) = luminance(atlas.rgb.at<cv::Vec3b>(y, x));
    }
    for (int y = 0; y < res.rgb.rows; ++y) {
      for (int x = 0; x < res.rgb.cols; ++x) yo_.at(x, y) = luminance(res.rgb.at<cv::Vec3b>(y, x));
    }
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
    nbi_.resize(full_.size());
    nbw_.resize(full_.size());
    nbv_.resize(full_.size());
    inside_.assign(atlas.rgb.total(), 0);
    for (int y = 0; y < atlas.rgb.rows; ++y) {
      for (int x = 0; x < atlas.rgb.cols; ++x) {
        const double dx = x - atlas.center.x, dy = y - atlas.center.y;
        inside_[static_cast<std::size_t>(y) * atlas.rgb.cols + x] = dx * dx + dy * dy <= max_r2_ ? 1 : 0;
      }
    }
  }

  void sweep(int pass) {
    const std::vector<Offset>& offs = pass == 0 ? causal_ : without_centre();
    const int W = gb_.mask.cols, H = gb_.mask.rows, R = o_.feedback_radius;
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
        if (m[x]) draw_object(x, y, offs);
        if (feedback_) {
          const bool d = m[x] != 0;
          rp_[x + 1] = rp_[x] + (d ? yo_.at(x, y) : 0.0);
          rc_[x + 1] = rc_[x] + (d ? 1.0 : 0.0);
        }
      }
    }
  }

  // The targeted search's silhouette pass: complete neighbourhood, window around the start.
  void silhouette(const std::vector<cv::Point>& band) {
    // q's complete neighbourhood is read once; each candidate sums the same terms in the same
    // (row-major) order as the definition and stops once it cannot be strictly smaller.
    const std::size_t m = full_.size();
    std::vector<float> w(m), qv(m);
    std::vector<std::ptrdiff_t> ai(m);
    const std::ptrdiff_t astride = atlas_.rgb.cols + 2 * ph_;
    for (std::size_t j = 0; j < m; ++j) {
      w[j] = static_cast<float>(full_[j].w);
      ai[j] = full_[j].dy * astride + full_[j].dx;
    }
    for (std::size_t i = 0; i < band.size(); ++i) {
      if (i % 4096 == 0) throw_if_cancelled();
      const cv::Point q = band[i];
      const cv::Point c = clamp_centre(silhouette_start(atlas_, gb_, q.x, q.y));
      for (std::size_t j = 0; j < m; ++j) qv[j] = yo_.at(q.x + full_[j].dx, q.y + full_[j].dy);
      float best = std::numeric_limits<float>::infinity();
      cv::Point b = c;
      auto score = [&](int kx, int ky) {
        const float* a = &ya_.at(kx, ky);
        float s = 0.f;
        for (std::size_t j = 0; j < m; ++j) {
          const float d = a[ai[j]] - qv[j];
          s += w[j] * (d * d);
          if (!(s < best)) return s;
        }
        return s;
      };
      best = score(c.x, c.y);
      for (int dy = -wh_; dy <= wh_; ++dy) {
        for (int dx = -wh_; dx <= wh_; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const float s = score(c.x + dx, c.y + dy);
          if (s < best) {
            best = s;
            b = {c.x + dx, c.y + dy};
          }
        }
      }
      put(q.x, q.y, b);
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
    const long x = std::lround(p.x), y = std::lround(p.y);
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

  void draw_object(int x, int y, const std::vector<Offset>& offs) {
    const cv::Point2d cq = atlas_.normal_to_pixel(cv::Vec3d(gb_.normals.at<cv::Vec3f>(y, x)), o_.inset);
    const float tq = bilinear(guide_, cq);
    // The compared neighbours (offsets sorted by decreasing weight, so that the partial sums
    // below pass the best score early).
    const int stride = atlas_.rgb.cols + 2 * ph_;
    std::size_t n = 0;
    float wsum = 0;
    for (const Offset& of : offs) {
      const int nx = x + of.dx, ny = y + of.dy;
      if (nx < 0 || ny < 0 || nx >= gb_.mask.cols || ny >= gb_.mask.rows) continue;
      if (!drawn_.at<std::uint8_t>(ny, nx)) continue;
      nb_[n] = of;
      nbi_[n] = of.dy * stride + of.dx;
      nbw_[n] = static_cast<float>(of.w);
      nbv_[n] = yo_.at(nx, ny);
      wsum += nbw_[n];
      ++n;
    }
    const float inv = wsum > 0 ? 1.f / wsum : 0.f;
    for (std::size_t i = 0; i < n; ++i) nbw_[i] *= inv;
    ++tick_;
    float best = std::numeric_limits<float>::infinity();
    cv::Point b(-1, -1);
    float bshift = 0.f;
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
      fa = static_cast<float>(S - static_cast<double>(bilinear(fguide_, cq)) * (N + 1.0));
      finv = static_cast<float>(1.0 / (N + 1.0));
    }
    // factor scales a candidate's whole score (coherence_factor for the coherence candidates);
    // the partial sums compare against best / factor.
    auto consider = [&](int kx, int ky, float factor) {
      if (kx < 0 || ky < 0 || kx >= atlas_.rgb.cols || ky >= atlas_.rgb.rows) return;
      const std::size_t ki = static_cast<std::size_t>(ky) * atlas_.rgb.cols + kx;
      if (!inside_[ki] || stamp_[ki] == tick_) return;
      stamp_[ki] = tick_;
      const float g = guide_.at<float>(ky, kx) - tq;
      const float px = static_cast<float>(kx) - cqx, py = static_cast<float>(ky) - cqy;
      const float limit = best / factor;
      const float* a = &ya_.at(kx, ky);
      const float sh = -ts * g;  // the copied luminance's shift toward q's tone
      const float f = (fa + a[0] + sh) * finv;
      float e = tw * g * g + pw * (px * px + py * py) + fb * (f * f);
      if (!(e < limit)) return;
      for (std::size_t i = 0; i < n; ++i) {
        const float d = a[nbi_[i]] + sh - nbv_[i];
        e += nbw_[i] * (d * d);
        if (!(e < limit)) return;
      }
      best = e * factor;
      b = {kx, ky};
      bshift = sh;
    };
    const float cf = static_cast<float>(o_.coherence_factor);
    if (o_.coherence) {
      for (std::size_t i = 0; i < n; ++i) {
        const cv::Vec2i s = res_.source.at<cv::Vec2i>(y + nb_[i].dy, x + nb_[i].dx);
        consider(s[0] - nb_[i].dx, s[1] - nb_[i].dy, cf);
      }
    }
    const cv::Point c = clamp_centre(cq);
    for (int dy = -wh_; dy <= wh_; ++dy) {
      for (int dx = -wh_; dx <= wh_; ++dx) consider(c.x + dx, c.y + dy, 1.f);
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
  std::vector<int> stamp_;
  int tick_ = 0;
  cv::Mat drawn_;
  double max_r2_ = 0;
  std::vector<Offset> full_, causal_, others_, nb_;
  std::vector<std::ptrdiff_t> nbi_;
  std::vector<float> nbw_, nbv_;
  std::vector<std::uint8_t> inside_;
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
  for (const cv::Point& q : band) {
    res.initial.at<cv::Vec3b>(q) = sample_bilinear(atlas.rgb, silhouette_start(atlas, gb, q.x, q.y));
  }
  res.coverage = gb.mask.clone();
  for (const cv::Point& q : band) res.coverage.at<std::uint8_t>(q) = 255;
  res.source = cv::Mat(gb.size(), CV_32SC2, cv::Scalar(-1, -1));
  res.rgb = res.initial.clone();
  Coherent run(atlas, gb, o, res);
  res.init_ms = ms_since(t_init);
  for (int pass = 0; pass < o.passes; ++pass) {
    auto t0 = Clock::now();
    run.sweep(pass);
    res.synthesis_ms += ms_since(t0);
    if (o.silhouette) {
      t0 = Clock::now();
      run.silhouette(band);
      res.band_pixels = static_cast<std::int64_t>(band.size());
      res.silhouette_ms += ms_since(t0);
    }
  }
  return res;
}

}  // namespace ss::synth::detail
