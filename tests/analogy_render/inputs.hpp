// What the analogy_render tests share: running the app, and inputs made in the test (a noisy
// shaded sphere as a plain image and as an atlas, an ellipsoid normal map and mask, a ball mesh).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <opencv2/core.hpp>

#include "ss/core/core.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/options.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::testing::analogy_render {

struct Outcome {
  int code;
  std::string err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline Outcome run(const TempDir& dir, const std::string& args) {
  const std::string err = dir.file("stderr.txt");
  const std::string cmd = std::string(ANALOGY_RENDER) + " " + args + " 2>" + err + " >/dev/null";
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// The image the app writes for a synthesis result with its defaults (--background paper, seed 0).
inline cv::Mat written(const ss::synth::Result& r, const ss::GBuffer& gb, const ss::StyleAtlas& atlas) {
  return ss::synth::compose(r, gb.mask, atlas, ss::synth::Background{});
}

// A noisy shaded sphere as a plain image (disc at 40, 40 radius 30 in an 81 x 81 image) and as an
// atlas JSON; an ellipsoid normal map and mask.
struct Inputs {
  std::string image, atlas, normals, mask;
  ss::StyleAtlas style;
  ss::GBuffer gb;
};

inline Inputs make_inputs(const TempDir& dir) {
  Inputs in;
  cv::Mat img(81, 81, CV_8UC3);
  ss::Rng rng(3);
  for (int y = 0; y < 81; ++y)
    for (int x = 0; x < 81; ++x) {
      const double nx = (x - 40) / 30.0, ny = -(y - 40) / 30.0, rr = nx * nx + ny * ny;
      const double shade = rr < 1 ? 60 + 160 * std::max(0.0, -0.4 * nx + 0.5 * ny + 0.77 * std::sqrt(1 - rr)) : 235;
      const auto v = static_cast<uchar>(std::clamp(shade + rng.uniform(-30, 30), 0.0, 255.0));
      img.at<cv::Vec3b>(y, x) = {v, static_cast<uchar>(v * 0.9), static_cast<uchar>(v * 0.8)};
    }
  in.image = dir.file("sphere.png");
  ss::write_image(in.image, img);
  in.style = ss::StyleAtlas::from_image(img, 40, 40, 30, 16, cv::Vec3b(235, 211, 188));
  in.atlas = dir.file("sphere.json");
  ss::save_atlas(in.atlas, in.style);
  cv::Mat normals(70, 90, CV_32FC3, cv::Scalar(0, 0, 0)), mask(70, 90, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < 70; ++y)
    for (int x = 0; x < 90; ++x) {
      const double X = (x - 45) / 32.0, Y = -(y - 35) / 22.0, rr = X * X + Y * Y;
      if (rr >= 1) continue;
      cv::Vec3d n(X / 32.0, Y / 22.0, std::sqrt(1 - rr) / 20.0);
      n /= cv::norm(n);
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(n);
      mask.at<uchar>(y, x) = 255;
    }
  ss::GBuffer gb = ss::gbuffer_from_normals(normals, mask, 10);
  in.normals = dir.file("normals.png");
  in.mask = dir.file("mask.png");
  ss::write_image(in.normals, ss::encode_normals(gb, CV_16U));
  ss::write_image(in.mask, mask);
  in.gb = ss::load_gbuffer(in.normals, in.mask, 10);  // what the app will see, after quantisation
  return in;
}

// An octahedron refined three times onto the unit sphere (scaled by sx, sy, sz), as OBJ text.
inline std::string icosphere_obj(double sx = 1, double sy = 1, double sz = 1) {
  std::vector<cv::Vec3d> v{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<cv::Vec3i> f{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int level = 0; level < 3; ++level) {
    std::vector<cv::Vec3i> g;
    for (const cv::Vec3i& t : f) {
      int m[3];
      for (int e = 0; e < 3; ++e) {
        v.push_back(cv::normalize(v[t[e]] + v[t[(e + 1) % 3]]));
        m[e] = int(v.size()) - 1;
      }
      g.push_back({t[0], m[0], m[2]});
      g.push_back({m[0], t[1], m[1]});
      g.push_back({m[2], m[1], t[2]});
      g.push_back({m[0], m[1], m[2]});
    }
    f = g;
  }
  std::ostringstream os;
  for (const auto& p : v) os << "v " << sx * p[0] << " " << sy * p[1] << " " << sz * p[2] << "\n";
  for (const auto& t : f) os << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return os.str();
}


}  // namespace ss::testing::analogy_render
