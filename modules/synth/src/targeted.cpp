#include "targeted.hpp"

#include <algorithm>
#include <cstdint>
#include <span>
#include <thread>
#include <vector>

#include "ss/core/cancel.hpp"
#include "ss/core/image.hpp"
#include "ss/core/rng.hpp"
#include "ss/core/row_bands.hpp"
#include "matcher.hpp"
#include "plane.hpp"
#include "sweep_setup.hpp"
#include "wavefront.hpp"

namespace ss::synth::detail {
namespace {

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

// float(w(o)) over the patch, row-major.
std::vector<float> patch_weights(const Options& o) {
  std::vector<float> w;
  const int h = o.patch / 2;
  for (int dy = -h; dy <= h; ++dy) {
    for (int dx = -h; dx <= h; ++dx) w.push_back(static_cast<float>(patch_weight(o, dx, dy)));
  }
  return w;
}

// One run of the targeted search: the feature planes of the atlas and the output, the matcher,
// and the sweeps.
template <int C>
class Run {
 public:
  Run(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, const float* paper, Result& res)
      : atlas_(atlas), gb_(gb), o_(o), res_(res),
        atlas_plane_(atlas.rgb.cols, atlas.rgb.rows, o.patch / 2, C, paper),
        output_plane_(gb.size().width, gb.size().height, o.patch / 2, C, paper),
        matcher_(atlas_plane_, output_plane_, o.patch, o.window, patch_weights(o)), half_window_(o.window / 2),
        normal_scale_(o.inset * atlas.radius) {
    fill_plane<C>(atlas_plane_, atlas.rgb);
    fill_plane<C>(output_plane_, res.rgb);
    matcher_.prepare(paper[0]);
  }

  // One sweep over the object in the chosen order.
  void sweep(int pass, int threads) {
    const int W = gb_.mask.cols, H = gb_.mask.rows;
    if (o_.order == Order::Scanline && threads > 1 && H > 1) {
      const int T = std::min(threads, H);
      std::vector<std::vector<float>> scratch(static_cast<std::size_t>(T), std::vector<float>(matcher_.scratch_size()));
      scanline_wavefront(W, H, o_.patch / 2, T, [&](int t, int y, int x0, int x1) {
        const auto* m = gb_.mask.ptr<std::uint8_t>(y);
        float* nb = scratch[static_cast<std::size_t>(t)].data();
        for (int x = x0; x < x1; ++x) {
          if (m[x]) draw_object(x, y, nb);
        }
      });
      return;
    }
    std::vector<float> scratch(matcher_.scratch_size());
    float* nb = scratch.data();
    if (o_.order == Order::Scanline) {
      for (int y = 0; y < H; ++y) {
        throw_if_cancelled();
        const auto* m = gb_.mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < W; ++x) {
          if (m[x]) draw_object(x, y, nb);
        }
      }
    } else if (o_.order == Order::Interval) {
      const int I = o_.interval;
      for (int oy = 0; oy < I; ++oy) {
        for (int ox = 0; ox < I; ++ox) {
          throw_if_cancelled();
          for (int y = oy; y < H; y += I) {
            const auto* m = gb_.mask.ptr<std::uint8_t>(y);
            for (int x = ox; x < W; x += I) {
              if (m[x]) draw_object(x, y, nb);
            }
          }
        }
      }
    } else {
      std::vector<cv::Point> pts;
      for (int y = 0; y < H; ++y) {
        const auto* m = gb_.mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < W; ++x) {
          if (m[x]) pts.emplace_back(x, y);
        }
      }
      Rng rng = Rng::derived(o_.seed, 1000 + static_cast<std::uint64_t>(pass));
      rng.shuffle(std::span<cv::Point>(pts));
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (i % 4096 == 0) throw_if_cancelled();
        draw_object(pts[i].x, pts[i].y, nb);
      }
    }
  }

  // The silhouette pass: each band pixel's window around its silhouette start, its neighbourhood
  // read turned as its start was (behind a shadow).
  void silhouette(const std::vector<cv::Point>& band, const std::vector<cv::Point2d>& starts,
                  const std::vector<double>& turns) {
    std::vector<float> scratch(matcher_.scratch_size());
    for (std::size_t i = 0; i < band.size(); ++i) {
      if (i % 4096 == 0) throw_if_cancelled();
      draw(band[i].x, band[i].y, starts[i], scratch.data(), turns[i]);
    }
  }

 private:
  void draw(int x, int y, cv::Point2d start, float* scratch, double turn = 0) {
    const cv::Point c = clamp_centre(start, half_window_, atlas_.rgb.size());
    const cv::Point b = turn == 0 ? matcher_.best(x, y, c.x, c.y, scratch)
                                  : matcher_.best_turned(x, y, turn, c.x, c.y, scratch);
    res_.rgb.at<cv::Vec3b>(y, x) = atlas_.rgb.at<cv::Vec3b>(b.y, b.x);
    res_.source.at<cv::Vec2i>(y, x) = {b.x, b.y};
    std::copy_n(atlas_plane_.at(b.x, b.y), C, output_plane_.at(x, y));  // the feature of the pixel just copied
  }

  // atlas.normal_to_pixel(n, inset), inlined: the same double arithmetic.
  void draw_object(int x, int y, float* scratch) {
    const cv::Vec3f& n = gb_.normals.at<cv::Vec3f>(y, x);
    draw(x, y, {atlas_.center.x + normal_scale_ * double(n[0]), atlas_.center.y - normal_scale_ * double(n[1])}, scratch);
  }

  const StyleAtlas& atlas_;
  const GBuffer& gb_;
  const Options& o_;
  Result& res_;
  Plane atlas_plane_, output_plane_;
  Matcher<C> matcher_;
  int half_window_;
  double normal_scale_;  // inset * radius, as in StyleAtlas::normal_to_pixel
};

template <int C>
void run_synthesis(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, const SweepSetup& setup,
                   Result& res) {
  float paper[3];
  feature_of<C>(atlas.background, paper);
  const Stopwatch planes;  // the planes and the kernels' atlas layout count as init
  Run<C> run(atlas, gb, o, paper, res);
  res.init_ms += planes.ms();
  const int threads = thread_count(o.threads);
  for (int pass = 0; pass < o.passes; ++pass) {
    const Stopwatch sweep;
    run.sweep(pass, threads);
    res.synthesis_ms += sweep.ms();
    if (o.silhouette) {
      const Stopwatch band;
      run.silhouette(setup.band, setup.starts, setup.turns);
      res.band_pixels = static_cast<std::int64_t>(setup.band.size());
      res.silhouette_ms += band.ms();
    }
  }
}

}  // namespace

Result synthesize_targeted(const StyleAtlas& atlas, const GBuffer& gb_in, const Options& o, ResultImages images) {
  const Stopwatch init;
  Result res;
  const bool draw_band = o.silhouette && o.search == Search::Targeted;
  const SweepSetup setup = set_up_sweep(atlas, gb_in, o, draw_band, o.init, images.initial, res);
  const GBuffer& gb = setup.gb();
  res.init_ms = init.ms();
  if (o.search == Search::Envmap) {
    res.coverage = gb.mask.clone();
    return res;  // no synthesis: the object keeps its initial colours; the band is not drawn
  }
  if (o.feature == Feature::Luminance) {
    run_synthesis<1>(atlas, gb, o, setup, res);
  } else {
    run_synthesis<3>(atlas, gb, o, setup, res);
  }
  return res;
}

}  // namespace ss::synth::detail
