// What a render asks for, read from the page's JSON through the option registries, so that every
// field the registries list is a control on the page and a key of the JSON, under the same name
// as its flag's field:
//   {"camera": {"width": 800, "azimuth": 30, ...}, "synth": {"window": 5, ...},
//    "analogy": {"kappa": 5, ...}, "mesh": {"weld": "on", ...}}
// A section or field left out keeps its default (Options{}); a value is read as its flag's text
// would be (ss::fields::parse), so the page and analogy_render accept the same values.
#pragma once

#include <nlohmann/json.hpp>

#include "ss/analogy/options.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera.hpp"
#include "ss/synth/options.hpp"

namespace ss::studio {

struct RenderSettings {
  ss::render::CameraOptions camera;
  ss::synth::Options synth;
  ss::analogy::Options analogy;
  ss::mesh::LoadOptions load;  // the "mesh" section
};

// Throws std::invalid_argument naming the field as section.name ("synth.window = 4: expected an odd
// number from 1 to 31"; "synth.windw: no such field") for an unknown section or field, a value of
// the wrong kind or out of range, and options their check() refuses.
RenderSettings parse_settings(const nlohmann::json& j);

// The settings as parse_settings reads them (every field).
nlohmann::json settings_json(const RenderSettings& s);

// For the page: {"sections": {"camera": [field descriptions], "synth": [...], "analogy": [...],
// "mesh": [...]}, "presets": {"default": settings, "paper": settings}} (ss::fields::describe).
nlohmann::json describe_settings();

}  // namespace ss::studio
