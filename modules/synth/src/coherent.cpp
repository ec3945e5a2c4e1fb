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
//    guide float(g) * (e * e), e = B_a(k) - b_q in float: b_q = gb.band_distance at q (on the inner
//    band, the distance to its occluding edge: ss/core/inner_band.hpp), B_a(k) the
//    distance from k to the nearest disc pixel (hypot in double <= radius), float(sqrt) of the
//    integer squared distance: 0 inside the disc, and beyond reach = band + ceil(sqrt(2) (window -
//    1) / 2) + 3 px (where no candidate lies), reach + 1. An outline drawn in screen space (ink a
//    few px wide just outside the silhouette) lies at the same distance outside both; the paper's
//    pass copies it up to a window's half width inward or outward (the 800 px sphere's outline
//    came out 0.2 px wider, with gaps), and the guide holds each copy to its own distance.
//
// The parts: the atlas's tables (coherent_atlas), the compared neighbourhood
// (coherent_neighbourhood), a pixel's candidate list (coherent_candidates), the kernels
// (coherent_kernels), the edge distances (edge_distance), the tone box (tone_box) and t_q
// (shift_speed); this file is the sweeps. On several threads the
// object sweep's rows run as a wavefront (wavefront.hpp): every read of a pixel lies in the rows
// above up to Coherent::reach columns right of it, or left of it in its own row, so each thread
// sees what the sweep on one thread sees, and the output is the same bytes at any thread count.
// The silhouette pass draws band pixels in distance order, each reading the output as drawn so far;
// on several threads each takes a band of columns and waits where their reads meet
// (band_schedule.hpp), so that every read sees what it sees on one thread.
#include "coherent.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "ss/core/bilinear.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/row_bands.hpp"
#include "band_schedule.hpp"
#include "coherent_atlas.hpp"
#include "coherent_candidates.hpp"
#include "coherent_kernels.hpp"
#include "coherent_neighbourhood.hpp"
#include "edge_distance.hpp"
#include "object_rows.hpp"
#include "plane.hpp"
#include "shift_speed.hpp"
#include "sweep_setup.hpp"
#include "temporal.hpp"
#include "tone_box.hpp"
#include "wavefront.hpp"

namespace ss::synth::detail {
namespace {

// What the threads of a run share: the atlas's tables, the output as drawn so far and its maps, and
// what every thread copies (the candidate stamps, the rim anchor's edges).
struct SweepState {
  SweepState(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, const Result& res,
             const std::vector<cv::Point>& band, int threads, bool frame, const FrameHistory* history)
      : tables(atlas, o, o.silhouette && o.band_guide > 0 && !band.empty()),
        output(gb.mask.cols, gb.mask.rows, o.patch / 2, luminance(atlas.background)),
        stamps(atlas, tables.luminance, o.window),
        drawn(static_cast<std::size_t>(gb.mask.cols) * gb.mask.rows + kLanes, 0),
        sources(static_cast<std::size_t>(gb.mask.cols) * gb.mask.rows + kLanes, 0), rows(object_rows(gb.mask)),
        error_rows(o.feedback_radius + threads), width(gb.mask.cols) {
    // Y_o starts as the paper's luminance (the initial image outside the object and the band) and
    // the band's initial colours; object pixels are only read once drawn, which sets them.
    for (const cv::Point& q : band) *output.at(q.x, q.y) = luminance(res.rgb.at<cv::Vec3b>(q));
    const int w = gb.mask.cols;  // locals: the byte stores could alias the members (no vectors)
    for (int y = 0; y < gb.mask.rows; ++y) {
      const std::uint8_t* m = gb.mask.ptr<std::uint8_t>(y);
      std::uint8_t* d = drawn.data() + static_cast<std::size_t>(y) * w;
      for (int x = 0; x < w; ++x) d[x] = m[x] != 0 ? 1 : 0;
    }
    shift = shift_fractions(gb, o, o.inset * atlas.radius, rows, threads);
    // The rim anchor's e_q: no object pixel is nearer than 1 to an outside one.
    if (o.rim_anchor >= 1) {
      rim_edges.emplace(gb.mask, rows, static_cast<int>(std::floor(o.rim_anchor)),
                        static_cast<int>(std::floor(o.rim_anchor * o.rim_anchor)));
    }
    if (o.tone_balance > 0) errors.assign(static_cast<std::size_t>(error_rows) * width, 0);
    // A frame of a sequence: the carried candidates, the temporal guide, the copies' records (each
    // thread writes its own pixels' records).
    if (frame) temporal.emplace(history, gb, atlas, o, tables.stride, tables.origin);
  }

