// Inner contours: where a nearer part of the object hides a farther one, the G-buffer's depth
// jumps between neighbouring object pixels; the farther side is drawn like the silhouette band
// (the nearer part's edge is a silhouette seen from there). Creases, where neighbouring normals
// turn by more than an angle with no jump in depth, may be added.
//
// Exact definitions (px: depth in units of the image's pixels, the depth units per px estimated
// from the G-buffer as below):
//  * Depth units per px, s: over the pairs of 4-neighbouring object pixels both with n_z >= 0.5 and
//    a predicted step |p| >= 0.2, p = n_x / n_z along x and -n_y / n_z along y averaged over the
//    two (the step of depth = distance along -z per unit of x or y on the tangent plane), the median
//    of dD / p over the pairs whose ratio is positive. Exact for orthographic views, within the
//    depth's spread for perspective ones. Fewer than 16 such pairs: the object's depth range over
//    the larger side of its bounding box.
//  * A pair p, q of 4-neighbours along an axis, q farther (D_q > D_p), is an occlusion when both
//    one-sided extrapolations miss by more than `depth_px`: D_q - (2 D_p - D_{p-1}) and
//    (2 D_q - D_{q+1}) - D_p, both over s, where p-1 and q+1 are the next pixels beyond them
//    along the axis and must be object pixels. On a smooth profile the two differ in sign (each is
//    the second difference, one with its sign turned), so a smooth surface at any slant never
//    passes; a step of depth G passes both with G.
//  * A crease (crease_deg > 0): p, q with no occlusion between them whose normals are more than
//    crease_deg apart; the one that faces the viewer less (smaller n_z; the later in scan order on
//    a tie) is its far side.
//  * The edge pixels are the nearer pixel of each occlusion (and the nearer-facing of each crease).
//    The inner band: every object pixel x within `band` px (Euclidean) of an edge pixel e, with
//    D_x > D_e + depth_px * s / 2 when e is an occlusion's (x lies behind e's part), or lying on
//    the crease's far side (n_z of x at most e's) for a crease's. x takes its nearest such e
//    (edge pixels in scan order, offsets by distance then row-major; the first wins a tie).
#pragma once

#include <opencv2/core.hpp>

#include "ss/core/gbuffer.hpp"

namespace ss {

struct InnerBandOptions {
  double depth_px = 3.0;    // a jump in depth beyond both sides' extrapolations, in px, that makes an occlusion
  double crease_deg = 0.0;  // neighbouring normals further apart than this are a crease; 0 = creases off
  int band = 4;             // px on the far side drawn like the silhouette band

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
  bool operator==(const InnerBandOptions&) const = default;
};

struct InnerBand {
  cv::Mat nearest;   // CV_32SC2: the nearest edge pixel (x, y) of each inner band pixel; (-1, -1) elsewhere
  cv::Mat distance;  // CV_32FC1: px to it; +inf elsewhere
  cv::Mat edges;     // CV_8UC1: 255 on the edge pixels (the nearer side of each occlusion or crease)
  double depth_scale = 0;  // s, depth units per px (0 without depth)
  InnerBandOptions options;  // what it was made with

  bool empty() const { return nearest.empty(); }
  bool in_band(int x, int y) const { return !nearest.empty() && nearest.at<cv::Vec2i>(y, x)[0] >= 0; }
};

// Depth units per px (see above); 0 when gb.depth is empty or the object has no depth range.
double depth_per_pixel(const GBuffer& gb);

// The inner band of `gb` (its normals, mask and depth). Without depth, only creases (when on) are
// found; with neither, the result's planes are all unset (no pixel in the band).
InnerBand compute_inner_band(const GBuffer& gb, const InnerBandOptions& options = {});

}  // namespace ss
