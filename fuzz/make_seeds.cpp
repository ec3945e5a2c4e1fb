// Writes the fuzzers' starting corpus (small valid inputs of every kind) into the given folder:
// <out>/image_loader/*.{png,jpg,bmp,exr} and <out>/atlas_reader/*.json; for each app's argument
// parser, <out>/<app>_args/* (NUL-separated command lines) and <out>/<app>_args.dict (libFuzzer
// dictionary of the flags its --help lists). Generated, not committed.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/image_io.hpp"
#if SS_FUZZ_HAVE_ANALOGY_RENDER
#include "../apps/analogy_render/cli.hpp"
#endif
#if SS_FUZZ_HAVE_SPHERE_CALIBRATE
#include "../apps/sphere_calibrate/cli.hpp"
#endif
#if SS_FUZZ_HAVE_MAKE_STYLE
#include "../apps/make_style/cli.hpp"
#endif
#if SS_FUZZ_HAVE_RENDER_GBUFFER
#include "../apps/render_gbuffer/cli.hpp"
#endif
#if SS_FUZZ_HAVE_SS_IMGDIFF
#include "../apps/ss_imgdiff/cli.hpp"
#endif

namespace {

namespace fs = std::filesystem;

// Seeds (command lines, one argument per vector element) and the dictionary from the help text.
template <class Parse>
void write_args(const fs::path& out, const std::string& target, Parse parse,
                const std::vector<std::vector<std::string>>& seeds) {
  fs::create_directories(out / target);
  const char* help_argv[] = {"app", "--help", nullptr};
  const std::string help = parse(2, help_argv).text;
  std::set<std::string> flags;
  const std::regex flag("--[A-Za-z0-9_-]+");
  for (auto it = std::sregex_iterator(help.begin(), help.end(), flag); it != std::sregex_iterator(); ++it) flags.insert(it->str());
  std::ofstream dict(out / (target + ".dict"));
  for (const auto& f : flags) dict << '"' << f << "\"\n";
  for (const char* v : {"0", "-1", "1e308", "nan", "inf", "3", "255,0,0", "1,2,3", "a.json", "x.png", "x.exr"})
    dict << '"' << v << "\"\n";
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    std::ofstream f(out / target / ("seed" + std::to_string(i)), std::ios::binary);
    for (std::size_t k = 0; k < seeds[i].size(); ++k) {
      if (k) f.put('\0');
      f << seeds[i][k];
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const fs::path out(argv[1]);
  fs::create_directories(out / "image_loader");
  fs::create_directories(out / "atlas_reader");
  cv::Mat rgb(6, 5, CV_8UC3);
  cv::randu(rgb, 0, 256);
  for (const char* ext : {".png", ".jpg", ".bmp"}) ss::write_image((out / "image_loader" / (std::string("rgb") + ext)).string(), rgb);
  ss::write_image((out / "image_loader" / "gray.png").string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(9)));
  ss::write_image((out / "image_loader" / "w16.png").string(), cv::Mat(3, 3, CV_16UC3, cv::Scalar(1000, 2, 65535)));
  ss::write_image((out / "image_loader" / "rgba.png").string(), cv::Mat(3, 3, CV_8UC4, cv::Scalar(1, 2, 3, 4)));
  ss::write_image((out / "image_loader" / "f.exr").string(), cv::Mat(3, 3, CV_32FC3, cv::Scalar(0.5, -1, 2)));
  cv::Mat img(48, 48, CV_8UC3, cv::Scalar(200, 190, 180));
  const ss::StyleAtlas atlas = ss::StyleAtlas::from_image(img, 23.5, 23.5, 12, 8);
  ss::save_atlas((out / "atlas_reader" / "a.json").string(), atlas, {}, "a.png");
  fs::remove(out / "atlas_reader" / "a.png");
#if SS_FUZZ_HAVE_ANALOGY_RENDER
  write_args(out, "analogy_render_args", ss::apps::parse_analogy_render_args,
             {{"--style", "s.json", "--normals", "n.png", "--mask", "m.png", "--out", "o.png"},
              {"--style", "s.png", "--disc", "10,10,5", "--normals", "n.exr", "--out", "o.exr", "--background", "#ff00aa",
               "--search", "envmap", "--window", "7", "--order", "interval", "--interval", "3"},
              {"--style", "s.json", "--mesh", "m.obj", "--out", "o.png", "--width", "64", "--height", "48", "--ortho",
               "--background", "transparent", "--stats", "s.json", "--allow-atlas-outside"},
              {"--style", "s.json", "--mesh", "a.obj", "--mesh", "b.obj", "--azimuth", "0,90", "--elevation", "-10,10",
               "--out", "{mesh}_{azimuth}_{elevation}.png", "--stats", "{index}.json", "--manifest", "m.json",
               "--weld", "--vertex-normals", "area", "--fill", "0.8"}});
#endif
#if SS_FUZZ_HAVE_SPHERE_CALIBRATE
  write_args(out, "sphere_calibrate_args", ss::apps::parse_sphere_calibrate_args,
             {{"scan.png"}, {"scan.jpg", "--out", "a.json", "--hint", "100,90,50", "--shape", "ellipse", "--no-refine"},
              {"scan.png", "--size", "128", "--margin", "16", "--overlay", "o.png"}});
#endif
#if SS_FUZZ_HAVE_MAKE_STYLE
  write_args(out, "make_style_args", ss::apps::parse_make_style_args,
             {{"--kind", "stipple", "--out", "s.json"},
              {"--from", "a.json", "--seed", "2", "--target-shape", "torus", "--radius", "60", "--minor_radius", "20", "--truth", "t.png"},
              {"--kind", "hatching", "--light", "1,2,3", "--paper", "1,2,3", "--hatch_spacing", "8", "--out", "h.json",
               "--shading", "toon", "--toon_levels", "4"}});
#endif
#if SS_FUZZ_HAVE_RENDER_GBUFFER
  write_args(out, "render_gbuffer_args", ss::apps::parse_render_gbuffer_args,
             {{"--mesh", "m.obj", "--out", "n.png"},
              {"--mesh", "m.stl", "--out", "n.png", "--mask-out", "k.png", "--depth", "d.exr", "--report", "r.json",
               "--weld", "--vertex-normals", "face", "--fov", "40", "--azimuth", "30"}});
#endif
#if SS_FUZZ_HAVE_SS_IMGDIFF
  write_args(out, "ss_imgdiff_args", ss::apps::parse_imgdiff_args,
             {{"a.png", "b.png", "--mask", "m.png"},
              {"a.png", "b.png", "--mask", "m.png", "--source", "s.png", "--atlas", "x.json", "--json", "--patch", "7"}});
#endif
  return 0;
}