  // Row r's tone errors: a ring of R + threads rows, as many as the rows a wavefront reads or draws
  // at once (a thread starts a row once its previous one, `threads` rows up, is finished).
  std::int32_t* error_row(int r) {
    return errors.data() + static_cast<std::size_t>(r % error_rows) * width;
  }

  AtlasTables tables;                  // Y_a, G_a, G_f, the (G_a, Y_a) pairs, B_a
  Plane output;                        // Y_o
  CandidateStamps stamps;              // each thread's start
  // width x height, 1 on the object, and kLanes bytes of slack: a sweep reads it only where the
  // pixels are drawn already if they are object pixels (the rows above up to its reach, the row's
  // left; in later passes all of them), so it is the map of the drawn pixels there, made before the
  // sweep and never stored to in it (a store there would stall the next pixel's wider reads).
  std::vector<std::uint8_t> drawn;
  // width x height: Y_a index of source(q), for the object pixels drawn; kLanes more, which the
  // AVX2 coherence listing reads past the last pixel (8 from the row's leftmost tap) and never uses
  std::vector<std::uint32_t> sources;
  std::vector<RowSpan> rows;           // each row's object columns
  std::vector<float> shift;            // t_q per output pixel, empty when it is tone_shift everywhere
  std::optional<ObjectEdgeDistance> rim_edges;  // e_q (rim_anchor >= 1), each thread's start
  std::vector<std::int32_t> errors;    // the tone balance's r_p, error_rows rows (with the balance)
  std::optional<Temporal> temporal;    // a frame of a sequence
  int error_rows, width;
};

// One thread's sweeps: its own candidate stamps, neighbourhood, tone box and candidate lists, over
// the shared state.
class Coherent {
 public:
  Coherent(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, Result& res, SweepState& state)
      : atlas_(atlas), gb_(gb), o_(o), res_(res), width_(gb.mask.cols), height_(gb.mask.rows),
        patch_half_(o.patch / 2), window_half_(o.window / 2), chunks_((o.patch + kLanes - 1) / kLanes),
        state_(state), tables_(state.tables), output_(state.output), drawn_(state.drawn),
        sources_(state.sources), rows_(state.rows), shift_(state.shift),
        normal_scale_(o.inset * atlas.radius), tone_scale_(o.tone_inset * atlas.radius),
        rim_edges_(state.rim_edges), rim_max_squared_(static_cast<int>(std::floor(o.rim_anchor * o.rim_anchor))),
        rim_reach_((1 - o.inset) * atlas.radius + 2.0),
        pixel_{atlas.center.x,
               atlas.center.y,
               atlas.rgb.size(),
               state.tables.tone.size(),
               atlas.rgb.data,
               atlas.rgb.step[0],
               state.tables.tone.ptr<float>(),
               state.tables.feedback_tone.ptr<float>(),
               state.tables.tone.step[0] / sizeof(float),
               state.tables.feedback_tone.step[0] / sizeof(float),
               static_cast<float>(o.tone_shift),
               static_cast<float>(o.tone_weight),
               static_cast<float>(o.tone_feedback),
               o.tone_balance},
        list_(state.tables, state.stamps, o.window, most_candidates(o), state.temporal.has_value()) {
    band_candidates_.resize(most_candidates(o));
    if (state.temporal) temporal_ = &*state.temporal;
  }

  // Room for every candidate a pixel tries (coherence and window, or the band's window), rounded up
  // to whole lane chunks.
  static std::size_t most_candidates(const Options& o) {
    return static_cast<std::size_t>(o.patch) * o.patch + static_cast<std::size_t>(o.window) * o.window + kLanes;
  }

