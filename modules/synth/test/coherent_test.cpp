// The coherent mode's object sweep (coherent.cpp, the default mode) against a plain reference
// written here from the definition at the top of coherent.cpp: every candidate's score computed in
// full, in the defined order, on the AVX2 lane sums (with the AVX-512 coherence listing, and
// without) and on the portable ones (SS_SYNTH_SIMD). The
// tone guide is the library's, tested on its own first; the bilinear read is core's
// (ss/core/bilinear.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "../src/coherent_atlas.hpp"  // tone_guide, tested below and used by the reference
#include "fixtures.hpp"
#include "simd_paths.hpp"
#include "ss/core/bilinear.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {
namespace {

using testing::atlas_from;
using testing::ellipsoid;

using detail::tone_guide;
using testing::ScopedEnv;

float bilinear(const cv::Mat& f, cv::Point2d p) { return Bilinear(f.cols, f.rows, p).read_float(f); }

struct Sweep {
  cv::Mat rgb, source;
};

// t_q of the definition: the larger singular value v of d c_q / d(x, y) (central differences where
// both neighbours are object pixels, one-sided where one is), ramped from tone_shift to 1.
cv::Mat shift_fraction(const StyleAtlas& A, const GBuffer& gb, const Options& o) {
  const int W = gb.mask.cols, H = gb.mask.rows;
  cv::Mat t(gb.size(), CV_32F, cv::Scalar(static_cast<float>(o.tone_shift)));
  if (o.shift_speed <= 0) return t;
  const double k = o.inset * A.radius;
  auto obj = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H && gb.mask.at<uchar>(y, x); };
  auto c = [&](int x, int y, int i) {  // c_q minus the centre, component i
    const cv::Vec3f n = gb.normals.at<cv::Vec3f>(y, x);
    return i == 0 ? k * n[0] : -k * n[1];
  };
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!obj(x, y)) continue;
      double J[2][2];  // J[i][j] = d c_i / d x_j
      for (int j = 0; j < 2; ++j) {
        const int dx = j == 0, dy = j == 1;
        const bool p = obj(x + dx, y + dy), m = obj(x - dx, y - dy);
        for (int i = 0; i < 2; ++i) {
          J[i][j] = p && m ? 0.5 * (c(x + dx, y + dy, i) - c(x - dx, y - dy, i))
                    : p    ? c(x + dx, y + dy, i) - c(x, y, i)
                    : m    ? c(x, y, i) - c(x - dx, y - dy, i)
                           : 0.0;
        }
      }
      const double f = (J[0][0] * J[0][0] + J[1][0] * J[1][0]) + (J[0][1] * J[0][1] + J[1][1] * J[1][1]);
      const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
      const double v = std::sqrt(0.5 * (f + std::sqrt(std::max(0.0, f * f - 4 * det * det))));
      const double r = std::clamp((v - o.shift_speed) / o.shift_speed_span, 0.0, 1.0);
      t.at<float>(y, x) = static_cast<float>(o.tone_shift + (1 - o.tone_shift) * r);
    }
  }
  return t;
}

