// The harness of the hostile-input tests: running the real programs with a time limit, the promise
// a refusal keeps (expect_refused), hand-broken PNG headers, the good inputs the corpus breaks, and
// the broken images and meshes more than one program is given.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "ss/core/core.hpp"
#include "ss_testing/gltf_writer.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::testing::hostile {


using ss::testing::TempDir;
using Clock = std::chrono::steady_clock;

struct Outcome {
  bool exited = false;  // a normal exit (not a signal, not killed for hanging)
  int code = -1;
  int signal = 0;
  std::string err;
  double seconds = 0;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline pid_t spawn(const std::vector<std::string>& argv, const std::string& err_path) {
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
inline Outcome wait_for(pid_t pid, const std::string& err_path, double limit, Clock::time_point t0) {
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

inline Outcome run(const TempDir& dir, const std::vector<std::string>& argv, double limit = 300) {
  const std::string err = dir.file("stderr.txt");
  const auto t0 = Clock::now();
  return wait_for(spawn(argv, err), err, limit, t0);
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

inline std::string base_name(const std::string& p) { return std::filesystem::path(p).filename().string(); }

// The promise for a refused input: one line naming `names`, code 1..127 (or exactly `code`), no
// output and no temporaries.
inline void expect_refused(const Outcome& o, const std::string& names, const std::string& out, [[maybe_unused]] const TempDir& dir,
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
inline void expect_clean(const Outcome& o, const std::string& names, const std::string& out, const TempDir& dir) {
  if (o.exited && o.code == 0) {
    EXPECT_TRUE(std::filesystem::exists(out));
    EXPECT_EQ(ss::testing::count_temporaries(std::filesystem::path(out).parent_path()), 0);
  } else {
    expect_refused(o, names, out, dir);
  }
}

inline std::string bytes_of(const cv::Mat& m, const std::string& ext) {
  std::vector<unsigned char> buf;
  EXPECT_TRUE(cv::imencode(ext, m, buf));
  return {buf.begin(), buf.end()};
}

inline std::uint32_t crc32(const unsigned char* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

inline void put_be32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s[at + k] = static_cast<char>((v >> (24 - 8 * k)) & 0xff);
}

// A valid PNG whose IHDR now declares w x h (CRC fixed, so only the size is a lie).
inline std::string png_with_size(const std::string& png, std::uint32_t w, std::uint32_t h) {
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

inline Good make_good(const TempDir& dir) {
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

inline std::vector<std::string> render_args(const std::string& style, const std::string& normals, const std::string& out) {
  return {ANALOGY_RENDER, "--style", style, "--normals", normals, "--out", out, "--threads", "1"};
}

class Hostile : public ::testing::Test {
 protected:
  TempDir dir;
  Good good = make_good(dir);
  std::string out = dir.file("out/result.png");
  void SetUp() override { std::filesystem::create_directories(dir.file("out")); }
};

// Broken images, as the style (a plain image with --disc) and as the normal map.
struct FileCase {
  std::string name, bytes;
};

// Zero-byte, truncated and corrupted PNG, JPEG and EXR; huge, zero and lying declared sizes.
inline std::vector<FileCase> broken_images(const TempDir& dir, const Good& good) {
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

#ifdef SS_APP_HAS_MESH
// Empty meshes, no faces, lying face counts, OBJ indices out of range or negative, non-finite
// coordinates, a million degenerate faces, an unknown format; and the hostile glTF, FBX and COLLADA
// files of ss_testing/gltf_writer.hpp.
inline std::vector<FileCase> bad_meshes() {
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
#endif

}  // namespace ss::testing::hostile
