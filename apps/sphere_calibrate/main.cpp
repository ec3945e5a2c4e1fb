// sphere_calibrate SCAN [--out atlas.json] [--size N] [--shape auto|circle|ellipse]
//                  [--hint cx,cy,r] [--overlay overlay.png] [--no-refine]
// Finds the drawn sphere in a scan or photo, fits its outline and writes the atlas (JSON + PNG).
// Exit codes: 0 ok, 1 other failure, 2 usage or bad flags, 3 bad input file, 4 no sphere found or
// ambiguous, 5 interrupted (SIGINT/SIGTERM before the outputs are written: exits at once, leaving no
// output or temporary; once writing starts the signals wait until the files are complete).
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "ss/calib/calib.hpp"
#include "ss/core/core.hpp"

namespace {

int fail(int code, const std::string& msg) {
  std::cerr << "sphere_calibrate: " << msg << "\n";
  return code;
}

extern "C" void on_signal(int) {
  // Async-signal-safe: unlink() over a fixed table, write(), _exit().
  ss::remove_pending_temporaries_from_signal_handler();
  static const char msg[] = "sphere_calibrate: interrupted\n";
  [[maybe_unused]] const auto n = ::write(ss::stderr_fd_for_signal_handler(), msg, sizeof msg - 1);
  ::_exit(5);
}

ss::calib::Hint parse_hint(const std::string& s) {
  ss::calib::Hint h;
  char c1 = 0, c2 = 0;
  std::istringstream is(s);
  if (!(is >> h.cx >> c1 >> h.cy >> c2 >> h.r) || c1 != ',' || c2 != ',' || !is.eof()) {
    ss::fail_arg("hint", ss::to_display(s), "cx,cy,r in scan pixels, e.g. 250,240,180");
  }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);  // first thing: a signal at any later moment is handled
  std::signal(SIGTERM, on_signal);
  CLI::App app{"Find the drawn sphere in a scan or photo, fit its outline and write a style atlas."};
  std::string scan, out = "atlas.json", shape = "auto", hint, overlay;
  ss::calib::CalibOptions opt;
  bool no_refine = false;
  app.add_option("scan", scan, "the scanned or photographed drawing (PNG, JPEG, BMP)")->required();
  app.add_option("--out", out, "atlas JSON to write; its PNG goes beside it")->capture_default_str();
  app.add_option("--size", opt.size, "atlas disc diameter in px (the image is size + 2*margin + 1)")->capture_default_str();
  app.add_option("--shape", shape, "outline model: auto (an ellipse only when clearly needed), circle, ellipse")
      ->capture_default_str();
  app.add_option("--hint", hint, "rough disc cx,cy,r in scan px: resolves ambiguity");
  app.add_option("--overlay", overlay, "write the scan with the fitted outline and boundary points drawn on it");
  app.add_option("--margin", opt.margin, "atlas px kept beyond the rim (>= 14)")->capture_default_str();
  app.add_flag("--no-refine", no_refine, "skip the Ceres refinement: the OpenCV fit is final");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(2, e.what());
  }
  try {
    opt.shape = ss::calib::parse_shape(shape);
    if (!hint.empty()) opt.hint = parse_hint(hint);
    opt.refine = !no_refine;
    opt.check();
  } catch (const std::invalid_argument& e) {
    return fail(2, e.what());
  }
  try {
    const cv::Mat rgb = ss::load_rgb8(scan);
    const ss::calib::CalibResult r = ss::calib::calibrate(rgb, opt);
    // The overlay, the atlas PNG and its JSON go out together or not at all.
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigprocmask(SIG_BLOCK, &block, nullptr);
    if (!overlay.empty()) ss::write_image(overlay, ss::calib::draw_overlay(rgb, r));
    ss::save_atlas(out, r.atlas, ss::calib::calibration_json(r, opt, scan));
    const auto& e = r.ellipse;
    std::printf("%s: %s centre (%.2f, %.2f) axes %.2f x %.2f angle %.1f deg; initial centre (%.2f, %.2f); "
                "rms %.3f px, %d/%d inliers, %d iterations; atlas %s (%dx%d, radius %.0f)\n",
                scan.c_str(), r.fit.shape.c_str(), e.cx, e.cy, e.a, e.b, e.angle_deg, r.initial.cx, r.initial.cy,
                r.fit.rms_px, r.fit.inliers, r.fit.points, r.fit.iterations, out.c_str(), r.atlas.rgb.cols,
                r.atlas.rgb.rows, r.atlas.radius);
  } catch (const ss::calib::NoSphereError& e) {
    return fail(4, scan + ": " + e.what());
  } catch (const ss::InputError& e) {
    return fail(3, e.what());
  } catch (const std::invalid_argument& e) {
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}