  // How far right of a pixel the lane chunks of its neighbourhood read: up to x - P + 8 chunks - 1.
  static int lane_reach(const Options& o) {
    const int P = o.patch / 2, chunks = (o.patch + kLanes - 1) / kLanes;
    return kLanes * chunks - P - 1;
  }

  // How far ahead of a pixel (x, y) the row above must be finished in a sweep: the lane chunks read
  // up to x - P + 8 chunks - 1, the taps and (pass 0) the tone box up to x + P and x + R; and in
  // later passes the row below, still drawing, must stay left of x - P.
  static int reach(const Options& o) { return std::max({lane_reach(o), o.patch / 2 + 1, o.feedback_radius}); }

  // Before a sweep over the object in scan-line order.
  void begin_sweep(int pass) {
    neighbourhood_.emplace(o_, pass, width_, height_, tables_.stride);
    kernels_ = pick_kernels(neighbourhood_->rows(), chunks_, true);
    kernels_unshifted_ = pick_kernels(neighbourhood_->rows(), chunks_, false);  // for the pixels whose t_q is 0
    candidates_ = {tables_.luminance.data.data(), tables_.stride, tables_.origin, list_.offsets.data(),
                   list_.shifts.data(), list_.costs.data(), 0, 0, 0, temporal_ ? temporal_->factor() : 1.f,
                   static_cast<float>(o_.coherence_factor), list_.scores.data()};
    lanes_ = {nullptr, static_cast<std::ptrdiff_t>(output_.row), nullptr, neighbourhood_->rows(), chunks_,
              pass == 0 ? patch_half_ : 0};
    feedback_ = pass == 0 && o_.tone_feedback > 0;
    balance_ = pass == 0 && o_.tone_balance > 0;
    box_.reset();
    if (feedback_ || balance_) box_.emplace(width_, o_.feedback_radius, balance_);
    list_.begin_sweep(*neighbourhood_, pass, o_.coherence, temporal_ != nullptr, width_, patch_half_);
  }

  // One sweep on this thread alone.
  [[gnu::noinline]] void sweep(int pass) {
    begin_sweep(pass);
    for (int y = 0; y < height_; ++y) {
      throw_if_cancelled();
      draw_columns(y, 0, width_);
    }
  }

  // Row y's object pixels in columns [x0, x1), left to right; a row's columns come in order.
  void draw_columns(int y, int x0, int x1) {
    const RowSpan span = rows_[y];
    const int first = std::max(x0, span.first), last = std::min(x1 - 1, span.last);
    if (first > last) return;
    if (first == span.first) begin_row(y);
    if (box_) box_->read_above(last);  // the row above is finished beyond x1 - 1 + reach
    const auto* mask = gb_.mask.ptr<std::uint8_t>(y);
    for (int x = first; x <= last; ++x) {
      if (!mask[x]) continue;
      if (box_) box_->move_to(x);
      draw_object(x, y);  // and to the tone box, with its r_q
    }
  }

  // How far a band pixel's reads reach from it: the lane chunks from x - P to x - P + 8 chunks - 1,
  // rows y - P to y + P (BandSchedule's reach_x and reach_y).
  static int band_reach_x(const Options& o) { return std::max(lane_reach(o), o.patch / 2); }

  // Before the silhouette pass: the patch weights in the lanes, not normalised.
  void begin_band() {
    const int P = patch_half_, lanes_per_row = chunks_ * kLanes;
    band_sums_ = pick_kernels(o_.patch, chunks_, false).sums;
    band_weights_.assign(static_cast<std::size_t>(o_.patch) * lanes_per_row, 0.f);
    for (int dy = -P; dy <= P; ++dy) {
      for (int dx = -P; dx <= P; ++dx) {
        band_weights_[(dy + P) * lanes_per_row + dx + P] = static_cast<float>(patch_weight(o_, dx, dy));
      }
    }
  }