// The object sweeps of Search::Coherent with the silhouette pass off, straight from the definition.
Sweep reference(const StyleAtlas& A, const GBuffer& gb, const Options& o) {
  const int P = o.patch / 2, wh = o.window / 2, W = gb.mask.cols, H = gb.mask.rows;
  Sweep s{lit_sphere(A, gb, o.inset, A.background), cv::Mat(gb.size(), CV_32SC2, cv::Scalar(-1, -1))};
  cv::Mat yo(gb.size(), CV_32F);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) yo.at<float>(y, x) = luminance(s.rgb.at<cv::Vec3b>(y, x));
  auto ya = [&](int x, int y) {
    return x < 0 || y < 0 || x >= A.rgb.cols || y >= A.rgb.rows ? luminance(A.background)
                                                                  : luminance(A.rgb.at<cv::Vec3b>(y, x));
  };
  const cv::Mat G = tone_guide(A, o.tone_sigma), Gf = tone_guide(A, o.feedback_sigma);
  const cv::Mat tshift = shift_fraction(A, gb, o);
  const double rr = A.radius - 0.5;
  // The rim anchor's e_q: the squared distance to the nearest image pixel outside the object, by
  // search; K = floor(rim_anchor^2).
  cv::Mat edge(gb.size(), CV_32S, cv::Scalar(std::numeric_limits<int>::max()));
  const int look = static_cast<int>(std::ceil(o.rim_anchor)) + 1;
  const int K = static_cast<int>(std::floor(o.rim_anchor * o.rim_anchor));
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!gb.mask.at<uchar>(y, x)) continue;
      for (int v = std::max(0, y - look); v <= std::min(H - 1, y + look); ++v)
        for (int u = std::max(0, x - look); u <= std::min(W - 1, x + look); ++u)
          if (!gb.mask.at<uchar>(v, u))
            edge.at<int>(y, x) = std::min(edge.at<int>(y, x), (u - x) * (u - x) + (v - y) * (v - y));
    }
  }
  cv::Mat drawn(gb.size(), CV_8U, cv::Scalar(0));
  cv::Mat terr(gb.size(), CV_32S, cv::Scalar(0));  // r_q of the tone balance, in 1/4096 levels
  auto weight = [&](int dx, int dy) {
    return o.weighting == Weighting::Uniform ? 1.0 : std::exp(-(dx * dx + dy * dy) / (2.0 * o.sigma * o.sigma));
  };
  for (int pass = 0; pass < o.passes; ++pass) {
    const bool feedback = pass == 0 && o.tone_feedback > 0;
    const bool balance = pass == 0 && o.tone_balance > 0;
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        if (!gb.mask.at<uchar>(y, x)) continue;
        cv::Point2d cq = A.normal_to_pixel(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), o.inset);
        if (o.rim_anchor > 0 && edge.at<int>(y, x) <= K) {
          const cv::Vec3f n = gb.normals.at<cv::Vec3f>(y, x);
          const double d = std::sqrt(double(edge.at<int>(y, x))), s = std::hypot(double(n[0]), double(n[1]));
          const double rn = o.inset * A.radius * s, ra = A.radius - (d - 0.5), g = ra - rn;
          const double reach = (1 - o.inset) * A.radius + 2.0;
          if (s > 0 && g > 0 && g <= reach) {
            const double f = std::min(1.0, (reach - g) / 2.0) * std::min(1.0, o.rim_anchor - d);
            const double r = f >= 1.0 ? ra : rn + g * f;
            cq = cv::Point2d(A.center.x + r * (n[0] / s), A.center.y - r * (n[1] / s));
          }
        }
        const cv::Point2d ct = A.normal_to_pixel(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), o.tone_inset);
        const float gq = bilinear(G, ct);
        float tq = gq;
        // The compared offsets, row-major, and their weights.
        struct Nb {
          int dx, dy;
          double w;
        };
        std::vector<Nb> nbs;
        for (int dy = -P; dy <= P; ++dy) {
          for (int dx = -P; dx <= P; ++dx) {
            if (pass == 0 ? !(dy < 0 || (dy == 0 && dx < 0)) : (dx == 0 && dy == 0)) continue;
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= W || ny >= H || !drawn.at<uchar>(ny, nx)) continue;
            nbs.push_back({dx, dy, weight(dx, dy)});
          }
        }
        std::vector<Nb> by_weight = nbs;
        std::stable_sort(by_weight.begin(), by_weight.end(), [](const Nb& a, const Nb& b) { return a.w > b.w; });
        float wsum = 0;
        for (const Nb& nb : by_weight) wsum += static_cast<float>(nb.w);
        const float inv = wsum > 0 ? 1.f / wsum : 0.f;
        // Tone feedback: the drawn object pixels of the box (rows y-R..y-1, columns x-R..x+R, and
        // row y left of x).
        // The tone balance: the same box's mean r_p taken off the target tone.
        float fb = 0, fa = 0, finv = 0;
        if (feedback || balance) {
          const int R = o.feedback_radius;
          double S = 0, N = 0;
          std::int64_t Sr = 0;
          for (int yy = std::max(0, y - R); yy <= y; ++yy) {
            for (int xx = std::max(0, x - R); xx <= std::min(W - 1, x + R); ++xx) {
              if (yy == y && xx >= x) break;
              if (!drawn.at<uchar>(yy, xx)) continue;
              S += yo.at<float>(yy, xx);
              Sr += terr.at<std::int32_t>(yy, xx);
              N += 1;
            }
          }
          if (feedback) {
            fb = static_cast<float>(o.tone_feedback);
            fa = static_cast<float>(S - static_cast<double>(bilinear(Gf, ct)) * (N + 1.0));
            finv = static_cast<float>(1.0 / (N + 1.0));
          }
          if (balance && N > 0) tq = static_cast<float>(gq - o.tone_balance * (static_cast<double>(Sr) / (4096.0 * N)));
        }
        // Candidates: coherence (neighbours by decreasing weight, then row-major), then the window.
        std::vector<std::pair<cv::Point, float>> cands;
        if (o.coherence) {
          for (const Nb& nb : by_weight) {
            const cv::Vec2i src = s.source.at<cv::Vec2i>(y + nb.dy, x + nb.dx);
            cands.push_back({{src[0] - nb.dx, src[1] - nb.dy}, static_cast<float>(o.coherence_factor)});
          }
        }
        const cv::Point c(std::clamp<int>(int(std::lround(cq.x)), wh, A.rgb.cols - 1 - wh),
                          std::clamp<int>(int(std::lround(cq.y)), wh, A.rgb.rows - 1 - wh));
        for (int dy = -wh; dy <= wh; ++dy)
          for (int dx = -wh; dx <= wh; ++dx) cands.push_back({c + cv::Point(dx, dy), 1.f});
        float best = std::numeric_limits<float>::infinity(), bshift = 0, bg = 0;
        cv::Point b(-1, -1);
        std::vector<cv::Point> seen;
        for (const auto& [k, f] : cands) {
          if (k.x < 0 || k.y < 0 || k.x >= A.rgb.cols || k.y >= A.rgb.rows) continue;
          const double ddx = k.x - A.center.x, ddy = k.y - A.center.y;
          if (ddx * ddx + ddy * ddy > rr * rr) continue;
          if (std::find(seen.begin(), seen.end(), k) != seen.end()) continue;
          seen.push_back(k);
          const float g = G.at<float>(k.y, k.x) - tq;
          const float px = static_cast<float>(k.x) - static_cast<float>(cq.x);
          const float py = static_cast<float>(k.y) - static_cast<float>(cq.y);
          const float sh = -tshift.at<float>(y, x) * g;
          const float fm = (fa + ya(k.x, k.y) + sh) * finv;
          const float t = static_cast<float>(o.tone_weight) * g * g +
                          static_cast<float>(o.position_weight) * (px * px + py * py) + fb * (fm * fm);
          // N(k) in eight lanes: lane l of chunk j holds dx = 8 j + l - P.
          float acc[8] = {};
          for (int dy = -P; dy <= (pass == 0 ? 0 : P); ++dy) {
            for (int dx = -P; dx <= P; ++dx) {
              const auto it = std::find_if(nbs.begin(), nbs.end(), [&](const Nb& nb) { return nb.dx == dx && nb.dy == dy; });
              if (it == nbs.end()) continue;
              const float d = (ya(k.x + dx, k.y + dy) + sh) - yo.at<float>(y + dy, x + dx);
              float& a = acc[(dx + P) % 8];
              a = a + (static_cast<float>(it->w) * inv) * (d * d);
            }
          }
          const float n = ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]));
          const float e = t + n;
          if (e < best / f) {
            best = e * f;
            b = k;
            bshift = sh;
            bg = G.at<float>(k.y, k.x);
          }
        }
        if (balance) {
          const float r = b.x < 0 ? 0.f : (1.f - tshift.at<float>(y, x)) * (bg - gq);
          terr.at<std::int32_t>(y, x) = static_cast<std::int32_t>(std::lround(static_cast<double>(r) * 4096.0));
        }
        if (b.x < 0) b = c;
        cv::Vec3b p = A.rgb.at<cv::Vec3b>(b);
        if (bshift != 0.f)
          for (int ch = 0; ch < 3; ++ch) p[ch] = cv::saturate_cast<uchar>(p[ch] + bshift);
        s.rgb.at<cv::Vec3b>(y, x) = p;
        s.source.at<cv::Vec2i>(y, x) = {b.x, b.y};
        yo.at<float>(y, x) = luminance(p);
        drawn.at<uchar>(y, x) = 1;
      }
    }
  }
  return s;
}

