#include "ss/synth/synth.hpp"

#include <algorithm>
#include <cstdlib>
#include <string_view>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <thread>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"
#include "coherent.hpp"

namespace ss::synth {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// C floats per pixel, padded by `pad` pixels on every side so that a patch around any image pixel
// can be read without bounds checks.
struct Plane {
  int w = 0, h = 0, pad = 0, C = 1;
  std::size_t row = 0;  // floats per padded row
  std::vector<float> data;

  Plane(int w_, int h_, int pad_, int C_, const float* fill)
      : w(w_), h(h_), pad(pad_), C(C_), row(static_cast<std::size_t>(w_ + 2 * pad_) * C_) {
    // Slack at the end: the luminance matcher reads up to 7 floats past a window row (lanes it
    // then ignores), which at the last row would leave the array.
    data.resize(row * static_cast<std::size_t>(h + 2 * pad) + 8);
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = fill[i % C];
  }
  float* at(int x, int y) {
    return data.data() + static_cast<std::size_t>(y + pad) * row + static_cast<std::size_t>(x + pad) * C;
  }
  const float* at(int x, int y) const {
    return data.data() + static_cast<std::size_t>(y + pad) * row + static_cast<std::size_t>(x + pad) * C;
  }
};

template <int C>
void feature_of(const cv::Vec3b& p, float* f) {
  if constexpr (C == 1) {
    f[0] = luminance(p);
  } else {
    f[0] = p[0];
    f[1] = p[1];
    f[2] = p[2];
  }
}

template <int C>
void fill_plane(Plane& plane, const cv::Mat& rgb) {
  for (int y = 0; y < rgb.rows; ++y) {
    const auto* src = rgb.ptr<cv::Vec3b>(y);
    float* dst = plane.at(0, y);
    for (int x = 0; x < rgb.cols; ++x) feature_of<C>(src[x], dst + x * C);
  }
}


// ---- Vectorised luminance distances (x86: AVX-512F or AVX2, chosen at run time) ----
//
// Lanes are window candidates: one window row of up to 8 candidates per 8 lanes. Every lane
// accumulates its candidate's sum in exactly the order of the definition (patch offsets
// row-major, sum += w * (d * d), separate roundings: the module is built with
// -ffp-contract=off so that no multiply-add is fused), so the distances are bit-identical to the
// scalar ones and so is the choice. `a0` is the atlas at the window's top-left candidate minus the
// patch half-size, `row` the plane's row stride, `nb` the output neighbourhood (P * P), `w` the
// weights; `dist` receives window row dy's candidates at dist[8 * dy + dx].
#if defined(__x86_64__) || defined(__i386__)
#define SS_SYNTH_X86 1
// Returns the chosen candidate as 8 * dy + dx (window row-major). `a0` is the atlas at the
// window's top-left candidate minus the patch half-size, `o0` the output at the pixel minus the
// patch half-size, `arow` / `orow` their row strides, `w` the P * P weights. The choice is the
// definition's (the centre first, then strictly smaller distances in row-major order), which with
// no NaN among the distances is: the minimum m; the centre if it scores m, else the first
// candidate that scores m.
template <int WIN>  // window rows, one 8-lane vector each (lanes dx >= WIN are ignored)
__attribute__((target("avx2"))) int lum_best_avx2(const float* a0, std::size_t arow, const float* o0,
                                                 std::size_t orow, const float* w, int P) {
  __m256 acc[WIN];
  for (int j = 0; j < WIN; ++j) acc[j] = _mm256_setzero_ps();
  for (int r = 0; r < P; ++r) {
    const float* ar = a0 + static_cast<std::size_t>(r) * arow;
    const float* orr = o0 + static_cast<std::size_t>(r) * orow;
    for (int i = 0; i < P; ++i, ++w) {
      const __m256 wv = _mm256_broadcast_ss(w), vv = _mm256_broadcast_ss(orr + i);
      for (int j = 0; j < WIN; ++j) {
        const __m256 d = _mm256_sub_ps(_mm256_loadu_ps(ar + static_cast<std::size_t>(j) * arow + i), vv);
        acc[j] = _mm256_add_ps(acc[j], _mm256_mul_ps(wv, _mm256_mul_ps(d, d)));
      }
    }
  }
  const __m256 inf = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256 valid = _mm256_castsi256_ps(
      _mm256_cmpgt_epi32(_mm256_set1_epi32(WIN), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
  __m256 m = inf;
  for (int j = 0; j < WIN; ++j) {
    acc[j] = _mm256_blendv_ps(inf, acc[j], valid);
    m = _mm256_min_ps(m, acc[j]);
  }
  m = _mm256_min_ps(m, _mm256_permute2f128_ps(m, m, 1));
  m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, 0x4E));
  m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, 0xB1));
  constexpr int h = WIN / 2;
  if (_mm256_movemask_ps(_mm256_cmp_ps(acc[h], m, _CMP_EQ_OQ)) & (1 << h)) return 8 * h + h;
  for (int j = 0; j < WIN; ++j) {
    const int eq = _mm256_movemask_ps(_mm256_cmp_ps(acc[j], m, _CMP_EQ_OQ));
    if (eq) return 8 * j + __builtin_ctz(static_cast<unsigned>(eq));
  }
  return 8 * h + h;  // not reached: some candidate scores the minimum
}
#endif

