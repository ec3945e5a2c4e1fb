// The hostile-input corpus (hostile.hpp) against the other programs: a real CMYK JPEG, make_style,
// render_gbuffer and ss_imgdiff refusals.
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

#ifdef SS_HAVE_LIBJPEG
#include <cstdio>  // jpeglib.h needs FILE

#include <jpeglib.h>
#endif

#include "hostile.hpp"
#include "ss/core/core.hpp"
#include "ss/core/exit_codes.hpp"

namespace {

using namespace ss::testing::hostile;
using ss::testing::TempDir;

#ifdef SS_HAVE_LIBJPEG
// A real CMYK JPEG as print workflows (Photoshop) write it: libjpeg with JCS_CMYK, the Adobe APP14
// marker, samples stored inverted (255 - ink). K = 1 - max(r, g, b), C = (1 - r - K) / (1 - K), ...
std::string cmyk_jpeg(const cv::Mat& rgb) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &buf, &size);
  c.image_width = static_cast<JDIMENSION>(rgb.cols);
  c.image_height = static_cast<JDIMENSION>(rgb.rows);
  c.input_components = 4;
  c.in_color_space = JCS_CMYK;
  jpeg_set_defaults(&c);
  jpeg_set_colorspace(&c, JCS_CMYK);
  jpeg_set_quality(&c, 98, TRUE);
  jpeg_start_compress(&c, TRUE);
  std::vector<unsigned char> row(static_cast<std::size_t>(rgb.cols) * 4);
  for (int y = 0; y < rgb.rows; ++y) {
    for (int x = 0; x < rgb.cols; ++x) {
      const cv::Vec3b p = rgb.at<cv::Vec3b>(y, x);
      const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0, k = 1 - std::max({r, g, b});
      const double d = k < 1 ? 1 - k : 1;
      const double ink[4] = {(1 - r - k) / d, (1 - g - k) / d, (1 - b - k) / d, k};
      for (int i = 0; i < 4; ++i) row[4 * x + i] = static_cast<unsigned char>(std::lround(255 * (1 - ink[i])));
    }
    JSAMPROW rp = row.data();
    jpeg_write_scanlines(&c, &rp, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  std::string out(reinterpret_cast<const char*>(buf), size);
  std::free(buf);
  return out;
}

// CMYK input is converted: the loader gives the RGB it was made from (within JPEG error), and the
// apps take it as a style and as an image to compare.
TEST_F(Hostile, CmykJpegIsConverted) {
  cv::Mat colour(81, 81, CV_8UC3);
  for (int y = 0; y < 81; ++y)
    for (int x = 0; x < 81; ++x) {
      const cv::Vec3b g = good.sphere.at<cv::Vec3b>(y, x);
      colour.at<cv::Vec3b>(y, x) = {g[0], static_cast<uchar>(g[1] * 0.8), static_cast<uchar>(std::min(255, g[2] / 2 + 40))};
    }
  const std::string bytes = cmyk_jpeg(colour);
  ASSERT_EQ(bytes[bytes.find("\xff\xc0") + 9], 4);  // the frame has four components
  ASSERT_NE(bytes.find("Adobe"), std::string::npos);
  const std::string path = dir.write("cmyk.jpg", bytes);
  const cv::Mat loaded = ss::load_rgb8(path);
  ASSERT_EQ(loaded.type(), CV_8UC3);
  ASSERT_EQ(loaded.size(), colour.size());
  cv::Mat diff;
  cv::absdiff(loaded, colour, diff);
  EXPECT_LT(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 3 * 3.0);
  EXPECT_LE(cv::norm(loaded, colour, cv::NORM_INF), 40);
  const Outcome o = run(dir, {ANALOGY_RENDER, "--style", path, "--disc", "40,40,30", "--normals", good.normals,
                              "--out", out, "--threads", "1"});
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(std::filesystem::exists(out));
#ifdef SS_IMGDIFF
  const std::string ref = dir.file("cmyk_ref.png");  // 81 x 81, like the CMYK image
  ss::write_image(ref, colour);
  const Outcome d = run(dir, {SS_IMGDIFF, path, ref, "--mask", dir.file("cmyk_mask.png")});
  EXPECT_NE(d.code, 0);  // the mask does not exist yet: refused, naming it
  EXPECT_NE(d.err.find("cmyk_mask.png"), std::string::npos) << d.err;
  cv::Mat mask(81, 81, CV_8UC1, cv::Scalar(0));
  cv::circle(mask, {40, 40}, 30, cv::Scalar(255), -1);
  ss::write_image(dir.file("cmyk_mask.png"), mask);
  const Outcome ok = run(dir, {SS_IMGDIFF, path, ref, "--mask", dir.file("cmyk_mask.png")});
  EXPECT_EQ(ok.code, 0) << ok.err;
#endif
}
#endif

// One table of argument cases: (extra argv, text the error line must contain, expected code).
struct ArgCase {
  std::vector<std::string> args;
  std::string names;
  int code;
};

void expect_all_refused(const TempDir& dir, const std::string& program, const std::vector<ArgCase>& cases,
                        const std::vector<std::string>& outputs) {
  for (const auto& c : cases) {
    std::vector<std::string> argv = {program};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    SCOPED_TRACE(base_name(program) + " " + joined);
    const Outcome o = run(dir, argv);
    expect_refused(o, c.names, outputs.front(), dir, c.code);
    for (const auto& f : outputs) EXPECT_FALSE(std::filesystem::exists(f)) << f;
  }
}

#ifdef MAKE_STYLE
// make_style: bad, contradicting and out-of-range flags (code 2); bad --from atlases (code 3).
TEST_F(Hostile, MakeStyleRefusals) {
  const std::string json = dir.file("out/style.json"), png = dir.file("out/style.png"), truth = dir.file("out/truth.png");
  nlohmann::json no_proc = nlohmann::json::parse(slurp(good.atlas));
  nlohmann::json bad_proc = no_proc;
  bad_proc["procedural"] = {{"kind", 7}, {"hatch_spacing", "wide"}};
  const std::string from_none = dir.write("no_procedural.json", no_proc.dump());
  const std::string from_bad = dir.write("bad_procedural.json", bad_proc.dump());
  const std::string from_empty = dir.write("empty_from.json", "");
  const std::string from_malformed = dir.write("malformed_from.json", "{\"procedural\": {");
  const int U = ss::exit_code::usage, I = ss::exit_code::bad_input;
  const std::vector<ArgCase> cases = {
      {{"--kind", "crayon", "--out", json}, "kind", U},
      {{"--hatch_spacing", "0.5", "--out", json}, "hatch_spacing", U},
      {{"--hatch_spacing", "nan", "--out", json}, "--hatch-spacing", U},
      {{"--ambient", "5", "--out", json}, "ambient", U},
      {{"--image-size", "5", "--out", json}, "--image-size", U},
      {{"--image-size", "99999999999", "--out", json}, "--image-size", U},
      {{"--size", "64", "--out", json}, "--image-size", U},  // renamed: sphere_calibrate's --size differs
      {{"--margin", "300", "--out", json}, "margin", U},
      {{"--light", "1,2", "--out", json}, "--light", U},
      {{"--paper", "300,0,0", "--out", json}, "paper", U},
      {{"--ink", "a,b,c", "--out", json}, "--ink", U},
      {{"--shading", "glossy", "--out", json}, "shading", U},
      {{"--seed", "-1", "--out", json}, "--seed", U},
      {{"--bogus", "--out", json}, "--bogus", U},
      {{"--kind", "stipple"}, "--out", U},  // nothing to write
      {{"--from", json, "--out", json}, "--from", U},
      {{"--target-shape", "torus", "--radius", "10", "--minor_radius", "20", "--truth", truth}, "minor_radius", U},
      {{"--target-shape", "cube", "--truth", truth}, "--target-shape", U},
      {{"--shape", "torus", "--truth", truth}, "--target-shape", U},  // renamed: sphere_calibrate's --shape differs
      {{"--width", "0", "--truth", truth}, "width", U},
      {{"--rotation", "nan,0,0", "--truth", truth}, "rotation", U},
      {{"--from", from_none, "--out", json}, "no_procedural.json", I},
      {{"--from", from_bad, "--out", json}, "bad_procedural.json", I},
      {{"--from", from_empty, "--out", json}, "empty_from.json", I},
      {{"--from", from_malformed, "--out", json}, "malformed_from.json", I},
      {{"--from", dir.file("missing.json"), "--out", json}, "missing.json", I},
  };
  expect_all_refused(dir, MAKE_STYLE, cases, {json, png, truth});
  // An output folder that does not exist: refused before any work, naming the flag (code 2).
  const std::string lost = dir.file("missing_folder/style.json");
  expect_refused(run(dir, {MAKE_STYLE, "--out", lost}), "--out", lost, dir, ss::exit_code::usage);
  expect_refused(run(dir, {MAKE_STYLE, "--out", lost}), "missing_folder", lost, dir, ss::exit_code::usage);
  // The baseline: good flags do work.
  EXPECT_EQ(run(dir, {MAKE_STYLE, "--kind", "stipple", "--image-size", "64", "--margin", "8", "--out", json}).code, 0);
  EXPECT_TRUE(std::filesystem::exists(json) && std::filesystem::exists(png));
}
#endif

#if defined(RENDER_GBUFFER) && defined(SS_APP_HAS_MESH)
// render_gbuffer: the hostile meshes (code 3) and bad or contradicting flags (code 2).
TEST_F(Hostile, RenderGbufferRefusals) {
  const std::string normals = dir.file("out/n.png"), mask = dir.file("out/m.png"), report = dir.file("out/r.json");
  for (const auto& c : bad_meshes()) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name, c.bytes);
    expect_refused(run(dir, {RENDER_GBUFFER, "--mesh", path, "--out", normals, "--mask-out", mask, "--width", "64",
                             "--height", "64"}), c.name, normals, dir, ss::exit_code::bad_input);
    EXPECT_FALSE(std::filesystem::exists(mask));
  }
  const std::string obj = dir.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const int U = ss::exit_code::usage;
  const std::vector<ArgCase> cases = {
      {{"--out", normals}, "--mesh", U},
      {{"--mesh", obj}, "--out", U},
      {{"--mesh", obj, "--out", normals, "--width", "0"}, "width", U},
      {{"--mesh", obj, "--out", normals, "--width", "100000", "--height", "100000"}, "width", U},
      {{"--mesh", obj, "--out", normals, "--fov", "180"}, "fov", U},
      {{"--mesh", obj, "--out", normals, "--fov", "nan"}, "fov", U},
      {{"--mesh", obj, "--out", normals, "--band", "-1"}, "band", U},
      {{"--mesh", obj, "--out", normals, "--vertex-normals", "smooth"}, "--vertex-normals", U},
      {{"--mesh", obj, "--out", normals, "--weld_tolerance", "-1"}, "--weld-tolerance", U},
      {{"--mesh", obj, "--out", normals, "--mask-out", normals}, "--mask-out", U},
      // The names that meant something else here are refused, pointing to their new names.
      {{"--mesh", obj, "--out", normals, "--normals", "face"}, "--vertex-normals", U},
      {{"--mesh", obj, "--out", normals, "--mask", mask}, "--mask-out", U},
      {{"--mesh", obj, "--out", dir.file("missing_folder/n.png")}, "--out", U},
      {{"--mesh", obj, "--out", normals, "--depth", dir.file("out/d.png")}, "--depth", U},
      {{"--mesh", obj, "--out", obj}, "--out", U},
      {{"--mesh", obj, "--out", normals, "--bogus"}, "--bogus", U},
  };
  expect_all_refused(dir, RENDER_GBUFFER, cases, {normals, mask, report});
  EXPECT_EQ(run(dir, {RENDER_GBUFFER, "--mesh", obj, "--out", normals, "--width", "32", "--height", "32"}).code, 0);
}
#endif

