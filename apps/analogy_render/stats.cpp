#include "stats.hpp"

#include "ss/apps/command_line.hpp"
#include "ss/core/fields_json.hpp"

#if SS_HAVE_RENDER && SS_HAVE_MESH
#include "ss/mesh/load_fields.hpp"
#include "ss/render/camera_fields.hpp"
#endif
#if SS_HAVE_ANALOGY
#include "ss/analogy/options.hpp"
#endif

namespace ss::apps {

nlohmann::json stats_json(const AnalogyRenderArgs& a, const Job& job, const std::string& style_how,
                          const ss::StyleAtlas& atlas, const ss::GBuffer& gb, const ss::synth::Result& res,
                          const Timings& t
#if SS_HAVE_RENDER && SS_HAVE_MESH
                          ,
                          const ss::mesh::MeshReport* report
#endif
) {
  namespace sf = ss::fields;
  const ss::synth::Options& o = a.synth;
  nlohmann::json p = sf::to_json(ss::synth::option_fields(), o, ss::synth::kSearchGroup);
  p.erase("seed");  // the seed is recorded beside the parameters
  p["style"] = a.style;
  p["style_disc"] = style_how;
  p["out"] = job.out;
  p.update(sf::to_json(ss::synth::output_fields(), a.output));  // background (as given), bit_depth
  p["preset"] = a.preset;
  if (o.search == ss::synth::Search::Coherent) {
    p["coherent"] = sf::to_json(ss::synth::option_fields(), o, ss::synth::kCoherentGroup);
  }
  if (!job.mesh.empty()) p["mesh"] = job.mesh;
  if (!a.normals.empty()) p["normals"] = a.normals;
  if (!a.mask.empty()) p["mask"] = a.mask;
  nlohmann::json j;
#if SS_HAVE_RENDER && SS_HAVE_MESH
  if (!job.mesh.empty()) {
    ss::render::CameraOptions cam = a.camera;
    cam.azimuth = job.azimuth;
    cam.elevation = job.elevation;
    nlohmann::json m = sf::to_json(ss::mesh::load_fields(), a.load);
    if (a.camera_matrix.empty()) {
      p["camera"] = sf::to_json(ss::render::camera_fields(), cam, ss::render::kCameraGroup);
      m.update(sf::to_json(ss::render::camera_fields(), cam, ss::render::kMeshGroup));
    } else {
      p["camera"] = {{"camera_matrix", a.camera_matrix}};
    }
    if (report) {
      const auto& r = *report;
      m["report"] = {{"vertices", r.vertices}, {"faces", r.faces}, {"boundary_edges", r.boundary_edges},
                     {"nonmanifold_edges", r.nonmanifold_edges}, {"welded_vertices", r.welded_vertices},
                     {"degenerate_dropped", r.degenerate_dropped}, {"closed", r.closed}};
    }
    j["mesh"] = m;
  }
#endif
#if SS_HAVE_ANALOGY
  if (a.full) p["analogy"] = sf::to_json(ss::analogy::option_fields(), a.analogy);
#endif
  j["parameters"] = p;
  j["seed"] = o.seed;
  j["atlas"] = {{"size", {atlas.rgb.cols, atlas.rgb.rows}}, {"center", {atlas.center.x, atlas.center.y}},
                {"radius", atlas.radius}, {"margin", atlas.margin}};
  j["pixels"] = {{"width", gb.size().width}, {"height", gb.size().height}, {"object", res.object_pixels},
                 {"band", res.band_pixels}};
  j["timings_ms"] = {{"load", t.load},          {"render", t.render},   {"init", res.init_ms},
                     {"synthesis", res.synthesis_ms}, {"silhouette", res.silhouette_ms}, {"write", t.write},
                     {"total", t.total}};
  return j;
}

nlohmann::json manifest_json(const AnalogyRenderArgs& a, const std::vector<Job>& done, const std::vector<std::string>& files) {
  nlohmann::json renders = nlohmann::json::array();
  for (const Job& job : done) {
    nlohmann::json r = {{"index", job.index}, {"out", job.out}};
    if (job.mesh.empty()) {
      r["normals"] = a.normals;
    } else {
      r["mesh"] = job.mesh;
      r["azimuth"] = job.azimuth;
      r["elevation"] = job.elevation;
    }
    if (!job.stats.empty()) r["stats"] = job.stats;
    if (!job.dump.empty()) r["dump"] = job.dump;
    renders.push_back(r);
  }
  return {{"program", "analogy_render"}, {"version", std::string(version())}, {"style", a.style},
          {"renders", renders}, {"files", files}};
}

}  // namespace ss::apps
