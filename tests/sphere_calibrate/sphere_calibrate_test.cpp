// End-to-end tests of sphere_calibrate: the files it writes, its summary line, --overlay, --hint,
// and its exit codes (2 usage, 3 bad input, 4 no sphere / ambiguous) with nothing written on failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ss_testing/temp_dir.hpp"
#include "synthetic.hpp"

namespace {

namespace fs = std::filesystem;
using ss::testing::TempDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Outcome {
  int code;
  std::string out, err;
};

Outcome run(const TempDir& dir, const std::string& args) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = std::string(SPHERE_CALIBRATE) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

// A synthetic scan (seeded, known ellipse) written as PNG (BGR on disk).
std::string write_case(const TempDir& dir, std::uint64_t seed, ss::calib::Ellipse* truth = nullptr) {
  const auto c = ss::calib::sets::make_case(seed);
  cv::Mat bgr;
  cv::cvtColor(c.rgb, bgr, cv::COLOR_RGB2BGR);
  const std::string path = dir.file("scan" + std::to_string(seed) + ".png");
  cv::imwrite(path, bgr);
  if (truth) *truth = c.truth;
  return path;
}

// Plain paper, with or without two equal shaded discs (BGR).
std::string write_paper(const TempDir& dir, const std::string& name, bool two_spheres) {
  cv::Mat img(300, 440, CV_8UC3, cv::Scalar(225, 236, 242));
  if (two_spheres) {
    for (int cx : {110, 330}) {
      for (int r = 70; r > 0; --r) {  // concentric shading, darker outside
        const double s = 0.45 + 0.55 * (1.0 - double(r) / 70);
        cv::circle(img, {cx - (70 - r) / 4, 150 - (70 - r) / 4}, r, cv::Scalar(60 * s, 70 * s, 210 * s), cv::FILLED,
                   cv::LINE_AA);
      }
    }
  }
  const std::string path = dir.file(name);
  cv::imwrite(path, img);
  return path;
}

int count_files(const TempDir& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) n += e.path().filename() != "stdout.txt" &&
                                                                e.path().filename() != "stderr.txt";
  return n;
}