  // The targeted search's silhouette pass at band pixel i: the window around its start, the centre
  // first and replaced only by a strictly smaller score; the sums with the weights not normalised,
  // plus the band guide (see the top). It reads the output within band_reach_x columns and P rows.
  void draw_band(std::size_t i, const std::vector<cv::Point>& band, const std::vector<cv::Point2d>& starts,
                 const std::vector<float>& distances) {
    const int P = patch_half_;
    const auto output_stride = static_cast<std::ptrdiff_t>(output_.row);
    const cv::Point q = band[i];
    const std::size_t qi = static_cast<std::size_t>(q.y) * width_ + q.x;
    // A frame of a sequence offers the carried candidates first, their scores times temporal_factor.
    std::ptrdiff_t carried[Temporal::kMostCandidates];
    const int carried_count = temporal_ ? temporal_->band_candidates(qi, carried) : 0;
    const int count = band_window(clamp_centre(starts[i], window_half_, atlas_.rgb.size()), carried, carried_count);
    const Lanes lanes{output_.at(q.x - P, q.y - P), output_stride, band_weights_.data(), o_.patch, chunks_};
    band_sums_(tables_.luminance.data.data(), tables_.stride, list_.offsets.data(), list_.shifts.data(), count, lanes,
               list_.scores.data());
    if (!tables_.band_distance.empty()) {  // the band guide
      const float bq = distances[i], guide = static_cast<float>(o_.band_guide);
      for (int j = 0; j < count; ++j) {
        const float e = tables_.band_distance.at<float>(band_candidates_[j].y, band_candidates_[j].x) - bq;
        list_.scores[j] += guide * (e * e);
      }
    }
    if (temporal_) {
      const float target = temporal_->band_target(qi, distances[i]);
      for (int j = 0; j < count; ++j) {
        const cv::Point k = band_candidates_[j];
        list_.scores[j] += temporal_->band_guide(target, *tables_.luminance.at(k.x, k.y));
      }
    }
    // The first is the first best; candidate j of factor f replaces it when its score is below
    // best / f, and best = score * f (f = temporal_factor for the carried, 1 for the window).
    const float carried_factor = carried_count ? temporal_->factor() : 1.f;
    int best = 0;
    float best_score = list_.scores[0] * carried_factor;
    for (int j = 1; j < count; ++j) {
      const float f = j < carried_count ? carried_factor : 1.f;
      if (list_.scores[j] < best_score / f) {
        best = j;
        best_score = list_.scores[j] * f;
      }
    }
    put(q.x, q.y, band_candidates_[best]);
    if (temporal_) {
      if (best < carried_count) temporal_->kept_band(qi, band_candidates_[best]);
      else temporal_->fresh(qi, starts[i]);
    }
  }

 private:
  // The band pixel's candidates: the carried ones (Y_a indices), the window's centre, then the
  // window row-major, unshifted.
  int band_window(cv::Point centre, const std::ptrdiff_t* carried, int carried_count) {
    int count = 0;
    const std::ptrdiff_t stride = tables_.stride;
    for (int i = 0; i < carried_count; ++i) {
      band_candidates_[count++] = {static_cast<int>((carried[i] - tables_.origin) % stride),
                                   static_cast<int>((carried[i] - tables_.origin) / stride)};
    }
    band_candidates_[count++] = centre;
    for (int dy = -window_half_; dy <= window_half_; ++dy) {
      for (int dx = -window_half_; dx <= window_half_; ++dx) {
        if (dx != 0 || dy != 0) band_candidates_[count++] = {centre.x + dx, centre.y + dy};
      }
    }
    const auto corner = static_cast<std::ptrdiff_t>(tables_.luminance.index(-patch_half_, -patch_half_));
    for (int j = 0; j < count; ++j) {
      list_.offsets[j] = corner + band_candidates_[j].y * tables_.stride + band_candidates_[j].x;
      list_.shifts[j] = 0.f;
    }
    return count;
  }

  // A row of the output as the tone box reads it (none above the image).
  ToneBox::Row box_row(int r) {
    if (r < 0) return {};
    return {drawn_.data() + static_cast<std::size_t>(r) * width_, output_.at(0, r),
            balance_ ? state_.error_row(r) : nullptr};
  }

