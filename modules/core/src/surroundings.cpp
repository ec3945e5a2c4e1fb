#include "ss/core/surroundings.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "ss/core/check.hpp"

namespace ss {

namespace {

constexpr std::array<std::string_view, 6> kNames{"outline", "paper", "shadow", "table-edge", "backdrop", "marks"};

double number_in(std::string_view text, std::string_view field, std::string_view item) {
  const std::string s(text);
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v) || v < 0 || v > 360) {
    fail_arg(field, to_display(item), "FROM:TO=KIND, angles in degrees from 0 to 360");
  }
  return v;
}

}  // namespace

std::string_view to_string(RimKind k) {
  const auto i = static_cast<std::size_t>(k);
  return i < kNames.size() ? kNames[i] : "unknown";
}

RimKind parse_rim_kind(std::string_view s, std::string_view field) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == s) return static_cast<RimKind>(i);
  }
  fail_arg(field, to_display(s), "one of outline, paper, shadow, table-edge, backdrop, marks");
}

int Surroundings::sector_of(double angle_deg) const {
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0) a += 360.0;
  const int i = static_cast<int>(std::floor(a / sector_deg()));
  return std::clamp(i, 0, size() - 1);
}

int Surroundings::clean_count() const {
  if (!known()) return 0;
  return static_cast<int>(std::count_if(sectors.begin(), sectors.end(), [](const RimSector& s) { return is_clean(s.kind); }));
}

void Surroundings::check() const {
  check_arg(sectors.empty() || (sectors.size() >= 8 && sectors.size() <= 3600), "surroundings.sectors", sectors.size(),
            "none, or 8 to 3600 sectors");
  for (std::size_t i = 0; i < sectors.size(); ++i) {
    const RimSector& s = sectors[i];
    const std::string name = "surroundings.outline_px[" + std::to_string(i) + "]";
    check_arg(std::isfinite(s.outline_px) && s.outline_px >= 0 && s.outline_px <= 64, name, s.outline_px, "0 to 64 px");
    check_arg(s.kind == RimKind::Outline || s.outline_px == 0, name, s.outline_px,
              "0 where the kind is not outline");
  }
}

nlohmann::json to_json(const Surroundings& s) {
  nlohmann::json kinds = nlohmann::json::array(), widths = nlohmann::json::array();
  for (const RimSector& r : s.sectors) {
    kinds.push_back(std::string(to_string(r.kind)));
    widths.push_back(std::round(r.outline_px * 100) / 100);
  }
  return {{"sector_deg", s.known() ? s.sector_deg() : 0.0}, {"kind", kinds}, {"outline_px", widths}};
}

Surroundings surroundings_from_json(const nlohmann::json& j) {
  check_arg(j.is_object() && j.contains("kind") && j.contains("outline_px"), "surroundings",
            j.dump().substr(0, 40), "an object with \"kind\" and \"outline_px\" arrays");
  const auto& kinds = j["kind"];
  const auto& widths = j["outline_px"];
  check_arg(kinds.is_array() && widths.is_array() && kinds.size() == widths.size(), "surroundings.kind",
            kinds.dump().substr(0, 40), "two arrays of one entry per sector");
  Surroundings s;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    check_arg(kinds[i].is_string(), "surroundings.kind[" + std::to_string(i) + "]", kinds[i].dump(), "a kind name");
    check_arg(widths[i].is_number(), "surroundings.outline_px[" + std::to_string(i) + "]", widths[i].dump(), "a number");
    RimSector r;
    r.kind = parse_rim_kind(kinds[i].get<std::string>(), "surroundings.kind[" + std::to_string(i) + "]");
    r.outline_px = widths[i].get<double>();
    s.sectors.push_back(r);
  }
  if (j.contains("sector_deg") && s.known()) {
    check_arg(j["sector_deg"].is_number() && std::abs(j["sector_deg"].get<double>() - s.sector_deg()) < 1e-6,
              "surroundings.sector_deg", j["sector_deg"].dump(), "360 / the number of sectors");
  }
  s.check();
  return s;
}

void override_surroundings(Surroundings& s, std::string_view spec, int sectors, double default_outline_px,
                           std::string_view field) {
  check_arg(sectors >= 8 && sectors <= 3600, "sectors", sectors, "8 to 3600");
  if (!s.known()) s.sectors.assign(static_cast<std::size_t>(sectors), RimSector{});
  // The width an overridden outline takes where none was measured: the median of the measured ones.
  std::vector<double> measured;
  for (const RimSector& r : s.sectors) {
    if (r.kind == RimKind::Outline && r.outline_px > 0) measured.push_back(r.outline_px);
  }
  double width = default_outline_px;
  if (!measured.empty()) {
    std::nth_element(measured.begin(), measured.begin() + static_cast<std::ptrdiff_t>(measured.size() / 2), measured.end());
    width = measured[measured.size() / 2];
  }
  std::size_t at = 0;
  check_arg(!spec.empty(), field, spec, "FROM:TO=KIND[,FROM:TO=KIND...]");
  while (at <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', at), spec.size());
    const std::string_view item = spec.substr(at, end - at);
    const std::size_t colon = item.find(':'), equals = item.find('=');
    if (colon == std::string_view::npos || equals == std::string_view::npos || equals < colon) {
      fail_arg(field, to_display(item), "FROM:TO=KIND, angles in degrees from 0 to 360");
    }
    const double from = number_in(item.substr(0, colon), field, item);
    const double to = number_in(item.substr(colon + 1, equals - colon - 1), field, item);
    const RimKind kind = parse_rim_kind(item.substr(equals + 1), std::string(field) + " kind");
    double length = to - from;
    if (length <= 0) length += 360.0;
    if (from == to) fail_arg(field, to_display(item), "a range FROM:TO of two different angles");
    for (int i = 0; i < s.size(); ++i) {
      const double centre = (i + 0.5) * s.sector_deg();
      double offset = centre - from;
      if (offset < 0) offset += 360.0;
      if (offset >= length) continue;
      RimSector& r = s.sectors[static_cast<std::size_t>(i)];
      const double kept = r.kind == RimKind::Outline && r.outline_px > 0 ? r.outline_px : width;
      r.kind = kind;
      r.outline_px = kind == RimKind::Outline ? kept : 0.0;
    }
    at = end + 1;
  }
  s.check();
}

}  // namespace ss
