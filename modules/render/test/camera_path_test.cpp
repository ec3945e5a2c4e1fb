#include "ss/render/camera_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "ss/core/check.hpp"
#include "ss/core/rng.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::render {
namespace {

using ss::fields::Value;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message a path's text is refused with ("" when it is accepted).
std::string refusal(const std::string& json) {
  try {
    parse_camera_path(json, "p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraPath, TheDocumentedExampleParsesAndIsShownInTheReadme) {
  const std::string file = std::string(SS_SOURCE_DIR) + "/docs/examples/camera_path.json";
  const CameraPath path = load_camera_path(file);
  EXPECT_EQ(path.interpolation, PathInterpolation::Smooth);
  EXPECT_EQ(path.timing, PathTiming::Frames);
  ASSERT_EQ(path.keyframes.size(), 4u);
  EXPECT_EQ(frame_count(path), 120);
  CameraOptions base;
  base.width = 320;
  base.height = 240;
  base.ortho = true;
  const auto cams = frames(path, frame_count(path), base);
  ASSERT_EQ(cams.size(), 120u);
  EXPECT_EQ(cams[0].azimuth, -30);
  EXPECT_EQ(cams[48].elevation, 35);
  EXPECT_EQ(cams[119].azimuth, 330);
  EXPECT_EQ(cams[119].roll, 10);
  EXPECT_NEAR(cams[50].fill, 0.8 + 0.1 * 50 / 96, 1e-12);  // fill keyed at 0 and 96 only: two keys, a straight line
  for (const CameraOptions& c : cams) {
    EXPECT_EQ(c.width, 320);
    EXPECT_TRUE(c.ortho);
    EXPECT_EQ(c.fov, base.fov);  // not keyed: the base camera's
  }
  // The README shows this very file, so the two cannot drift apart.
  const std::string readme = read_text(std::string(SS_SOURCE_DIR) + "/modules/render/README.md");
  EXPECT_NE(readme.find(read_text(file)), std::string::npos) << "modules/render/README.md must quote " << file;
}

TEST(CameraPath, LinearChannelsAreStraightBetweenTheirOwnKeys) {
  const CameraPath path = parse_camera_path(R"({"keyframes": [
      {"frame": 0, "azimuth": 0, "elevation": 10},
      {"frame": 10, "azimuth": 360},
      {"frame": 20, "azimuth": 350, "elevation": 40, "fov": 50}]})");
  CameraOptions base;
  base.fov = 20;
  const auto cams = frames(path, 25, base);
  for (int f = 0; f < 25; ++f) {
    const double az = f <= 10 ? 36.0 * f : f <= 20 ? 360 - (f - 10) : 350;
    const double el = f <= 20 ? 10 + 30.0 * f / 20 : 40;  // keyed at 0 and 20: keyframe 1 is no key of it
    EXPECT_NEAR(cams[f].azimuth, az, 1e-9) << f;        // unwrapped: 0 -> 360 is a whole turn
    EXPECT_NEAR(cams[f].elevation, el, 1e-9) << f;
    EXPECT_EQ(cams[f].fov, 50) << f;                    // one key: held before and after it
  }
}

TEST(CameraPath, SmoothChannelsAreMonotoneBetweenKeysAndContinuousInSlope) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::string json = R"({"interpolation": "smooth", "keyframes": [)";
    std::vector<double> at, el;
    int frame = 0;
    for (int k = 0; k < 6; ++k) {
      frame += 1 + int(rng.uniform() * 30);
      at.push_back(frame);
      el.push_back(k % 2 == 0 && rng.uniform() < 0.5 ? 90 : -90 + 180 * rng.uniform());  // keys at the range's end
      json += std::string(k ? "," : "") + R"({"frame": )" + std::to_string(frame) + R"(, "elevation": )" +
              std::to_string(el.back()) + "}";
    }
    for (std::size_t k = 0; k < el.size(); ++k) el[k] = std::stod(std::to_string(el[k]));
    const CameraPath path = parse_camera_path(json + "]}");
    const auto cams = frames(path, frame + 5);  // each checked by CameraOptions::check (|elevation| <= 90)
    for (std::size_t k = 0; k < at.size(); ++k) {
      EXPECT_NEAR(cams[int(at[k])].elevation, el[k], 1e-9);
      if (k + 1 == at.size()) break;
      const double lo = std::min(el[k], el[k + 1]), hi = std::max(el[k], el[k + 1]);
      for (int f = int(at[k]); f < int(at[k + 1]); ++f) {
        EXPECT_GE(cams[f].elevation, lo - 1e-9) << trial << " " << f;
        EXPECT_LE(cams[f].elevation, hi + 1e-9) << trial << " " << f;
        // Monotone on each interval.
        const double step = cams[f + 1].elevation - cams[f].elevation;
        EXPECT_GE(step * (el[k + 1] - el[k]), -1e-9) << trial << " " << f;
      }
    }
  }
  // C1: the slopes on either side of an inner key agree (sampled at quarter frames around frame 40).
  const CameraPath path =
      parse_camera_path(R"({"interpolation": "smooth", "keyframes": [{"frame": 0, "azimuth": 0}, {"frame": 40, "azimuth": 50},
                        {"frame": 100, "azimuth": 200}]})");
  const CameraPath linear = parse_camera_path(R"({"keyframes": [{"frame": 0, "azimuth": 0}, {"frame": 40, "azimuth": 50},
                        {"frame": 100, "azimuth": 200}]})");
  const auto s = frames(path, 101), l = frames(linear, 101);
  EXPECT_NEAR(s[41].azimuth - s[40].azimuth, s[40].azimuth - s[39].azimuth, 0.05);
  EXPECT_GT(std::abs((l[41].azimuth - l[40].azimuth) - (l[40].azimuth - l[39].azimuth)), 1.0);  // linear has a kink
  // Two keys: the smooth curve is the straight line.
  const CameraPath two = parse_camera_path(R"({"interpolation": "smooth", "keyframes": [{"frame": 0, "fill": 0.5}, {"frame": 8, "fill": 0.9}]})");
  const auto t = frames(two, 9);
  for (int f = 0; f <= 8; ++f) EXPECT_NEAR(t[f].fill, 0.5 + 0.05 * f, 1e-12);
}