  // Before row y's first object pixel: its e_q and its tone box.
  void begin_row(int y) {
    rim_row_ = rim_edges_ ? rim_edges_->row(y) : nullptr;
    rgb_row_ = res_.rgb.ptr<cv::Vec3b>(y);
    normal_row_ = gb_.normals.ptr<cv::Vec3f>(y);
    source_row_ = res_.source.ptr<cv::Vec2i>(y);
    output_row_ = output_.at(0, y);
    neighbourhood_->begin_row(y, drawn_.data() + static_cast<std::size_t>(y) * width_);
    if (!box_) return;
    const int R = o_.feedback_radius;
    box_above_.resize(static_cast<std::size_t>(R));
    for (int i = 0; i < R; ++i) box_above_[static_cast<std::size_t>(i)] = box_row(y - R + i);
    box_->begin_row(rows_[y], box_above_.data(), balance_ ? state_.error_row(y) : nullptr);
  }

  // c_q: normal_to_pixel(n_q, inset), moved out to the atlas rim by the rim anchor (see the top).
  cv::Point2d window_centre(int x, const cv::Vec3f& nq) const {  // x in the sweep's row
    const cv::Point2d c(pixel_.centre_x + normal_scale_ * nq[0], pixel_.centre_y - normal_scale_ * nq[1]);
    if (!rim_row_ || rim_row_[x] > rim_max_squared_) return c;
    const double d = std::sqrt(static_cast<double>(rim_row_[x]));
    const double s = std::hypot(static_cast<double>(nq[0]), static_cast<double>(nq[1]));
    const double rn = normal_scale_ * s, ra = atlas_.radius - (d - 0.5), g = ra - rn;
    if (s <= 0 || g <= 0 || g > rim_reach_) return c;
    const double f = std::min(1.0, (rim_reach_ - g) / 2.0) * std::min(1.0, o_.rim_anchor - d);
    const double r = f >= 1.0 ? ra : rn + g * f;
    return {pixel_.centre_x + r * (nq[0] / s), pixel_.centre_y - r * (nq[1] / s)};
  }

  // One object pixel: its window centre and tone, its candidates, their scores, the winner.
  [[gnu::always_inline]] void draw_object(int x, int y) {
    const cv::Vec3f normal = normal_row_[x];
    const cv::Point2d centre = window_centre(x, normal);
    // The tone is read where the normal lies on the drawn sphere (tone_inset), not inset as the window.
    const cv::Point2d tone_at(pixel_.centre_x + tone_scale_ * normal[0], pixel_.centre_y - tone_scale_ * normal[1]);
    const Bilinear tone_taps(pixel_.tone_size.width, pixel_.tone_size.height, tone_at);
    const float* g = pixel_.tone;  // G_a(c'_q), as read_float
    const auto guide_tone = static_cast<float>(
        tone_taps.mix_rows(g + tone_taps.row0() * pixel_.tone_step, g + tone_taps.row1() * pixel_.tone_step));
    const std::size_t q = static_cast<std::size_t>(y) * width_ + x;
    const float shift_fraction = shift_.empty() ? pixel_.tone_shift : shift_[q];
    const Neighbourhood::Compared compared = neighbourhood_->compared_at(x, y, drawn_.data() + q);
    const ToneTerms terms = tone_terms(x, tone_taps, guide_tone, shift_fraction);
    const cv::Point window = clamp_centre(centre, window_half_, pixel_.atlas_size);
    const Kernels& kernels = shift_fraction != 0.f ? kernels_ : kernels_unshifted_;  // t_q = 0: every shift is +-0
    // The kernels' arguments: what is the sweep's set once (begin_sweep), the pixel's here.
    lanes_.output = output_.at(x - patch_half_, y - patch_half_);
    lanes_.weights = compared.weights;
    int temporal_count = 0, coherence_count = 0;
    const int count = list_.list(q, *neighbourhood_, compared, drawn_.data(), sources_.data(), width_, o_.coherence,
                                 temporal_, centre, window, temporal_count, coherence_count);
    score_tones(kernels, terms, count, centre);
    if (temporal_) temporal_->add_guide(q, list_.pairs.data(), list_.shifts.data(), count, list_.costs.data());
    candidates_.count = count;
    candidates_.temporal_count = temporal_count;
    candidates_.coherence_count = coherence_count;
    const int best = kernels.pick(candidates_, lanes_);
    draw_winner(x, y, best, window, guide_tone, shift_fraction);
    if (temporal_) {
      if (best >= 0 && best < temporal_count) temporal_->kept(q, source_pixel(list_.offsets[best]));
      else if (best >= 0 && best < coherence_count) temporal_->continued(q, list_.froms[best], centre);
      else temporal_->fresh(q, centre);
    }
  }