// A noisy shaded atlas: strokes of random tone, so that candidates rarely tie.
StyleAtlas noisy_atlas(std::uint64_t seed, int r) {
  Rng rng(seed);
  return atlas_from(r, 4, {235, 230, 220}, [&](int, int, cv::Vec3d n, bool inside) {
    const double base = inside ? 40 + 180 * std::max(0.0, n.dot(cv::Vec3d(-0.3, 0.5, 0.81))) : 232;
    const auto v = static_cast<uchar>(std::clamp(base + rng.uniform(-40, 40), 0.0, 255.0));
    return cv::Vec3b(v, static_cast<uchar>(v * 0.9), static_cast<uchar>(255 - v / 2));
  });
}

// The ellipsoid fixture (inside the image) or one cut by the image's left and bottom edges.
GBuffer fixture(bool clipped) {
  return clipped ? ellipsoid(30, 26, 2.0, 24.5, 17.5, 14.0, 12.0) : ellipsoid(42, 36, 20.5, 17.0, 17.5, 14.0, 12.0);
}

// The fixture with a hole and a slit: rows with gaps inside, edges inside the object.
GBuffer punched() {
  GBuffer gb = fixture(false);
  for (int y = 12; y <= 15; ++y)
    for (int x = 18; x <= 21; ++x) gb.mask.at<uchar>(y, x) = 0;
  for (int y = 20; y <= 30; ++y) gb.mask.at<uchar>(y, 26) = 0;
  compute_silhouette_band(gb, gb.band);
  return gb;
}

