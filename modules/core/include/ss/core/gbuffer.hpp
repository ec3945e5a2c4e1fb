// GBuffer: what the synthesis needs to know about the target, per output pixel.
//
// It comes from the renderer (ss/render) or from files (load_gbuffer): camera-space unit normals
// (x right, y up, z toward the viewer), an object mask that is exact against the normals, and,
// for every background pixel within `band` px of the object, its nearest object pixel (which is
// always a silhouette pixel) and the distance to it.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace ss {

struct InnerBand;  // inner_band.hpp

inline constexpr int kDefaultBand = 10;  // the paper's silhouette band, px outside the object

struct GBuffer {
  cv::Mat normals;        // CV_32FC3, unit inside the mask, (0,0,0) outside
  cv::Mat depth;          // CV_32FC1 eye-space distance along -z, +inf outside; empty when from files
  cv::Mat mask;           // CV_8UC1, 255 inside the object, 0 outside
  cv::Mat band_distance;  // CV_32FC1: 0 inside, Euclidean px to the nearest object pixel within the band, +inf beyond
  cv::Mat nearest;        // CV_32SC2: (x, y) of that nearest object pixel; (-1, -1) inside and beyond the band
  int band = 0;
  // The inner band of these maps, made ahead (ss::synth::prepare on a renderer's thread); the
  // synthesis reads it when it was made with its options, else makes its own. Null when not made;
  // whoever changes the normals, the depth or the mask in place must reset it.
  std::shared_ptr<const InnerBand> inner;

  cv::Size size() const { return mask.size(); }
  bool in_band(int x, int y) const { return nearest.at<cv::Vec2i>(y, x)[0] >= 0; }
  // Normal of the nearest silhouette pixel of a band pixel.
  cv::Vec3f silhouette_normal(int x, int y) const {
    const cv::Vec2i s = nearest.at<cv::Vec2i>(y, x);
    return normals.at<cv::Vec3f>(s[1], s[0]);
  }

  // Throws std::invalid_argument naming the field unless sizes and types agree, the mask is
  // non-empty, and normals inside it are finite and unit (within 1e-3).
  void check() const;
};

// Makes `m` a rows x cols matrix of `type` that no other cv::Mat shares: keeps its buffer when it
// already is one (so repeated renders reuse memory), else allocates. Contents are unspecified.
void ensure_exclusive(cv::Mat& m, int rows, int cols, int type);

// Fills band_distance and nearest for the current mask (reusing their buffers when exclusive).
// Exact Euclidean nearest object pixel (ties broken by a fixed offset order, so results are
// deterministic). band in [0, 256].
void compute_silhouette_band(GBuffer& gb, int band = kDefaultBand);

// A G-buffer from arrays: CV_32FC3 normals and a CV_8UC1 mask (non-zero = inside). Normals inside
// the mask are renormalised when their length is within [0.8, 1.2] (quantised files); NaN, zero or
// far-from-unit normals are refused, naming the first such pixel.
GBuffer gbuffer_from_normals(const cv::Mat& normals, const cv::Mat& mask, int band = kDefaultBand);

// A G-buffer from files: a normal map (PNG 8/16-bit RGB = n * 0.5 + 0.5, or EXR float n) and an
// optional mask image (non-zero = inside); without a mask, the normal map's alpha channel, else the
// pixels whose stored value is not all zero. With a mask file and `threads` other than 1 (0 = all
// cores), the mask is read and its silhouette band made on a second thread while the normal map
// decodes; with 1, everything runs on the calling thread. The same G-buffer either way, and the
// same error first (the normal map's, then the mask's).
GBuffer load_gbuffer(const std::string& normals_path, const std::string& mask_path = "",
                     int band = kDefaultBand, int threads = 1);

// Normals encoded as RGB = n * 0.5 + 0.5 in CV_8UC3 or CV_16UC3 (depth = CV_8U / CV_16U), zero
// outside the mask, the encoding load_gbuffer reads.
cv::Mat encode_normals(const GBuffer& gb, int depth = CV_16U);

}  // namespace ss