  // The tone feedback's terms and the target tone tau_q at pixel x of the sweep's row: the finished
  // output's mean over the box with the candidate added, against G_f(c'_q), and g_q less the box's
  // mean tone error with the tone balance.
  [[gnu::always_inline]] ToneTerms tone_terms(int x, const Bilinear& tone_taps, float guide_tone,
                                              float shift_fraction) const {
    ToneTerms t{guide_tone, shift_fraction, pixel_.tone_weight, 0.f, 0.f, 0.f};
    if (!box_) return t;
    const double count = box_->count(x);  // counts: exact in int
    if (feedback_) {
      const double sum = box_->luminance_sum(x);
      t.feedback_weight = pixel_.tone_feedback;
      const float* f = pixel_.feedback_tone;  // G_f(c'_q), as read_float
      const auto feedback_tone = static_cast<double>(static_cast<float>(tone_taps.mix_rows(
          f + tone_taps.row0() * pixel_.feedback_step, f + tone_taps.row1() * pixel_.feedback_step)));
      t.feedback_offset = static_cast<float>(sum - feedback_tone * (count + 1.0));
      t.feedback_scale = static_cast<float>(1.0 / (count + 1.0));
    }
    if (balance_ && count > 0) {
      const auto errors = static_cast<double>(box_->error_sum(x));
      const double mean_error = errors / (ToneBox::kErrorUnit * count);
      t.target_tone = static_cast<float>(static_cast<double>(guide_tone) - pixel_.tone_balance * mean_error);
    }
    return t;
  }

  // T(k) and the shift of each candidate: in the kernel when position_weight is 0, here with the
  // position term |k - c_q|^2.
  [[gnu::always_inline]] void score_tones(const Kernels& kernels, const ToneTerms& t, int count, cv::Point2d centre) {
    const float* pairs = list_.pairs.data();  // (G_a(k), Y_a(k)) of candidate i at 2i
    float *costs = list_.costs.data(), *shifts = list_.shifts.data();
    const float position_weight = static_cast<float>(o_.position_weight);
    if (position_weight == 0.f) {
      kernels.tone(t, pairs, count, costs, shifts);
      return;
    }
    const std::ptrdiff_t stride = tables_.stride, P = patch_half_, *offsets = list_.offsets.data();
    const float cx = static_cast<float>(centre.x), cy = static_cast<float>(centre.y);
    for (int i = 0; i < count; ++i) {
      const std::ptrdiff_t k = offsets[i];
      const float g = pairs[2 * i] - t.target_tone;
      const float s = -t.shift_fraction * g;  // the copied luminance's shift toward q's tone
      const float f = (t.feedback_offset + pairs[2 * i + 1] + s) * t.feedback_scale;
      const float px = static_cast<float>(k % stride - P) - cx, py = static_cast<float>(k / stride - P) - cy;
      costs[i] = t.tone_weight * g * g + position_weight * (px * px + py * py) + t.feedback_weight * (f * f);
      shifts[i] = s;
    }
  }