using LumBestFn = int (*)(const float*, std::size_t, const float*, std::size_t, const float*, int);

// The vectorised luminance matcher for a window of `win` (odd) candidates per side when this CPU
// has AVX2, else nullptr (then the portable lane code runs, with the same result).
// SS_SYNTH_SIMD=scalar in the environment forces the portable code (to benchmark and test it).
LumBestFn pick_lum_kernel(int win) {
#ifdef SS_SYNTH_X86
  const char* force = std::getenv("SS_SYNTH_SIMD");
  if (win > 7 || (force && std::string_view(force) == "scalar")) return nullptr;
  if (__builtin_cpu_supports("avx2")) {
    switch (win) {
      case 1: return &lum_best_avx2<1>;
      case 3: return &lum_best_avx2<3>;
      case 5: return &lum_best_avx2<5>;
      default: return &lum_best_avx2<7>;
    }
  }
#else
  (void)win;
#endif
  return nullptr;
}

// std::lround (half away from zero) without the library call: the fraction v - trunc(v) is exact.
inline long round_half_away(double v) {
  if (!(std::fabs(v) < 1e15)) return std::lround(v);
  long i = static_cast<long>(v);
  const double f = v - static_cast<double>(i);
  if (f >= 0.5) {
    ++i;
  } else if (f <= -0.5) {
    --i;
  }
  return i;
}

// BESTMATCH over a padded atlas plane, against the current output plane.
template <int C>
class Matcher {
 public:
  Matcher(const Plane& atlas, const Plane& out, int patch, int window, std::vector<float> weights)
      : atlas_(atlas), out_(out), P_(patch), ph_(patch / 2), wh_(window / 2), w_(std::move(weights)),
        lum_kernel_(C == 1 ? pick_lum_kernel(window) : nullptr) {}

  // Best atlas pixel for output pixel (qx, qy), window centred at atlas pixel (cx, cy) (already
  // clamped so that the window lies inside the atlas). `nb` is scratch of scratch_size() floats.
  cv::Point best(int qx, int qy, int cx, int cy, float* nb) const {
    if constexpr (C == 1) {
      if (lum_kernel_) return best_by_kernel(qx, qy, cx, cy);
    }
    const std::size_t prow = static_cast<std::size_t>(P_) * C;
    for (int r = 0; r < P_; ++r) {
      const float* src = out_.at(qx - ph_, qy - ph_ + r);
      std::copy(src, src + prow, nb + r * prow);
    }
    if constexpr (C == 1) {
      return best_by_lanes(cx, cy, nb);
    } else {
      float best = distance(cx, cy, nb, std::numeric_limits<float>::infinity());
      cv::Point b(cx, cy);
      for (int dy = -wh_; dy <= wh_; ++dy) {
        for (int dx = -wh_; dx <= wh_; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const float d = distance(cx + dx, cy + dy, nb, best);
          if (d < best) {
            best = d;
            b = {cx + dx, cy + dy};
          }
        }
      }
      return b;
    }
  }

