#include "ss/render/camera_path.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"

namespace ss::render {

namespace {

using ss::fields::Kind;
using ss::fields::Value;

constexpr std::size_t kFieldCount = kCameraFields.size();

// The registry index of a field, or kFieldCount.
std::size_t index_of(std::string_view name) {
  const auto* f = ss::fields::find(camera_fields(), name);
  return f ? static_cast<std::size_t>(f - camera_fields().data()) : kFieldCount;
}

// The registry index of a field a keyframe may set (the image size is the base camera's), or kFieldCount.
std::size_t animated_index(std::string_view name) {
  return name == "width" || name == "height" ? kFieldCount : index_of(name);
}

const std::size_t kOrtho = index_of("ortho");
const std::size_t kFov = index_of("fov");

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// "keyframe 2 (frame 48)" or "keyframe 2 (time 1.5 s)".
std::string keyframe_name(const CameraPath& path, std::size_t k) {
  const double at = path.keyframes[k].at;
  return "keyframe " + std::to_string(k) + (path.timing == PathTiming::Frames ? " (frame " + number_text(at) + ")"
                                                                              : " (time " + number_text(at) + " s)");
}

[[noreturn]] void fail_keyframe(const CameraPath& path, std::size_t k, const std::string& problem) {
  throw std::invalid_argument(keyframe_name(path, k) + ": " + problem);
}

// The names a keyframe may hold, for the unknown-key message.
std::string keyframe_keys() {
  std::string s = "frame or time";
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    if (animated_index(kCameraFields[i].name) == i) s.append(", ").append(kCameraFields[i].name);
  }
  return s;
}

// Whether the camera is orthographic at keyframe k as the path's ortho channel says: the last
// keyframe at or before k that sets ortho; none (before the first such keyframe) when the base
// camera decides.
std::optional<bool> ortho_at(const CameraPath& path, std::size_t k) {
  std::optional<bool> ortho;
  for (std::size_t j = 0; j <= k && j < path.keyframes.size(); ++j) {
    if (path.keyframes[j].set[kOrtho]) ortho = path.keyframes[j].values.ortho;
  }
  return ortho;
}

[[noreturn]] void fail_file(const std::string& source, const std::string& problem) {
  fail_input("camera path", source, problem);
}

}  // namespace

// ---- keyframes and their check

bool CameraKeyframe::sets(std::string_view field) const {
  const std::size_t i = index_of(field);
  return i < kFieldCount && set[i];
}

void CameraKeyframe::set_field(std::string_view field, const Value& value) {
  const std::size_t i = animated_index(field);
  if (i == kFieldCount) {
    if (field == "width" || field == "height") {
      throw std::invalid_argument(std::string(field) + ": not animated: the image size is the base camera's (--width, --height)");
    }
    fail_arg("keyframe field", to_display(field), keyframe_keys());
  }
  kCameraFields[i].set(values, value);
  set[i] = true;
}

void CameraPath::check() const {
  if (keyframes.empty()) throw std::invalid_argument("keyframes: expected at least one keyframe");
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    const CameraKeyframe& key = keyframes[k];
    const double at = key.at;
    if (timing == PathTiming::Frames && !(std::isfinite(at) && at >= 0 && at <= 1e9 && at == std::floor(at))) {
      fail_keyframe(*this, k, "frame = " + number_text(at) + ": expected a whole frame number, 0 or more");
    }
    if (timing == PathTiming::Seconds && !(std::isfinite(at) && at >= 0 && at <= 1e7)) {
      fail_keyframe(*this, k, "time = " + number_text(at) + ": expected seconds, 0 or more");
    }
    if (k > 0 && !(at > keyframes[k - 1].at)) {
      fail_keyframe(*this, k, std::string("keyframes must be in increasing order of ") +
                                  (timing == PathTiming::Frames ? "frame" : "time") + ", and " +
                                  keyframe_name(*this, k - 1) + " comes before it");
    }
    if (std::none_of(key.set.begin(), key.set.end(), [](bool b) { return b; })) {
      fail_keyframe(*this, k, "sets no camera field (expected some of " + keyframe_keys() + ")");
    }
    for (std::size_t i = 0; i < kFieldCount; ++i) {
      if (!key.set[i]) continue;
      const auto& f = kCameraFields[i];
      if (animated_index(f.name) != i) fail_keyframe(*this, k, std::string(f.name) + ": not animated: the image size is the base camera's");
      const Value v = f.get(key.values);
      if (!ss::fields::in_range(f, f.kind, v)) {
        fail_keyframe(*this, k, std::string(f.name) + " = " + ss::fields::display(v) + ": expected " + std::string(f.expected));
      }
    }
    if (key.set[kFov] && ortho_at(*this, k).value_or(false)) {
      fail_keyframe(*this, k, "fov = " + number_text(key.values.fov) +
                                  ": the camera is orthographic here (ortho true), which has no field of view; set "
                                  "\"ortho\": false at this keyframe for a perspective camera");
    }
  }
}

