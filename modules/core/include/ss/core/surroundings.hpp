// What lies around a drawn sphere, angle by angle: the band just outside the rim holds the
// drawing's outline, clean paper, or something that is not part of the sphere's drawing (its cast
// shadow, the table's edge, a backdrop, other marks). The silhouette pass copies the band around a
// model from the band around the sphere, so it reads only the clean angles (synth README).
//
// Angles are those of the rim normal on screen: degrees counter-clockwise from +x (right) with y
// up, so 90 is the top of the sphere and 270 its bottom (where a cast shadow usually lies). The
// circle is cut into `sectors.size()` equal sectors, sector i covering [i, i + 1) * 360 / size.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace ss {

// outline:    an ink ring drawn along the rim, then paper;
// paper:      the paper alone;
// shadow:     darker than the paper (a cast shadow or the sphere's own dark side seen against it);
// table-edge: a line or an edge between two regions crossing the band;
// backdrop:   a region of another colour than the paper (a coloured wall, a wash);
// marks:      anything else (hatching, strokes, stains).
// The first two are clean: the silhouette pass copies them.
enum class RimKind { Outline, Paper, Shadow, TableEdge, Backdrop, Marks };

std::string_view to_string(RimKind k);
// "outline", "paper", "shadow", "table-edge", "backdrop", "marks"; throws std::invalid_argument
// naming `field` otherwise.
RimKind parse_rim_kind(std::string_view s, std::string_view field = "kind");
inline bool is_clean(RimKind k) { return k == RimKind::Outline || k == RimKind::Paper; }

struct RimSector {
  RimKind kind = RimKind::Paper;
  double outline_px = 0;  // the ink ring's width across the rim, atlas px (0 unless kind is outline)
};

struct Surroundings {
  std::vector<RimSector> sectors;  // empty: not known, every angle is taken as clean

  bool known() const { return !sectors.empty(); }
  int size() const { return static_cast<int>(sectors.size()); }
  double sector_deg() const { return 360.0 / size(); }
  // The sector holding `angle_deg` (any finite angle; wrapped into [0, 360)).
  int sector_of(double angle_deg) const;
  // Whether sector i is clean (every sector is when nothing is known).
  bool clean(int i) const { return !known() || is_clean(sectors[static_cast<std::size_t>(i)].kind); }
  int clean_count() const;

  // Throws std::invalid_argument naming the field unless there are 0 or 8 to 3600 sectors and every
  // width is finite, in [0, 64] px, and 0 where the kind is not outline.
  void check() const;
};

// {"sector_deg": 5, "kind": ["outline", ...], "outline_px": [2.5, 0, ...]}: one entry per sector.
nlohmann::json to_json(const Surroundings& s);
// The inverse; throws std::invalid_argument naming the field for a malformed object.
Surroundings surroundings_from_json(const nlohmann::json& j);

// Overrides sectors from a person's reading: "FROM:TO=KIND[,FROM:TO=KIND...]", angles in degrees
// as above, counter-clockwise from FROM to TO (so "330:30=paper" crosses 0), each sector whose
// centre lies in the range taking KIND ("outline" keeps a measured width, else takes the median of
// the measured ones, else `default_outline_px`). Unknown surroundings become `sectors` sectors of
// paper first. Throws std::invalid_argument naming `field` and the bad item.
void override_surroundings(Surroundings& s, std::string_view spec, int sectors = 72,
                           double default_outline_px = 2.5, std::string_view field = "surroundings");

}  // namespace ss