  static constexpr int kLanes = 8;  // candidates of one window row evaluated together
  std::size_t scratch_size() const {
    return static_cast<std::size_t>(P_ * P_ * C + (2 * wh_ + 1) * (2 * wh_ + 1));
  }

 private:
  // The run-time chosen kernel reads the atlas and output planes in place.
  cv::Point best_by_kernel(int qx, int qy, int cx, int cy) const {
    const int k = lum_kernel_(atlas_.at(cx - wh_ - ph_, cy - wh_ - ph_), atlas_.row, out_.at(qx - ph_, qy - ph_),
                              out_.row, w_.data(), P_);
    return {cx - wh_ + k % 8, cy - wh_ + k / 8};
  }

  // Luminance: the distances of all window candidates, kLanes neighbouring candidates of a window
  // row at a time (each lane accumulates its own sum in the same order as distance(), so the
  // result is bit-identical; the compiler vectorises across lanes), then the same selection as
  // the scalar path: the centre first, then strictly smaller distances in row-major order.
  cv::Point best_by_lanes(int cx, int cy, float* nb) const {
    const int win = 2 * wh_ + 1;
    float* dist = nb + P_ * P_;  // the rest of the caller's scratch
    for (int dy = -wh_; dy <= wh_; ++dy) {
      for (int x0 = 0; x0 < win; x0 += kLanes) {
        float acc[kLanes] = {};
        const float* w = w_.data();
        const float* v = nb;
        for (int r = 0; r < P_; ++r) {
          const float* a = atlas_.at(cx - wh_ + x0 - ph_, cy + dy - ph_ + r);
          for (int i = 0; i < P_; ++i, ++w, ++v) {
            const float wi = *w, vi = *v;
            for (int j = 0; j < kLanes; ++j) {
              const float d = a[i + j] - vi;
              acc[j] += wi * (d * d);
            }
          }
        }
        const int n = std::min(kLanes, win - x0);
        for (int j = 0; j < n; ++j) dist[(dy + wh_) * win + x0 + j] = acc[j];
      }
    }
    float best = dist[wh_ * win + wh_];
    cv::Point b(cx, cy);
    for (int k = 0; k < win * win; ++k) {
      if (dist[k] < best) {
        best = dist[k];
        b = {cx - wh_ + k % win, cy - wh_ + k / win};
      }
    }
    return b;
  }

  // The weighted distance, or a partial sum already above `limit` (then the candidate cannot win:
  // float sums of non-negative terms never decrease).
  float distance(int kx, int ky, const float* nb, float limit) const {
    float sum = 0.f;
    const float* w = w_.data();
    for (int r = 0; r < P_; ++r) {
      const float* a = atlas_.at(kx - ph_, ky - ph_ + r);
      for (int i = 0; i < P_; ++i, ++w, a += C, nb += C) {
        if constexpr (C == 1) {
          const float d = a[0] - nb[0];
          sum += *w * (d * d);
        } else {
          const float d0 = a[0] - nb[0], d1 = a[1] - nb[1], d2 = a[2] - nb[2];
          sum += *w * (d0 * d0 + d1 * d1 + d2 * d2);
        }
      }
      if (sum > limit) return sum;
    }
    return sum;
  }

  const Plane& atlas_;
  const Plane& out_;
  int P_, ph_, wh_;
  std::vector<float> w_;  // patch weights, row-major
  LumBestFn lum_kernel_;  // vectorised luminance matcher, or nullptr
};

std::vector<float> patch_weights(const Options& o) {
  std::vector<float> w;
  const int h = o.patch / 2;
  for (int dy = -h; dy <= h; ++dy) {
    for (int dx = -h; dx <= h; ++dx) {
      w.push_back(o.weighting == Weighting::Uniform
                      ? 1.f
                      : static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2.0 * o.sigma * o.sigma))));
    }
  }
  return w;
}

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : static_cast<int>(hc);
}

