#include "ss/synth/synth.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <thread>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>  // _mm_pause
#define SS_SYNTH_X86 1
#endif

#ifdef __linux__
#include <climits>
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "ss/core/bilinear.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"
#include "ss/core/round.hpp"
#include "coherent.hpp"
#include "matcher_kernels.hpp"
#include "plane.hpp"

namespace ss::synth {

namespace {

using detail::LaneAtlas;
using detail::LumBestFn;
using detail::Plane;
using detail::pick_lum_kernel;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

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

inline void cpu_relax() {
#ifdef SS_SYNTH_X86
  _mm_pause();
#endif
}

// Sleep while `a` holds `v` (or until woken); wake every thread sleeping on `a`. Linux futexes;
// elsewhere a yield.
void sleep_while(std::atomic<int>& a, int v) {
#ifdef __linux__
  static_assert(sizeof(std::atomic<int>) == sizeof(int));
  syscall(SYS_futex, reinterpret_cast<int*>(&a), FUTEX_WAIT_PRIVATE, v, nullptr, nullptr, 0);
#else
  (void)a;
  (void)v;
  std::this_thread::yield();
#endif
}
void wake_all([[maybe_unused]] std::atomic<int>& a) {
#ifdef __linux__
  syscall(SYS_futex, reinterpret_cast<int*>(&a), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#endif
}

// BESTMATCH over a padded atlas plane, against the current output plane.
template <int C>
class Matcher {
 public:
  Matcher(const Plane& atlas, const Plane& out, int patch, int window, std::vector<float> weights)
      : atlas_(atlas), out_(out), P_(patch), ph_(patch / 2), wh_(window / 2), w_(std::move(weights)),
        lum_kernel_(C == 1 ? pick_lum_kernel(window, patch) : nullptr) {}

  // Once the atlas plane holds the atlas: its copy in the vector kernels' layout.
  void prepare(float fill) {
    if (!lum_kernel_) return;
    const int win = 2 * wh_ + 1;
    lanes_ = LaneAtlas(atlas_, win, fill);
    for (int k = 0; k < win * win; ++k) koff_.emplace_back(k % win, k / win);
  }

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
    const int k = lum_kernel_(lanes_.at(cx - wh_ - ph_, cy - wh_ - ph_, ph_), lanes_.row, out_.at(qx - ph_, qy - ph_),
                              out_.row, w_.data(), P_);
    return {cx - wh_ + koff_[static_cast<std::size_t>(k)].x, cy - wh_ + koff_[static_cast<std::size_t>(k)].y};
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
  LaneAtlas lanes_;       // the atlas in the vector kernels' layout (with lum_kernel_ only)
  std::vector<cv::Point> koff_;  // candidate k's (column, row) in the window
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
    matcher.prepare(bg[0]);
  }

  cv::Point clamp_centre(cv::Point2d p) const {
    const long x = round_half_away(p.x), y = round_half_away(p.y);
    return {static_cast<int>(std::clamp<long>(x, wh, atlas.rgb.cols - 1 - wh)),
            static_cast<int>(std::clamp<long>(y, wh, atlas.rgb.rows - 1 - wh))};
  }

  void draw(int x, int y, cv::Point2d start, float* nb) {
    const cv::Point c = clamp_centre(start);
    const cv::Point b = matcher.best(x, y, c.x, c.y, nb);
    rgb.at<cv::Vec3b>(y, x) = atlas.rgb.at<cv::Vec3b>(b.y, b.x);
    source.at<cv::Vec2i>(y, x) = {b.x, b.y};
    std::copy_n(apl.at(b.x, b.y), C, opl.at(x, y));  // the feature of the pixel just copied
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
  // the rows below untouched over its whole neighbourhood, as in the sequential sweep. Rows go to
  // the threads in turn. To keep the threads from fighting over cache lines, each row's progress
  // counter has a line of its own and is published every kStep columns, and a row waits until the
  // row above is kLag columns further ahead than it must be (so that it reads output lines the
  // other thread has finished writing). A waiting thread spins briefly, then sleeps until the row
  // above publishes (so that on a busy machine it gives its core away instead of spinning).
  static constexpr int kStep = 16, kLag = 32, kSpins = 256, kWakeAhead = 128;
  struct alignas(64) Progress {
    std::atomic<int> x{0};                      // columns finished
    std::atomic<int> wake_at{INT_MAX};          // the sleeping reader's wake-up column, if any
    void publish(int v) {
      x.store(v, std::memory_order_seq_cst);
      if (v >= wake_at.load(std::memory_order_seq_cst) && wake_at.exchange(INT_MAX) != INT_MAX) wake_all(x);
    }
    // Returns once x >= need (the reader of the row below is the only one who waits on x). Spins
    // briefly; then sleeps until x reaches `later` >= need, so that a thread that fell asleep on
    // a busy machine wakes with a batch of work instead of once per published step.
    int wait_for(int need, int later) {
      int v = x.load(std::memory_order_acquire);
      for (int spins = 0; v < need && spins < kSpins; ++spins) {
        cpu_relax();
        v = x.load(std::memory_order_acquire);
      }
      if (v >= need) return v;
      wake_at.store(later, std::memory_order_seq_cst);
      for (v = x.load(std::memory_order_seq_cst); v < later; v = x.load(std::memory_order_seq_cst)) {
        sleep_while(x, v);
      }
      return v;  // publish() has reset wake_at
    }
  };

  void sweep_wavefront(int T) {
    const int W = gb.mask.cols, H = gb.mask.rows, ph = o.patch / 2;
    std::vector<Progress> done(static_cast<std::size_t>(H));
    std::atomic<bool> stop{false};
    auto worker = [&](int t) {
      std::vector<float> nb(matcher.scratch_size());
      for (int y = t; y < H; y += T) {
        Progress& mine = done[static_cast<std::size_t>(y)];
        if (cancelled()) stop.store(true);
        if (stop.load(std::memory_order_relaxed)) {
          mine.publish(W);  // release the row below (its work is discarded)
          return;
        }
        const auto* m = gb.mask.ptr<std::uint8_t>(y);
        int above = y == 0 ? W : 0;
        for (int x0 = 0; x0 < W; x0 += kStep) {
          const int x1 = std::min(W, x0 + kStep);
          // Columns x0 .. x1-1 need the row above finished up to x1 - 1 + ph; ask for kLag more.
          const int need = std::min(W, x1 + ph + kLag);
          if (above < need) above = done[static_cast<std::size_t>(y - 1)].wait_for(need, std::min(W, need + kWakeAhead));
          for (int x = x0; x < x1; ++x) {
            if (m[x]) draw_object(x, y, nb.data());
          }
          mine.publish(x1);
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
  const auto t_planes = Clock::now();  // the planes and the kernels' atlas layout count as init
  Run<C> run(atlas, gb, o, patch_weights(o), bg, res.rgb, res.source);
  res.init_ms += ms_since(t_planes);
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
