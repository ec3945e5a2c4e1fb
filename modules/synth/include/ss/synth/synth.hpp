// Style Spheres synthesis (Roy & Humphreys, sections 3.2 to 3.4): the output starts as the
// lit-sphere image; each object pixel, in the chosen order, is replaced by a copy of the atlas
// pixel whose neighbourhood best matches the pixel's current neighbourhood, searched only in a
// small window around the atlas pixel at the pixel's normal (BESTMATCH); then the silhouette band
// is drawn in a separate pass, nearest the edge first, each band pixel searched around the atlas
// rim point of its nearest silhouette pixel's normal, offset by its screen vector from it.
//
// Exact definitions (the tests hold the code to them):
//  * Window centre of object pixel q: the atlas pixel nearest (std::lround) normal_to_pixel(n_q,
//    inset), moved inward just enough that the whole window lies inside the atlas image.
//  * Silhouette start of band pixel q with nearest object pixel s (screen direction d = unit
//    (n_s.x, -n_s.y)): center + (radius - 0.5) d + (q - s). The object's last pixel s sits half a
//    pixel inside the silhouette, so the silhouette itself lands on the drawn rim (radius): an
//    outline drawn just outside the rim comes out just outside the model's outline. Where the
//    atlas's surroundings say the angle of d is not clean (a shadow, a table's edge, a backdrop,
//    marks), d and q - s turn to a clean angle first (synth README, "Around the sphere"); the
//    inner band's pixels (options.inner_contours, ss/core/inner_band.hpp) are drawn the same way
//    from their occluding edge pixel, after the band.
//  * Distance of atlas pixel k to output pixel q: D = sum over the patch offsets o in row-major
//    order of w(o) * sum_c (S_c(k+o) - O_c(q+o))^2, accumulated in float, features in 0..255
//    (luminance y = 0.299 r + 0.587 g + 0.114 b, or r, g, b). w is exp(-|o|^2 / (2 sigma^2))
//    (gaussian) or 1 (uniform). The window centre is the first best; another candidate (window
//    row-major) replaces it only when strictly closer.
//  * What neighbourhoods read outside the object: the output image as it currently is. Beyond the
//    object that is the band's initial image (the atlas sampled at each band pixel's silhouette
//    start, when the silhouette pass is on), then what the silhouette pass drew, and the paper
//    colour elsewhere; beyond the image edge, the paper colour. The atlas likewise holds what is
//    drawn there, and the paper colour beyond its image edge.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/motion/motion.hpp"
#include "ss/synth/options.hpp"

namespace ss::synth {

// Which of Result's images a call fills beside the output (rgb, source, coverage: always).
struct ResultImages {
  // Result::initial, the whole initial image. Without it the field is left empty and the output
  // is the same bytes; the coherent search, which reads no object pixel of the initial image, then
  // skips drawing the lit sphere there.
  bool initial = true;
};

// Runs Style Spheres. Search::Envmap returns the initial image of the object unchanged (no
// synthesis, no band). Search::FullFlann / FullExact are refused here (std::invalid_argument):
// they live in ss::analogy::synthesize. The G-buffer's band is recomputed when it differs from
// options.band. Throws std::invalid_argument for bad options, an unusable atlas or G-buffer, or a
// window larger than the atlas; ss::Cancelled when cancellation is requested.
Result synthesize(const StyleAtlas& atlas, const GBuffer& gb, const Options& options, ResultImages images = {});

// Makes ahead what a call with this atlas and these options reads of the atlas alone (the coherent
// search's tables of the atlas), so that the call finds it made: a program can run this on a thread
// while it loads the G-buffer. The calls give the same bytes either way. Every coherent call keeps
// the tables of the last two atlases and options for the process's next calls, from any thread
// (about 28 bytes an atlas pixel each: 2 MB for a 256 px atlas, 30 MB for 1024 px).
// Throws std::invalid_argument for bad options.
void prepare(const StyleAtlas& atlas, const Options& options);
// The same for what the call reads of the G-buffer: its inner band (GBuffer::inner), when the
// silhouette pass draws inner contours with this atlas (draws_inner_contours); nothing otherwise.
// A sequence makes it on the renderer's thread.
void prepare(GBuffer& gb, const StyleAtlas& atlas, const Options& options);

// What frame t of a sequence leaves for frame t + 1: its output and atlas points (Result::rgb and
// Result::position of synthesize_frame) and the exact motion of each pixel of frame t + 1 back to
// frame t, with the disocclusion mask (ss::render::compute_motion from frame t + 1's surface map to
// frame t's).
struct FrameHistory {
  cv::Mat rgb;                     // CV_8UC3, frame t's size
  cv::Mat source;                  // CV_32SC2, frame t's Result::source
  cv::Mat position;                // CV_32FC2, frame t's size; (-1, -1) where nothing was drawn
  cv::Mat anchor;                  // CV_32FC2, frame t's Result::anchor
  ss::motion::MotionField motion;  // frame t + 1's size
};

// One frame of a sequence (synth README, "Sequences"). Without a history, with temporal off, or
// with a search other than coherent, the frame is drawn on its own: the bytes of synthesize(), and
// Result::position = the source map. With one, the coherent search also offers each pixel the
// atlas point its surface point showed in frame t, carried along the motion with its sub-pixel
// offset (see src/temporal.hpp for the exact terms). Throws as synthesize() does, and
// std::invalid_argument naming the history's field when its images do not fit the G-buffer.
Result synthesize_frame(const StyleAtlas& atlas, const GBuffer& gb, const Options& options,
                        const FrameHistory* history, ResultImages images = {});

// Whether the silhouette pass draws inner contours with this atlas: options.inner_contours on or
// off as given; auto, where the atlas's rim carries ink as far out as the inner band's copies reach
// (ss::rim_ink, ss/core/rim_ink.hpp, out to band_rim_radius - radius + inner_band px). Without the
// silhouette pass or outside the coherent and targeted searches, never. Throws
// std::invalid_argument for bad options or an unusable atlas.
bool draws_inner_contours(const StyleAtlas& atlas, const Options& options);

// Sub-pixel atlas point where the silhouette pass starts for band pixel (x, y) (see above), with
// every angle clean.
cv::Point2d silhouette_start(const StyleAtlas& atlas, const GBuffer& gb, int x, int y);

// Band pixels in the silhouette pass's order: increasing distance from the object, ties in
// scan-line order.
std::vector<cv::Point> band_order(const GBuffer& gb);

}  // namespace ss::synth
