// The surroundings of a real drawing's sphere, drawn onto a procedural atlas: each layer is a
// transmittance multiplied into the drawing (as pigment over pigment), so the order of the layers
// does not matter and the outline's ink stays on top of a shadow.
#include "ss/procedural/surroundings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "noise.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"

namespace ss::procedural {

namespace {

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// A soft edge one px wide around a signed distance in px (positive inside).
double edge(double signed_px) { return std::clamp(signed_px + 0.5, 0.0, 1.0); }

}  // namespace

void SurroundOptions::check() const {
  check_arg(in(shadow, 0, 1), "shadow", shadow, "a darkness from 0 to 1");
  check_arg(std::isfinite(shadow_angle), "shadow_angle", shadow_angle, "a finite angle in degrees");
  check_arg(in(shadow_length, 0.05, 8), "shadow_length", shadow_length, "0.05 to 8 radii");
  check_arg(in(shadow_width, 0.05, 4), "shadow_width", shadow_width, "0.05 to 4 radii");
  check_arg(in(table_edge, 0, 1), "table_edge", table_edge, "a darkness from 0 to 1");
  check_arg(in(table_height, -1, 1), "table_height", table_height, "-1 to 1 radii");
  check_arg(in(table_edge_px, 0.5, 16), "table_edge_px", table_edge_px, "0.5 to 16 px");
  check_arg(in(backdrop, 0, 1), "backdrop", backdrop, "a strength from 0 to 1");
}

cv::Mat surroundings_coverage(cv::Size size, cv::Point2d center, double radius, const SurroundOptions& s) {
  s.check();
  check_arg(std::isfinite(radius) && radius >= 1, "radius", radius, "at least 1 px");
  const double a = s.shadow_angle * std::numbers::pi / 180;
  const cv::Point2d u(std::cos(a), -std::sin(a)), across(-u.y, u.x);  // image coordinates, y down
  const double half = 0.5 * s.shadow_length, middle = 0.6 + half;     // the shadow's ellipse, radii
  const double line = center.y - s.table_height * radius;             // the table's edge, image y
  cv::Mat cov(size, CV_32FC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < size.height; ++y) {
    auto* row = cov.ptr<cv::Vec3f>(y);
    for (int x = 0; x < size.width; ++x) {
      const cv::Point2d d(x - center.x, y - center.y);
      if (std::hypot(d.x, d.y) <= radius) continue;  // the sphere hides what lies behind it
      if (s.shadow > 0) {
        const double along = d.dot(u) / radius - middle, side = d.dot(across) / radius;
        const double e = std::hypot(along / half, side / s.shadow_width);  // 1 on the ellipse
        row[x][0] = static_cast<float>(edge((1 - e) * std::min(half, s.shadow_width) * radius / 2.0));
      }
      if (s.table_edge > 0) row[x][1] = static_cast<float>(edge(0.5 * s.table_edge_px - std::abs(y - line)));
      if (s.backdrop > 0) row[x][2] = static_cast<float>(edge(line - y));
    }
  }
  return cov;
}

Surroundings draw_surroundings(cv::Mat& rgb, const GBuffer& sphere, cv::Point2d center, double radius,
                               const StyleOptions& o, const SurroundOptions& s, int reach, int sectors) {
  o.check();
  check_image(rgb, "rgb", CV_8UC3);
  check_arg(rgb.size() == sphere.size() && !sphere.band_distance.empty(), "sphere", sphere.size(),
            "the image's size, with its band computed");
  check_arg(reach >= 1 && reach <= sphere.band, "reach", reach, "1 px to the sphere G-buffer's band");
  check_arg(sectors >= 8 && sectors <= 3600, "sectors", sectors, "8 to 3600");
  const cv::Mat cov = surroundings_coverage(rgb.size(), center, radius, s);
  const cv::Vec3d paper(o.paper[0], o.paper[1], o.paper[2]);
  cv::Vec3d ink_t, wash_t;  // transmittance of the ink and of the backdrop's colour over the paper
  for (int c = 0; c < 3; ++c) {
    ink_t[c] = std::min(1.0, o.ink[c] / std::max(1.0, paper[c]));
    wash_t[c] = std::min(1.0, s.backdrop_colour[c] / std::max(1.0, paper[c]));
  }
  // The shadow's darkness wanders a little, as a drawn one does.
  const std::uint64_t key = detail::mix64(o.seed ^ 0x5eed5ad0ull);
  // Per sector, the largest change each layer makes in the band.
  std::vector<cv::Vec3d> change(static_cast<std::size_t>(sectors), cv::Vec3d(0, 0, 0));
  const double sector_deg = 360.0 / sectors;
  for (int y = 0; y < rgb.rows; ++y) {
    auto* row = rgb.ptr<cv::Vec3b>(y);
    const auto* c = cov.ptr<cv::Vec3f>(y);
    const auto* m = sphere.mask.ptr<std::uint8_t>(y);
    const auto* bd = sphere.band_distance.ptr<float>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      if (m[x] || (c[x][0] == 0 && c[x][1] == 0 && c[x][2] == 0)) continue;
      const double wander = 0.85 + 0.3 * detail::value_noise(key, x / 7.0, y / 7.0);
      const double k[3] = {s.shadow * c[x][0] * std::min(1.0, wander), s.table_edge * c[x][1], s.backdrop * c[x][2]};
      const cv::Vec3d before(row[x][0], row[x][1], row[x][2]);
      cv::Vec3d after = before;
      cv::Vec3d by_layer;
      for (int l = 0; l < 3; ++l) {
        const cv::Vec3d& t = l == 2 ? wash_t : ink_t;
        cv::Vec3d layer;
        for (int ch = 0; ch < 3; ++ch) layer[ch] = 1.0 + (t[ch] - 1.0) * k[l];
        cv::Vec3d alone;
        for (int ch = 0; ch < 3; ++ch) {
          alone[ch] = before[ch] * layer[ch];
          after[ch] *= layer[ch];
        }
        by_layer[l] = cv::norm(alone - before, cv::NORM_INF);
      }
      for (int ch = 0; ch < 3; ++ch) row[x][ch] = cv::saturate_cast<std::uint8_t>(after[ch]);
      if (bd[x] > reach) continue;
      double angle = std::atan2(-(y - center.y), x - center.x) * 180 / std::numbers::pi;
      if (angle < 0) angle += 360;
      const int i = std::min(sectors - 1, static_cast<int>(angle / sector_deg));
      for (int l = 0; l < 3; ++l) change[static_cast<std::size_t>(i)][l] = std::max(change[static_cast<std::size_t>(i)][l], by_layer[l]);
    }
  }
  Surroundings out;
  const RimKind layers[3] = {RimKind::Shadow, RimKind::TableEdge, RimKind::Backdrop};
  for (const cv::Vec3d& ch : change) {
    RimSector r;
    int most = 0;
    for (int l = 1; l < 3; ++l) {
      if (ch[l] > ch[most]) most = l;
    }
    if (ch[most] > 1.0) {
      r.kind = layers[most];
    } else if (o.has_outline()) {
      r.kind = RimKind::Outline;
      r.outline_px = o.outline_px;
    }
    out.sectors.push_back(r);
  }
  return out;
}

StyleAtlas make_atlas(const StyleOptions& o, const SurroundOptions& s, int size, int margin, int paper_px) {
  s.check();
  check_arg(paper_px >= 8 && paper_px <= 4096, "paper_px", paper_px, "8 to 4096 px");
  StyleAtlas atlas = make_atlas(o, size, margin);
  const GBuffer gb = sphere_gbuffer(size, atlas.radius, margin);
  atlas.surroundings = draw_surroundings(atlas.rgb, gb, atlas.center, atlas.radius, o, s, margin);
  // The paper alone: the style drawn where there is no object (an outlined style's paper is its grain's).
  StyleOptions paper = o;
  paper.outline = false;
  if (paper.kind == StyleKind::Outlined) paper.kind = StyleKind::Grain;
  GBuffer empty;
  empty.mask = cv::Mat(paper_px, paper_px, CV_8UC1, cv::Scalar(0));
  empty.normals = cv::Mat(paper_px, paper_px, CV_32FC3, cv::Scalar(0, 0, 0));
  atlas.paper = draw(empty, paper);
  atlas.check();
  return atlas;
}

}  // namespace ss::procedural
