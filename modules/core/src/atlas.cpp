#include "ss/core/atlas.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/image.hpp"
#include "ss/core/image_io.hpp"

namespace ss {

namespace fs = std::filesystem;

void StyleAtlas::check() const {
  check_image(rgb, "atlas.rgb", CV_8UC3);
  check_arg(std::isfinite(radius) && radius >= 2.0, "atlas.radius", radius, "a finite radius >= 2 px");
  check_arg(std::isfinite(center.x) && std::isfinite(center.y), "atlas.center", center, "finite");
  check_arg(margin >= 0, "atlas.margin", margin, "a margin >= 0");
  check_arg(margin <= available_margin(), "atlas.margin", margin,
            "at most " + std::to_string(available_margin()) + " px, the room the image has around the disc");
  surroundings.check();
  if (!paper.empty()) {
    check_image(paper, "atlas.paper", CV_8UC3);
    check_arg(paper.cols >= 8 && paper.rows >= 8, "atlas.paper size", paper.size(), "at least 8 x 8 px");
  }
}

int StyleAtlas::available_margin() const {
  const double room = std::min({center.x, center.y, rgb.cols - 1 - center.x, rgb.rows - 1 - center.y}) - radius;
  return room < 0 ? -1 : static_cast<int>(std::floor(room + 1e-9));
}

cv::Vec3d StyleAtlas::pixel_to_normal(const cv::Point2d& p, double inset) const {
  const double s = inset * radius;
  const double x = (p.x - center.x) / s;
  const double y = -(p.y - center.y) / s;
  const double rr = x * x + y * y;
  if (rr >= 1.0) {
    const double len = std::sqrt(rr);
    if (len == 0.0) return {0, 0, 1};
    return {x / len, y / len, 0.0};
  }
  return {x, y, std::sqrt(1.0 - rr)};
}

cv::Point2d StyleAtlas::rim_point(double dx, double dy, double inset) const {
  const double len = std::hypot(dx, dy);
  if (len == 0.0) return center;
  return normal_to_pixel({dx / len, dy / len, 0.0}, inset);
}

cv::Vec3b estimate_background(const cv::Mat& rgb, cv::Point2d center, double radius) {
  check_image(rgb, "rgb", CV_8UC3);
  std::vector<std::uint8_t> ch[3];
  const double r0 = 1.08 * radius, r1 = 1.25 * radius;
  const int step = std::max(1, static_cast<int>(radius / 64));
  for (int y = 0; y < rgb.rows; y += step) {
    for (int x = 0; x < rgb.cols; x += step) {
      const double d = std::hypot(x - center.x, y - center.y);
      if (d < r0 || d > r1) continue;
      const auto& p = rgb.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) ch[c].push_back(p[c]);
    }
  }
  if (ch[0].size() < 16) {  // the ring left the image: use the corners instead
    for (int c = 0; c < 3; ++c) ch[c].clear();
    for (int y : {0, rgb.rows - 1}) {
      for (int x : {0, rgb.cols - 1}) {
        if (std::hypot(x - center.x, y - center.y) <= radius * 1.02) continue;
        const auto& p = rgb.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) ch[c].push_back(p[c]);
      }
    }
  }
  if (ch[0].empty()) return {255, 255, 255};
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) {
    auto mid = ch[c].begin() + static_cast<std::ptrdiff_t>(ch[c].size() / 2);
    std::nth_element(ch[c].begin(), mid, ch[c].end());
    out[c] = *mid;
  }
  return out;
}

