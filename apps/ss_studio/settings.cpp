#include "settings.hpp"

#include <string>

#include "ss/core/fields_json.hpp"
#include "ss/mesh/load_fields.hpp"
#include "ss/render/camera_fields.hpp"

namespace ss::studio {

namespace {

namespace fields = ss::fields;

// A JSON value as the text its flag would take: numbers as JSON writes them (doubles round-trip),
// booleans as true/false, strings as they are.
std::string as_text(const nlohmann::json& v, const std::string& label) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return v.dump();
  throw std::invalid_argument(label + ": expected a number, a name or a boolean, not " + std::string(v.type_name()));
}

template <class S>
void read_section(std::span<const fields::Field<S>> registry, const nlohmann::json& j, const std::string& section,
                  S& target) {
  if (!j.is_object()) throw std::invalid_argument(section + ": expected an object of fields");
  for (const auto& [name, value] : j.items()) {
    const std::string label = section + "." + name;
    const fields::Field<S>* field = fields::find(registry, name);
    if (!field) throw std::invalid_argument(label + ": no such field");
    const fields::Value v = fields::parse(field->kind, field->choices, as_text(value, label), label);
    if (field->kind != fields::Kind::Bool && field->kind != fields::Kind::Choice && !fields::in_range(*field, field->kind, v)) {
      throw std::invalid_argument(label + " = " + as_text(value, label) + ": expected " + std::string(field->expected));
    }
    field->set(target, v);
  }
}

// Each check() names the bare field; the page's names carry their section.
template <class S>
void check_section(const S& s, const std::string& section) {
  try {
    s.check();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(section + "." + e.what());
  }
}

}  // namespace

RenderSettings parse_settings(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("settings: expected a JSON object");
  RenderSettings s;
  for (const auto& [section, value] : j.items()) {
    if (section == "camera") read_section(ss::render::camera_fields(), value, section, s.camera);
    else if (section == "synth") read_section(ss::synth::option_fields(), value, section, s.synth);
    else if (section == "analogy") read_section(ss::analogy::option_fields(), value, section, s.analogy);
    else if (section == "mesh") read_section(ss::mesh::load_fields(), value, section, s.load);
    else throw std::invalid_argument("settings." + section + ": no such section (camera, synth, analogy, mesh)");
  }
  check_section(s.camera, "camera");
  check_section(s.synth, "synth");
  check_section(s.analogy, "analogy");
  check_section(s.load, "mesh");
  return s;
}

nlohmann::json settings_json(const RenderSettings& s) {
  return {{"camera", fields::to_json(ss::render::camera_fields(), s.camera)},
          {"synth", fields::to_json(ss::synth::option_fields(), s.synth)},
          {"analogy", fields::to_json(ss::analogy::option_fields(), s.analogy)},
          {"mesh", fields::to_json(ss::mesh::load_fields(), s.load)}};
}

nlohmann::json describe_settings() {
  RenderSettings paper;
  paper.synth = ss::synth::preset("paper");
  return {{"sections",
           {{"camera", fields::describe(ss::render::camera_fields())},
            {"synth", fields::describe(ss::synth::option_fields())},
            {"analogy", fields::describe(ss::analogy::option_fields())},
            {"mesh", fields::describe(ss::mesh::load_fields())}}},
          {"presets", {{"default", settings_json(RenderSettings{})}, {"paper", settings_json(paper)}}}};
}

}  // namespace ss::studio
