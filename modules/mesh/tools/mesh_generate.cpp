// Writes a mesh made by our own code: mesh_generate torus_knot OUT.obj [p q segments sides]
//                                     mesh_generate icosphere OUT.obj [subdivisions]
// The bundled data/meshes/torus_knot.obj comes from data/scripts/make_meshes.sh.
#include <cstdlib>
#include <iostream>
#include <string>

#include "ss/mesh/generate.hpp"

int main(int argc, char** argv) {
  try {
    if (argc < 3) {
      std::cerr << "usage: mesh_generate torus_knot|icosphere OUT [parameters]\n";
      return 2;
    }
    const std::string kind = argv[1], out = argv[2];
    auto arg = [&](int i, int fallback) { return argc > i ? std::stoi(argv[i]) : fallback; };
    ss::mesh::PolygonSoup soup;
    if (kind == "torus_knot") {
      ss::mesh::TorusKnotOptions o;
      o.p = arg(3, o.p);
      o.q = arg(4, o.q);
      o.segments = arg(5, o.segments);
      o.sides = arg(6, o.sides);
      soup = ss::mesh::torus_knot(o);
    } else if (kind == "icosphere") {
      soup = ss::mesh::icosphere(arg(3, 4));
    } else {
      std::cerr << "mesh_generate: unknown kind '" << kind << "': expected torus_knot or icosphere\n";
      return 2;
    }
    ss::mesh::save(soup, out);
    const ss::mesh::Mesh check = ss::mesh::load(out);  // what we wrote reads back as a closed mesh
    std::cout << check.report.summary() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mesh_generate: " << e.what() << "\n";
    return 1;
  }
}