TEST(CameraPath, OrthoHoldsFromItsKeyAndIsACut) {
  const CameraPath path = parse_camera_path(R"({"keyframes": [
      {"frame": 0, "fov": 20},
      {"frame": 10, "fov": 60},
      {"frame": 12, "ortho": true, "fill": 0.5},
      {"frame": 20, "ortho": false, "fov": 40}]})");
  const auto cams = frames(path, 24);
  for (int f = 0; f < 24; ++f) EXPECT_EQ(cams[f].ortho, f >= 12 && f < 20) << f;
  EXPECT_EQ(cams[5].fov, 40);
  EXPECT_EQ(cams[21].fov, 40);
  // Before the first ortho key, the base camera's projection: the key is a cut.
  const CameraPath cut = parse_camera_path(R"({"keyframes": [{"frame": 0, "azimuth": 0}, {"frame": 5, "ortho": true}]})");
  const auto from_perspective = frames(cut, 8);
  for (int f = 0; f < 8; ++f) EXPECT_EQ(from_perspective[f].ortho, f >= 5) << f;
  CameraOptions ortho;
  ortho.ortho = true;
  for (const auto& c : frames(cut, 8, ortho)) EXPECT_TRUE(c.ortho);
}

TEST(CameraPath, TimesInSecondsAreFramesAtTheFrameRate) {
  const CameraPath path = parse_camera_path(R"({"keyframes": [{"time": 0, "azimuth": 0}, {"time": 2.5, "azimuth": 90}]})");
  EXPECT_EQ(path.timing, PathTiming::Seconds);
  EXPECT_EQ(frame_count(path, 24), 61);
  EXPECT_EQ(frame_count(path, 10), 26);
  const auto cams = frames(path, 61, {}, 24);
  EXPECT_NEAR(cams[30].azimuth, 90 * (30 / 24.0) / 2.5, 1e-9);
  EXPECT_EQ(cams[60].azimuth, 90);
}