// ---- the file

namespace {

// Keyframe k of the file, as written: its place and the fields it sets (checked by type; their
// ranges and order are CameraPath::check's).
CameraKeyframe parse_keyframe(const nlohmann::json& o, std::size_t k, PathTiming timing, const std::string& source) {
  const std::string name = "keyframe " + std::to_string(k);
  const auto fail = [&](const std::string& problem) { fail_file(source, name + ": " + problem); };
  if (!o.is_object()) fail("expected an object");
  const bool has_frame = o.contains("frame"), has_time = o.contains("time");
  if (has_frame == has_time) fail("expected either \"frame\" or \"time\"");
  if ((timing == PathTiming::Seconds) != has_time) {
    fail(std::string("every keyframe gives a \"frame\" or every one a \"time\"; keyframe 0 gives ") +
         (timing == PathTiming::Seconds ? "\"time\"" : "\"frame\""));
  }
  const auto& at = o[has_time ? "time" : "frame"];
  if (!at.is_number()) fail(std::string(has_time ? "time" : "frame") + " = " + at.dump() + ": expected a number");
  CameraKeyframe key;
  key.at = at.get<double>();
  for (const auto& [field, value] : o.items()) {
    if (field == "frame" || field == "time") continue;
    const std::size_t i = index_of(field);
    if (i == kFieldCount) fail("unknown field \"" + field + "\" (expected " + keyframe_keys() + ")");
    const auto& f = kCameraFields[i];
    Value v;
    if (f.kind == Kind::Bool && value.is_boolean()) v = value.get<bool>();
    else if (f.kind == Kind::Real && value.is_number()) v = value.get<double>();
    else if (f.kind == Kind::Int && value.is_number_integer()) v = value.get<std::int64_t>();
    else fail(field + " = " + value.dump() + ": expected " + ss::fields::type_words(f.kind, f.choices));
    try {
      key.set_field(field, v);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }
  return key;
}

}  // namespace

CameraPath parse_camera_path(std::string_view text, const std::string& source) {
  const auto fail = [&source](const std::string& problem) { fail_file(source, problem); };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    std::string why = e.what();  // "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    if (const std::size_t at = why.find("] "); at != std::string::npos) why = why.substr(at + 2);
    fail("not valid JSON: " + why);
  }
  if (!j.is_object()) fail("expected a JSON object at the top level");
  for (const auto& [key, value] : j.items()) {
    if (key != "format" && key != "version" && key != "interpolation" && key != "keyframes") {
      fail("unknown field \"" + key + "\" (expected format, version, interpolation, keyframes)");
    }
  }
  if (j.contains("format") && j["format"] != "stylespheres-camera-path") fail("field \"format\" must be \"stylespheres-camera-path\"");
  if (j.contains("version") && j["version"] != 1) fail("field \"version\" must be 1");
  CameraPath path;
  if (j.contains("interpolation")) {
    const auto& v = j["interpolation"];
    if (v == "linear") path.interpolation = PathInterpolation::Linear;
    else if (v == "smooth") path.interpolation = PathInterpolation::Smooth;
    else fail("interpolation = " + v.dump() + ": expected \"linear\" or \"smooth\"");
  }
  if (!j.contains("keyframes")) fail("missing field \"keyframes\"");
  const auto& keys = j["keyframes"];
  if (!keys.is_array() || keys.empty()) fail("field \"keyframes\" must be a non-empty array of objects");
  path.timing = keys[0].is_object() && keys[0].contains("time") ? PathTiming::Seconds : PathTiming::Frames;
  for (std::size_t k = 0; k < keys.size(); ++k) path.keyframes.push_back(parse_keyframe(keys[k], k, path.timing, source));
  try {
    path.check();
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  return path;
}

CameraPath load_camera_path(const std::string& file) {
  const auto bytes = read_file(file, "camera path", 16u << 20);
  return parse_camera_path(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), file);
}

// ---- sampling

namespace {

// One numeric channel: the keys of one field, and the tangents of the smooth curve through them.
struct Channel {
  std::vector<double> at, value, tangent;

