#include "session.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "http_error.hpp"
#include "ss/analogy/analogy.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/fields_json.hpp"
#include "ss/core/image_io.hpp"
#include "ss/mesh/load_fields.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/synth.hpp"

namespace ss::studio {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Previews and panels favour speed (level 1); exports go through ss::write_image like the apps'.
std::vector<unsigned char> encode_png(const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) throw std::runtime_error("cannot encode a PNG");
  return png;
}

std::vector<unsigned char> read_bytes(const fs::path& p) { return ss::read_file(p.string(), "export"); }

nlohmann::json load_key(const ss::mesh::LoadOptions& o) { return ss::fields::to_json(ss::mesh::load_fields(), o); }

// The drawing's overlay is for a screen: at most this many px on its longer side.
constexpr int kOverlaySide = 1024;

// An OBJ's mtllib line names a file to read beside it (or anywhere, with ".."); the studio draws no
// materials, so an uploaded OBJ's mtllib lines are turned into comments before it is read.
void drop_material_libraries(std::string& obj) {
  std::size_t at = 0;
  while ((at = obj.find("mtllib", at)) != std::string::npos) {
    std::size_t line = at;
    while (line > 0 && (obj[line - 1] == ' ' || obj[line - 1] == '\t')) --line;
    if (line == 0 || obj[line - 1] == '\n' || obj[line - 1] == '\r') obj[at] = '#';
    at += 6;
  }
}

}  // namespace

Panel parse_panel(std::string_view name) {
  if (name == "lit-sphere") return Panel::LitSphere;
  if (name == "paper") return Panel::Paper;
  if (name == "default") return Panel::Default;
  if (name == "full-flann") return Panel::FullFlann;
  throw HttpError(404, "no panel '" + std::string(name) + "' (there are: lit-sphere, paper, default, full-flann)");
}

Session::Session(std::string id, fs::path folder, const Catalog& catalog, const Limits& limits, WorkerGates& gates)
    : id_(std::move(id)), folder_(std::move(folder)), catalog_(catalog), limits_(limits), gates_(gates) {
  touch();
  fs::create_directories(folder_);
  try {
    use_style(catalog_.first_style());
    use_mesh(catalog_.first_mesh());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(folder_, ec);
    throw;
  }
}

Session::~Session() {
  std::error_code ec;
  fs::remove_all(folder_, ec);
}

void Session::close() {
  closed_ = true;
  ++full_generation_;
}

// The report names the file by what the page calls it, not by its path on the server.
std::string Session::mesh_report() const {
  std::string s = mesh_->report.summary();
  const std::string path = mesh_source_.path.string();
  if (const std::size_t at = s.find(path); at != std::string::npos) s.replace(at, path.size(), mesh_source_.name);
  return s;
}

void Session::check_open() const {
  if (closed_) throw HttpError(410, "this session has been closed");
}

// ---- style and drawing

nlohmann::json Session::state() const {
  std::lock_guard lock(state_mutex_);
  return {{"id", id_},
          {"style", style_name_},
          {"drawing", drawing_ ? drawing_json(*drawing_) : nlohmann::json()},
          {"mesh", mesh_source_.name},
          {"mesh_report", mesh_ ? mesh_report() : ""},
          {"atlas", {{"size", {atlas_->rgb.cols, atlas_->rgb.rows}}, {"radius", atlas_->radius}}}};
}

nlohmann::json Session::use_style(const std::string& name) {
  check_open();
  const fs::path path = catalog_.style_path(name);
  auto atlas = std::make_shared<const StyleAtlas>(ss::load_atlas(path.string()));
  std::lock_guard edit(edit_mutex_);
  {
    std::lock_guard lock(state_mutex_);
    style_name_ = name;
    atlas_ = std::move(atlas);
    drawing_.reset();
  }
  return state();
}