TEST(CameraPath, EachMalformedPathGetsOneLineNamingTheKeyframeAndField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"keyframes": [{"frame": 0, "azimuth": 0},)", "not valid JSON: parse error at line 1, column 43"},
      {R"([1, 2])", "expected a JSON object at the top level"},
      {R"({"frames": []})", "unknown field \"frames\" (expected format, version, interpolation, keyframes)"},
      {R"({"interpolation": "spline", "keyframes": [{"frame": 0, "azimuth": 1}]})",
       "interpolation = \"spline\": expected \"linear\" or \"smooth\""},
      {R"({})", "missing field \"keyframes\""},
      {R"({"keyframes": []})", "field \"keyframes\" must be a non-empty array of objects"},
      {R"({"keyframes": [{"azimuth": 1}]})", "keyframe 0: expected either \"frame\" or \"time\""},
      {R"({"keyframes": [{"frame": 0, "azimuth": 1}, {"time": 2, "azimuth": 3}]})",
       "keyframe 1: every keyframe gives a \"frame\" or every one a \"time\"; keyframe 0 gives \"frame\""},
      {R"({"keyframes": [{"frame": 0, "elevaton": 1}]})",
       "keyframe 0: unknown field \"elevaton\" (expected frame or time, azimuth, elevation, fov, ortho, roll, fill)"},
      {R"({"keyframes": [{"frame": 0, "azimuth": "left"}]})", "keyframe 0: azimuth = \"left\": expected a finite number"},
      {R"({"keyframes": [{"frame": 0, "ortho": 1}]})", "keyframe 0: ortho = 1: expected "},
      {R"({"keyframes": [{"frame": 0, "width": 400}]})",
       "keyframe 0: width: not animated: the image size is the base camera's (--width, --height)"},
      {R"({"keyframes": [{"frame": 0, "azimuth": 0}, {"frame": 48, "elevation": 120}]})",
       "keyframe 1 (frame 48): elevation = 120: expected degrees from -90 to 90"},
      {R"({"keyframes": [{"frame": 0, "fill": 1.5}]})", "keyframe 0 (frame 0): fill = 1.5: expected a fraction in (0, 1]"},
      {R"({"keyframes": [{"frame": 10, "azimuth": 0}, {"frame": 5, "azimuth": 9}]})",
       "keyframe 1 (frame 5): keyframes must be in increasing order of frame, and keyframe 0 (frame 10) comes before it"},
      {R"({"keyframes": [{"frame": 2.5, "azimuth": 0}]})", "keyframe 0 (frame 2.5): frame = 2.5: expected a whole frame number, 0 or more"},
      {R"({"keyframes": [{"frame": -1, "azimuth": 0}]})", "keyframe 0 (frame -1): frame = -1: expected a whole frame number"},
      {R"({"keyframes": [{"time": -1, "azimuth": 0}]})", "keyframe 0 (time -1 s): time = -1: expected seconds, 0 or more"},
      {R"({"keyframes": [{"frame": 3}]})", "keyframe 0 (frame 3): sets no camera field"},
      {R"({"keyframes": [{"frame": 0, "ortho": true, "fov": 40}]})",
       "keyframe 0 (frame 0): fov = 40: the camera is orthographic here (ortho true), which has no field of view"},
      {R"({"keyframes": [{"frame": 0, "ortho": true}, {"frame": 9, "fov": 40}]})",
       "keyframe 1 (frame 9): fov = 40: the camera is orthographic here"},
  };
  for (const auto& [json, want] : cases) {
    const std::string got = refusal(json);
    EXPECT_EQ(got.rfind(std::string("camera path 'p.json': ") + want, 0), 0u) << json << "\n  got: " << got;
    EXPECT_EQ(got.find('\n'), std::string::npos) << got;
  }
  // A file: missing, and the same refusals naming it.
  testing::TempDir dir;
  EXPECT_THROW(load_camera_path(dir.file("none.json")), InputError);
  const std::string bad = dir.write("bad.json", R"({"keyframes": [{"frame": 0, "fov": 0.5}]})");
  try {
    load_camera_path(bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "camera path '" + bad + "': keyframe 0 (frame 0): fov = 0.5: expected degrees from 1 to 150");
  }
}

TEST(CameraPath, SamplingRefusesNoFramesAndAFovOnAnOrthographicBase) {
  const CameraPath path = parse_camera_path(R"({"keyframes": [{"frame": 0, "azimuth": 0}, {"frame": 4, "fov": 40}]})");
  try {
    frames(path, 0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "frames = 0: expected 1 or more");
  }
  CameraOptions ortho;
  ortho.ortho = true;
  try {
    frames(path, 5, ortho);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("keyframe 1 (frame 4): fov = 40: the base camera is orthographic (--ortho) and no "
                                          "keyframe up to this one sets \"ortho\": false", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(frames(path, 5, {}, 0), std::invalid_argument);
  CameraOptions bad;
  bad.fill = 2;
  EXPECT_THROW(frames(path, 5, bad), std::invalid_argument);
  // Built in code, a path is held to the same rules.
  CameraPath coded;
  EXPECT_THROW(coded.check(), std::invalid_argument);
  CameraKeyframe key;
  EXPECT_THROW(key.set_field("height", Value(std::int64_t(5))), std::invalid_argument);
  EXPECT_THROW(key.set_field("zoom", Value(1.0)), std::invalid_argument);
  EXPECT_THROW(key.set_field("azimuth", Value(true)), std::invalid_argument);
  key.set_field("azimuth", Value(45.0));
  EXPECT_TRUE(key.sets("azimuth"));
  EXPECT_FALSE(key.sets("elevation"));
  coded.keyframes = {key};
  EXPECT_EQ(frames(coded, 2)[1].azimuth, 45);
}

}  // namespace
}  // namespace ss::render
