#include "batch.hpp"

#include <charconv>
#include <filesystem>
#include <map>

#include "dump.hpp"
#include "ss/apps/outputs.hpp"

namespace fs = std::filesystem;

namespace ss::apps {

namespace {

const std::vector<std::string> kImageExtensions{".png", ".jpg", ".jpeg", ".bmp", ".exr"};
const std::vector<std::string> kJsonExtension{".json"};

}  // namespace

std::string format_angle(double degrees) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, degrees);
  std::string s(buf, r.ptr);
  return s == "-0" ? "0" : s;
}

std::string expand_placeholders(std::string_view flag, const std::string& pattern, const Job& job) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    const std::size_t close = pattern.find('}', i);
    if (close == std::string::npos) {
      throw ss::UsageError(std::string(flag) + " '" + pattern + "': a '{' without its '}'");
    }
    const std::string name = pattern.substr(i + 1, close - i - 1);
    const bool camera = name == "mesh" || name == "azimuth" || name == "elevation";
    if (camera && job.mesh.empty()) {
      throw ss::UsageError(std::string(flag) + " '" + pattern + "': {" + name + "} needs --mesh");
    }
    if (name == "mesh") out += fs::path(job.mesh).stem().string();
    else if (name == "azimuth") out += format_angle(job.azimuth);
    else if (name == "elevation") out += format_angle(job.elevation);
    else if (name == "index") out += std::to_string(job.index);
    else {
      throw ss::UsageError(std::string(flag) + " '" + pattern + "': unknown placeholder {" + name +
                           "}; expected {mesh}, {azimuth}, {elevation} or {index}");
    }
    i = close;
  }
  return out;
}

void plan_jobs(AnalogyRenderArgs& a) {
  a.jobs.clear();
  const std::vector<std::string> meshes = a.meshes.empty() ? std::vector<std::string>{""} : a.meshes;
  for (const std::string& mesh : meshes) {
    for (const double elevation : a.elevations) {
      for (const double azimuth : a.azimuths) {
        Job j;
        j.index = a.jobs.size();
        j.mesh = mesh;
        j.azimuth = azimuth;
        j.elevation = elevation;
        j.out = expand_placeholders("--out", a.out, j);
        if (!a.stats.empty()) j.stats = expand_placeholders("--stats", a.stats, j);
        if (!a.dump.empty()) j.dump = expand_placeholders("--dump", a.dump, j);
        a.jobs.push_back(std::move(j));
      }
    }
  }
  // Every file written: two renders on one name is a pattern missing a placeholder.
  std::vector<NamedPath> outputs;
  std::map<std::string, std::size_t> seen;  // flag + path -> renders naming it
  for (const Job& j : a.jobs) {
    check_output("--out", j.out, kImageExtensions);
    outputs.push_back({"--out", j.out});
    if (!j.stats.empty()) {
      check_output("--stats", j.stats);
      outputs.push_back({"--stats", j.stats});
    }
    if (!j.dump.empty()) {
      check_output_folder("--dump", j.dump);
      for (const char* f : kDumpFiles) outputs.push_back({"--dump", (fs::path(j.dump) / f).string()});
    }
  }
  if (!a.manifest.empty()) {
    check_output("--manifest", a.manifest, kJsonExtension);
    outputs.push_back({"--manifest", a.manifest});
  }
  for (const NamedPath& o : outputs) {
    const std::size_t n = ++seen[o.flag + '\n' + fs::path(o.path).lexically_normal().string()];
    if (n == 2 && a.jobs.size() > 1 && o.flag != "--manifest") {
      throw ss::UsageError(o.flag + " '" + o.path + "': " + std::to_string(a.jobs.size()) +
                           " renders would write to this one name; add {mesh}, {azimuth}, {elevation} or {index} to the pattern");
    }
  }
  std::vector<NamedPath> inputs{{"--style", a.style}, {"--normals", a.normals}, {"--mask", a.mask}};
  for (const auto& m : a.meshes) inputs.push_back({"--mesh", m});
#if SS_HAVE_RENDER && SS_HAVE_MESH
  inputs.push_back({"--camera-matrix", a.camera_matrix});
#endif
  check_distinct(outputs, inputs);
}

}  // namespace ss::apps