nlohmann::json Session::upload_drawing(const std::string& bytes) {
  check_open();
  if (bytes.size() > static_cast<std::size_t>(limits_.drawing_mib) << 20) {
    throw HttpError(413, "drawing: " + std::to_string(bytes.size()) + " bytes is over the studio's " +
                             std::to_string(limits_.drawing_mib) + " MiB");
  }
  const std::vector<unsigned char> data(bytes.begin(), bytes.end());
  const ImageInfo info = ss::probe_image(data, "drawing");  // refuses what no app would decode
  const double megapixels = 1e-6 * info.width * info.height;
  if (megapixels > limits_.drawing_megapixels) {
    throw HttpError(413, "drawing: " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                             " is over the studio's " + ss::to_display(limits_.drawing_megapixels) + " megapixels");
  }
  const char* ext = info.format == ImageFormat::Png ? "png" : info.format == ImageFormat::Jpeg ? "jpg"
                    : info.format == ImageFormat::Bmp ? "bmp" : "exr";
  std::lock_guard edit(edit_mutex_);
  const fs::path path = folder_ / (std::string("drawing.") + ext);
  for (const char* old : {"drawing.png", "drawing.jpg", "drawing.bmp", "drawing.exr"}) fs::remove(folder_ / old);
  ss::write_file_atomic(path.string(), data.data(), data.size());
  cv::Mat rgb = ss::load_rgb8(path.string());  // the apps' decoder and its refusals (EXR included)
  auto drawing = std::make_shared<const Drawing>(calibrate_drawing(std::move(rgb)));
  {
    std::lock_guard lock(state_mutex_);
    style_name_ = "drawing";
    atlas_ = std::make_shared<const StyleAtlas>(drawing->result.atlas);
    drawing_ = drawing;
  }
  return drawing_json(*drawing);
}

nlohmann::json Session::correct_ellipse(const nlohmann::json& ellipse) {
  check_open();
  const ss::calib::Ellipse e = ellipse_from_json(ellipse);
  std::lock_guard edit(edit_mutex_);
  std::shared_ptr<const Drawing> current;
  {
    std::lock_guard lock(state_mutex_);
    current = drawing_;
  }
  if (!current) throw HttpError(409, "no drawing in this session: upload one first");
  auto corrected = std::make_shared<const Drawing>(with_ellipse(*current, e));
  {
    std::lock_guard lock(state_mutex_);
    atlas_ = std::make_shared<const StyleAtlas>(corrected->result.atlas);
    drawing_ = corrected;
  }
  return drawing_json(*corrected);
}

std::vector<unsigned char> Session::overlay_png() const {
  std::shared_ptr<const Drawing> d;
  {
    std::lock_guard lock(state_mutex_);
    d = drawing_;
  }
  if (!d) throw HttpError(404, "no drawing in this session");
  cv::Mat overlay = ss::calib::draw_overlay(d->rgb, d->result);
  const double scale = static_cast<double>(kOverlaySide) / std::max(overlay.cols, overlay.rows);
  if (scale < 1) cv::resize(overlay, overlay, cv::Size(), scale, scale, cv::INTER_AREA);
  return encode_png(overlay);
}

std::vector<unsigned char> Session::atlas_png() const {
  std::lock_guard lock(state_mutex_);
  return encode_png(atlas_->rgb);
}

AtlasExport Session::export_atlas() {
  check_open();
  std::shared_ptr<const StyleAtlas> atlas;
  std::shared_ptr<const Drawing> drawing;
  std::string name;
  {
    std::lock_guard lock(state_mutex_);
    atlas = atlas_;
    drawing = drawing_;
    name = style_name_;
  }
  AtlasExport out;
  out.json_name = name + "_atlas.json";
  out.png_name = name + "_atlas.png";
  const fs::path folder = folder_ / "atlas";
  std::lock_guard edit(edit_mutex_);
  fs::remove_all(folder);
  fs::create_directories(folder);
  const nlohmann::json extra = drawing ? drawing_provenance(*drawing) : nlohmann::json{{"source", {{"style", name}}}};
  ss::save_atlas((folder / out.json_name).string(), *atlas, extra);
  const auto json = read_bytes(folder / out.json_name);
  out.json.assign(json.begin(), json.end());
  out.png = read_bytes(folder / out.png_name);
  if (!atlas->paper.empty()) {
    out.paper_name = name + "_atlas_paper.png";  // save_atlas's name for it, beside the PNG
    out.paper = read_bytes(folder / out.paper_name);
  }
  return out;
}