void expect_same_on(const char* simd, const Options& o, std::uint64_t seed, const std::string& what, bool clipped,
                    const GBuffer* target) {
  const StyleAtlas A = noisy_atlas(seed, 20);
  const GBuffer gb = target ? *target : fixture(clipped);
  const Sweep ref = reference(A, gb, o);
  ScopedEnv env("SS_SYNTH_SIMD", simd);
  const Result r = synthesize(A, gb, o);
  cv::Mat diff;
  cv::compare(r.source.reshape(1), ref.source.reshape(1), diff, cv::CMP_NE);
  EXPECT_EQ(cv::countNonZero(diff), 0) << what << " on " << simd;
  EXPECT_EQ(cv::norm(r.rgb, ref.rgb, cv::NORM_INF), 0.0) << what << " on " << simd;
}

// The sweeps against the reference, once per vector path (Paths/CoherentSweep.*/avx512, avx2 and
// scalar); a path this CPU cannot run is skipped by name.
class CoherentSweep : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { SS_SKIP_UNLESS_THE_CPU_RUNS(GetParam()); }
  void expect_same(const Options& o, std::uint64_t seed, const std::string& what, bool clipped = false,
                   const GBuffer* target = nullptr) {
    expect_same_on(GetParam(), o, seed, what, clipped, target);
  }
};

Options base() {
  Options o;  // the default, coherent mode
  o.silhouette = false;
  return o;
}

TEST(Coherent, ToneGuideIsTheDiscsToneUpToTheRim) {
  // Two greys (left and right halves) in the disc, d <= radius as the guide counts it, on a white
  // sheet: near the rim the guide is its half's grey (the paper does not bleed in).
  const StyleAtlas A = atlas_from(20, 4, {255, 255, 255}, [](int x, int y, cv::Vec3d, bool) {
    if (std::hypot(x - 24.0, y - 24.0) > 20.0) return cv::Vec3b(255, 255, 255);
    return x < 24 ? cv::Vec3b(100, 100, 100) : cv::Vec3b(60, 60, 60);
  });
  const cv::Mat g = tone_guide(A, 3.0);
  ASSERT_EQ(g.type(), CV_32F);
  EXPECT_NEAR(g.at<float>(24, 5), 100.f, 1e-3);   // left rim, 19 px from the centre
  EXPECT_NEAR(g.at<float>(24, 43), 60.f, 1e-3);   // right rim
  // Across the edge between the halves (x = 23.5) the guide is the step 100 -> 60 blurred by the
  // Gaussian: 60 + 40 Phi((23.5 - x) / sigma). Inside the disc, 2 px left of the middle column:
  const auto step = [](double x) { return 60.0 + 40.0 * 0.5 * std::erfc((x - 23.5) / (3.0 * std::sqrt(2.0))); };
  EXPECT_NEAR(g.at<float>(24, 22), step(22), 0.1);  // 87.66
  // At the top rim, on the edge: the same step (77.35), moved 0.5 by the disc's curved edge.
  EXPECT_NEAR(g.at<float>(5, 24), step(24), 1.0);
  EXPECT_EQ(g.at<float>(0, 0), 0.f);              // far outside the disc
}