  // Copies the winner `best` (the window centre when every candidate was outside the disc: tiny
  // atlases) to q, with the tone balance's r_q. Its Y_a index goes to the source map and, without a
  // shift, its Y_a to Y_o, so that the next pixels' reads do not wait for the division that finds
  // its atlas pixel.
  [[gnu::always_inline]] void draw_winner(int x, int y, int best, cv::Point window, float guide_tone,
                                          float shift_fraction) {
    const std::size_t q = static_cast<std::size_t>(y) * width_ + x;
    const std::ptrdiff_t stride = tables_.stride, P = patch_half_;
    const std::ptrdiff_t k = best < 0 ? window.y * stride + window.x + tables_.origin : list_.offsets[best];
    const float shift = best < 0 ? 0.f : list_.shifts[best];
    sources_[q] = static_cast<std::uint32_t>(k);
    // As put(), through the row's pointers; without a shift Y_a(k) is the atlas pixel's luminance.
    const int kx = static_cast<int>(k % stride - P), ky = static_cast<int>(k / stride - P);
    cv::Vec3b p = reinterpret_cast<const cv::Vec3b*>(pixel_.rgb + static_cast<std::size_t>(ky) * pixel_.rgb_step)[kx];
    float drawn_luminance = tables_.luminance.data[k];
    if (shift != 0.f) {
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(p[c] + shift);
      drawn_luminance = luminance(p);
    }
    rgb_row_[x] = p;
    source_row_[x] = {kx, ky};
    output_row_[x] = drawn_luminance;
    if (box_) {  // r_q = (1 - t_q) (G_a(k) - G_a(ct)), in 1/kErrorUnit levels; 0 without a candidate
      const float r = best < 0 ? 0.f : (1.f - shift_fraction) * (list_.pairs[2 * best] - guide_tone);
      box_->draw(x, drawn_luminance, balance_ ? error_units(r) : 0);
    }
  }

  // r in 1/kErrorUnit levels, rounded half away from zero (as round_half_away). r is a float, so
  // v = r kErrorUnit (a power of two) is exact with at most 24 significant bits, and v +- 0.5 is
  // exact wherever it matters (|v| >= 2^-30; below, it truncates to 0 either way): truncating it
  // rounds half away.
  static std::int32_t error_units(float r) {
    const double v = static_cast<double>(r) * ToneBox::kErrorUnit;
    return static_cast<std::int32_t>(v + std::copysign(0.5, v));
  }

  // The atlas pixel of Y_a index k.
  cv::Point source_pixel(std::ptrdiff_t k) const {
    return {static_cast<int>(k % tables_.stride - patch_half_), static_cast<int>(k / tables_.stride - patch_half_)};
  }

  void put(int x, int y, cv::Point k, float shift = 0.f) {
    cv::Vec3b p = atlas_.rgb.at<cv::Vec3b>(k.y, k.x);
    if (shift != 0.f) {
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(p[c] + shift);
    }
    res_.rgb.at<cv::Vec3b>(y, x) = p;
    res_.source.at<cv::Vec2i>(y, x) = {k.x, k.y};
    *output_.at(x, y) = luminance(p);
  }

