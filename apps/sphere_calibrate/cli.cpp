#include "cli.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <CLI/CLI.hpp>

#include "ss/apps/command_line.hpp"

namespace ss::apps {

ss::calib::Hint parse_hint(const std::string& s) {
  ss::calib::Hint h;
  char c1 = 0, c2 = 0;
  std::istringstream is(s);
  if (!(is >> h.cx >> c1 >> h.cy >> c2 >> h.r) || c1 != ',' || c2 != ',' || !is.eof()) {
    ss::fail_arg("hint", ss::to_display(s), "cx,cy,r in scan pixels, e.g. 250,240,180");
  }
  return h;
}

ss::ParsedArgs<SphereCalibrateArgs> parse_sphere_calibrate_args(int argc, const char* const* argv) {
  SphereCalibrateArgs a;
  CLI::App app{"Find the drawn sphere in a scan or photo, fit its outline and write a style atlas."};
  app.footer(ss::kExitCodesHelp);
  std::string shape = "auto", hint;
  ss::calib::CalibOptions& opt = a.calib;
  bool no_refine = false;
  app.add_option("scan", a.scan, "the scanned or photographed drawing (PNG, JPEG, BMP)")->required();
  app.add_option("--out", a.out, "atlas JSON to write; its PNG goes beside it")->capture_default_str();
  app.add_option("--size", opt.size, "atlas disc diameter in px (the image is size + 2*margin + 1)")->capture_default_str();
  app.add_option("--shape", shape, "outline model: auto (an ellipse only when clearly needed), circle, ellipse")
      ->capture_default_str();
  app.add_option("--hint", hint, "rough disc cx,cy,r in scan px: resolves ambiguity");
  app.add_option("--overlay", a.overlay, "write the scan with the fitted outline and boundary points drawn on it");
  app.add_option("--margin", opt.margin, "atlas px kept beyond the rim (>= 14)")->capture_default_str();
  app.add_flag("--no-refine", no_refine, "skip the Ceres refinement: the OpenCV fit is final");
  return ss::apps::parse_command_line<SphereCalibrateArgs>(app, argc, argv, [&] {
    // CLI11 takes "" as given; an empty path is a usage error here, not a file to fail on later
    // (the fuzzer's input is kept in fuzz/regressions/sphere_calibrate_args/).
    if (a.scan.empty()) throw ss::UsageError("scan: an empty path; expected the scanned drawing");
    if (a.out.empty()) throw ss::UsageError("--out: an empty path; expected the atlas JSON to write");
    opt.shape = ss::calib::parse_shape(shape);
    if (!hint.empty()) opt.hint = parse_hint(hint);
    opt.refine = !no_refine;
    opt.check();
    if (!a.overlay.empty() && a.overlay == a.out) throw ss::UsageError("--overlay and --out name the same file '" + a.out + "'");
    return std::move(a);
  });
}

}  // namespace ss::apps