TEST_P(CoherentSweep, DefaultMatchesTheDefinition) {
  for (std::uint64_t seed : {1u, 2u, 3u}) expect_same(base(), seed, "default seed " + std::to_string(seed));
}

TEST_P(CoherentSweep, PatchAndWindowSizesMatchTheDefinition) {
  // Patch 9 and 11 take two 8-lane chunks per row; window 1 leaves only the coherence candidates.
  for (int patch : {1, 3, 7, 9, 11}) {
    Options o = base();
    o.patch = patch;
    expect_same(o, 4, "patch " + std::to_string(patch));
  }
  for (int window : {1, 5}) {
    Options o = base();
    o.window = window;
    expect_same(o, 5, "window " + std::to_string(window));
  }
}

TEST_P(CoherentSweep, EveryTermMatchesTheDefinition) {
  Options o = base();
  o.passes = 2;
  expect_same(o, 6, "two passes");
  o = base();
  o.tone_shift = 0.5;
  o.position_weight = 0.02;
  expect_same(o, 7, "tone shift and position weight");
  o = base();
  o.shift_speed = 0;  // the constant tone shift only
  o.tone_shift = 0.3;
  expect_same(o, 11, "shift speed off");
  o = base();
  o.shift_speed = 1.0;  // the ellipsoid's c_q moves 1.19 (centre) to 2.1 atlas px per px
  o.shift_speed_span = 0.5;
  o.tone_shift = 0.2;
  expect_same(o, 12, "shift speed 1 + 0.5");
  o = base();
  o.tone_feedback = 0;
  o.coherence = false;
  expect_same(o, 8, "no feedback, no coherence");
  o = base();
  o.feedback_sigma = o.tone_sigma;
  o.feedback_radius = 5;
  o.weighting = Weighting::Uniform;
  expect_same(o, 9, "feedback on the tone guide, uniform weights");
  o = base();
  o.tone_balance = 0;  // the balance off, the tone read at the search's inset
  o.tone_inset = o.inset;
  expect_same(o, 13, "no tone balance, tone read at the search's inset");
  o = base();
  o.tone_feedback = 0;  // the balance's box without the feedback term
  o.tone_balance = 2.5;
  o.feedback_radius = 2;
  expect_same(o, 14, "tone balance without feedback");
  o = base();
  o.tone_balance = 0.7;  // r_q leaves out the shifted share
  o.tone_shift = 0.4;
  o.tone_inset = 0.9;
  expect_same(o, 15, "tone balance with a shift, tone inset 0.9");
  o = base();
  o.passes = 2;  // the balance acts in pass 0 only, as the feedback
  o.tone_balance = 3;
  expect_same(o, 16, "tone balance, two passes");
  o = base();
  o.rim_anchor = 0;  // the anchor off: every window at c_q
  expect_same(o, 17, "rim anchor off");
  o = base();
  o.rim_anchor = 2.5;  // a shorter anchor, with a deeper inset (it moves c_q further out)
  o.inset = 0.9;
  o.position_weight = 0.05;  // the position term reads the moved c_q
  expect_same(o, 18, "rim anchor 2.5, inset 0.9, position weight");
  o = base();
  o.rim_anchor = 3;  // the clipped fixture: the image border is not the object's edge
  expect_same(o, 19, "rim anchor 3, object clipped by the image", true);
  const GBuffer holed = punched();
  o = base();  // a hole and a slit: edges inside the object, rows with gaps
  expect_same(o, 20, "rim anchor, a hole and a slit", false, &holed);
  o.rim_anchor = 7.99999999;  // K = floor(rim_anchor^2) = 63: the d = 8 pixels are left out
  o.inset = 0.85;             // a longer reach: the fades act
  expect_same(o, 21, "rim anchor 7.99999999, inset 0.85, a hole and a slit", false, &holed);
}

