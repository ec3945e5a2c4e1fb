#include "ss/analogy/analogy.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <opencv2/imgproc.hpp>

#include "search.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/rng.hpp"

namespace ss::analogy {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// One entry of a neighbourhood: offset and the square root of its weight, so that the squared
// Euclidean distance between feature vectors is the weighted sum of squared differences.
struct Tap {
  int dx, dy;
  float w;
};

// size x size taps weighted by a Gaussian of `sigma` px (or uniformly), normalised to sum 1 over
// the full square; `causal` keeps only the half already synthesised in scanline order.
std::vector<Tap> neighbourhood(int size, bool gaussian, double sigma, bool causal) {
  const int h = size / 2;
  double sum = 0;
  for (int dy = -h; dy <= h; ++dy)
    for (int dx = -h; dx <= h; ++dx) sum += gaussian ? std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma)) : 1.0;
  std::vector<Tap> taps;
  for (int dy = -h; dy <= h; ++dy) {
    for (int dx = -h; dx <= h; ++dx) {
      if (causal && !(dy < 0 || (dy == 0 && dx < 0))) continue;
      const double w = (gaussian ? std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma)) : 1.0) / sum;
      taps.push_back({dx, dy, static_cast<float>(std::sqrt(w))});
    }
  }
  return taps;
}

struct Layout {
  std::vector<Tap> fine, causal, coarse;
  int kg = 0;        // guide channels
  int ka = 0;        // A'/B' feature channels
  bool has_coarse = false;
  float guide_w = 1;  // sqrt(guide_weight)
  int dims() const {
    int d = static_cast<int>(fine.size()) * kg + static_cast<int>(causal.size()) * ka;
    if (has_coarse) d += static_cast<int>(coarse.size()) * (kg + ka);
    return d;
  }
};

// The feature vector of pixel (x, y): guide over `fine`, A'/B' over `causal`, then the coarser
// level's guide and A'/B' over `coarse` at (x/2, y/2). Guides are clamped at the border; A'/B'
// read `fill` beyond it.
void features(const Layout& L, const cv::Mat& guide, const cv::Mat& app, const cv::Mat& cguide,
              const cv::Mat& capp, const float* fill, int x, int y, float* out) {
  const auto put_guide = [&](const cv::Mat& g, const std::vector<Tap>& taps, int cx, int cy) {
    for (const Tap& t : taps) {
      const int xx = std::clamp(cx + t.dx, 0, g.cols - 1), yy = std::clamp(cy + t.dy, 0, g.rows - 1);
      const float* p = g.ptr<float>(yy) + xx * L.kg;
      const float w = t.w * L.guide_w;
      for (int c = 0; c < L.kg; ++c) *out++ = w * p[c];
    }
  };
  const auto put_app = [&](const cv::Mat& a, const std::vector<Tap>& taps, int cx, int cy) {
    for (const Tap& t : taps) {
      const int xx = cx + t.dx, yy = cy + t.dy;
      const float* p = (xx < 0 || yy < 0 || xx >= a.cols || yy >= a.rows) ? fill : a.ptr<float>(yy) + xx * L.ka;
      for (int c = 0; c < L.ka; ++c) *out++ = t.w * p[c];
    }
  };
  put_guide(guide, L.fine, x, y);
  put_app(app, L.causal, x, y);
  if (L.has_coarse) {
    put_guide(cguide, L.coarse, x / 2, y / 2);
    put_app(capp, L.coarse, x / 2, y / 2);
  }
}

struct Level {
  cv::Mat a_guide, a_app, a_rgb;  // A, A' features, A' colour
  cv::Mat b_guide, b_mask;
  cv::Mat b_app, b_rgb, source;   // B' as synthesised
};

// Coarser mask: a coarse pixel is synthesised when any fine pixel under it is, grown by one
// pixel so that the finer level's coarse neighbourhoods read synthesised values.
cv::Mat coarser_mask(const cv::Mat& fine, cv::Size coarse_size) {
  cv::Mat m(coarse_size, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < fine.rows; ++y) {
    const auto* f = fine.ptr<std::uint8_t>(y);
    auto* c = m.ptr<std::uint8_t>(y / 2);
    for (int x = 0; x < fine.cols; ++x)
      if (f[x]) c[x / 2] = 255;
  }
  cv::dilate(m, m, cv::Mat::ones(3, 3, CV_8U));
  return m;
}

struct MeanStd {
  double mean = 0, std = 0;
};
MeanStd stats_of(const cv::Mat& img, const cv::Mat& mask) {
  cv::Scalar m, s;
  cv::meanStdDev(img, m, s, mask);
  return {m[0], s[0]};
}