// ---- mesh

void Session::load_mesh(const MeshSource& source, const ss::mesh::LoadOptions& load) {
  auto mesh = std::make_shared<const ss::mesh::Mesh>(ss::mesh::load(source.path.string(), load));
  mesh_source_ = source;
  mesh_ = std::move(mesh);
  mesh_loaded_with_ = load_key(load);
}

nlohmann::json Session::use_mesh(const std::string& name) {
  check_open();
  const MeshSource source{catalog_.mesh_path(name), name};
  std::lock_guard edit(edit_mutex_);
  {
    std::lock_guard lock(state_mutex_);
    ss::mesh::LoadOptions load;
    if (!mesh_loaded_with_.is_null()) load = parse_settings({{"mesh", mesh_loaded_with_}}).load;
    load_mesh(source, load);
  }
  return state();
}

nlohmann::json Session::upload_mesh(const std::string& bytes, const std::string& ext_in) {
  check_open();
  std::string ext = ext_in;
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto& exts = studio_mesh_extensions();
  if (std::find(exts.begin(), exts.end(), ext) == exts.end()) {
    throw HttpError(415, "mesh: format '" + ext_in + "' is not one the studio takes (obj, off, ply, stl, gltf, glb)");
  }
  if (bytes.size() > static_cast<std::size_t>(limits_.mesh_mib) << 20) {
    throw HttpError(413, "mesh: " + std::to_string(bytes.size()) + " bytes is over the studio's " +
                             std::to_string(limits_.mesh_mib) + " MiB");
  }
  std::string data = bytes;
  if (ext == "obj") drop_material_libraries(data);
  std::lock_guard edit(edit_mutex_);
  const fs::path folder = folder_ / "mesh";  // alone in its folder: a glTF may name buffers only beside it
  fs::remove_all(folder);
  fs::create_directories(folder);
  const MeshSource source{folder / ("upload." + ext), "upload." + ext};
  ss::write_file_atomic(source.path.string(), data);
  {
    std::lock_guard lock(state_mutex_);
    ss::mesh::LoadOptions load;
    if (!mesh_loaded_with_.is_null()) load = parse_settings({{"mesh", mesh_loaded_with_}}).load;
    load_mesh(source, load);
  }
  return state();
}

// ---- rendering

Session::View Session::snapshot(const ss::mesh::LoadOptions& load) {
  std::lock_guard lock(state_mutex_);
  if (load_key(load) != mesh_loaded_with_) load_mesh(mesh_source_, load);
  return {atlas_, mesh_};
}

Rendered Session::render(const RenderSettings& settings, Purpose purpose) {
  check_open();
  return draw(snapshot(settings.load), settings, purpose, "view");
}

Rendered Session::compare(const RenderSettings& settings, Panel panel) {
  check_open();
  RenderSettings s = settings;
  s.camera.width = s.camera.height = limits_.compare_size;
  s.synth = ss::synth::Options{};
  if (panel == Panel::LitSphere) s.synth.search = ss::synth::Search::Envmap;
  if (panel == Panel::Paper) s.synth = ss::synth::preset("paper");
  if (panel == Panel::FullFlann) s.synth.search = ss::synth::Search::FullFlann;
  return draw(snapshot(s.load), s, Purpose::View, "full-flann panel");
}

