// calib_measure_sets [--existing N] [--hard N] [--first K] [--jobs J] [--rows] [--only STYLE]:
// calibrates the seeded synthetic sets (calib/sets: the existing set, cases 0..N-1 of make_case,
// and the hard kinds, cases K..K+N-1 of make_hard_case) and prints, as markdown, the figures
// against the exact truth: found, centre error median and p90, the axes' median error and the rim's
// max-distance median, per style and mount, each set alone and both together; with --rows one line
// per case.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hard.hpp"
#include "ss/calib/calib.hpp"
#include "synthetic.hpp"

namespace {

using ss::calib::Ellipse;
namespace sets = ss::calib::sets;

struct Row {
  std::string set, style, mount, describe, error;
  bool found = false;
  double centre = 0, axes = 0, rim = 0, seconds = 0, implied = 0, support = 0, gap = 0, confidence = 0;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

void summary(const std::string& name, const std::vector<const Row*>& rows) {
  std::vector<double> c, a, r;
  int found = 0;
  for (const Row* row : rows) {
    if (!row->found) continue;
    ++found;
    c.push_back(row->centre);
    a.push_back(row->axes);
    r.push_back(row->rim);
  }
  std::printf("| %s | %d/%zu | %.3f | %.3f | %.3f | %.3f | %.3f |\n", name.c_str(), found, rows.size(), quantile(c, 0.5),
              quantile(c, 0.9), c.empty() ? NAN : *std::max_element(c.begin(), c.end()), 100 * quantile(a, 0.5), quantile(r, 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  int existing = 60, hard = 60, first = 0, jobs = 1;
  bool rows_wanted = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "calib_measure_sets: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--existing") existing = std::stoi(next());
    else if (a == "--hard") hard = std::stoi(next());
    else if (a == "--first") first = std::stoi(next());
    else if (a == "--jobs") jobs = std::max(1, std::stoi(next()));
    else if (a == "--only") only = next();
    else if (a == "--rows") rows_wanted = true;
    else {
      std::fprintf(stderr, "usage: calib_measure_sets [--existing N] [--hard N] [--first K] [--jobs J] [--rows] [--only STYLE]\n");
      return 2;
    }
  }
  std::vector<Row> rows(static_cast<std::size_t>(existing + hard));
  std::atomic<int> next_case{0};
  auto work = [&] {
    for (int k; (k = next_case++) < existing + hard;) {
      const bool is_hard = k >= existing;
      const auto seed = static_cast<std::uint64_t>(is_hard ? first + k - existing : k);
      const sets::SynthCase c = is_hard ? sets::make_hard_case(seed) : sets::make_case(seed);
      Row& row = rows[static_cast<std::size_t>(k)];
      row.set = is_hard ? "hard " + std::to_string(seed) : "existing " + std::to_string(seed);
      row.style = sets::to_string(c.style);
      row.mount = sets::to_string(c.mount);
      row.describe = c.describe();
      row.implied = c.implied_rim;
      if (!only.empty() && row.style != only) continue;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const auto r = ss::calib::calibrate(c.rgb);
        row.found = true;
        row.centre = std::hypot(r.ellipse.cx - c.truth.cx, r.ellipse.cy - c.truth.cy);
        row.axes = std::max(std::abs(r.ellipse.a - c.truth.a) / c.truth.a, std::abs(r.ellipse.b - c.truth.b) / c.truth.b);
        row.rim = ss::calib::max_radial_difference(c.truth, r.ellipse);
        row.support = r.confidence.support;
        row.gap = r.confidence.largest_gap_deg;
        row.confidence = r.confidence.value;
      } catch (const std::exception& e) {
        row.error = e.what();
      }
      row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (!only.empty()) {
    std::erase_if(rows, [&](const Row& r) { return r.style != only; });
  }
  if (rows_wanted) {
    std::printf("| case | describe | centre px | axes %% | rim max px | support | widest gap deg | confidence | s |\n|---|---|---|---|---|---|---|---|---|\n");
    for (const Row& r : rows) {
      if (r.found) {
        std::printf("| %s | %s | %.3f | %.3f | %.3f | %.2f | %.0f | %.2f | %.2f |\n", r.set.c_str(), r.describe.c_str(), r.centre, 100 * r.axes,
                    r.rim, r.support, r.gap, r.confidence, r.seconds);
      } else {
        std::printf("| %s | %s | not found: %s | | | | | | %.2f |\n", r.set.c_str(), r.describe.c_str(), r.error.c_str(), r.seconds);
      }
    }
    std::printf("\n");
  }
  std::printf("| cases | found | centre median px | centre p90 px | centre max px | axes median %% | rim max-distance median px |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::map<std::string, std::vector<const Row*>> by;
  std::vector<const Row*> all, ex, hd;
  for (const Row& r : rows) {
    all.push_back(&r);
    (r.set.rfind("hard", 0) == 0 ? hd : ex).push_back(&r);
    by[(r.set.rfind("hard", 0) == 0 ? "hard: " : "existing: ") + r.style].push_back(&r);
    by[(r.set.rfind("hard", 0) == 0 ? "hard: " : "existing: ") + r.mount].push_back(&r);
  }
  for (const auto& [name, v] : by) summary(name, v);
  if (!ex.empty()) summary("**existing set**", ex);
  if (!hd.empty()) summary("**hard kinds**", hd);
  if (!ex.empty() && !hd.empty()) summary("**both together**", all);
  return 0;
}
