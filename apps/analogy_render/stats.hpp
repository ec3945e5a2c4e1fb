// What analogy_render writes about a run: the --stats JSON of one render and the --manifest of a
// call. The parameters come from the option registries (ss::synth::option_fields() and the
// camera's, mesh's and analogy's), so a new option reaches --stats without an edit here.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"

#if SS_HAVE_RENDER && SS_HAVE_MESH
#include "ss/mesh/mesh.hpp"
#endif

namespace ss::apps {

struct Timings {
  double load = 0, render = 0, write = 0, total = 0;  // ms
};

// {"parameters": {...the search group's fields, "coherent": {...} for search coherent, "camera",
// "analogy" for full-*, the inputs and out}, "seed", "atlas", "pixels", "timings_ms"} and, for a
// mesh, "mesh": its load options, fill and the load report.
nlohmann::json stats_json(const AnalogyRenderArgs& a, const Job& job, const std::string& style_how,
                          const ss::StyleAtlas& atlas, const ss::GBuffer& gb, const ss::synth::Result& res,
                          const Timings& t
#if SS_HAVE_RENDER && SS_HAVE_MESH
                          ,
                          const ss::mesh::MeshReport* report
#endif
);

// {"program", "version", "style", "renders": [{index, mesh | normals, azimuth, elevation, out,
// stats, dump}], "files": every file written, in the order written}.
nlohmann::json manifest_json(const AnalogyRenderArgs& a, const std::vector<Job>& done, const std::vector<std::string>& files);

}  // namespace ss::apps