Rendered Session::draw(const View& view, RenderSettings s, Purpose purpose, std::string_view what) {
  ss::render::CameraOptions& cam = s.camera;
  check_size(cam);
  const bool full = s.synth.search == ss::synth::Search::FullFlann || s.synth.search == ss::synth::Search::FullExact;
  if (purpose == Purpose::Preview) {
    const double scale = std::min(1.0, static_cast<double>(limits_.preview_size) / std::max(cam.width, cam.height));
    cam.width = std::max(1, static_cast<int>(std::lround(cam.width * scale)));
    cam.height = std::max(1, static_cast<int>(std::lround(cam.height * scale)));
    if (full) s.synth = ss::synth::preset("paper");  // seconds a frame: the paper's search stands in while dragging
  }
  Rendered out;
  out.width = cam.width;
  out.height = cam.height;
  auto t = Clock::now();
  GBuffer gb;
  {
    std::lock_guard lock(renderer_mutex_);
    if (!renderer_) renderer_.emplace();
    gb = renderer_->render(*view.mesh, cam, s.synth.band);
  }
  out.render_ms = ms_since(t);
  t = Clock::now();
  ss::synth::Result res;
  if (purpose != Purpose::Preview && full) {
    res = synthesize_full(*view.atlas, gb, s, what);
  } else {
    GatePass pass(gates_.any);
    res = ss::synth::synthesize(*view.atlas, gb, s.synth);
  }
  out.synthesis_ms = ms_since(t);
  t = Clock::now();
  const cv::Mat under = sheet(view.atlas, res.rgb.size(), s.synth.seed);
  const cv::Mat image = ss::synth::compose(res, gb.mask, *view.atlas, paper(s.synth.seed), under);
  if (purpose == Purpose::Export) {
    const fs::path file = folder_ / "export.png";
    ss::write_image(file.string(), image);  // as analogy_render writes --out
    out.png = read_bytes(file);
  } else {
    out.png = encode_png(image);
  }
  out.encode_ms = ms_since(t);
  return out;
}

ss::synth::Background Session::paper(std::uint64_t seed) {
  ss::synth::Background b;  // analogy_render's default: the drawing's own paper, seeded as the synthesis
  b.seed = seed;
  return b;
}

cv::Mat Session::sheet(const std::shared_ptr<const StyleAtlas>& atlas, cv::Size size, std::uint64_t seed) {
  std::lock_guard lock(sheet_mutex_);
  for (std::size_t i = 0; i < sheets_.size(); ++i) {
    const Sheet& k = sheets_[i];
    if (k.atlas == atlas && k.size == size && k.seed == seed) {
      const auto at = sheets_.begin() + static_cast<std::ptrdiff_t>(i);
      std::rotate(sheets_.begin(), at, at + 1);
      return sheets_.front().image;  // shared: compose() only reads it
    }
  }
  // The previews', the view's and the panels' sizes: a few sheets, the most recent first.
  if (sheets_.size() == kSheets) sheets_.pop_back();
  sheets_.insert(sheets_.begin(), {atlas, size, seed, ss::synth::background_sheet(*atlas, paper(seed), size)});
  return sheets_.front().image;
}

void Session::check_size(const ss::render::CameraOptions& cam) const {
  if (std::max(cam.width, cam.height) > limits_.max_side) {
    throw HttpError(400, "camera: " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                             " is over the studio's largest side, " + std::to_string(limits_.max_side) + " px");
  }
}

ss::synth::Result Session::synthesize_full(const StyleAtlas& atlas, const GBuffer& gb, const RenderSettings& s,
                                           std::string_view what) {
  const std::uint64_t generation = ++full_generation_;
  GatePass full_pass(gates_.full_search);
  GatePass pass(gates_.any);
  if (closed_ || full_generation_ != generation) throw Superseded();
  {
    std::lock_guard lock(progress_mutex_);
    running_ = true;
    running_what_ = what;
    progress_ = {};
  }
  const auto stop = [&](bool current) {
    std::lock_guard lock(progress_mutex_);
    if (current) running_ = false;
  };
  try {
    auto res = ss::analogy::synthesize(atlas, gb, s.synth, s.analogy, [&](const ss::analogy::Progress& p) {
      if (closed_ || full_generation_ != generation) throw Superseded();
      std::lock_guard lock(progress_mutex_);
      progress_ = p;
    });
    stop(full_generation_ == generation);
    return res;
  } catch (...) {
    stop(full_generation_ == generation);
    throw;
  }
}

nlohmann::json Session::progress() const {
  std::lock_guard lock(progress_mutex_);
  return {{"running", running_},          {"what", running_what_},        {"fraction", progress_.fraction},
          {"level", progress_.level},     {"levels", progress_.levels},   {"elapsed_s", progress_.elapsed_s},
          {"remaining_s", progress_.remaining_s},
          {"turntable", {{"running", turntable_.running}, {"frame", turntable_.frame}, {"frames", turntable_.frames}}}};
}

}  // namespace ss::studio