TEST(Coherent, ToneBalanceDoesNotFeedOnItself) {
  // A shifted copy takes the balanced target; if its share counted as tone error, the balance
  // would grow by t * b each pixel and saturate the output (it did at b = 8, t = 0.5: 234 clipped
  // pixels). Bounded: about as many clipped pixels as without the balance.
  const StyleAtlas A = noisy_atlas(17, 20);
  const GBuffer gb = fixture(false);
  auto clipped = [&](double b) {
    Options o = base();
    // Long chunks held loosely (factor 0.8, feedback 1) give the balance the most to take back: at
    // these settings a balance that fed on itself saturates the output, and a correct one clips at
    // most 1% more of the object's pixels than no balance.
    o.coherence_factor = 0.8;
    o.tone_feedback = 1.0;
    o.tone_shift = 0.5;
    o.tone_balance = b;
    const Result r = synthesize(A, gb, o);
    int n = 0;
    for (int y = 0; y < gb.mask.rows; ++y)
      for (int x = 0; x < gb.mask.cols; ++x) {
        const cv::Vec3b p = r.rgb.at<cv::Vec3b>(y, x);
        if (gb.mask.at<uchar>(y, x) && (p[0] == 0 || p[0] == 255 || p[1] == 0 || p[1] == 255)) ++n;
      }
    return n;
  };
  const int off = clipped(0);
  EXPECT_LE(clipped(10), off + cv::countNonZero(gb.mask) / 100);
}

