// beyond_eval: the coherent mode against the lit sphere (envmap), the paper preset and, with
// --full, full-flann Image Analogies, on the procedural styles with ground truth (synth README,
// "Beyond the paper"). Prints one table row per style and method, then the means.
//
//   beyond_eval [--shape sphere|ellipsoid|torus|capsule|blob | --mesh PATH] [--size 800] [--styles grain,hatching,...]
//               [--full] [--repeat N] [--dump DIR] [--bands] [--FIELD VALUE ...]
//
// --FIELD VALUE sets any field of the coherent run's options by its registry name (ss/synth/
// options.hpp: --tone_weight 0.3, --coherence off, --inner_contours off, ...), parsed as
// analogy_render parses it.
//
// Columns: tex = texture-statistics distance (band-pass energy, metrics texture_distance) to the
// truth in the object; gap = (tex_lit - tex) / (tex_lit - tex_floor), the floor being the style
// drawn again with seed 2; orient = gradient-orientation distance; tone = tone error / the lit
// sphere's; band = outline-band tone error (luminance, the band of the truth) and band texture
// distance; seam = source-map seam contrast in the object; ms = CPU time of the whole synthesize call.
//
// --mesh PATH (builds with modules/mesh and modules/render): the target is the mesh's normals and
// mask rendered by OSMesa at --size x --size, framed as analogy_render frames a mesh by default
// (ss::render::CameraOptions{}: azimuth 0, elevation 0, fov 30, fill 0.9; band = the synthesis band).
// The truth and the floor are the procedural styles drawn on that G-buffer (sp::draw).
//
// The last line, "SUMMARY target ... | method gap G tone T tonemax M ms C | ...", gives per method
// the mean gap, the mean and the largest tone/lit over the styles and the mean CPU ms (for grep).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/core/image.hpp"
#include "ss/metrics/compare.hpp"
#include "ss/metrics/source_map.hpp"
#include "ss/procedural/procedural.hpp"
#include "ss/synth/synth.hpp"
#ifdef SS_EVAL_ANALOGY
#include "ss/analogy/analogy.hpp"
#endif
#ifdef SS_EVAL_MESH
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"
#endif

namespace sp = ss::procedural;
namespace sm = ss::metrics;
namespace sy = ss::synth;

namespace {

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? std::nan("") : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Process CPU time of one call (the box is shared: wall time is noisy), ms.
template <class F>
sy::Result timed(F&& f, double& cpu_ms) {
  const std::clock_t c0 = std::clock();
  sy::Result r = f();
  cpu_ms = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return r;
}

struct Row {
  double tone6 = 0, tex = 0, orient = 0, tone = 0, band_tone = 0, band_tex = 0, seam = 0, ms = 0;
};

Row measure(const cv::Mat& out, const cv::Mat& truth, const ss::GBuffer& gb, const cv::Mat& source,
            const cv::Mat& domain, double ms) {
  const sm::Scores s = source.empty() ? sm::compare(out, truth, gb) : sm::compare(out, truth, gb, source, domain);
  Row r;
  r.tex = s.object.band_energy_distance;
  r.orient = s.object.orientation_distance;
  r.tone = s.object.tone_error;
  sm::ToneOptions t6;
  t6.sigma = 6;
  r.tone6 = sm::tone_error(out, truth, gb.mask, t6);
  r.band_tone = s.band.tone_error;
  r.band_tex = s.band.band_energy_distance;
  r.seam = s.object.source ? s.object.source->seam_contrast : std::nan("");
  r.ms = ms;
  return r;
}

void save(const std::string& dir, const std::string& name, const cv::Mat& rgb) {
  if (dir.empty()) return;
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::imwrite(dir + "/" + name + ".png", bgr);
}

// Side-by-side 3x crops of the same window of each image (for looking at texture and outline).
void save_crops(const std::string& dir, const std::string& name, const std::vector<cv::Mat>& imgs, cv::Rect r) {
  if (dir.empty()) return;
  std::vector<cv::Mat> parts;
  for (const cv::Mat& m : imgs) {
    cv::Mat c;
    cv::resize(m(r & cv::Rect(0, 0, m.cols, m.rows)), c, cv::Size(), 3, 3, cv::INTER_NEAREST);
    parts.push_back(c);
  }
  cv::Mat row;
  cv::hconcat(parts, row);
  save(dir, name, row);
}

// The options field named by a flag "--name", or null.
const ss::fields::Field<sy::Options>* coherent_field(const std::string& flag) {
  if (flag.rfind("--", 0) != 0) return nullptr;
  return ss::fields::find(sy::option_fields(), std::string_view(flag).substr(2));
}

}  // namespace

