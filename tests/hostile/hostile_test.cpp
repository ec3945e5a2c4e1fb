// A corpus of broken and hostile inputs, made here, run against the real programs (hostile.hpp). Every refusal
// must be: exactly one line on stderr that names the input, an exit code from 1 to 127 (a normal
// exit, never a signal), no output file and no temporary left in the output folder.
// This file: images, normal maps, meshes, atlases and analogy_render's and sphere_calibrate's flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hostile.hpp"
#include "ss/core/core.hpp"
#include "ss/core/exit_codes.hpp"

namespace {

using namespace ss::testing::hostile;
using ss::testing::TempDir;

TEST_F(Hostile, GoodInputsRender) {  // the baseline the corpus breaks: these inputs do work
  const Outcome o = run(dir, render_args(good.atlas, good.normals, out));
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST_F(Hostile, BrokenImages) {
  const std::vector<FileCase> cases = broken_images(dir, good);
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name, c.bytes);
    expect_refused(run(dir, {ANALOGY_RENDER, "--style", path, "--disc", "40,40,30", "--normals", good.normals,
                             "--out", out}),
                   c.name, out, dir, 3);
    expect_refused(run(dir, render_args(good.atlas, path, out)), c.name, out, dir, 3);
#ifdef SPHERE_CALIBRATE
    const std::string atlas_out = dir.file("out/atlas.json");
    expect_refused(run(dir, {SPHERE_CALIBRATE, path, "--out", atlas_out}), c.name, atlas_out, dir, 3);
#endif
  }
}

// Tiny images are refused as styles (no disc fits); 16-bit, gray and alpha styles are converted;
// an EXR style (float) is refused by the 8-bit style loader.
TEST_F(Hostile, TinyAndOddFormatImages) {
  for (int n : {1, 2}) {
    SCOPED_TRACE(n);
    const std::string path = dir.file("tiny" + std::to_string(n) + ".png");
    ss::write_image(path, cv::Mat(n, n, CV_8UC3, cv::Scalar(90, 90, 90)));
    expect_refused(run(dir, {ANALOGY_RENDER, "--style", path, "--normals", good.normals, "--out", out}),
                   base_name(path), out, dir);
    expect_refused(run(dir, {ANALOGY_RENDER, "--style", path, "--disc", "0,0,1", "--normals", good.normals,
                             "--out", out}), "--disc", out, dir, 2);
    // A tiny normal map: refused or rendered, cleanly.
    const std::string nm = dir.file("tiny_normals" + std::to_string(n) + ".png");
    ss::write_image(nm, cv::Mat(n, n, CV_16UC3, cv::Scalar(32768, 32768, 65535)));
    expect_clean(run(dir, render_args(good.atlas, nm, out)), base_name(nm), out, dir);
    std::filesystem::remove(out);
  }
  // 16-bit, grey and opaque RGBA copies of the (grey) 8-bit style convert back to its exact pixels:
  // the same output bytes as the 8-bit run. A grey JPEG is lossy: converted, and rendered.
  const std::string ref = dir.file("ref.png");
  const Outcome r8 = run(dir, {ANALOGY_RENDER, "--style", good.style_png, "--disc", "40,40,30", "--normals",
                               good.normals, "--out", ref});
  ASSERT_EQ(r8.code, 0) << r8.err;
  cv::Mat s16, gray, rgba;
  good.sphere.convertTo(s16, CV_16UC3, 257);
  cv::cvtColor(good.sphere, gray, cv::COLOR_RGB2GRAY);
  cv::cvtColor(good.sphere, rgba, cv::COLOR_RGB2RGBA);
  cv::Mat first;
  cv::extractChannel(good.sphere, first, 0);
  ASSERT_EQ(cv::norm(gray, first, cv::NORM_INF), 0);  // the style is grey: the grey copy loses nothing
  for (const auto& [name, img] : std::vector<std::pair<std::string, cv::Mat>>{
           {"s16.png", s16}, {"gray.png", gray}, {"rgba.png", rgba}, {"gray.jpg", gray}}) {
    SCOPED_TRACE(name);
    ss::write_image(dir.file(name), img);
    const Outcome o = run(dir, {ANALOGY_RENDER, "--style", dir.file(name), "--disc", "40,40,30", "--normals",
                                good.normals, "--out", out});
    ASSERT_EQ(o.code, 0) << o.err;  // converted to 8-bit RGB
    if (name != "gray.jpg") {
      EXPECT_EQ(cv::norm(ss::load_rgb8(out), ss::load_rgb8(ref), cv::NORM_INF), 0) << "differs from the 8-bit run";
      EXPECT_TRUE(slurp(out) == slurp(ref)) << "not the same bytes as the 8-bit run";
    }
    std::filesystem::remove(out);
  }
  std::filesystem::remove(ref);
  cv::Mat f32;
  good.sphere.convertTo(f32, CV_32FC3, 1 / 255.0);
  ss::write_image(dir.file("float.exr"), f32);
  expect_refused(run(dir, {ANALOGY_RENDER, "--style", dir.file("float.exr"), "--disc", "40,40,30", "--normals",
                           good.normals, "--out", out}), "float.exr", out, dir, 3);
}