TEST(Coherent, RimAnchorCopiesAMarkAtTheRimAtItsWidth) {
  // A graded dark edge in the atlas's last 3 px inside the rim (a wash's pooled edge, a contour:
  // 40, 80, 120, then a flat 160) and a sphere 2.5x the atlas. The search is reduced to its window
  // (1 px, no coherence, no tone terms) so each pixel copies the atlas pixel nearest c_q. At
  // `inset` c_q moves 0.39 atlas px per px and stops 1.8 px short of the rim: the edge's darkest
  // px are never copied (measured, d = 1..5: 101 117 131 149 160). With the anchor the target's
  // edge takes the atlas's profile px for px (49 85 118 149 160).
  const StyleAtlas A = atlas_from(60, 4, {255, 255, 255}, [](int x, int y, cv::Vec3d, bool) {
    const double d = std::hypot(x - 64.0, y - 64.0);
    const std::uint8_t v = d > 60.0 ? 255 : d > 59.0 ? 40 : d > 58.0 ? 80 : d > 57.0 ? 120 : 160;
    return cv::Vec3b(v, v, v);
  });
  const GBuffer gb = testing::sphere(320, 320, 159.5, 159.5, 150.0);
  cv::Mat edge;
  cv::distanceTransform(gb.mask, edge, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  auto mean_at = [&](const cv::Mat& rgb, int d) {  // mean grey where d_q rounds to d
    double sum = 0;
    int n = 0;
    for (int y = 0; y < rgb.rows; ++y) {
      for (int x = 0; x < rgb.cols; ++x) {
        if (!gb.mask.at<uchar>(y, x) || std::lround(edge.at<float>(y, x)) != d) continue;
        sum += rgb.at<cv::Vec3b>(y, x)[0];
        ++n;
      }
    }
    return n ? sum / n : -1.0;
  };
  Options o = base();
  o.window = 1;
  o.patch = 1;
  o.coherence = false;
  o.tone_weight = o.tone_feedback = o.tone_balance = 0;
  const Result on = synthesize(A, gb, o);
  o.rim_anchor = 0;
  const Result off = synthesize(A, gb, o);
  EXPECT_LT(mean_at(on.rgb, 1), 60);  // mostly the 40 px
  EXPECT_NEAR(mean_at(on.rgb, 2), 80, 12);
  EXPECT_NEAR(mean_at(on.rgb, 3), 120, 12);
  EXPECT_GT(mean_at(on.rgb, 5), 155);  // the mark ends where the atlas's does
  EXPECT_GT(mean_at(off.rgb, 1), 90);  // without the anchor: no 40, a lighter edge
  EXPECT_GT(mean_at(off.rgb, 2), 105);
  for (int d = 7; d <= 40; d += 11) EXPECT_EQ(mean_at(on.rgb, d), mean_at(off.rgb, d)) << d;  // inside: untouched
  std::printf("mean grey by distance to the edge, d = 1..8: anchor");
  for (int d = 1; d <= 8; ++d) std::printf(" %.0f", mean_at(on.rgb, d));
  std::printf(", off");
  for (int d = 1; d <= 8; ++d) std::printf(" %.0f", mean_at(off.rgb, d));
  std::printf("\n");
}

TEST(Coherent, BandGuideCopiesTheOutlineAtItsDistance) {
  // An outline 2 px wide just outside the atlas's disc (ink where 0 < d - 60 <= 2, d the distance
  // from the centre; paper beyond; grey inside) and a sphere 2.5x the atlas. The band pixels
  // should copy atlas pixels as far outside the disc as they are outside the object.
  const StyleAtlas A = atlas_from(60, 14, {240, 240, 240}, [](int x, int y, cv::Vec3d, bool) {
    const double d = std::hypot(x - 74.0, y - 74.0) - 60.0;
    const std::uint8_t v = d <= 0 ? 160 : d <= 2.0 ? 40 : 240;
    return cv::Vec3b(v, v, v);
  });
  const GBuffer gb = testing::sphere(320, 320, 159.5, 159.5, 150.0);
  auto score = [&](double guide, double& spread, double& ink_near) {
    Options o;  // the default mode, silhouette on
    o.band_guide = guide;
    const Result r = synthesize(A, gb, o);
    double e = 0;
    int n = 0, near = 0, near_ink = 0;
    for (int y = 0; y < gb.mask.rows; ++y) {
      for (int x = 0; x < gb.mask.cols; ++x) {
        const cv::Vec2i s = r.source.at<cv::Vec2i>(y, x);
        const float b = gb.band_distance.at<float>(y, x);
        if (gb.mask.at<uchar>(y, x) || s[0] < 0) continue;
        e += std::abs(std::max(0.0, std::hypot(s[0] - 74.0, s[1] - 74.0) - 60.0) - b);
        ++n;
        const bool ink = r.rgb.at<cv::Vec3b>(y, x)[0] < 100;
        if (b <= 1.5f) near += 1, near_ink += ink;
      }
    }
    spread = e / n;
    ink_near = double(near_ink) / near;
  };
  double s_on, n_on, s_off, n_off;
  score(Options{}.band_guide, s_on, n_on);
  score(0, s_off, n_off);
  std::printf("band: mean |distance outside the disc - outside the object| %.3f (guide off %.3f); ink at "
              "<= 1.5 px %.3f (%.3f)\n", s_on, s_off, n_on, n_off);
  // measured 0.428 against 0.633 (the window's grid has no candidate at every distance), ink just
  // outside the silhouette 0.997 against 0.888 (the paper's pass leaves gaps)
  EXPECT_LT(s_on, 0.8 * s_off);
  EXPECT_GT(n_on, 0.97);
  EXPECT_LT(n_off, 0.95);
}

TEST(Coherent, ShiftSpeedActsOnlyWhereTheAtlasMovesFast) {
  // The ramp's input on two known targets: a sphere 2.5x the atlas moves c_q 0.97 / 2.5 = 0.39 atlas
  // px per px everywhere (t_q = tone_shift: the same bytes as with the ramp off); the ellipsoid
  // fixture is small against its atlas, so its rim ramps and the output changes.
  const StyleAtlas A = noisy_atlas(13, 20);
  const GBuffer big = ellipsoid(110, 110, 55, 55, 50, 50, 50);
  Options on = base(), off = base();
  off.shift_speed = 0;
  const cv::Mat t = shift_fraction(A, big, on);
  double lo, hi;
  cv::minMaxLoc(t, &lo, &hi, nullptr, nullptr, big.mask);
  EXPECT_EQ(hi, 0.0);
  EXPECT_EQ(cv::norm(synthesize(A, big, on).rgb, synthesize(A, big, off).rgb, cv::NORM_INF), 0.0);
  const GBuffer small = ellipsoid(42, 36, 20.5, 17.0, 17.5, 14.0, 12.0);
  const cv::Mat ts = shift_fraction(A, small, on);
  cv::minMaxLoc(ts, &lo, &hi, nullptr, nullptr, small.mask);
  EXPECT_GT(hi, 0.5);                     // the rim, where n_z -> 0
  EXPECT_EQ(ts.at<float>(17, 20), 0.f);   // the middle moves 19.4 * 12 / 14^2 = 1.19 atlas px per px
  // The copies there take q's tone: their colours change (their sources barely, as the tone balance
  // already holds the chunks to the target's tone).
  cv::Mat diff;
  cv::compare(synthesize(A, small, on).rgb.reshape(1), synthesize(A, small, off).rgb.reshape(1), diff, cv::CMP_NE);
  EXPECT_GT(cv::countNonZero(diff), 10);
}

TEST_P(CoherentSweep, TheImageBorderMatchesTheDefinition) {
  // Object pixels on the image's edges: taps beyond the image, one-sided speed differences there.
  for (int patch : {1, 3, 5, 7}) {
    Options o = base();
    o.patch = patch;
    expect_same(o, 14, "clipped, patch " + std::to_string(patch), true);
  }
  Options o = base();
  o.passes = 2;
  o.tone_shift = 0.3;
  o.shift_speed = 1.0;
  o.shift_speed_span = 0.5;
  expect_same(o, 15, "clipped, two passes, shift", true);
}

TEST(Coherent, ShiftSpeedIsTheJacobiansLargerSingularValue) {
  // Independent of the reference's formula: at the ellipsoid's centre, n = (X / a, Y / b, 1 / c)
  // normalised, so c_q moves k c / a^2 and k c / b^2 atlas px per px along x and y (k = 0.97 * 20
  // = 19.4): v = 19.4 * 12 / 14^2 = 1.188. With shift_speed 1 and span 1, t = 0.188 there.
  const StyleAtlas A = noisy_atlas(16, 20);
  const GBuffer gb = fixture(false);
  Options o = base();
  o.shift_speed = 1.0;
  o.shift_speed_span = 1.0;
  const double k = o.inset * A.radius, v = k * 12.0 / (14.0 * 14.0);
  EXPECT_NEAR(shift_fraction(A, gb, o).at<float>(17, 20), v - 1.0, 2e-3);  // the pixel centre is 0.5 px off
  // Away from the centre, against cv::SVD of the same central differences.
  for (const cv::Point q : {cv::Point(28, 12), cv::Point(12, 22), cv::Point(31, 25)}) {
    ASSERT_TRUE(gb.mask.at<uchar>(q) && gb.mask.at<uchar>(q + cv::Point(1, 1)) && gb.mask.at<uchar>(q - cv::Point(1, 1)));
    auto c = [&](cv::Point p) {
      const cv::Vec3f n = gb.normals.at<cv::Vec3f>(p);
      return cv::Vec2d(k * n[0], -k * n[1]);
    };
    const cv::Vec2d jx = 0.5 * (c(q + cv::Point(1, 0)) - c(q - cv::Point(1, 0)));
    const cv::Vec2d jy = 0.5 * (c(q + cv::Point(0, 1)) - c(q - cv::Point(0, 1)));
    const cv::Matx22d J(jx[0], jy[0], jx[1], jy[1]);
    cv::Mat w;
    cv::SVD::compute(cv::Mat(J), w, cv::SVD::NO_UV);
    const double expect = std::clamp(w.at<double>(0) - 1.0, 0.0, 1.0);
    EXPECT_NEAR(shift_fraction(A, gb, o).at<float>(q), expect, 1e-5) << q;
  }
  EXPECT_EQ(cv::norm(synthesize(A, gb, o).rgb, reference(A, gb, o).rgb, cv::NORM_INF), 0.0);  // the library's t_q
}

TEST(Coherent, ReferenceSeesABrokenTerm) {
  // The comparison can fail: the same run with the tone weight changed disagrees with the reference.
  const StyleAtlas A = noisy_atlas(10, 20);
  const GBuffer gb = ellipsoid(42, 36, 20.5, 17.0, 17.5, 14.0, 12.0);
  Options o = base();
  const Sweep ref = reference(A, gb, o);
  o.tone_weight *= 3;
  const Result r = synthesize(A, gb, o);
  cv::Mat diff;
  cv::compare(r.source.reshape(1), ref.source.reshape(1), diff, cv::CMP_NE);
  EXPECT_GT(cv::countNonZero(diff), 10);
  o = base();  // and with the tone balance changed
  o.tone_balance *= 1.5;
  cv::compare(synthesize(A, gb, o).source.reshape(1), ref.source.reshape(1), diff, cv::CMP_NE);
  EXPECT_GT(cv::countNonZero(diff), 10);
}

INSTANTIATE_TEST_SUITE_P(Paths, CoherentSweep, ::testing::Values("avx512", "avx2", "scalar"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace ss::synth