int main(int argc, char** argv) {
  sp::TargetOptions t;
  std::vector<std::string> styles{"grain", "hatching", "stipple", "watercolor", "outlined"};
  bool full = false, bands_out = false;
  int repeat = 1;
  std::map<std::string, double> cpu_paper, cpu_coh, cpu_ff;
  std::vector<double> stage_ratio;  // per style, median coherent / median paper synthesis + silhouette
  std::string dump, mesh_path;
  sy::Options co = sy::preset("coherent");
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--shape") {
      t.shape = sp::parse_shape(next());
      if (t.shape == sp::Shape::Torus) t.rotation = {60, 0, 20};
    } else if (a == "--size") {
      const int s = std::stoi(next());
      const double k = s / 800.0;
      t.width = t.height = s;
      t.radius *= k;
      t.minor_radius *= k;
      t.axes *= k;
    } else if (a == "--styles") {
      styles.clear();
      std::stringstream ss(next());
      for (std::string s; std::getline(ss, s, ',');) styles.push_back(s);
    } else if (a == "--repeat") {
      repeat = std::max(1, std::stoi(next()));
    } else if (a == "--full") {
      full = true;
    } else if (a == "--bands") {
      bands_out = true;
    } else if (a == "--mesh") {
      mesh_path = next();
    } else if (a == "--dump") {
      dump = next();
    } else if (const ss::fields::Field<sy::Options>* f = coherent_field(a)) {
      // Any field of the coherent run's options, by its name (ss/synth/options.hpp's registry).
      const std::string text = next();
      try {
        f->set(co, ss::fields::parse(f->kind, f->choices, text, a));
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
      }
    } else {
      std::fprintf(stderr, "unknown flag %s\n", a.c_str());
      return 2;
    }
  }
  try {
    co.check();  // each field's range, and what the coherent search refuses
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  ss::GBuffer gb;
  std::string target_name;
  if (mesh_path.empty()) {
    gb = sp::analytic_target(t);
    target_name = std::string(sp::to_string(t.shape));
  } else {
#ifdef SS_EVAL_MESH
    ss::render::CameraOptions cam;
    cam.width = cam.height = t.width;  // --size
    const ss::mesh::Mesh mesh = ss::mesh::load(mesh_path);
    ss::render::Renderer renderer;
    gb = renderer.render(mesh, cam, co.band);
    target_name = "mesh:" + mesh_path;
#else
    std::fprintf(stderr, "--mesh: this build has no modules/mesh and modules/render\n");
    return 2;
#endif
  }
  // The crops: the top of the object (its outline) and a window below and right of its centre.
  const cv::Rect bbox = cv::boundingRect(gb.mask);
  std::printf("target %s %dx%d, object %d px (bounding box %dx%d); coherent: tone_weight %g tone_sigma %g position_weight %g patch %d window %d passes %d coherence %d factor %g feedback %g r %d shift %g speed %g+%g tone_inset %g balance %g rim %g band_guide %g\n",
              target_name.c_str(), gb.mask.cols, gb.mask.rows, cv::countNonZero(gb.mask), bbox.width, bbox.height, co.tone_weight, co.tone_sigma,
              co.position_weight, co.patch, co.window, co.passes, co.coherence ? 1 : 0, co.coherence_factor, co.tone_feedback, co.feedback_radius, co.tone_shift, co.shift_speed, co.shift_speed_span, co.tone_inset, co.tone_balance, co.rim_anchor, co.band_guide);
  std::printf("%-11s %-10s %7s %6s %7s %6s %8s %8s %6s %8s\n", "style", "method", "tex", "gap", "orient", "tone",
              "bandtone", "bandtex", "seam", "ms");
  std::map<std::string, std::vector<double>> gaps, tones;
  std::map<std::string, std::vector<double>> seams, bands, msec;
  for (const std::string& name : styles) {
    sp::StyleOptions so = sp::default_options(sp::parse_style_kind(name));
    so.seed = 1;
    const ss::StyleAtlas atlas = sp::make_atlas(so);
    const cv::Mat domain = sm::atlas_domain(atlas);
    const cv::Mat truth = sp::draw(gb, so);
    sp::StyleOptions fo = so;
    fo.seed = 2;
    const cv::Mat floor_img = sp::draw(gb, fo);
    const Row fl = measure(floor_img, truth, gb, cv::Mat(), domain, 0);

    std::vector<std::pair<std::string, Row>> rows;
    sy::Options lo;
    lo.search = sy::Search::Envmap;
    const sy::Result lit = sy::synthesize(atlas, gb, lo);
    const Row lr = measure(lit.rgb, truth, gb, cv::Mat(), domain, lit.synthesis_ms);
    rows.emplace_back("lit", lr);
    rows.emplace_back("floor", fl);
    double cpu = 0;
    const sy::Options po = sy::preset("paper");
    // The paper preset and the coherent mode alternate `repeat` times; ms = median process CPU.
    std::vector<double> cpu_p, cpu_c, wall_p, wall_c, stage_p, stage_c;
    sy::Result pap, coh;
    // One untimed call of each first: the process's first calls pay its heap's page faults.
    pap = sy::synthesize(atlas, gb, po);
    coh = sy::synthesize(atlas, gb, co);
    for (int rep = 0; rep < repeat; ++rep) {
      auto w0 = std::chrono::steady_clock::now();
      pap = timed([&] { return sy::synthesize(atlas, gb, po); }, cpu);
      wall_p.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
      cpu_p.push_back(cpu);
      stage_p.push_back(pap.synthesis_ms + pap.silhouette_ms);
      w0 = std::chrono::steady_clock::now();
      coh = timed([&] { return sy::synthesize(atlas, gb, co); }, cpu);
      wall_c.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
      cpu_c.push_back(cpu);
      stage_c.push_back(coh.synthesis_ms + coh.silhouette_ms);
    }
    rows.emplace_back("paper", measure(pap.rgb, truth, gb, pap.source, domain, median(cpu_p)));
    rows.emplace_back("coherent", measure(coh.rgb, truth, gb, coh.source, domain, median(cpu_c)));
    std::printf("%s: median of %d, CPU ms paper %.1f coherent %.1f (x%.2f); wall ms paper %.1f coherent %.1f\n",
                name.c_str(), repeat, median(cpu_p), median(cpu_c), median(cpu_c) / median(cpu_p), median(wall_p),
                median(wall_c));
    std::printf("%s: synthesis + silhouette stages, median wall ms: paper %.1f coherent %.1f (x%.2f)\n", name.c_str(),
                median(stage_p), median(stage_c), median(stage_c) / median(stage_p));
    stage_ratio.push_back(median(stage_c) / median(stage_p));
    std::printf("%s: last run's stages, wall ms (init, synthesis, silhouette): paper %.1f %.1f %.1f, coherent %.1f %.1f %.1f\n",
                name.c_str(), pap.init_ms, pap.synthesis_ms, pap.silhouette_ms, coh.init_ms, coh.synthesis_ms,
                coh.silhouette_ms);
    cpu_paper[name] = median(cpu_p);
    cpu_coh[name] = median(cpu_c);
    save(dump, name + "_truth", truth);
    save(dump, name + "_floor", floor_img);
    save(dump, name + "_lit", lit.rgb);
    save(dump, name + "_paper", pap.rgb);
    save(dump, name + "_coherent", coh.rgb);
    const int cx = bbox.x + bbox.width / 2, cy = bbox.y + bbox.height / 2;
    save_crops(dump, name + "_crops_edge", {truth, lit.rgb, pap.rgb, coh.rgb},
               cv::Rect(cx - 60, std::max(0, bbox.y - 30), 120, 120));
    save_crops(dump, name + "_crops_mid", {truth, lit.rgb, pap.rgb, coh.rgb}, cv::Rect(cx + 20, cy + 20, 120, 120));
#ifdef SS_EVAL_ANALOGY
    if (full) {
      sy::Options fo2;
      fo2.search = sy::Search::FullFlann;
      const sy::Result ff = timed([&] { return ss::analogy::synthesize(atlas, gb, fo2, ss::analogy::Options{}); }, cpu);
      rows.emplace_back("full-flann", measure(ff.rgb, truth, gb, ff.source, domain, cpu));
      std::printf("%s: full-flann CPU ms %.0f = %.0fx coherent\n", name.c_str(), cpu, cpu / cpu_coh[name]);
      cpu_ff[name] = cpu;
      save(dump, name + "_fullflann", ff.rgb);
    }
#else
    (void)full;
#endif
    if (bands_out) {  // each method's band energies next to the truth's, per scale
      std::vector<std::pair<std::string, cv::Mat>> imgs{{"truth", truth}, {"floor", floor_img}, {"lit", lit.rgb},
                                                        {"paper", pap.rgb}, {"coherent", coh.rgb}};
      for (const auto& [m, img] : imgs) {
        sm::TextureOptions to;
        to.scales = 6;
        const sm::TextureStats ts = sm::texture_stats(img, gb.mask, to);
        std::printf("%-11s %-10s mean %.2f bands", name.c_str(), m.c_str(), cv::mean(ss::luminance(img), gb.mask)[0]);
        for (double e : ts.band_energy) std::printf(" %8.2f", e);
        std::printf("\n");
      }
    }
    for (const auto& [m, r] : rows) {
      const double gap = (lr.tex - r.tex) / (lr.tex - fl.tex);
      std::printf("%-11s %-10s %7.4f %6.3f %7.4f %6.3f %6.2f %6.2f %8.2f %8.4f %6.3f %8.1f\n", name.c_str(), m.c_str(), r.tex, gap,
                  r.orient, r.tone / lr.tone, r.tone, r.tone6, r.band_tone, r.band_tex, r.seam, r.ms);
      gaps[m].push_back(gap);
      tones[m].push_back(r.tone / lr.tone);
      seams[m].push_back(r.seam);
      bands[m].push_back(r.band_tone);
      msec[m].push_back(r.ms);
    }
    std::fflush(stdout);
  }
  double rp = 0, rf = 0;
  for (const auto& [n, c] : cpu_coh) {
    rp += c / cpu_paper[n];
    if (cpu_ff.count(n)) rf += cpu_ff[n] / c;
  }
  std::printf("CPU time: coherent / paper %.2f (mean over styles)", rp / cpu_coh.size());
  if (!cpu_ff.empty()) std::printf(", full-flann / coherent %.0f", rf / cpu_ff.size());
  std::printf("; synthesis + silhouette stages: coherent / paper %.2f (medians, mean over styles)\n", mean(stage_ratio));
  std::printf("mean over %zu styles:\n", styles.size());
  for (const auto& [m, g] : gaps) {
    std::printf("  %-10s gap %6.3f  tone/lit %6.3f  seam %6.3f  bandtone %6.2f\n", m.c_str(), mean(g), mean(tones[m]),
                mean(seams[m]), mean(bands[m]));
  }
  // One line for grep: per synthesis method, mean gap, mean and largest tone/lit, mean CPU ms.
  std::printf("SUMMARY target %s %dx%d styles %zu", target_name.c_str(), gb.mask.cols, gb.mask.rows, styles.size());
  for (const char* m : {"paper", "coherent", "full-flann"}) {
    if (!gaps.count(m)) continue;
    const std::vector<double>& tl = tones[m];
    std::printf(" | %s gap %.3f tone %.3f tonemax %.3f ms %.1f", m, mean(gaps[m]), mean(tl),
                *std::max_element(tl.begin(), tl.end()), mean(msec[m]));
  }
  std::printf("\n");
  return 0;
}