// Everything one run shares.
template <int C>
struct Run {
  const StyleAtlas& atlas;
  const GBuffer& gb;
  const Options& o;
  Plane apl, opl;
  Matcher<C> matcher;
  cv::Mat& rgb;
  cv::Mat& source;
  int wh;
  double scale;  // inset * radius, as in StyleAtlas::normal_to_pixel

  Run(const StyleAtlas& a, const GBuffer& g, const Options& opt, const std::vector<float>& weights,
      const float* bg, cv::Mat& out_rgb, cv::Mat& src)
      : atlas(a), gb(g), o(opt),
        apl(a.rgb.cols, a.rgb.rows, opt.patch / 2, C, bg),
        opl(g.size().width, g.size().height, opt.patch / 2, C, bg),
        matcher(apl, opl, opt.patch, opt.window, weights), rgb(out_rgb), source(src), wh(opt.window / 2),
        scale(opt.inset * a.radius) {
    fill_plane<C>(apl, a.rgb);
    fill_plane<C>(opl, rgb);
  }

  cv::Point clamp_centre(cv::Point2d p) const {
    const long x = round_half_away(p.x), y = round_half_away(p.y);
    return {static_cast<int>(std::clamp<long>(x, wh, atlas.rgb.cols - 1 - wh)),
            static_cast<int>(std::clamp<long>(y, wh, atlas.rgb.rows - 1 - wh))};
  }

  void draw(int x, int y, cv::Point2d start, float* nb) {
    const cv::Point c = clamp_centre(start);
    const cv::Point b = matcher.best(x, y, c.x, c.y, nb);
    const cv::Vec3b& p = atlas.rgb.at<cv::Vec3b>(b.y, b.x);
    rgb.at<cv::Vec3b>(y, x) = p;
    source.at<cv::Vec2i>(y, x) = {b.x, b.y};
    feature_of<C>(p, opl.at(x, y));
  }

  // atlas.normal_to_pixel(n, inset), inlined: the same double arithmetic.
  void draw_object(int x, int y, float* nb) {
    const cv::Vec3f& n = gb.normals.at<cv::Vec3f>(y, x);
    draw(x, y, {atlas.center.x + scale * double(n[0]), atlas.center.y - scale * double(n[1])}, nb);
  }