// A JPEG whose frame header claims four components (as CMYK does) over three components' data must
// be refused cleanly. (A real CMYK JPEG, written with libjpeg, is converted: CmykJpegIsConverted.)
TEST_F(Hostile, FourComponentJpegHeader) {
  std::string jpg = bytes_of(good.sphere, ".jpg");
  const std::size_t sof = jpg.find("\xff\xc0");
  ASSERT_NE(sof, std::string::npos);
  jpg[sof + 9] = 4;  // components: 3 -> 4, the component table now runs into the next marker
  const std::string path = dir.write("cmyk_lie.jpg", jpg);
  expect_refused(run(dir, {ANALOGY_RENDER, "--style", path, "--disc", "40,40,30", "--normals", good.normals,
                           "--out", out}), "cmyk_lie.jpg", out, dir);
}

// Normal maps with NaN, zero-length or non-unit normals, or an empty mask.
TEST_F(Hostile, BadNormalMaps) {
  cv::Mat base(20, 20, CV_32FC3, cv::Scalar(0, 0, 1));
  cv::Mat mask(20, 20, CV_8UC1, cv::Scalar(255));
  const auto exr_with = [&](const std::string& name, cv::Vec3f v) {
    cv::Mat m = base.clone();
    m.at<cv::Vec3f>(10, 10) = v;
    ss::write_image(dir.file(name), m);
    return dir.file(name);
  };
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<std::string> bad_exr = {exr_with("nan.exr", {nan, 0, 1}), exr_with("inf.exr", {0, inf, 0}),
                                            exr_with("zero.exr", {0, 0, 0}), exr_with("long.exr", {0, 0, 3}),
                                            exr_with("short.exr", {0, 0.2f, 0.2f})};
  const std::string mask_path = dir.file("full_mask.png");
  ss::write_image(mask_path, mask);
  for (const auto& p : bad_exr) {
    SCOPED_TRACE(p);
    expect_refused(run(dir, {ANALOGY_RENDER, "--style", good.atlas, "--normals", p, "--mask", mask_path, "--out", out}),
                   base_name(p), out, dir, 3);
  }
  // PNG encoding: 32768 everywhere decodes to a zero-length normal.
  const std::string zero_png = dir.file("zero_normals.png");
  ss::write_image(zero_png, cv::Mat(20, 20, CV_16UC3, cv::Scalar(32768, 32768, 32768)));
  expect_refused(run(dir, {ANALOGY_RENDER, "--style", good.atlas, "--normals", zero_png, "--mask", mask_path,
                           "--out", out}), "zero_normals.png", out, dir, 3);
  // An empty mask, a mask of the wrong size.
  const std::string empty_mask = dir.file("empty_mask.png"), small_mask = dir.file("small_mask.png");
  ss::write_image(empty_mask, cv::Mat(40, 50, CV_8UC1, cv::Scalar(0)));
  ss::write_image(small_mask, cv::Mat(7, 9, CV_8UC1, cv::Scalar(255)));
  expect_refused(run(dir, {ANALOGY_RENDER, "--style", good.atlas, "--normals", good.normals, "--mask", empty_mask,
                           "--out", out}), "empty_mask.png", out, dir, 3);
  expect_refused(run(dir, {ANALOGY_RENDER, "--style", good.atlas, "--normals", good.normals, "--mask", small_mask,
                           "--out", out}), "small_mask.png", out, dir, 3);
}

#ifdef SS_APP_HAS_MESH
TEST_F(Hostile, BadMeshes) {
  const std::vector<FileCase> cases = bad_meshes();
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name, c.bytes);
    const Outcome o = run(dir, {ANALOGY_RENDER, "--style", good.atlas, "--mesh", path, "--out", out, "--width", "64",
                                "--height", "64"});
    expect_refused(o, c.name, out, dir, 3);
  }
}
#endif

