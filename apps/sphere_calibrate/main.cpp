// sphere_calibrate SCAN [--out atlas.json] [--size N] [--shape auto|circle|ellipse]
//                  [--hint cx,cy,r[,tol]] [--overlay overlay.png] [--no-refine]
// Finds the drawn sphere in a scan or photo, fits its outline and writes the atlas: the JSON named
// by --out and the PNG beside it (the same name, .png), then prints a summary line and a confidence
// line. The outputs are checked before any work. When no sphere is found, --overlay is still
// written: the candidates examined and why each was refused.
// Exit codes (ss/core/exit_codes.hpp): 0 ok, 1 other failure, 2 bad or contradicting flags (a
// --out not ending in .json, a missing output folder), 3 bad input file, 4 no sphere found or
// ambiguous, 5 interrupted (SIGINT/SIGTERM before the outputs are written: exits at once, leaving
// no output or temporary; once writing starts the signals wait until the files are complete). The
// command line is parsed by cli.cpp.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include <signal.h>
#include <unistd.h>

#include "cli.hpp"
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
  ::_exit(ss::exit_code::interrupted);
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);  // first thing: a signal at any later moment is handled
  std::signal(SIGTERM, on_signal);
  const auto parsed = ss::apps::parse_sphere_calibrate_args(argc, argv);
  if (!parsed.options) return ss::finish_parse("sphere_calibrate", parsed);
  const ss::apps::SphereCalibrateArgs& args = *parsed.options;
  const std::string &scan = args.scan, &out = args.out, &overlay = args.overlay;
  const ss::calib::CalibOptions& opt = args.calib;
  // Once writing starts the signals wait until the files are complete.
  auto block_signals = [] {
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigprocmask(SIG_BLOCK, &block, nullptr);
  };
  cv::Mat rgb;
  try {
    rgb = ss::load_rgb8(scan);
    ss::calib::CalibResult r = ss::calib::calibrate(rgb, opt);
    if (!args.surroundings.empty()) {  // a person's reading over the calibration's
      ss::override_surroundings(r.surroundings.surroundings, args.surroundings, 72, 2.5, "--surroundings");
      r.atlas.surroundings = r.surroundings.surroundings;
    }
    // The overlay, the atlas PNG and its JSON go out together or not at all.
    block_signals();
    if (!overlay.empty()) ss::write_image(overlay, ss::calib::draw_overlay(rgb, r));
    nlohmann::json extra = ss::calib::calibration_json(r, opt, scan);
    if (!args.surroundings.empty()) extra["surroundings_found"]["override"] = args.surroundings;
    ss::save_atlas(out, r.atlas, extra);
    const auto& e = r.ellipse;
    std::printf("%s: %s centre (%.2f, %.2f) axes %.2f x %.2f angle %.1f deg; initial centre (%.2f, %.2f); "
                "rms %.3f px, %d/%d inliers, %d iterations; atlas %s (%dx%d, radius %.0f); %d of %d sectors "
                "around the rim clean\n",
                scan.c_str(), r.fit.shape.c_str(), e.cx, e.cy, e.a, e.b, e.angle_deg, r.initial.cx, r.initial.cy,
                r.fit.rms_px, r.fit.inliers, r.fit.points, r.fit.iterations, out.c_str(), r.atlas.rgb.cols,
                r.atlas.rgb.rows, r.atlas.radius, r.atlas.surroundings.clean_count(), r.atlas.surroundings.size());
    std::printf("%s\n", r.confidence.line().c_str());
  } catch (const ss::calib::NoSphereError& e) {
    // The overlay shows what was examined and why each candidate was refused.
    if (!overlay.empty() && e.diagnosis()) {
      try {
        block_signals();
        ss::write_image(overlay, ss::calib::draw_failure_overlay(rgb, *e.diagnosis()));
      } catch (const std::exception& w) {
        return fail(ss::exit_code_for(w), w.what());
      }
    }
    return fail(ss::exit_code::nothing_found, scan + ": " + e.what());
  } catch (const std::exception& e) {
    return fail(ss::exit_code_for(e), e.what());
  }
  return 0;
}