StyleAtlas StyleAtlas::from_image(const cv::Mat& rgb, double cx, double cy, double r, int margin,
                                  std::optional<cv::Vec3b> background) {
  check_image(rgb, "image", CV_8UC3);
  check_arg(std::isfinite(r) && r >= 2.0, "disc radius", r, "a finite radius >= 2 px");
  check_arg(std::isfinite(cx) && std::isfinite(cy), "disc centre", cv::Point2d(cx, cy), "finite");
  check_arg(cx + r >= 0 && cy + r >= 0 && cx - r <= rgb.cols - 1 && cy - r <= rgb.rows - 1,
            "disc", cv::Vec3d(cx, cy, r), "a disc that overlaps the image");
  check_arg(margin >= 0 && margin <= 1024, "margin", margin, "0 to 1024 px");
  StyleAtlas atlas;
  atlas.background = background ? *background : estimate_background(rgb, {cx, cy}, r);
  // Integer crop so that pixels are copied, not resampled; the sub-pixel centre is kept exactly.
  const int x0 = static_cast<int>(std::floor(cx - r)) - margin;
  const int y0 = static_cast<int>(std::floor(cy - r)) - margin;
  const int x1 = static_cast<int>(std::ceil(cx + r)) + margin;
  const int y1 = static_cast<int>(std::ceil(cy + r)) + margin;
  const cv::Scalar bg(atlas.background[0], atlas.background[1], atlas.background[2]);
  atlas.rgb = cv::Mat(y1 - y0 + 1, x1 - x0 + 1, CV_8UC3, bg);
  const cv::Rect src = cv::Rect(x0, y0, atlas.rgb.cols, atlas.rgb.rows) & cv::Rect(0, 0, rgb.cols, rgb.rows);
  if (src.area() > 0) rgb(src).copyTo(atlas.rgb(cv::Rect(src.x - x0, src.y - y0, src.width, src.height)));
  atlas.center = {cx - x0, cy - y0};
  atlas.radius = r;
  atlas.margin = margin;
  atlas.check();
  return atlas;
}

void save_atlas(const std::string& json_path, const StyleAtlas& atlas, const nlohmann::json& extra,
                const std::string& image_name) {
  atlas.check();
  const fs::path jp(json_path);
  const std::string png = image_name.empty() ? jp.stem().string() + ".png" : image_name;
  nlohmann::json j = extra.is_object() ? extra : nlohmann::json::object();
  j["format"] = "stylespheres-atlas";
  j["version"] = 1;
  j["atlas"] = {{"image", png},
                {"size", {atlas.rgb.cols, atlas.rgb.rows}},
                {"center", {atlas.center.x, atlas.center.y}},
                {"radius", atlas.radius},
                {"margin", atlas.margin}};
  j["background"] = {atlas.background[0], atlas.background[1], atlas.background[2]};
  const auto beside = [&](const std::string& name) { return (jp.has_parent_path() ? jp.parent_path() / name : fs::path(name)).string(); };
  if (atlas.surroundings.known()) j["surroundings"] = to_json(atlas.surroundings);
  if (!atlas.paper.empty()) {
    const std::string paper = fs::path(png).stem().string() + "_paper.png";
    j["paper_sample"] = {{"image", paper}, {"size", {atlas.paper.cols, atlas.paper.rows}}};
    write_image(beside(paper), atlas.paper);
  }
  write_image(beside(png), atlas.rgb);
  write_file_atomic(json_path, j.dump(2) + "\n");
}

nlohmann::json load_atlas_json(const std::string& json_path) {
  const auto bytes = read_file(json_path, "atlas", 16u << 20);
  nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (j.is_discarded()) fail_input("atlas", json_path, "is not valid JSON");
  if (!j.is_object()) fail_input("atlas", json_path, "expected a JSON object at the top level");
  return j;
}