// Atlas JSON: malformed, missing fields, wrong types, an image outside its folder.
TEST_F(Hostile, BadAtlases) {
  const nlohmann::json ok = nlohmann::json::parse(slurp(good.atlas));
  std::filesystem::create_directories(dir.file("atlases"));
  std::filesystem::copy_file(dir.file("sphere.png"), dir.file("atlases/sphere.png"));
  const auto with = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = ok;
    edit(j);
    return std::make_pair(name, j.dump());
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty.json", ""},
      {"malformed.json", "{\"atlas\": {\"image\": \"sphere.png\", "},
      {"array.json", "[1, 2, 3]"},
      {"nul.json", std::string("{\"a\":\0}", 7)},
      with("no_atlas.json", [](auto& j) { j.erase("atlas"); }),
      with("no_image.json", [](auto& j) { j["atlas"].erase("image"); }),
      with("no_radius.json", [](auto& j) { j["atlas"].erase("radius"); }),
      with("radius_string.json", [](auto& j) { j["atlas"]["radius"] = "thirty"; }),
      with("center_short.json", [](auto& j) { j["atlas"]["center"] = {1}; }),
      with("size_wrong.json", [](auto& j) { j["atlas"]["size"] = {5, 5}; }),
      with("image_number.json", [](auto& j) { j["atlas"]["image"] = 7; }),
      with("negative_radius.json", [](auto& j) { j["atlas"]["radius"] = -3; }),
      with("huge_margin.json", [](auto& j) { j["atlas"]["margin"] = 1e300; }),
      with("wrong_format.json", [](auto& j) { j["format"] = "something-else"; }),
      with("parent.json", [](auto& j) { j["atlas"]["image"] = "../sphere.png"; }),
      with("absolute.json", [&](auto& j) { j["atlas"]["image"] = dir.file("sphere.png"); }),
      with("missing_image.json", [](auto& j) { j["atlas"]["image"] = "nothere.png"; }),
  };
  for (const auto& [name, text] : cases) {
    SCOPED_TRACE(name);
    const std::string path = dir.write("atlases/" + name, text);
    expect_refused(run(dir, render_args(path, good.normals, out)), name, out, dir, 3);
  }
}

// Flags that contradict each other or are out of range: code 2, one line naming the flag.
TEST_F(Hostile, BadFlags) {
  const std::string A = ANALOGY_RENDER;
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const std::vector<Case> cases = {
      {{"--normals", good.normals, "--out", out}, "--style"},
      {{"--style", good.atlas, "--out", out}, "--mesh or --normals"},
      {{"--style", good.atlas, "--normals", good.normals}, "--out"},
      {{"--style", good.atlas, "--normals", good.normals, "--mesh", "x.obj", "--out", out}, "--mesh"},
      {{"--style", good.atlas, "--mask", good.mask, "--mesh", "x.obj", "--out", out}, "--mask"},
      {{"--style", good.atlas, "--disc", "1,2,3", "--normals", good.normals, "--out", out}, "--disc"},
      {{"--style", good.style_png, "--disc", "1,2", "--normals", good.normals, "--out", out}, "--disc"},
      {{"--style", good.style_png, "--disc", "40,40,nan", "--normals", good.normals, "--out", out}, "--disc"},
      {{"--style", good.style_png, "--disc", "4000,40,30", "--normals", good.normals, "--out", out}, "--disc"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--window", "4"}, "window"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--window", "-3"}, "window"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--patch", "0"}, "patch"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--inset", "2"}, "inset"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--inset", "nan"}, "inset"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--sigma", "-1"}, "sigma"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--passes", "0"}, "passes"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--threads", "-1"}, "threads"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--threads", "99999999999"}, "threads"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--band", "-5"}, "band"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--search", "magic"}, "search"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--init", ""}, "init"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--order", "sideways"}, "order"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--silhouette", "maybe"}, "silhouette"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--background", "300,0,0"}, "--background"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--background", "#12345"}, "--background"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--bogus"}, "--bogus"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", out, "--seed", "-1"}, "--seed"},
      {{"--style", "", "--normals", good.normals, "--out", out}, "--style"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", dir.file("out/result.tiff")}, "result.tiff"},
      {{"--style", good.atlas, "--normals", good.normals, "--out", dir.file("missing_folder/result.png")},
       "result.png"},
#ifdef SS_APP_HAS_MESH
      {{"--style", good.atlas, "--mesh", dir.file("x.obj"), "--out", out, "--width", "0"}, "width"},
      {{"--style", good.atlas, "--mesh", dir.file("x.obj"), "--out", out, "--width", "100000", "--height",
        "100000"}, "width"},
      {{"--style", good.atlas, "--mesh", dir.file("x.obj"), "--out", out, "--fov", "180"}, "fov"},
#endif
  };
  dir.write("x.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  for (const auto& c : cases) {
    std::vector<std::string> argv = {A};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    SCOPED_TRACE(joined);
    const auto at = std::find(c.args.begin(), c.args.end(), "--out");
    expect_refused(run(dir, argv), c.names, at != c.args.end() ? *(at + 1) : out, dir, 2);
  }
}