  // One sweep over the object in the chosen order.
  void sweep(int pass, int threads) {
    const int W = gb.mask.cols, H = gb.mask.rows;
    std::vector<float> nb(matcher.scratch_size());
    if (o.order == Order::Scanline && threads > 1 && H > 1) {
      sweep_wavefront(std::min(threads, H));
      return;
    }
    if (o.order == Order::Scanline) {
      for (int y = 0; y < H; ++y) {
        throw_if_cancelled();
        const auto* m = gb.mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < W; ++x) {
          if (m[x]) draw_object(x, y, nb.data());
        }
      }
    } else if (o.order == Order::Interval) {
      const int I = o.interval;
      for (int oy = 0; oy < I; ++oy) {
        for (int ox = 0; ox < I; ++ox) {
          throw_if_cancelled();
          for (int y = oy; y < H; y += I) {
            const auto* m = gb.mask.ptr<std::uint8_t>(y);
            for (int x = ox; x < W; x += I) {
              if (m[x]) draw_object(x, y, nb.data());
            }
          }
        }
      }
    } else {
      std::vector<cv::Point> pts;
      for (int y = 0; y < H; ++y) {
        const auto* m = gb.mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < W; ++x) {
          if (m[x]) pts.emplace_back(x, y);
        }
      }
      Rng rng = Rng::derived(o.seed, 1000 + static_cast<std::uint64_t>(pass));
      rng.shuffle(std::span<cv::Point>(pts));
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (i % 4096 == 0) throw_if_cancelled();
        draw_object(pts[i].x, pts[i].y, nb.data());
      }
    }
  }

  // Scan-line order on several threads with exactly the sequential result: row y may draw column x
  // once row y-1 has finished column x + patch/2, so every pixel sees the rows above finished and
  // the rows below untouched over its whole neighbourhood, as in the sequential sweep.
  void sweep_wavefront(int T) {
    const int W = gb.mask.cols, H = gb.mask.rows, ph = o.patch / 2;
    std::vector<std::atomic<int>> done(static_cast<std::size_t>(H));
    for (auto& d : done) d.store(0, std::memory_order_relaxed);
    std::atomic<bool> stop{false};
    auto worker = [&](int t) {
      std::vector<float> nb(matcher.scratch_size());
      for (int y = t; y < H; y += T) {
        if (cancelled()) stop.store(true);
        if (stop.load(std::memory_order_relaxed)) return;
        const auto* m = gb.mask.ptr<std::uint8_t>(y);
        int above = y == 0 ? W : 0;
        for (int x = 0; x < W; ++x) {
          const int need = std::min(W, x + ph + 1);
          int spins = 0;
          while (above < need) {
            above = done[static_cast<std::size_t>(y - 1)].load(std::memory_order_acquire);
            if (above >= need) break;
            if (stop.load(std::memory_order_relaxed)) return;
            if (++spins > 64) std::this_thread::yield();
          }
          if (m[x]) draw_object(x, y, nb.data());
          done[static_cast<std::size_t>(y)].store(x + 1, std::memory_order_release);
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < T; ++t) pool.emplace_back(worker, t);
    worker(0);
    for (auto& th : pool) th.join();
    if (stop.load()) throw Cancelled();
  }

  std::int64_t silhouette(const std::vector<cv::Point>& band, const std::vector<cv::Point2d>& starts) {
    std::vector<float> nb(matcher.scratch_size());
    for (std::size_t i = 0; i < band.size(); ++i) {
      if (i % 4096 == 0) throw_if_cancelled();
      const cv::Point q = band[i];
      draw(q.x, q.y, starts[i], nb.data());
    }
    return static_cast<std::int64_t>(band.size());
  }
};

template <int C>
void run_synthesis(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, Result& res,
                   const std::vector<cv::Point>& band, const std::vector<cv::Point2d>& starts) {
  float bg[3];
  feature_of<C>(atlas.background, bg);
  Run<C> run(atlas, gb, o, patch_weights(o), bg, res.rgb, res.source);
  const int threads = resolve_threads(o.threads);
  for (int pass = 0; pass < o.passes; ++pass) {
    auto t0 = Clock::now();
    run.sweep(pass, threads);
    res.synthesis_ms += ms_since(t0);
    if (o.silhouette) {
      t0 = Clock::now();
      res.band_pixels = run.silhouette(band, starts);
      res.silhouette_ms += ms_since(t0);
    }
  }
}

}  // namespace

cv::Point2d silhouette_start(const StyleAtlas& atlas, const GBuffer& gb, int x, int y) {
  const cv::Vec2i s = gb.nearest.at<cv::Vec2i>(y, x);
  const cv::Vec3f n = gb.normals.at<cv::Vec3f>(s[1], s[0]);
  double dx = n[0], dy = -n[1];  // screen direction, y down
  double len = std::hypot(dx, dy);
  if (len < 1e-6) {  // a silhouette pixel facing the viewer (one-pixel objects): use the band offset
    dx = x - s[0];
    dy = y - s[1];
    len = std::hypot(dx, dy);
  }
  dx /= len;
  dy /= len;
  const double rr = atlas.radius - 0.5;
  return {atlas.center.x + rr * dx + (x - s[0]), atlas.center.y + rr * dy + (y - s[1])};
}

std::vector<cv::Point> band_order(const GBuffer& gb) {
  std::vector<cv::Point> pts;
  for (int y = 0; y < gb.mask.rows; ++y) {
    const auto* near = gb.nearest.ptr<cv::Vec2i>(y);
    for (int x = 0; x < gb.mask.cols; ++x) {
      if (near[x][0] >= 0) pts.emplace_back(x, y);
    }
  }
  std::stable_sort(pts.begin(), pts.end(), [&](const cv::Point& a, const cv::Point& b) {
    return gb.band_distance.at<float>(a.y, a.x) < gb.band_distance.at<float>(b.y, b.x);
  });
  return pts;
}