void check_problem(const Problem& p) {
  check_arg(!p.a.empty() && p.a.depth() == CV_32F && p.a.channels() >= 1 && p.a.channels() <= 4, "problem.a",
            p.a.empty() ? std::string("empty") : "type " + std::to_string(p.a.type()), "a CV_32F image with 1 to 4 channels");
  check_arg(p.b.type() == p.a.type() && !p.b.empty(), "problem.b", p.b.empty() ? std::string("empty") : "type " + std::to_string(p.b.type()),
            "an image of A's type");
  check_arg(p.a_prime.type() == CV_8UC3 && p.a_prime.size() == p.a.size(), "problem.a_prime", p.a_prime.size(),
            "CV_8UC3 of A's size " + to_display(p.a.size()));
  if (!p.b_mask.empty()) {
    check_arg(p.b_mask.type() == CV_8UC1 && p.b_mask.size() == p.b.size(), "problem.b_mask", p.b_mask.size(),
              "CV_8UC1 of B's size " + to_display(p.b.size()));
    check_arg(cv::countNonZero(p.b_mask) > 0, "problem.b_mask", "empty", "at least one pixel to synthesise");
  }
  if (!p.b_luminance.empty())
    check_arg(p.b_luminance.type() == CV_32FC1 && p.b_luminance.size() == p.b.size(), "problem.b_luminance",
              p.b_luminance.size(), "CV_32FC1 of B's size");
  if (!p.a_stats_mask.empty())
    check_arg(p.a_stats_mask.type() == CV_8UC1 && p.a_stats_mask.size() == p.a.size(), "problem.a_stats_mask",
              p.a_stats_mask.size(), "CV_8UC1 of A's size");
  for (const cv::Mat* m : {&p.a, &p.b}) {
    check_arg(cv::checkRange(*m), m == &p.a ? "problem.a" : "problem.b", "non-finite values", "finite values");
  }
}

void check_synth_fields(const synth::Options& so) {
#ifdef SS_ANALOGY_HAVE_SYNTH
  so.check();
#endif
  // Named here: without synth's library, synth::to_string is not linked.
  auto name = [](synth::Search s) {
    switch (s) {
      case synth::Search::Targeted: return "targeted";
      case synth::Search::Envmap: return "envmap";
      case synth::Search::Coherent: return "coherent";
      case synth::Search::FullFlann: return "full-flann";
      case synth::Search::FullExact: return "full-exact";
    }
    return "unknown";
  };
  check_arg(so.search == synth::Search::FullFlann || so.search == synth::Search::FullExact, "search",
            std::string(name(so.search)), "full-flann or full-exact for ss::analogy");
  check_arg(so.patch >= 3 && so.patch <= 15 && so.patch % 2 == 1, "patch", so.patch, "an odd number from 3 to 15");
  check_arg(std::isfinite(so.sigma) && so.sigma > 0 && so.sigma <= 100, "sigma", so.sigma, "a finite sigma in (0, 100] px");
  check_arg(so.order == synth::Order::Scanline, "order", so.order == synth::Order::Random ? "random" : "interval",
            "scanline for full-flann/full-exact (the causal neighbourhood needs it)");
  check_arg(so.passes == 1, "passes", so.passes, "1 for full-flann/full-exact (Image Analogies makes one pass per level)");
}

}  // namespace

