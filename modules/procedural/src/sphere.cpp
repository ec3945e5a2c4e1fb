#include <cmath>

#include "ss/core/check.hpp"
#include "ss/procedural/style.hpp"
#include "ss/procedural/target.hpp"

namespace ss::procedural {

GBuffer sphere_gbuffer(int size, double radius, int band) {
  check_arg(size >= 1 && size <= 8192, "size", size, "1 to 8192 px");
  check_arg(std::isfinite(radius) && radius >= 1.0, "radius", radius, "at least 1 px");
  TargetOptions t;
  t.shape = Shape::Sphere;
  t.width = t.height = size;
  t.radius = radius;
  t.band = band;
  return analytic_target(t);
}

StyleAtlas make_atlas(const StyleOptions& o, int size, int margin) {
  o.check();
  check_arg(size >= 16 && size <= 8192, "size", size, "16 to 8192 px");
  check_arg(margin >= 0 && margin <= 256 && 2 * margin + 8 <= size, "margin", margin, "0 to 256 px, leaving a disc of radius >= 3");
  StyleAtlas atlas;
  atlas.center = {(size - 1) / 2.0, (size - 1) / 2.0};
  atlas.radius = (size - 1) / 2.0 - margin;
  atlas.margin = margin;
  atlas.background = o.paper;
  const GBuffer gb = sphere_gbuffer(size, atlas.radius, margin);
  atlas.rgb = draw(gb, o);
  atlas.check();
  return atlas;
}

}  // namespace ss::procedural