#ifdef SPHERE_CALIBRATE
// A scan with no sphere in it: sphere_calibrate says so (code 4), and analogy_render too (code 4)
// when given such a style without --disc.
TEST_F(Hostile, ScanWithoutSphere) {
  // (Pure uniform noise is not here: the calibrator currently finds a "sphere" in it; see the report.)
  cv::Mat blank(300, 400, CV_8UC3, cv::Scalar(236, 232, 224));
  cv::Mat lines = blank.clone();
  for (int k = 0; k < 12; ++k) cv::line(lines, {0, 20 + 22 * k}, {399, 10 + 25 * k}, cv::Scalar(40, 40, 40), 2);
  for (const auto& [name, img] : std::vector<std::pair<std::string, cv::Mat>>{
           {"blank.png", blank}, {"lines.png", lines}}) {
    SCOPED_TRACE(name);
    ss::write_image(dir.file(name), img);
    const std::string atlas_out = dir.file("out/atlas.json");
    expect_refused(run(dir, {SPHERE_CALIBRATE, dir.file(name), "--out", atlas_out}), name, atlas_out, dir, 4);
    EXPECT_FALSE(std::filesystem::exists(dir.file("out/atlas.png")));
    expect_refused(run(dir, {ANALOGY_RENDER, "--style", dir.file(name), "--normals", good.normals, "--out", out}),
                   name, out, dir, ss::exit_code::nothing_found);
  }
}

TEST_F(Hostile, CalibrateBadFlags) {
  const std::string atlas_out = dir.file("out/atlas.json");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--size", "-4"}, "size"},         {{"--size", "0"}, "size"},
      {{"--size", "100000000"}, "size"},  {{"--shape", "square"}, "shape"},
      {{"--hint", "1,2"}, "hint"},        {{"--hint", "nan,2,3"}, "hint"},
      {{"--margin", "-1"}, "margin"},     {{"--bogus"}, "--bogus"},
      {{"--out", ""}, "--out"},
  };
  for (const auto& [extra, names] : cases) {
    SCOPED_TRACE(names);
    std::vector<std::string> argv = {SPHERE_CALIBRATE, good.style_png, "--out", atlas_out};
    argv.insert(argv.end(), extra.begin(), extra.end());
    expect_refused(run(dir, argv), names, atlas_out, dir, 2);
  }
}
#endif

// An atlas naming an image outside its own folder is refused (BadAtlases) unless the user passes
// --allow-atlas-outside; the flag is for atlas styles only.
TEST_F(Hostile, AtlasImageOutsideItsFolderNeedsTheExplicitFlag) {
  nlohmann::json j = nlohmann::json::parse(slurp(good.atlas));
  std::filesystem::create_directories(dir.file("atlases"));
  j["atlas"]["image"] = "../sphere.png";
  const std::string parent = dir.write("atlases/parent.json", j.dump());
  j["atlas"]["image"] = dir.file("sphere.png");
  const std::string absolute = dir.write("atlases/absolute.json", j.dump());
  for (const std::string& atlas : {parent, absolute}) {
    SCOPED_TRACE(atlas);
    const Outcome refused = run(dir, render_args(atlas, good.normals, out));
    expect_refused(refused, base_name(atlas), out, dir, ss::exit_code::bad_input);
    EXPECT_NE(refused.err.find("outside"), std::string::npos) << refused.err;
    std::vector<std::string> argv = render_args(atlas, good.normals, out);
    argv.push_back("--allow-atlas-outside");
    const Outcome allowed = run(dir, argv);
    EXPECT_EQ(allowed.code, 0) << allowed.err;
    EXPECT_TRUE(std::filesystem::exists(out));
    std::filesystem::remove(out);
  }
  std::vector<std::string> argv = {ANALOGY_RENDER, "--style", good.style_png, "--disc", "40,40,30", "--normals",
                                   good.normals, "--out", out, "--allow-atlas-outside"};
  expect_refused(run(dir, argv), "--allow-atlas-outside", out, dir, ss::exit_code::usage);
}

}  // namespace
