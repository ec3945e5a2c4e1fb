#include "cli.hpp"

#include <filesystem>
#include <sstream>

#include "ss/apps/command_line.hpp"
#include "ss/apps/outputs.hpp"

namespace ss::apps {

namespace {

AppInfo app_info() {
  AppInfo info;
  info.name = "sphere_calibrate";
  info.summary = "Find the drawn sphere in a scan or photo, fit its outline and write a style atlas (JSON + PNG).";
  info.usage = "sphere_calibrate SCAN [--out ATLAS.json] [--overlay OVERLAY.png] [flags]";
  info.exit_codes = {ss::exit_code::ok, ss::exit_code::failure, ss::exit_code::usage, ss::exit_code::bad_input,
                     ss::exit_code::nothing_found, ss::exit_code::interrupted};
  info.examples = {"sphere_calibrate drawing.jpg --out styles/drawing.json --overlay styles/drawing_overlay.png",
                   "sphere_calibrate scan.png --out atlas.json --hint 250,240,180 --shape ellipse --size 512"};
  return info;
}

}  // namespace

ss::calib::Hint parse_hint(const std::string& s) {
  ss::calib::Hint h;
  char c1 = 0, c2 = 0, c3 = 0;
  std::istringstream is(s);
  bool ok = static_cast<bool>(is >> h.cx >> c1 >> h.cy >> c2 >> h.r) && c1 == ',' && c2 == ',';
  if (ok && !is.eof()) ok = static_cast<bool>(is >> c3 >> h.tolerance) && c3 == ',' && h.tolerance > 0;
  if (!ok || !is.eof()) {
    ss::fail_arg("--hint", ss::to_display(s),
                 "cx,cy,r in scan pixels, e.g. 250,240,180, or cx,cy,r,tolerance with the tolerance in px, e.g. 250,240,180,6");
  }
  return h;
}

std::string atlas_image_path(const std::string& json) {
  return std::filesystem::path(json).replace_extension(".png").string();
}

std::string paper_image_path(const std::string& json) {
  const std::filesystem::path p(json);
  return (p.parent_path() / (p.stem().string() + "_paper.png")).string();
}

ss::ParsedArgs<SphereCalibrateArgs> parse_sphere_calibrate_args(int argc, const char* const* argv) {
  SphereCalibrateArgs a;
  CommandLine cli(app_info());
  std::string shape = "auto", hint;
  ss::calib::CalibOptions& opt = a.calib;
  bool no_refine = false;
  cli.group("Input");
  cli.positional("scan", a.scan, "the scanned or photographed drawing (PNG, JPEG, BMP)");
  cli.text("--hint", hint, "CX,CY,R[,TOL]",
           "rough disc in scan px: resolves an ambiguous scan; with TOL the rim is searched only within TOL px of it "
           "(centre and radius) and a fit beyond is refused");
  cli.group("Fit");
  cli.text("--shape", shape, "auto|circle|ellipse", "outline model: auto (an ellipse only when clearly needed), circle, ellipse",
           "auto");
  cli.flag("--no-refine", no_refine, "skip the Ceres refinement: the OpenCV fit is final");
  cli.group("Surroundings");
  cli.text("--surroundings", a.surroundings, "FROM:TO=KIND,...",
           "override what the band around the rim holds where the calibration read it wrong: degrees "
           "counter-clockwise from the right (90 = top, 270 = bottom), KIND outline, paper, shadow, table-edge, "
           "backdrop or marks (the overlay's ring shows the reading)");
  cli.group("Output");
  cli.output("--out", a.out, "ATLAS.json", "atlas JSON to write; its PNG (the same name, .png) goes beside it", {".json"});
  cli.output("--overlay", a.overlay, "OVERLAY.png",
             "the scan with the fitted outline and boundary points drawn on it; when no sphere is found, the candidates "
             "examined and why each was refused",
             {".png", ".jpg", ".jpeg", ".bmp"});
  cli.number("--size", opt.size, "atlas disc diameter, px (the image is size + 2 margin + 1)");
  cli.number("--margin", opt.margin, "atlas px kept beyond the rim (14 or more)");
  return cli.parse<SphereCalibrateArgs>(argc, argv, [&] {
    opt.shape = ss::calib::parse_shape(shape);
    if (!hint.empty()) opt.hint = parse_hint(hint);
    opt.refine = !no_refine;
    opt.check();
    // The atlas image is an output too: it must not be the scan or the overlay.
    if (!a.surroundings.empty()) {  // the spelling, checked before any work
      ss::Surroundings check;
      try {
        ss::override_surroundings(check, a.surroundings, 72, 2.5, "--surroundings");
      } catch (const std::invalid_argument& e) {
        throw ss::UsageError(e.what());
      }
    }
    a.atlas_image = atlas_image_path(a.out);
    a.paper_image = paper_image_path(a.out);
    check_distinct({{"--out", a.out}, {"--overlay", a.overlay}, {"--out (its PNG)", a.atlas_image},
                    {"--out (its paper sample)", a.paper_image}},
                   {{"SCAN", a.scan}});
    return std::move(a);
  });
}

}  // namespace ss::apps