Output image_analogy(const Problem& problem, const synth::Options& so, const Options& ao, const ProgressFn& progress) {
  check_problem(problem);
  check_synth_fields(so);
  ao.check();
  const auto t_start = Clock::now();
  const bool exact = so.search == synth::Search::FullExact;
  const int kg = problem.a.channels();
  const bool rgb_feature = so.feature == synth::Feature::Rgb;
  const int ka = rgb_feature ? 3 : 1;
  const int L = ao.levels;

  // Pyramid sizes: every level of A and B must hold a whole fine neighbourhood.
  {
    cv::Size sa = problem.a.size(), sb = problem.b.size();
    for (int l = 0; l < L; ++l) {
      if (std::min({sa.width, sa.height, sb.width, sb.height}) < so.patch) {
        fail_arg("levels", std::to_string(L),
                 "at most " + std::to_string(l) + " for A " + to_display(problem.a.size()) + " and B " +
                     to_display(problem.b.size()) + " (every level at least patch = " + std::to_string(so.patch) + " px wide)");
      }
      sa = {(sa.width + 1) / 2, (sa.height + 1) / 2};
      sb = {(sb.width + 1) / 2, (sb.height + 1) / 2};
    }
  }

  // Level 0: the inputs, A' features in [0, 1], remapped as asked.
  std::vector<Level> lv(L);
  lv[0].a_guide = problem.a.clone();
  lv[0].b_guide = problem.b;
  lv[0].a_rgb = problem.a_prime;
  lv[0].b_mask = problem.b_mask.empty() ? cv::Mat(problem.b.size(), CV_8UC1, cv::Scalar(255)) : (problem.b_mask != 0);
  cv::Mat a_rgbf;
  problem.a_prime.convertTo(a_rgbf, CV_32FC3, 1.0 / 255);
  std::vector<float> fill(3);
  const cv::Vec3f fill_rgb = cv::Vec3f(problem.fill[0], problem.fill[1], problem.fill[2]) / 255.f;
  if (rgb_feature) {
    lv[0].a_app = a_rgbf;
    fill = {fill_rgb[0], fill_rgb[1], fill_rgb[2]};
  } else {
    cv::transform(a_rgbf, lv[0].a_app, cv::Matx13f(0.299f, 0.587f, 0.114f));
    fill = {0.299f * fill_rgb[0] + 0.587f * fill_rgb[1] + 0.114f * fill_rgb[2]};
  }
  if (ao.remap_luminance) {
    cv::Mat a_luma;
    cv::transform(a_rgbf, a_luma, cv::Matx13f(0.299f, 0.587f, 0.114f));
    const cv::Mat& amask = problem.a_stats_mask;
    MeanStd from, to;
    bool remap_guide = false;
    if (!problem.b_luminance.empty()) {
      from = stats_of(a_luma, amask);
      to = stats_of(problem.b_luminance, lv[0].b_mask);
    } else {
      check_arg(kg == 1, "remap_luminance", true,
                "single-channel (luminance) guides, or problem.b_luminance, to take B's statistics from");
      from = stats_of(problem.a, amask);
      to = stats_of(problem.b, lv[0].b_mask);
      remap_guide = true;
    }
    const double scale = from.std > 1e-6 ? to.std / from.std : 1.0;
    const double offset = to.mean - scale * from.mean;
    lv[0].a_app.convertTo(lv[0].a_app, -1, scale, offset);
    for (float& f : fill) f = static_cast<float>(scale * f + offset);
    if (remap_guide) lv[0].a_guide.convertTo(lv[0].a_guide, -1, scale, offset);
  }
  for (int l = 1; l < L; ++l) {
    const Level& f = lv[l - 1];
    Level& c = lv[l];
    cv::pyrDown(f.a_guide, c.a_guide);
    cv::pyrDown(f.a_app, c.a_app);
    cv::pyrDown(f.a_rgb, c.a_rgb);
    cv::pyrDown(f.b_guide, c.b_guide);
    c.b_mask = coarser_mask(f.b_mask, c.b_guide.size());
  }

  // Work estimate per level for the progress fraction: queries, times A's size for exact search.
  std::vector<double> work(L);
  double total_work = 0;
  for (int l = 0; l < L; ++l) {
    work[l] = cv::countNonZero(lv[l].b_mask) * (exact ? double(lv[l].a_guide.total()) : 1.0);
    total_work += work[l];
  }
  double work_done = 0;

  Output out;
  out.stats.levels.resize(L);
  const cv::Mat empty;
  for (int l = L - 1; l >= 0; --l) {
    Level& V = lv[l];
    const bool has_coarse = l + 1 < L;
    const cv::Mat& cguide_a = has_coarse ? lv[l + 1].a_guide : empty;
    const cv::Mat& capp_a = has_coarse ? lv[l + 1].a_app : empty;
    const cv::Mat& cguide_b = has_coarse ? lv[l + 1].b_guide : empty;
    const cv::Mat& capp_b = has_coarse ? lv[l + 1].b_app : empty;
    Layout lay;
    const bool gaussian = so.weighting == synth::Weighting::Gaussian;
    lay.fine = neighbourhood(so.patch, gaussian, so.sigma, false);
    lay.causal = neighbourhood(so.patch, gaussian, so.sigma, true);
    lay.coarse = neighbourhood(ao.coarse_patch, gaussian, so.sigma, false);
    lay.kg = kg;
    lay.ka = ka;
    lay.has_coarse = has_coarse;
    lay.guide_w = static_cast<float>(std::sqrt(ao.guide_weight));
    const int D = lay.dims();
    if (l == 0) out.stats.feature_dims = D;

    LevelStats& st = out.stats.levels[l];
    st.a_size = V.a_guide.size();
    st.b_size = V.b_guide.size();

    // A's features and the index over them.
    const auto t_index = Clock::now();
    const int aw = V.a_guide.cols, ah = V.a_guide.rows;
    std::vector<float> table(static_cast<std::size_t>(aw) * ah * D);
    for (int y = 0; y < ah; ++y)
      for (int x = 0; x < aw; ++x)
        features(lay, V.a_guide, V.a_app, cguide_a, capp_a, fill.data(), x, y,
                 table.data() + (static_cast<std::size_t>(y) * aw + x) * D);
    const detail::FeatureTable ft{table.data(), aw * ah, D};
    const auto seed = static_cast<std::uint32_t>(Rng::derived(so.seed, static_cast<std::uint64_t>(l)).next_u64() >> 33);
    const auto search = exact ? detail::make_exact_search(ft)
                              : detail::make_flann_search(ft, ao.flann_trees, ao.flann_checks, seed);
    st.index_ms = ms_since(t_index);
    out.index_ms += st.index_ms;

    // B' in scanline order.
    const auto t_search = Clock::now();
    const int bw = V.b_guide.cols, bh = V.b_guide.rows;
    V.b_app = cv::Mat(bh, bw, CV_32FC(ka));
    for (int y = 0; y < bh; ++y) {
      float* p = V.b_app.ptr<float>(y);
      for (int x = 0; x < bw; ++x)
        for (int c = 0; c < ka; ++c) p[x * ka + c] = fill[c];
    }
    V.b_rgb = cv::Mat(bh, bw, CV_8UC3, cv::Scalar(problem.fill[0], problem.fill[1], problem.fill[2]));
    V.source = cv::Mat(bh, bw, CV_32SC2, cv::Scalar(-1, -1));
    const double coherence_factor = 1.0 + std::ldexp(1.0, -l) * ao.kappa;
    const double per_query = work[l] / std::max(1, cv::countNonZero(V.b_mask));
    std::vector<float> q(D);
    const auto report = [&](int row) {
      if (!progress) return;
      Progress pr;
      pr.level = l;
      pr.levels = L;
      pr.row = row;
      pr.rows = bh;
      pr.fraction = total_work > 0 ? std::min(1.0, work_done / total_work) : 1.0;
      pr.elapsed_s = ms_since(t_start) / 1000.0;
      pr.remaining_s = pr.fraction > 0 ? pr.elapsed_s * (1 - pr.fraction) / pr.fraction : -1;
      progress(pr);
    };
    report(0);
    for (int y = 0; y < bh; ++y) {
      throw_if_cancelled();
      const auto* m = V.b_mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < bw; ++x) {
        if (!m[x]) continue;
        features(lay, V.b_guide, V.b_app, cguide_b, capp_b, fill.data(), x, y, q.data());
        float d_app = 0;
        const int i_app = search->nearest(q.data(), d_app);
        // Ashikhmin's candidates: continue the source of each synthesised causal neighbour.
        int i_coh = -1;
        float d_coh = std::numeric_limits<float>::infinity();
        for (const Tap& t : lay.causal) {
          const int rx = x + t.dx, ry = y + t.dy;
          if (rx < 0 || ry < 0 || rx >= bw) continue;
          const cv::Vec2i s = V.source.at<cv::Vec2i>(ry, rx);
          if (s[0] < 0) continue;
          const int cx = s[0] - t.dx, cy = s[1] - t.dy;
          if (cx < 0 || cy < 0 || cx >= aw || cy >= ah) continue;
          const int idx = cy * aw + cx;
          if (idx == i_coh) continue;
          const float d = detail::distance2(ft.row(idx), q.data(), D, d_coh);
          if (d < d_coh) {
            d_coh = d;
            i_coh = idx;
          }
        }
        int pick = i_app;
        if (i_coh >= 0 && i_coh != i_app && d_coh <= d_app * coherence_factor) {
          pick = i_coh;
          ++st.coherent;
        }
        ++st.queries;
        const int sx = pick % aw, sy = pick / aw;
        V.source.at<cv::Vec2i>(y, x) = {sx, sy};
        const float* src = V.a_app.ptr<float>(sy) + sx * ka;
        float* dst = V.b_app.ptr<float>(y) + x * ka;
        for (int c = 0; c < ka; ++c) dst[c] = src[c];
        V.b_rgb.at<cv::Vec3b>(y, x) = V.a_rgb.at<cv::Vec3b>(sy, sx);
        work_done += per_query;
      }
      report(y + 1);
    }
    st.search_ms = ms_since(t_search);
    out.search_ms += st.search_ms;
  }

  out.rgb = lv[0].b_rgb;
  out.source = lv[0].source;
  cv::resize(lv[L - 1].b_rgb, out.stats.coarsest, problem.b.size(), 0, 0, cv::INTER_NEAREST);
  out.stats.coarsest.setTo(cv::Scalar(problem.fill[0], problem.fill[1], problem.fill[2]), lv[0].b_mask == 0);
  return out;
}

}  // namespace ss::analogy