Result synthesize(const StyleAtlas& atlas, const GBuffer& gb_in, const Options& o) {
  o.check();
  if (o.search == Search::FullFlann || o.search == Search::FullExact) {
    fail_arg("search", to_display(to_string(o.search)),
             "targeted or envmap here; full-image analogies run through ss::analogy::synthesize");
  }
  atlas.check();
  gb_in.check();
  const int amin = std::min(atlas.rgb.cols, atlas.rgb.rows);
  check_arg(o.window <= amin, "window", o.window,
            "at most the atlas's smaller side, " + std::to_string(amin) + " px");
  if (o.search == Search::Coherent) return detail::synthesize_coherent(atlas, gb_in, o);

  const auto t_init = Clock::now();
  GBuffer gb_local;
  const GBuffer* gbp = &gb_in;
  if (o.silhouette && o.search == Search::Targeted && (gb_in.nearest.empty() || gb_in.band != o.band)) {
    gb_local = gb_in;
    compute_silhouette_band(gb_local, o.band);
    gbp = &gb_local;
  }
  const GBuffer& gb = *gbp;
  const bool draw_band = o.silhouette && o.search == Search::Targeted;

  Result res;
  res.object_pixels = cv::countNonZero(gb.mask);
  const std::vector<cv::Point> band = draw_band ? band_order(gb) : std::vector<cv::Point>{};
  std::vector<cv::Point2d> starts(band.size());  // silhouette starts, computed once
  for (std::size_t i = 0; i < band.size(); ++i) starts[i] = silhouette_start(atlas, gb, band[i].x, band[i].y);

  // The initial image: lit sphere (or noise) on the object, the atlas at the silhouette start on
  // the band, the paper colour elsewhere.
  const cv::Vec3b bg = atlas.background;
  if (o.init == Init::Envmap) {
    res.initial = lit_sphere(atlas, gb, o.inset, bg);
    for (const cv::Point& q : band) {
      res.initial.at<cv::Vec3b>(q) = sample_bilinear(atlas.rgb, starts[&q - band.data()]);
    }
  } else {
    // Wei and Levoy's start: every pixel to be drawn holds a random atlas pixel.
    res.initial = cv::Mat(gb.size(), CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
    Rng rng(o.seed);
    auto random_pixel = [&] {
      const auto x = static_cast<int>(rng.below(static_cast<std::uint64_t>(atlas.rgb.cols)));
      const auto y = static_cast<int>(rng.below(static_cast<std::uint64_t>(atlas.rgb.rows)));
      return atlas.rgb.at<cv::Vec3b>(y, x);
    };
    for (int y = 0; y < gb.mask.rows; ++y) {
      for (int x = 0; x < gb.mask.cols; ++x) {
        if (gb.mask.at<std::uint8_t>(y, x)) res.initial.at<cv::Vec3b>(y, x) = random_pixel();
      }
    }
    for (const cv::Point& q : band) res.initial.at<cv::Vec3b>(q) = random_pixel();
  }
  res.coverage = gb.mask.clone();
  for (const cv::Point& q : band) res.coverage.at<std::uint8_t>(q) = 255;
  res.source = cv::Mat(gb.size(), CV_32SC2, cv::Scalar(-1, -1));
  res.rgb = res.initial.clone();
  res.init_ms = ms_since(t_init);

  if (o.search == Search::Envmap) {
    res.coverage = gb.mask.clone();
    // No synthesis: the object keeps its initial colours; the band is not drawn.
    for (const cv::Point& q : band) res.rgb.at<cv::Vec3b>(q) = bg;
    return res;
  }
  if (o.feature == Feature::Luminance) {
    run_synthesis<1>(atlas, gb, o, res, band, starts);
  } else {
    run_synthesis<3>(atlas, gb, o, res, band, starts);
  }
  return res;
}

}  // namespace ss::synth