  const StyleAtlas& atlas_;
  const GBuffer& gb_;
  const Options& o_;
  Result& res_;
  const int width_, height_, patch_half_, window_half_;
  const int chunks_;  // lane chunks per patch row
  // What the threads share.
  SweepState& state_;
  const AtlasTables& tables_;
  Plane& output_;
  std::vector<std::uint8_t>& drawn_;
  std::vector<std::uint32_t>& sources_;
  const std::vector<RowSpan>& rows_;
  const std::vector<float>& shift_;
  const double normal_scale_;  // inset * radius: StyleAtlas::normal_to_pixel's scale
  const double tone_scale_;    // the same for the tone's place, tone_inset * radius
  // The rim anchor: e_q row by row (rim_anchor >= 1; this thread's copy), the sweep's row, K, and
  // how far out it moves c_q at most.
  std::optional<ObjectEdgeDistance> rim_edges_;
  const int* rim_row_ = nullptr;
  // The sweep's row of the normals, the output, its source map and Y_o.
  const cv::Vec3f* normal_row_ = nullptr;
  cv::Vec3b* rgb_row_ = nullptr;
  cv::Vec2i* source_row_ = nullptr;
  float* output_row_ = nullptr;
  const int rim_max_squared_;
  const double rim_reach_;
  // What a pixel's set-up reads, in place (the Mats' fields would be reloaded after every store):
  // the atlas's centre, size and pixels, the tone guides G_a and G_f (rows tone_step floats apart),
  // and the options' terms as the sweep uses them.
  struct PixelConstants {
    double centre_x, centre_y;
    cv::Size atlas_size, tone_size;  // the atlas's; G_a's, which is G_f's too
    const std::uint8_t* rgb;
    std::size_t rgb_step;
    const float *tone, *feedback_tone;
    std::size_t tone_step, feedback_step;
    float tone_shift, tone_weight, tone_feedback;
    double tone_balance;
  };
  const PixelConstants pixel_;
  // One object pixel's candidates (this thread's stamps with them); the band's: its atlas pixels,
  // with their Y_a indices (of (k.x - P, k.y - P)), shifts and scores in the list's.
  CandidateList list_;
  std::vector<cv::Point> band_candidates_;
  // The silhouette pass's lane sums and patch weights (begin_band).
  LaneSumsFn band_sums_ = nullptr;
  std::vector<float> band_weights_;
  // This sweep: its neighbourhood, kernels (with and without shifts) and terms, and the tone box
  // (either term on) with the rows above it reads.
  std::optional<Neighbourhood> neighbourhood_;
  Kernels kernels_{}, kernels_unshifted_{};
  Candidates candidates_{};
  Lanes lanes_{};
  bool feedback_ = false, balance_ = false;
  std::optional<ToneBox> box_;
  std::vector<ToneBox::Row> box_above_;
  // A frame of a sequence: the temporal unit.
  Temporal* temporal_ = nullptr;
};

}  // namespace

Result synthesize_coherent(const StyleAtlas& atlas, const GBuffer& gb_in, const Options& o, ResultImages images,
                           bool frame, const FrameHistory* history) {
  const Stopwatch init;
  // The sweep keeps sources as Y_a indices in 32 bits: refuse before anything is allocated.
  const std::size_t padded = Plane::floats(atlas.rgb.cols, atlas.rgb.rows, o.patch / 2, 1);  // Y_a's size
  check_arg(padded < (std::size_t{1} << 32), "atlas size", static_cast<double>(padded),
            "fewer than 2^32 pixels padded by patch / 2");
  Result res;
  // The initial image only feeds the band's neighbourhoods (the object's own search reads finished
  // pixels): the lit sphere on the object, the atlas at the silhouette start on the band.
  const SweepSetup setup = set_up_sweep(atlas, gb_in, o, o.silhouette, Init::Envmap, images.initial, res);
  const GBuffer& gb = setup.gb();
  const int threads = std::min(thread_count(o.threads), std::max(1, gb.mask.rows));
  SweepState state(atlas, gb, o, res, setup.band, threads, frame, history);
  std::vector<Coherent> runs;
  runs.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) runs.emplace_back(atlas, gb, o, res, state);
  // The silhouette pass's threads: each a band of columns, waiting where their reads meet.
  const BandSchedule band_schedule(setup.band, Coherent::band_reach_x(o), o.patch / 2, o.silhouette ? threads : 1);
  res.init_ms = init.ms();
  for (int pass = 0; pass < o.passes; ++pass) {
    const Stopwatch sweep;
    if (threads == 1) {
      runs[0].sweep(pass);
    } else {  // rows as a wavefront: the same reads as the sweep on one thread
      for (Coherent& run : runs) run.begin_sweep(pass);
      scanline_wavefront(gb.mask.cols, gb.mask.rows, Coherent::reach(o), threads, [&](int t, int y, int x0, int x1) {
        runs[static_cast<std::size_t>(t)].draw_columns(y, x0, x1);
      });
    }
    res.synthesis_ms += sweep.ms();
    if (o.silhouette) {
      const Stopwatch band;
      for (Coherent& run : runs) run.begin_band();
      band_schedule.run([&](int t, std::size_t i) {
        runs[static_cast<std::size_t>(t)].draw_band(i, setup.band, setup.starts, setup.distances);
      });
      res.band_pixels = static_cast<std::int64_t>(setup.band.size());
      res.silhouette_ms += band.ms();
    }
  }
  if (state.temporal) state.temporal->write(res);
  return res;
}

}  // namespace ss::synth::detail
