// One tab's studio: its style (a bundled atlas, or a drawing it calibrated), its mesh (bundled or
// uploaded), the renderer context it draws with, and the progress of its full-image search. Each
// session has its own folder in the working folder for what it uploads and exports, removed with it.
//
// Threads: the page may have several requests in flight (a preview, the comparison panels, a
// progress poll). The state is swapped under a mutex and read as immutable snapshots, the
// renderer has a mutex of its own, and the syntheses run outside both, so a long full-flann run
// never holds up the previews.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "catalog.hpp"
#include "drawing.hpp"
#include "settings.hpp"
#include "ss/analogy/progress.hpp"
#include "ss/core/atlas.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"
#include "ss/synth/compose.hpp"
#include "studio_limits.hpp"
#include "worker_gate.hpp"

namespace ss::studio {

// What a render is for: a preview while orbiting (at most limits.preview_size on its longer side,
// fast PNG), the view on release (the camera's size), an export (the camera's size, written as
// analogy_render writes its --out).
enum class Purpose { Preview, View, Export };

// The panels side by side: the lit sphere, the paper preset, the default, full-flann.
enum class Panel { LitSphere, Paper, Default, FullFlann };
Panel parse_panel(std::string_view name);  // "lit-sphere", "paper", "default", "full-flann"; else HttpError 404

struct Rendered {
  std::vector<unsigned char> png;
  int width = 0, height = 0;
  double render_ms = 0, synthesis_ms = 0, encode_ms = 0;
};

// A turntable: `frames` frames from the camera's azimuth through `degrees` (frame i at
// azimuth + i * degrees / frames, as analogy_render --frames --orbit), drawn in the temporal mode
// when the settings keep it on, written as an H.264 MP4 at `fps`.
struct TurntableRequest {
  int frames = 48;
  double degrees = 360;
  double fps = 24;
};

struct TurntableExport {
  std::vector<unsigned char> mp4;
  int frames = 0, width = 0, height = 0;
  double ms = 0;  // the whole export
};

struct AtlasExport {
  std::string json_name, png_name;  // the JSON names the PNG, as save_atlas writes them
  std::string json;
  std::vector<unsigned char> png;
  std::string paper_name;           // the paper sample the JSON names beside them ("" when the atlas has none)
  std::vector<unsigned char> paper;
};

class Session {
 public:
  using Clock = std::chrono::steady_clock;

  // Creates `folder` and opens the catalog's first style and mesh. Throws as loading them does.
  Session(std::string id, std::filesystem::path folder, const Catalog& catalog, const Limits& limits,
          WorkerGates& gates);
  ~Session();  // removes the folder
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const std::string& id() const { return id_; }
  void touch() { last_used_.store(Clock::now().time_since_epoch().count()); }
  Clock::time_point last_used() const { return Clock::time_point(Clock::duration(last_used_.load())); }
  // Stops a running full-image search (it answers 409) and refuses new work.
  void close();

  nlohmann::json state() const;  // the style, the drawing (or null), the mesh and its report

  nlohmann::json use_style(const std::string& name);              // a bundled style; drops the drawing
  nlohmann::json upload_drawing(const std::string& bytes);        // decodes, calibrates: drawing_json
  nlohmann::json correct_ellipse(const nlohmann::json& ellipse);  // rectifies with it: drawing_json
  std::vector<unsigned char> overlay_png() const;                 // draw_overlay of the ellipse in force
  std::vector<unsigned char> atlas_png() const;                   // the atlas in force
  AtlasExport export_atlas();

  nlohmann::json use_mesh(const std::string& name);                               // a bundled mesh
  nlohmann::json upload_mesh(const std::string& bytes, const std::string& ext);   // ext: studio_mesh_extensions()

  Rendered render(const RenderSettings& settings, Purpose purpose);
  Rendered compare(const RenderSettings& settings, Panel panel);
  // Refuses (HttpError 400) a request past the limits and a full-image search (a sequence is drawn
  // by the coherent, targeted or envmap search). Its progress is progress()'s, "what": "turntable".
  TurntableExport export_turntable(const RenderSettings& settings, const TurntableRequest& request);
  // {"running", "what", "fraction", "level", "levels", "elapsed_s", "remaining_s"} of the full
  // search or the turntable running.
  nlohmann::json progress() const;

 private:
  struct MeshSource {
    std::filesystem::path path;
    std::string name;  // what the page calls it
  };
  struct View {
    std::shared_ptr<const StyleAtlas> atlas;
    std::shared_ptr<const ss::mesh::Mesh> mesh;
  };

  View snapshot(const ss::mesh::LoadOptions& load);
  void load_mesh(const MeshSource& source, const ss::mesh::LoadOptions& load);  // state_mutex_ held
  Rendered draw(const View& view, RenderSettings settings, Purpose purpose, std::string_view what);
  ss::synth::Result synthesize_full(const StyleAtlas& atlas, const GBuffer& gb, const RenderSettings& s,
                                    std::string_view what);
  void check_open() const;
  void check_size(const ss::render::CameraOptions& camera) const;
  // The background the session's pictures are composed on, and its sheet for pictures of `size`:
  // kept while the atlas, size and seed hold (the paper texture is most of composing's time).
  static ss::synth::Background paper(std::uint64_t seed);
  cv::Mat sheet(const std::shared_ptr<const StyleAtlas>& atlas, cv::Size size, std::uint64_t seed);
  std::string mesh_report() const;  // state_mutex_ held

  const std::string id_;
  const std::filesystem::path folder_;
  const Catalog& catalog_;
  const Limits limits_;
  WorkerGates& gates_;
  std::atomic<Clock::rep> last_used_{0};
  std::atomic<bool> closed_{false};

  mutable std::mutex state_mutex_;  // guards the fields below up to renderer_
  std::string style_name_;
  std::shared_ptr<const StyleAtlas> atlas_;
  std::shared_ptr<const Drawing> drawing_;
  MeshSource mesh_source_;
  std::shared_ptr<const ss::mesh::Mesh> mesh_;
  nlohmann::json mesh_loaded_with_;  // the load options mesh_ was read with

  std::mutex edit_mutex_;  // one drawing or mesh change at a time (they run long, outside state_mutex_)

  std::mutex renderer_mutex_;
  std::optional<ss::render::Renderer> renderer_;

  std::mutex sheet_mutex_;
  struct Sheet {
    std::shared_ptr<const StyleAtlas> atlas;
    cv::Size size;
    std::uint64_t seed = 0;
    cv::Mat image;
  };
  static constexpr std::size_t kSheets = 4;
  std::vector<Sheet> sheets_;

  mutable std::mutex progress_mutex_;
  bool running_ = false;
  std::string running_what_;
  ss::analogy::Progress progress_;
  struct TurntableProgress {
    bool running = false;
    int frame = 0, frames = 0;  // frames drawn, of frames
  } turntable_;
  std::atomic<std::uint64_t> full_generation_{0};  // a newer full search stops the one running
};

}  // namespace ss::studio
