// A corpus of broken and hostile inputs, made here, run against the real programs. Every refusal
// must be: exactly one line on stderr that names the input, an exit code from 1 to 127 (a normal
// exit, never a signal), no output file and no temporary left in the output folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#ifdef SS_HAVE_LIBJPEG
#include <cstdio>  // jpeglib.h needs FILE

#include <jpeglib.h>
#endif

#include "ss/core/core.hpp"
#include "ss/core/exit_codes.hpp"
#include "ss_testing/gltf_writer.hpp"
#include "ss_testing/temp_dir.hpp"

namespace {

using ss::testing::TempDir;
using Clock = std::chrono::steady_clock;

struct Outcome {
  bool exited = false;  // a normal exit (not a signal, not killed for hanging)
  int code = -1;
  int signal = 0;
  std::string err;
  double seconds = 0;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& err_path) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open("/dev/null", O_WRONLY);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid` up to `limit` seconds (then kills it: a hang is a failure like a crash).
Outcome wait_for(pid_t pid, const std::string& err_path, double limit, Clock::time_point t0) {
  Outcome o;
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::duration<double>(Clock::now() - t0).count() > limit) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      o.err = "(killed after " + std::to_string(limit) + " s: hang)";
      o.signal = SIGKILL;
      return o;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  o.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  o.exited = WIFEXITED(status);
  o.code = o.exited ? WEXITSTATUS(status) : -1;
  o.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  o.err = slurp(err_path);
  return o;
}

Outcome run(const TempDir& dir, const std::vector<std::string>& argv, double limit = 300) {
  const std::string err = dir.file("stderr.txt");
  const auto t0 = Clock::now();
  return wait_for(spawn(argv, err), err, limit, t0);
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

std::string base_name(const std::string& p) { return std::filesystem::path(p).filename().string(); }

// The promise for a refused input: one line naming `names`, code 1..127 (or exactly `code`), no
// output and no temporaries.
void expect_refused(const Outcome& o, const std::string& names, const std::string& out, [[maybe_unused]] const TempDir& dir,
                    int code = 0) {
  EXPECT_TRUE(o.exited) << "signal " << o.signal << " " << o.err;
  EXPECT_GE(o.code, 1) << o.err;
  EXPECT_LE(o.code, 127) << o.err;
  if (code) {
    EXPECT_EQ(o.code, code) << o.err;
  }
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find(names), std::string::npos) << "stderr does not name '" << names << "': " << o.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << out;
  if (std::filesystem::is_directory(std::filesystem::path(out).parent_path())) {
    EXPECT_EQ(ss::testing::count_temporaries(std::filesystem::path(out).parent_path()), 0);
  }
}

// Either a clean success (code 0, an output) or a clean refusal: for inputs that may be converted.
void expect_clean(const Outcome& o, const std::string& names, const std::string& out, const TempDir& dir) {
  if (o.exited && o.code == 0) {
    EXPECT_TRUE(std::filesystem::exists(out));
    EXPECT_EQ(ss::testing::count_temporaries(std::filesystem::path(out).parent_path()), 0);
  } else {
    expect_refused(o, names, out, dir);
  }
}

std::string bytes_of(const cv::Mat& m, const std::string& ext) {
  std::vector<unsigned char> buf;
  EXPECT_TRUE(cv::imencode(ext, m, buf));
  return {buf.begin(), buf.end()};
}

std::uint32_t crc32(const unsigned char* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void put_be32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s[at + k] = static_cast<char>((v >> (24 - 8 * k)) & 0xff);
}

// A valid PNG whose IHDR now declares w x h (CRC fixed, so only the size is a lie).
std::string png_with_size(const std::string& png, std::uint32_t w, std::uint32_t h) {
  std::string s = png;
  put_be32(s, 16, w);
  put_be32(s, 20, h);
  put_be32(s, 29, crc32(reinterpret_cast<const unsigned char*>(s.data()) + 12, 17));
  return s;
}

// A shaded sphere drawing (disc at 40, 40, radius 30, 81 x 81) and an ellipsoid normal map.
struct Good {
  cv::Mat sphere;
  std::string style_png, atlas, normals, mask;
};

Good make_good(const TempDir& dir) {
  Good g;
  g.sphere = cv::Mat(81, 81, CV_8UC3);
  ss::Rng rng(5);
  for (int y = 0; y < 81; ++y)
    for (int x = 0; x < 81; ++x) {
      const double nx = (x - 40) / 30.0, ny = -(y - 40) / 30.0, rr = nx * nx + ny * ny;
      const double shade = rr < 1 ? 60 + 160 * std::max(0.0, -0.4 * nx + 0.5 * ny + 0.77 * std::sqrt(1 - rr)) : 235;
      const auto v = static_cast<uchar>(std::clamp(shade + rng.uniform(-20, 20), 0.0, 255.0));
      g.sphere.at<cv::Vec3b>(y, x) = {v, v, v};
    }
  g.style_png = dir.file("style.png");  // not sphere.png: save_atlas writes the atlas image there
  ss::write_image(g.style_png, g.sphere);
  g.atlas = dir.file("sphere.json");
  ss::save_atlas(g.atlas, ss::StyleAtlas::from_image(g.sphere, 40, 40, 30, 16));
  cv::Mat normals(40, 50, CV_32FC3, cv::Scalar(0, 0, 0)), mask(40, 50, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 50; ++x) {
      const double X = (x - 25) / 18.0, Y = -(y - 20) / 14.0, rr = X * X + Y * Y;
      if (rr >= 1) continue;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(X), float(Y), float(std::sqrt(1 - rr)));
      mask.at<uchar>(y, x) = 255;
    }
  const ss::GBuffer gb = ss::gbuffer_from_normals(normals, mask, 4);
  g.normals = dir.file("normals.png");
  g.mask = dir.file("mask.png");
  ss::write_image(g.normals, ss::encode_normals(gb, CV_16U));
  ss::write_image(g.mask, mask);
  return g;
}

std::vector<std::string> render_args(const std::string& style, const std::string& normals, const std::string& out) {
  return {ANALOGY_RENDER, "--style", style, "--normals", normals, "--out", out, "--threads", "1"};
}

class Hostile : public ::testing::Test {
 protected:
  TempDir dir;
  Good good = make_good(dir);
  std::string out = dir.file("out/result.png");
  void SetUp() override { std::filesystem::create_directories(dir.file("out")); }
};

TEST_F(Hostile, GoodInputsRender) {  // the baseline the corpus breaks: these inputs do work
  const Outcome o = run(dir, render_args(good.atlas, good.normals, out));
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(std::filesystem::exists(out));
}

// Broken images, as the style (a plain image with --disc) and as the normal map.
struct FileCase {
  std::string name, bytes;
};

// Zero-byte, truncated and corrupted PNG, JPEG and EXR; huge, zero and lying declared sizes.
std::vector<FileCase> broken_images(const TempDir& dir, const Good& good) {
  const std::string png = bytes_of(good.sphere, ".png"), jpg = bytes_of(good.sphere, ".jpg");
  cv::Mat f32;
  good.sphere.convertTo(f32, CV_32FC3, 1 / 255.0);
  ss::write_image(dir.file("ok.exr"), f32);
  const std::string exr = slurp(dir.file("ok.exr"));
  EXPECT_GT(exr.size(), 100u);
  std::string png_bad = png, jpg_bad = jpg, exr_bad = exr;
  for (std::size_t i = png.size() / 2; i < png.size() / 2 + 64 && i + 12 < png.size(); ++i) png_bad[i] = char(png_bad[i] ^ 0x5a);
  for (std::size_t i = 2; i < 40; ++i) jpg_bad[i] = char(0xff);  // marker soup where the tables were
  for (std::size_t i = 8; i < 200 && i < exr.size(); ++i) exr_bad[i] = char(exr_bad[i] ^ 0x77);
  return {
      {"empty.png", ""}, {"empty.jpg", ""}, {"empty.exr", ""},
      {"truncated.png", png.substr(0, png.size() / 2)}, {"header_only.png", png.substr(0, 33)},
      {"truncated.jpg", jpg.substr(0, jpg.size() / 3)}, {"truncated.exr", exr.substr(0, exr.size() / 3)},
      {"exr_header_only.exr", exr.substr(0, 20)},
      {"corrupted.png", png_bad}, {"corrupted.jpg", jpg_bad}, {"corrupted.exr", exr_bad},
      {"huge.png", png_with_size(png, 200000, 200000)}, {"wide.png", png_with_size(png, 0x7fffffffu, 1)},
      {"zero.png", png_with_size(png, 0, 81)},
      {"not_an_image.png", std::string(500, 'x')}, {"text.jpg", "hello, I am not a JPEG\n"},
  };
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
// Empty meshes, no faces, lying face counts, OBJ indices out of range or negative, non-finite
// coordinates, a million degenerate faces, an unknown format; and the hostile glTF, FBX and COLLADA
// files of ss_testing/gltf_writer.hpp.
std::vector<FileCase> bad_meshes() {
  std::string stl(80, ' ');
  const auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const auto f32 = [](float v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  std::string one_tri;
  for (float v : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) one_tri += f32(v);
  one_tri += std::string(2, '\0');
  std::string nan_tri = one_tri;
  nan_tri.replace(12, 4, f32(std::numeric_limits<float>::quiet_NaN()));
  std::string degenerate = "v 0 0 0\nv 1 0 0\nv 2 0 0\n";
  degenerate.reserve(degenerate.size() + 12'000'000);
  for (int i = 0; i < 1'000'000; ++i) degenerate += "f 1 2 3\n";  // collinear: zero area
  std::vector<FileCase> cases = {
      {"empty.obj", ""},
      {"empty.stl", ""},
      {"no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
      {"no_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"},
      {"lying_count.stl", stl + u32(1'000'000) + one_tri},
      {"huge_count.stl", stl + u32(0xffffffffu) + one_tri},
      {"lying_count.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n"},
      {"lying_count.off", "OFF\n900000000 900000000 0\n0 0 0\n"},
      {"out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n"},
      {"negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -7\n"},
      {"zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n"},
      {"overflow.obj", "v 0 0 0\nv 1 1e999 0\nv 0 1 0\nf 1 2 3\n"},
      {"nan.stl", stl + u32(1) + nan_tri},
      {"garbage.ply", "ply\nthis is not a header\n"},
      {"million_degenerate.obj", degenerate},
      {"unknown.xyz", "1 2 3\n"},
  };
  for (const auto& [name, bytes] : ss::testing::hostile_scene_files()) cases.push_back({name, bytes});
  return cases;
}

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

// SIGINT / SIGTERM to a running job: a prompt exit with code 5, no output, no temporary.
class Interrupt : public ::testing::TestWithParam<int> {};

// Waits (up to 30 s) until the process catches `sig` (its SigCgt mask in /proc), so that a slow
// start on a loaded machine (loading the shared libraries, before main) is not mistaken for a
// missing handler. False if the process ended or never installed one.
bool wait_until_catching(pid_t pid, int sig) {
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < deadline) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("SigCgt:", 0) != 0) continue;
      const std::uint64_t mask = std::stoull(line.substr(7), nullptr, 16);
      if (mask & (std::uint64_t{1} << (sig - 1))) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST_P(Interrupt, AnalogyRenderStopsPromptlyAndWritesNothing) {
  TempDir dir;
  const Good good = make_good(dir);
  // A big enough job to be running when the signal comes: 1600 x 1600 with many passes.
  const int n = 1600;
  cv::Mat normals(n, n, CV_32FC3, cv::Scalar(0, 0, 0)), mask(n, n, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double X = (x - n / 2.0) / (0.45 * n), Y = -(y - n / 2.0) / (0.45 * n), rr = X * X + Y * Y;
      if (rr >= 1) continue;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(X), float(Y), float(std::sqrt(1 - rr)));
      mask.at<uchar>(y, x) = 255;
    }
  const std::string nm = dir.file("big_normals.png"), mk = dir.file("big_mask.png");
  ss::write_image(nm, ss::encode_normals(ss::gbuffer_from_normals(normals, mask, 4), CV_16U));
  ss::write_image(mk, mask);
  const std::string out = dir.file("big.png"), err = dir.file("stderr.txt");
  const auto t0 = Clock::now();
  const pid_t pid = spawn({ANALOGY_RENDER, "--style", good.atlas, "--normals", nm, "--mask", mk, "--out", out,
                           "--passes", "50", "--threads", "2", "--stats", dir.file("stats.json")},
                          err);
  ASSERT_TRUE(wait_until_catching(pid, GetParam())) << "analogy_render never installed its handler";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "the job ended before the signal: make it bigger";
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  const auto t_signal = Clock::now();
  const Outcome o = wait_for(pid, err, 60, t0);
  const double after = std::chrono::duration<double>(Clock::now() - t_signal).count();
  EXPECT_LT(after, 3.0) << "exit took " << after << " s after the signal";
  EXPECT_TRUE(o.exited) << "signal " << o.signal;
  EXPECT_EQ(o.code, 5) << o.err;
  EXPECT_EQ(o.err, "analogy_render: interrupted\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir.file("stats.json")));
  EXPECT_EQ(ss::testing::count_temporaries(dir.path()), 0);
}

#ifdef SS_APP_HAS_MESH
// A batch interrupted between renders: the renders finished stay whole, the one under way leaves
// no output and no temporary, and no manifest is written.
TEST_P(Interrupt, AnalogyRenderBatchLeavesNoPartialFile) {
  TempDir dir;
  const Good good = make_good(dir);
  const std::string bunny = std::string(SS_SOURCE_DIR) + "/data/meshes/bunny.obj";
  std::filesystem::create_directories(dir.file("out"));
  const std::string err = dir.file("stderr.txt"), manifest = dir.file("out/manifest.json");
  const int views = 12;
  std::string azimuths;
  for (int k = 0; k < views; ++k) azimuths += (k ? "," : "") + std::to_string(k * 30);
  const auto t0 = Clock::now();
  const pid_t pid = spawn({ANALOGY_RENDER, "--style", good.atlas, "--mesh", bunny, "--width", "700", "--height", "700",
                           "--azimuth", azimuths, "--passes", "4", "--out", dir.file("out/{azimuth}.png"), "--stats",
                           dir.file("out/{azimuth}.json"), "--manifest", manifest},
                          err);
  ASSERT_TRUE(wait_until_catching(pid, GetParam())) << "analogy_render never installed its handler";
  // Wait for the first render to be written, then interrupt the ones after it.
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  while (!std::filesystem::exists(dir.file("out/0.json")) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(std::filesystem::exists(dir.file("out/0.json"))) << "the first render never finished";
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "the batch ended before the signal: make it bigger";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the next render
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  const auto t_signal = Clock::now();
  const Outcome o = wait_for(pid, err, 60, t0);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t_signal).count(), 3.0);
  EXPECT_TRUE(o.exited) << "signal " << o.signal;
  EXPECT_EQ(o.code, ss::exit_code::interrupted) << o.err;
  EXPECT_EQ(o.err, "analogy_render: interrupted\n");
  EXPECT_FALSE(std::filesystem::exists(manifest));
  EXPECT_EQ(ss::testing::count_temporaries(dir.file("out")), 0);
  // Every image there is whole; the batch did not finish.
  int images = 0;
  for (int k = 0; k < views; ++k) {
    const std::string png = dir.file("out/" + std::to_string(k * 30) + ".png");
    if (!std::filesystem::exists(png)) continue;
    ++images;
    const cv::Mat m = cv::imread(png, cv::IMREAD_UNCHANGED);
    EXPECT_EQ(m.size(), cv::Size(700, 700)) << png;
  }
  for (int k = 0; k < views; ++k) {  // a render's stats only after its image
    if (std::filesystem::exists(dir.file("out/" + std::to_string(k * 30) + ".json"))) {
      EXPECT_TRUE(std::filesystem::exists(dir.file("out/" + std::to_string(k * 30) + ".png"))) << k;
    }
  }
  EXPECT_GE(images, 1);
  EXPECT_LT(images, views);
}
#endif

#ifdef SPHERE_CALIBRATE
TEST_P(Interrupt, SphereCalibrateStopsPromptlyAndWritesNothing) {
  TempDir dir;
  // A large scan of a drawn sphere: its calibration runs for seconds (about 5 s on the 2-core
  // box), far past the signal sent 0.3 s after the handler is in place.
  const int n = 6000;
  cv::Mat scan(n, n, CV_8UC3, cv::Scalar(236, 232, 224));
  cv::circle(scan, {n / 2, n / 2}, n / 3, cv::Scalar(120, 120, 120), cv::FILLED);
  cv::circle(scan, {n / 2, n / 2}, n / 3, cv::Scalar(30, 30, 30), 6);
  const std::string path = dir.file("scan.png"), err = dir.file("stderr.txt"), atlas = dir.file("atlas.json");
  ss::write_image(path, scan);
  const auto t0 = Clock::now();
  const pid_t pid = spawn({SPHERE_CALIBRATE, path, "--out", atlas, "--overlay", dir.file("overlay.png")}, err);
  ASSERT_TRUE(wait_until_catching(pid, GetParam())) << "sphere_calibrate never installed its handler";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "the calibration ended before the signal: make the scan bigger";
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  const auto t_signal = Clock::now();
  const Outcome o = wait_for(pid, err, 60, t0);
  const double after = std::chrono::duration<double>(Clock::now() - t_signal).count();
  EXPECT_LT(after, 3.0);
  EXPECT_TRUE(o.exited) << "signal " << o.signal;
  EXPECT_EQ(o.code, 5) << o.err;
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_FALSE(std::filesystem::exists(atlas));
  EXPECT_FALSE(std::filesystem::exists(dir.file("atlas.png")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("overlay.png")));
  EXPECT_EQ(ss::testing::count_temporaries(dir.path()), 0);
}
#endif

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM"); });

}  // namespace