namespace {

const nlohmann::json& field(const nlohmann::json& obj, const char* key, const std::string& path,
                            const char* where) {
  if (!obj.contains(key)) fail_input("atlas", path, std::string("missing field \"") + where + key + "\"");
  return obj[key];
}

double number(const nlohmann::json& v, const std::string& path, const std::string& name) {
  if (!v.is_number()) fail_input("atlas", path, "field \"" + name + "\" must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail_input("atlas", path, "field \"" + name + "\" must be finite");
  return d;
}

std::vector<double> numbers(const nlohmann::json& v, std::size_t n, const std::string& path,
                            const std::string& name) {
  if (!v.is_array() || v.size() != n) {
    fail_input("atlas", path, "field \"" + name + "\" must be an array of " + std::to_string(n) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(number(v[i], path, name));
  return out;
}

}  // namespace

StyleAtlas load_atlas(const std::string& json_path, const AtlasLoadOptions& options) {
  const nlohmann::json j = load_atlas_json(json_path);
  if (j.contains("format") && j["format"] != "stylespheres-atlas") {
    fail_input("atlas", json_path, "field \"format\" must be \"stylespheres-atlas\"");
  }
  const auto& a = field(j, "atlas", json_path, "");
  if (!a.is_object()) fail_input("atlas", json_path, "field \"atlas\" must be an object");
  const auto& img = field(a, "image", json_path, "atlas.");
  if (!img.is_string() || img.get<std::string>().empty()) {
    fail_input("atlas", json_path, "field \"atlas.image\" must be a non-empty string");
  }
  const auto size = numbers(field(a, "size", json_path, "atlas."), 2, json_path, "atlas.size");
  const auto center = numbers(field(a, "center", json_path, "atlas."), 2, json_path, "atlas.center");
  const double radius = number(field(a, "radius", json_path, "atlas."), json_path, "atlas.radius");
  const double margin = number(field(a, "margin", json_path, "atlas."), json_path, "atlas.margin");
  const auto bg = numbers(field(j, "background", json_path, ""), 3, json_path, "background");
  for (double c : bg) {
    if (c < 0 || c > 255 || c != std::floor(c)) fail_input("atlas", json_path, "field \"background\" must hold integers 0 to 255");
  }
  if (margin < 0 || margin != std::floor(margin) || margin > 4096) {
    fail_input("atlas", json_path, "field \"atlas.margin\" must be a whole number of pixels from 0 to 4096");
  }

  const fs::path folder = fs::path(json_path).parent_path();
  // An image the JSON names, read from the JSON's folder (refused outside it unless allowed).
  const auto read_named = [&](const std::string& name, const std::string& field_name, const std::vector<double>& size) {
    const fs::path image_path = folder / name;
    if (!options.allow_image_outside_folder) {
      // Absolute first: weakly_canonical leaves a relative path relative when none of it exists (a
      // missing image beside an atlas named relative to the working folder), which lexically_relative
      // to the absolute folder would call outside it.
      std::error_code ec;
      const fs::path base = fs::weakly_canonical(fs::absolute(folder.empty() ? fs::path(".") : folder, ec), ec);
      const fs::path target = fs::weakly_canonical(fs::absolute(image_path, ec), ec);
      const auto rel = target.lexically_relative(base);
      if (fs::path(name).is_absolute() || rel.empty() || *rel.begin() == "..") {
        fail_input("atlas", json_path,
                   "its image '" + name + "' lies outside the atlas's folder (refused unless allowed explicitly)");
      }
    }
    cv::Mat rgb;
    try {
      rgb = load_rgb8(image_path.string());
    } catch (const InputError& e) {
      fail_input("atlas", json_path, e.what());
    }
    if (rgb.cols != static_cast<int>(size[0]) || rgb.rows != static_cast<int>(size[1])) {
      fail_input("atlas", json_path,
                 "\"" + field_name + ".size\" says " + std::to_string(int(size[0])) + "x" + std::to_string(int(size[1])) +
                     " but the image is " + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows));
    }
    return rgb;
  };

  StyleAtlas atlas;
  atlas.rgb = read_named(img.get<std::string>(), "atlas", size);
  if (j.contains("surroundings")) {
    try {
      atlas.surroundings = surroundings_from_json(j["surroundings"]);
    } catch (const std::invalid_argument& e) {
      fail_input("atlas", json_path, e.what());
    }
  }
  if (j.contains("paper_sample")) {
    const auto& p = j["paper_sample"];
    if (!p.is_object()) fail_input("atlas", json_path, "field \"paper_sample\" must be an object");
    const auto& name = field(p, "image", json_path, "paper_sample.");
    if (!name.is_string() || name.get<std::string>().empty()) {
      fail_input("atlas", json_path, "field \"paper_sample.image\" must be a non-empty string");
    }
    const auto psize = numbers(field(p, "size", json_path, "paper_sample."), 2, json_path, "paper_sample.size");
    atlas.paper = read_named(name.get<std::string>(), "paper_sample", psize);
  }
  atlas.center = {center[0], center[1]};
  atlas.radius = radius;
  atlas.margin = static_cast<int>(margin);
  atlas.background = {static_cast<std::uint8_t>(bg[0]), static_cast<std::uint8_t>(bg[1]),
                      static_cast<std::uint8_t>(bg[2])};
  try {
    atlas.check();
  } catch (const std::invalid_argument& e) {
    fail_input("atlas", json_path, e.what());
  }
  return atlas;
}

}  // namespace ss