#ifdef SS_IMGDIFF
// ss_imgdiff: the broken images as A, B and mask (code 3), sizes that disagree, an empty mask, and
// bad or contradicting flags (code 2). It writes no file; nothing may appear in out/.
TEST_F(Hostile, ImgDiffRefusals) {
  cv::Mat mask(81, 81, CV_8UC1, cv::Scalar(0));
  cv::circle(mask, {40, 40}, 30, cv::Scalar(255), -1);
  const std::string a = dir.file("diff_a.png"), m = dir.file("diff_mask.png");  // 81 x 81 (sphere.png is the atlas's)
  ss::write_image(a, good.sphere);
  ss::write_image(m, mask);
  const std::string none = dir.file("out/nothing");  // stands for "no output": must not appear
  for (const auto& c : broken_images(dir, good)) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name, c.bytes);
    expect_refused(run(dir, {SS_IMGDIFF, path, a, "--mask", m}), c.name, none, dir, ss::exit_code::bad_input);
    expect_refused(run(dir, {SS_IMGDIFF, a, path, "--mask", m}), c.name, none, dir, ss::exit_code::bad_input);
    expect_refused(run(dir, {SS_IMGDIFF, a, a, "--mask", path}), c.name, none, dir, ss::exit_code::bad_input);
  }
  ss::write_image(dir.file("small.png"), cv::Mat(10, 12, CV_8UC3, cv::Scalar(1, 2, 3)));
  ss::write_image(dir.file("empty_mask.png"), cv::Mat(81, 81, CV_8UC1, cv::Scalar(0)));
  ss::write_image(dir.file("source8.png"), cv::Mat(81, 81, CV_8UC3, cv::Scalar(1, 2, 3)));
  const int U = ss::exit_code::usage, I = ss::exit_code::bad_input;
  const std::vector<ArgCase> cases = {
      {{a, dir.file("small.png"), "--mask", m}, "small.png", I},
      {{a, a, "--mask", dir.file("small.png")}, "small.png", I},
      {{a, a, "--mask", dir.file("empty_mask.png")}, "empty_mask.png", I},
      {{a, a, "--mask", m, "--source", dir.file("source8.png")}, "source8.png", I},
      {{a, a, "--mask", m, "--source", dir.file("small.png")}, "small.png", I},
      {{a, a}, "--mask", U},
      {{a, "--mask", m}, "B", U},
      {{a, a, "--mask", m, "--atlas", good.atlas}, "--atlas", U},
      {{a, a, "--mask", m, "--band", "-1"}, "band", U},
      {{a, a, "--mask", m, "--patch", "4"}, "patch", U},
      {{a, a, "--mask", m, "--tone_sigma", "nan"}, "sigma", U},
      {{a, a, "--mask", m, "--projections", "0"}, "projections", U},
      {{a, a, "--mask", m, "--seed", "-1"}, "--seed", U},
      {{a, a, "--mask", m, "--bogus"}, "--bogus", U},
  };
  expect_all_refused(dir, SS_IMGDIFF, cases, {none});
  EXPECT_TRUE(std::filesystem::is_empty(dir.file("out")));
  EXPECT_EQ(run(dir, {SS_IMGDIFF, a, a, "--mask", m}).code, 0);
}
#endif

}  // namespace
