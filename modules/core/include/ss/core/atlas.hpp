// StyleAtlas: a rectified image of a drawn sphere, indexed by camera-space normal.
//
// Normals are camera-space unit vectors: x right, y up, z toward the viewer. A normal maps to the
// atlas pixel
//     u = cx + inset * r * n.x,     v = cy - inset * r * n.y        (v grows downward)
// where (cx, cy) and r are the disc's centre and radius in atlas pixels (pixel centres at
// integers). inset < 1 moves every normal toward the centre so that the model's silhouette
// (n.z = 0) lands just inside the drawn rim; inset = 1 puts it exactly on the rim.
//
// The file format is a PNG plus a JSON description naming it (see save_atlas).
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ss/core/surroundings.hpp"

namespace ss {

struct StyleAtlas {
  cv::Mat rgb;             // CV_8UC3, RGB: the sphere and `margin` pixels beyond its rim
  cv::Point2d center;      // disc centre in atlas pixels
  double radius = 0;       // disc radius in atlas pixels
  int margin = 0;          // pixels kept beyond the rim on every side (the silhouette pass reads there)
  cv::Vec3b background{255, 255, 255};  // paper colour, RGB
  Surroundings surroundings;  // what the band outside the rim holds, angle by angle (empty: all clean)
  cv::Mat paper;              // CV_8UC3 RGB, a clean sample of the paper at the atlas's scale; may be empty

  // Throws std::invalid_argument naming the field unless the atlas is usable: a non-empty
  // CV_8UC3 image, radius >= 2, the disc plus margin inside the image, valid surroundings, and a
  // paper sample that is empty or CV_8UC3 of at least 8 x 8 px.
  void check() const;

  // Atlas pixel (sub-pixel) of unit normal n.
  cv::Point2d normal_to_pixel(const cv::Vec3d& n, double inset = 1.0) const {  // inline: once per pixel
    const double s = inset * radius;
    return {center.x + s * n[0], center.y - s * n[1]};
  }
  // Unit normal at atlas pixel p; beyond the rim, the rim normal in that direction (z = 0).
  cv::Vec3d pixel_to_normal(const cv::Point2d& p, double inset = 1.0) const;
  // The rim point whose normal points along the screen direction (dx, dy up) : center + r*inset*dir.
  cv::Point2d rim_point(double dx, double dy, double inset = 1.0) const;

  // Largest margin available on every side of the disc in this image.
  int available_margin() const;

  // An atlas from a plain image of a sphere with its disc at (cx, cy) radius r in image pixels.
  // The result is cropped to the disc plus `margin` (padded with `background` where the image
  // ends); when background is not given it is estimated from outside the disc.
  static StyleAtlas from_image(const cv::Mat& rgb, double cx, double cy, double r, int margin = 16,
                               std::optional<cv::Vec3b> background = std::nullopt);
};

// Median colour of a ring outside the disc (1.08 r to 1.25 r, clipped to the image), or of the
// image corners when the ring leaves the image; white when nothing is outside.
cv::Vec3b estimate_background(const cv::Mat& rgb, cv::Point2d center, double radius);

struct AtlasLoadOptions {
  // The JSON's image must lie in the JSON's own folder (or below it) unless this is set; an atlas
  // file from elsewhere should not make us read an arbitrary file.
  bool allow_image_outside_folder = false;
};

// Writes `json_path` and the PNG beside it (named after the JSON: foo.json -> foo.png, unless
// `image_name` is given). `extra` fields (calibration results, provenance) are merged into the
// JSON. Both files are written atomically, the PNG first.
//
// {
//   "format": "stylespheres-atlas", "version": 1,
//   "atlas": {"image": "foo.png", "size": [w, h], "center": [cx, cy], "radius": r, "margin": m},
//   "background": [r, g, b],
//   "surroundings": {...},                                  (when known, see surroundings.hpp)
//   "paper_sample": {"image": "foo_paper.png", "size": [w, h]},   (when there is one; written beside)
//   ... extra ...
// }
void save_atlas(const std::string& json_path, const StyleAtlas& atlas,
                const nlohmann::json& extra = nlohmann::json::object(),
                const std::string& image_name = "");

// Reads an atlas JSON and its image; refuses (InputError naming the file and the field) malformed
// JSON, missing or mistyped fields, a size that disagrees with the image, and image paths outside
// the JSON's folder (see AtlasLoadOptions).
StyleAtlas load_atlas(const std::string& json_path, const AtlasLoadOptions& options = {});

// The parsed JSON of an atlas file (for tools that read the calibration fields).
nlohmann::json load_atlas_json(const std::string& json_path);

}  // namespace ss