TEST(SphereCalibrate, WritesAtlasJsonAndPngAndSummaryAndConfidenceLines) {
  TempDir dir;
  ss::calib::Ellipse truth;
  const std::string scan = write_case(dir, 1, &truth);  // an ink outline
  const std::string atlas = dir.file("out/atlas.json");
  fs::create_directories(dir.file("out"));
  const Outcome r = run(dir, scan + " --out " + atlas + " --size 128 --overlay " + dir.file("overlay.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  // Two lines: the summary, then the confidence.
  ASSERT_FALSE(r.out.empty());
  const auto first_end = r.out.find('\n');
  ASSERT_NE(first_end, std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\n', first_end + 1), r.out.size() - 1) << r.out;
  EXPECT_NE(r.out.find("centre"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("inliers"), std::string::npos) << r.out;
  const std::string confidence_line = r.out.substr(first_end + 1, r.out.size() - first_end - 2);
  EXPECT_EQ(confidence_line.rfind("confidence ", 0), 0u) << confidence_line;

  const auto j = nlohmann::json::parse(slurp(atlas));
  EXPECT_EQ(j["atlas"]["image"].get<std::string>(), "atlas.png");
  EXPECT_NEAR(j["ellipse"]["cx"].get<double>(), truth.cx, 1.0);
  EXPECT_NEAR(j["ellipse"]["cy"].get<double>(), truth.cy, 1.0);
  EXPECT_NEAR(j["ellipse"]["a"].get<double>(), truth.a, 0.01 * truth.a);
  EXPECT_EQ(j["source"]["image"].get<std::string>(), scan);
  // The confidence, printed and in the JSON: an ink outline seen all round is high.
  EXPECT_EQ(j["confidence"]["summary"].get<std::string>(), confidence_line);
  EXPECT_EQ(j["confidence"]["level"].get<std::string>(), "high");
  EXPECT_GE(j["confidence"]["value"].get<double>(), 0.7);
  EXPECT_LE(j["confidence"]["value"].get<double>(), 1.0);
  EXPECT_EQ(j["fit"]["rim"].get<std::string>(), "edges");
  for (const char* k : {"rms_px", "inliers", "points", "iterations"}) EXPECT_TRUE(j["fit"][k].is_number()) << k;
  const cv::Mat png = cv::imread(dir.file("out/atlas.png"), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 128 + 2 * 16 + 1);
  EXPECT_EQ(png.rows, png.cols);
  EXPECT_EQ(png.channels(), 3);

  // The overlay: the scan's size, with the fitted outline drawn in green on the rim.
  const cv::Mat ov = cv::imread(dir.file("overlay.png"), cv::IMREAD_COLOR);
  const cv::Mat sc = cv::imread(scan, cv::IMREAD_COLOR);
  ASSERT_FALSE(ov.empty());
  EXPECT_EQ(ov.size(), sc.size());
  cv::Mat diff;
  cv::absdiff(ov, sc, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 500);  // something drawn
  const ss::calib::Ellipse fitted{j["ellipse"]["cx"].get<double>(), j["ellipse"]["cy"].get<double>(),
                                  j["ellipse"]["a"].get<double>(), j["ellipse"]["b"].get<double>(),
                                  j["ellipse"]["angle_deg"].get<double>()};
  int green = 0;
  for (int k = 0; k < 360; ++k) {
    const cv::Point2d p = fitted.point(k * M_PI / 180);
    const cv::Vec3b bgr = ov.at<cv::Vec3b>(int(std::lround(p.y)), int(std::lround(p.x)));
    green += bgr[1] > 150 && bgr[1] > bgr[2] + 60 && bgr[1] > bgr[0] + 60;
  }
  EXPECT_GT(green, 300) << "fitted outline not drawn where the JSON says";
}

TEST(SphereCalibrate, NoRefineAndShapeFlags) {
  TempDir dir;
  const std::string scan = write_case(dir, 0);
  Outcome r = run(dir, scan + " --out " + dir.file("a.json") + " --no-refine --shape circle");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(slurp(dir.file("a.json")));
  EXPECT_EQ(j["fit"]["iterations"].get<int>(), 0);
  EXPECT_EQ(j["fit"]["shape"].get<std::string>(), "circle");
  EXPECT_DOUBLE_EQ(j["ellipse"]["a"].get<double>(), j["ellipse"]["b"].get<double>());
  EXPECT_EQ(j["ellipse"], j["initial"]);
  r = run(dir, scan + " --out " + dir.file("b.json") + " --shape ellipse");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(slurp(dir.file("b.json")));
  EXPECT_EQ(j["fit"]["shape"].get<std::string>(), "ellipse");
  EXPECT_GT(j["fit"]["iterations"].get<int>(), 0);
}

TEST(SphereCalibrate, SameInputSameBytes) {
  TempDir dir;
  const std::string scan = write_case(dir, 7);
  ASSERT_EQ(run(dir, scan + " --out " + dir.file("a.json")).code, 0);
  ASSERT_EQ(run(dir, scan + " --out " + dir.file("b.json")).code, 0);
  EXPECT_EQ(slurp(dir.file("a.png")), slurp(dir.file("b.png")));
  auto ja = nlohmann::json::parse(slurp(dir.file("a.json"))), jb = nlohmann::json::parse(slurp(dir.file("b.json")));
  EXPECT_EQ(slurp(dir.file("a_paper.png")), slurp(dir.file("b_paper.png")));
  for (auto* j : {&ja, &jb}) {  // the PNGs' names differ by construction
    (*j)["atlas"].erase("image");
    (*j)["paper_sample"].erase("image");
  }
  EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(SphereCalibrate, UsageErrorsExit2AndWriteNothing) {
  TempDir dir;
  const std::string scan = write_case(dir, 1);
  const std::string out = " --out " + dir.file("atlas.json");
  for (const std::string& args : {std::string(""), scan + out + " --size 3", scan + out + " --shape oval",
                                 scan + out + " --hint 1,2", scan + out + " --hint a,b,c", scan + out + " --margin 5",
                                 scan + out + " --bogus"}) {
    const Outcome r = run(dir, args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("sphere_calibrate"), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir.file("atlas.json"))) << args;
  }
  EXPECT_EQ(count_files(dir), 1);  // just the scan
}

TEST(SphereCalibrate, BadInputExit3AndWriteNothing) {
  TempDir dir;
  const std::string junk = dir.write("junk.png", "this is not a PNG");
  for (const std::string& in : {dir.file("missing.png"), junk}) {
    const Outcome r = run(dir, in + " --out " + dir.file("atlas.json") + " --overlay " + dir.file("ov.png"));
    EXPECT_EQ(r.code, 3) << in << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_FALSE(fs::exists(dir.file("atlas.json")));
    EXPECT_FALSE(fs::exists(dir.file("ov.png")));
  }
}

TEST(SphereCalibrate, NoSphereAndAmbiguousExit4AndHintResolves) {
  TempDir dir;
  const std::string blank = write_paper(dir, "blank.png", false);
  const std::string two = write_paper(dir, "two.png", true);
  const std::string out = " --out " + dir.file("atlas.json") + " --overlay " + dir.file("ov.png");
  Outcome r = run(dir, blank + out);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("no sphere"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = run(dir, two + out);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("ambiguous"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("atlas.json")));
  EXPECT_FALSE(fs::exists(dir.file("atlas.png")));
  // The overlay is written on failure too: the scan with the candidates, the legend below it.
  const cv::Mat ov = cv::imread(dir.file("ov.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(ov.empty());
  EXPECT_EQ(ov.cols, 440);
  EXPECT_GT(ov.rows, 300);

  r = run(dir, two + out + " --hint 335,150,65");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir.file("atlas.json")));
  EXPECT_NEAR(j["ellipse"]["cx"].get<double>(), 330, 1.0);
  EXPECT_NEAR(j["ellipse"]["cy"].get<double>(), 150, 1.0);
  EXPECT_NEAR(j["ellipse"]["a"].get<double>(), 70, 1.5);
  // A hint with a tolerance: taken within it, refused beyond it, recorded in the JSON.
  r = run(dir, two + out + " --hint 333,151,68,6");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto jt = nlohmann::json::parse(slurp(dir.file("atlas.json")));
  EXPECT_NEAR(jt["ellipse"]["cx"].get<double>(), 330, 1.0);
  EXPECT_EQ(jt["calibration"]["hint_tolerance_px"].get<double>(), 6.0);
  r = run(dir, two + out + " --hint 300,150,70,5");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("tolerance"), std::string::npos) << r.err;
  EXPECT_EQ(run(dir, two + out + " --hint 330,150,70,x").code, 2);
}

// A lone colour swatch and uniform noise: "no sphere" (code 4, nothing written); the swatch is
// taken when a hint points at it.
TEST(SphereCalibrate, SwatchAndNoiseExit4UnlessHinted) {
  TempDir dir;
  cv::Mat swatch(300, 440, CV_8UC3, cv::Scalar(225, 236, 242));
  cv::rectangle(swatch, cv::Rect(180, 120, 80, 56), cv::Scalar(40, 140, 200), cv::FILLED);
  cv::Mat noise(240, 320, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(256));  // OpenCV's default seed: same bytes every run
  cv::imwrite(dir.file("swatch.png"), swatch);
  cv::imwrite(dir.file("noise.png"), noise);
  const std::string out = " --out " + dir.file("atlas.json");
  for (const std::string name : {"swatch.png", "noise.png"}) {
    SCOPED_TRACE(name);
    const Outcome r = run(dir, dir.file(name) + out);
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("no sphere"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("atlas.json")));
  }
  const Outcome r = run(dir, dir.file("swatch.png") + out + " --hint 219.5,147.5,40");
  ASSERT_EQ(r.code, 0) << r.err;
  // The fit is the swatch's (x 179.5..259.5, y 119.5..175.5 to the pixels' edges): its centre
  // inside it, within half the hinted radius of the hint, its size between the swatch's half
  // height and half diagonal, and its width the swatch's (the rim points lie on its short sides).
  const auto e = nlohmann::json::parse(slurp(dir.file("atlas.json")))["ellipse"];
  const double cx = e["cx"], cy = e["cy"], a = e["a"], b = e["b"], th = e["angle_deg"].get<double>() * M_PI / 180;
  EXPECT_GT(cx, 179.5) << e.dump();
  EXPECT_LT(cx, 259.5) << e.dump();
  EXPECT_GT(cy, 119.5) << e.dump();
  EXPECT_LT(cy, 175.5) << e.dump();
  EXPECT_LT(std::hypot(cx - 219.5, cy - 147.5), 20.0) << e.dump();
  EXPECT_GT(0.5 * (a + b), 28.0) << e.dump();
  EXPECT_LT(0.5 * (a + b), std::hypot(40.0, 28.0)) << e.dump();
  const double half_width = std::hypot(a * std::cos(th), b * std::sin(th));
  EXPECT_NEAR(cx - half_width, 179.5, 3.0) << e.dump();
  EXPECT_NEAR(cx + half_width, 259.5, 3.0) << e.dump();
}

// --out names the atlas JSON: anything not ending in .json is refused (code 2) with nothing
// written, the PNG goes beside it, and every output is checked before the calibration starts.
TEST(SphereCalibrate, OutMustBeJsonAndOutputsAreCheckedBeforeAnyWork) {
  TempDir dir;
  const std::string scan = write_case(dir, 1);
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {scan + " --out " + dir.file("s.png"), "--out '" + dir.file("s.png") + "': extension '.png': expected .json"},
      {scan + " --out " + dir.file("s"), "--out '" + dir.file("s") + "': extension '': expected .json"},
      {scan + " --out " + dir.file("no/s.json"), "--out '" + dir.file("no/s.json") + "': folder '" + dir.file("no") + "' does not exist"},
      {scan + " --out " + dir.file("a.json") + " --overlay " + dir.file("no/o.png"), "--overlay '"},
      {scan + " --out " + dir.file("a.json") + " --overlay " + dir.file("o.tiff"), "--overlay '" + dir.file("o.tiff") + "': extension"},
      {scan + " --out " + dir.file("a.json") + " --overlay " + dir.file("a.png"), "--out (its PNG) '" + dir.file("a.png") + "': names a file --overlay also writes"},
      {scan + " --out " + dir.file("scan1.json"), "--out (its PNG) '" + scan + "': names the file SCAN reads"},
      {dir.file("missing.png") + " --out " + dir.file("s.png"), "--out '"},  // the output first: no read tried
      {scan + " --out ''", "--out: an empty path"},
  };
  for (const Case& c : cases) {
    const Outcome r = run(dir, c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("sphere_calibrate: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << "no calibration before the refusal: " << r.out;
  }
  EXPECT_EQ(count_files(dir), 1);  // just the scan: nothing written
  // The atlas image beside the JSON, named after it.
  const Outcome ok = run(dir, scan + " --out " + dir.file("style.json"));
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("style.json")))["atlas"]["image"], "style.png");
  EXPECT_TRUE(fs::exists(dir.file("style.png")));
}

TEST(SphereCalibrate, HelpVersionAndTheNearestFlag) {
  TempDir dir;
  Outcome r = run(dir, "--help");
  EXPECT_EQ(r.code, 0);
  for (const char* part : {"\nInput:\n", "\nOutput:\n", "\nExamples:\n  sphere_calibrate ", "--no-refine",
                           "Exit codes: 0 ok, 1 other failure, 2 bad or contradicting flags, 3 bad input file, 4 nothing found"}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << part;
  }
  r = run(dir, "--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, std::string("sphere_calibrate ") + SS_PROJECT_VERSION + " (stylespheres)\n");
  const std::string scan = write_case(dir, 1);
  r = run(dir, scan + " --out " + dir.file("a.json") + " --no-refin");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sphere_calibrate: unknown flag --no-refin: did you mean --no-refine? (see --help)\n");
  r = run(dir, scan + " --out " + dir.file("a.json") + " --no_refine --size 96");  // the snake_case spelling
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("a.json")))["fit"]["iterations"], 0);
  r = run(dir, scan + " --out " + dir.file("b.json") + " --size big");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sphere_calibrate: --size = 'big': expected an integer\n");
}

}  // namespace