  // Fritsch and Carlson's monotone tangents: zero at a local extremum, one-sided at the ends, the
  // weighted harmonic mean of the neighbouring slopes inside (Fritsch and Butland), then limited
  // to the circle of radius 3 on each interval, which keeps every interval monotone.
  void smooth_tangents() {
    const std::size_t n = at.size();
    tangent.assign(n, 0.0);
    if (n < 2) return;
    std::vector<double> h(n - 1), slope(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      h[i] = at[i + 1] - at[i];
      slope[i] = (value[i + 1] - value[i]) / h[i];
    }
    tangent[0] = slope[0];
    tangent[n - 1] = slope[n - 2];
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double a = slope[i - 1], b = slope[i];
      if (a * b <= 0) continue;
      tangent[i] = 3 * (h[i - 1] + h[i]) / ((2 * h[i] + h[i - 1]) / a + (h[i] + 2 * h[i - 1]) / b);
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if (slope[i] == 0) {
        tangent[i] = tangent[i + 1] = 0;
        continue;
      }
      const double alpha = tangent[i] / slope[i], beta = tangent[i + 1] / slope[i];
      const double r2 = alpha * alpha + beta * beta;
      if (r2 > 9) {
        const double tau = 3 / std::sqrt(r2);
        tangent[i] = tau * alpha * slope[i];
        tangent[i + 1] = tau * beta * slope[i];
      }
    }
  }

  double sample(double x, PathInterpolation how) const {
    if (x <= at.front()) return value.front();
    if (x >= at.back()) return value.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(at.begin(), at.end(), x) - at.begin()) - 1;
    const double h = at[i + 1] - at[i], t = (x - at[i]) / h;
    if (how == PathInterpolation::Linear) return value[i] + t * (value[i + 1] - value[i]);
    // Cubic Hermite on [at_i, at_i+1].
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * value[i] + (t3 - 2 * t2 + t) * h * tangent[i] + (-2 * t3 + 3 * t2) * value[i + 1] +
           (t3 - t2) * h * tangent[i + 1];
  }
};

}  // namespace

int frame_count(const CameraPath& path, double fps) {
  path.check();
  check_arg(std::isfinite(fps) && fps > 0 && fps <= 1000, "fps", fps, "frames per second in (0, 1000]");
  const double last = path.keyframes.back().at * (path.timing == PathTiming::Seconds ? fps : 1.0);
  return static_cast<int>(std::floor(last + 1e-9)) + 1;
}

std::vector<CameraOptions> frames(const CameraPath& path, int count, const CameraOptions& base, double fps) {
  path.check();
  base.check();
  check_arg(count >= 1, "frames", count, "1 or more");
  check_arg(std::isfinite(fps) && fps > 0 && fps <= 1000, "fps", fps, "frames per second in (0, 1000]");
  // A fov keyed on a path that leaves the projection to an orthographic base camera.
  for (std::size_t k = 0; k < path.keyframes.size(); ++k) {
    if (base.ortho && path.keyframes[k].set[kFov] && !ortho_at(path, k)) {
      fail_keyframe(path, k, "fov = " + number_text(path.keyframes[k].values.fov) +
                                 ": the base camera is orthographic (--ortho) and no keyframe up to this one sets "
                                 "\"ortho\": false; an orthographic camera has no field of view");
    }
  }
  const double scale = path.timing == PathTiming::Seconds ? fps : 1.0;  // keyframe positions in frames
  std::vector<CameraOptions> out(static_cast<std::size_t>(count), base);
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const auto& f = kCameraFields[i];
    Channel ch;
    std::vector<bool> flags;
    for (const CameraKeyframe& key : path.keyframes) {
      if (!key.set[i]) continue;
      ch.at.push_back(key.at * scale);
      const Value v = f.get(key.values);
      if (f.kind == Kind::Bool) flags.push_back(std::get<bool>(v));
      else ch.value.push_back(std::get<double>(v));
    }
    if (ch.at.empty()) continue;
    if (f.kind == Kind::Real && path.interpolation == PathInterpolation::Smooth) ch.smooth_tangents();
    for (int frame = 0; frame < count; ++frame) {
      CameraOptions& camera = out[static_cast<std::size_t>(frame)];
      if (f.kind == Kind::Bool) {  // held from the last key at or before the frame; the base's before the first
        const auto after = std::upper_bound(ch.at.begin(), ch.at.end(), double(frame) + 1e-9);
        if (after == ch.at.begin()) continue;
        f.set(camera, Value(flags[static_cast<std::size_t>(after - ch.at.begin()) - 1]));
      } else {
        f.set(camera, Value(ch.sample(frame, path.interpolation)));
      }
    }
  }
  for (CameraOptions& camera : out) camera.check();
  return out;
}

}  // namespace ss::render
