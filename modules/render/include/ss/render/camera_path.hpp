// A camera path: keyframes of the camera's fields, interpolated per frame (analogy_render
// --camera-path FILE.json). The format, with an example, is in modules/render/README.md.
//
// Each animated field is a channel of its own: it is keyed by the keyframes that set it and
// interpolated between them, so a keyframe sets only what changes there. A field no keyframe sets
// keeps the base camera's value (the app's flags). Before its first key a channel holds that key's
// value, after its last key the last one's.
//
// - Numbers (azimuth, elevation, fov, fill, roll) are interpolated linearly, or with "smooth" by a
//   monotone cubic (Fritsch and Carlson: C1, and between two keys it never leaves their values, so
//   an elevation keyed at 90 never passes 90 and a fill never passes 1; Catmull-Rom would).
//   Angles are not wrapped: azimuth 0 to 360 is a full turn, 350 to 10 turns back 340 degrees
//   (write 370 to go on 20 degrees).
// - ortho is not interpolated: it holds from a keyframe that sets it until the next one that does
//   (before the first, the base camera's), so a change of projection is a cut at that keyframe.
//   fov is a channel of perspective frames only: a keyframe that sets fov where the camera is
//   orthographic is refused.
// - The image size is not animated: keyframes may not set width or height.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "ss/core/fields.hpp"
#include "ss/render/camera.hpp"
#include "ss/render/camera_fields.hpp"

namespace ss::render {

enum class PathInterpolation { Linear, Smooth };
inline constexpr std::array<std::string_view, 2> kPathInterpolationNames{"linear", "smooth"};

// Keyframes sit at frame numbers, or at times in seconds (frame = time x fps when sampled).
enum class PathTiming { Frames, Seconds };

struct CameraKeyframe {
  double at = 0;  // frame number (an integer), or seconds
  // The values of the fields this keyframe sets; the others are unused.
  CameraOptions values;
  // set[i]: whether it sets camera_fields()[i].
  std::array<bool, kCameraFields.size()> set{};

  bool sets(std::string_view field) const;
  // Sets `field` (a camera field's name, not width or height) to `value`. Throws
  // std::invalid_argument naming the field for an unknown name or a value of the wrong kind.
  void set_field(std::string_view field, const ss::fields::Value& value);
};

struct CameraPath {
  PathTiming timing = PathTiming::Frames;
  PathInterpolation interpolation = PathInterpolation::Linear;
  std::vector<CameraKeyframe> keyframes;  // in increasing order of `at`

  // Throws std::invalid_argument "keyframe <i> (frame <f>): <field> = <value>: expected ..." for
  // the first problem: no keyframes, keyframes out of order or at one place, a frame that is not a
  // whole number >= 0, a time < 0, a keyframe that sets nothing or sets width or height, a value
  // out of its field's range, a keyframe setting ortho and fov together when ortho is true.
  void check() const;
};

// Reads a camera path file. Throws ss::InputError "camera path '<file>': ..." naming the keyframe
// and field for anything malformed (see CameraPath::check and the README's format), unknown keys
// included, so that a misspelt field is not silently ignored.
CameraPath load_camera_path(const std::string& path);
// The same from JSON text; `source` names it in messages.
CameraPath parse_camera_path(std::string_view json, const std::string& source = "(text)");

// The number of frames the path spans: its last keyframe's frame + 1 (a path timed in seconds:
// the whole frames up to its last time at `fps`, + 1).
int frame_count(const CameraPath& path, double fps = 24);

// The camera of each frame 0 .. count - 1: `base` with the path's channels interpolated at frame
// f (a path in seconds: at time f / fps). Throws std::invalid_argument for count < 1, a bad fps or
// base, or a keyframe that sets fov where `base` and the path make the camera orthographic.
std::vector<CameraOptions> frames(const CameraPath& path, int count, const CameraOptions& base = {}, double fps = 24);

}  // namespace ss::render
