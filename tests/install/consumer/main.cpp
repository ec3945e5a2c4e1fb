// Synthesises from the installed package's bundled data, as analogy_render does, so that the test
// (tests/install/install_test.sh) can compare the bytes: the bundled bunny in the bundled pencil
// style with the default (coherent) search and with full-flann Image Analogies, and in a style
// calibrated from the atlas's plain image, each on its paper as the app writes it. Uses every library with private dependencies (OSMesa
// and OpenMesh, FLANN and its seeded kd-trees, Ceres), so their links reach this program.
//   consumer OUT_DIR SIZE
#include <cstdio>
#include <exception>
#include <string>

#include "ss/analogy/analogy.hpp"
#include "ss/calib/calibrate.hpp"
#include "ss/core/core.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/synth.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer OUT_DIR SIZE\n");
    return 2;
  }
  try {
    const std::string data = STYLESPHERES_DATA, out = argv[1];
    const ss::StyleAtlas atlas = ss::load_atlas(data + "/styles/pencil_hatching.json");
    const ss::synth::Options options;  // the default mode, as analogy_render's
    ss::render::CameraOptions camera;
    camera.width = camera.height = std::stoi(argv[2]);
    ss::render::Renderer renderer;
    const ss::GBuffer gb = renderer.render(ss::mesh::load(data + "/meshes/bunny.obj"), camera, options.band);

    const ss::synth::Background paper;  // analogy_render's default background, seed 0
    ss::write_image(out + "/coherent.png", ss::synth::compose(ss::synth::synthesize(atlas, gb, options), gb.mask, atlas, paper));

    ss::synth::Options flann = options;
    flann.search = ss::synth::Search::FullFlann;
    ss::write_image(out + "/full_flann.png", ss::synth::compose(ss::analogy::synthesize(atlas, gb, flann, {}), gb.mask, atlas, paper));

    const ss::StyleAtlas calibrated = ss::calib::calibrate(ss::load_rgb8(data + "/styles/pencil_hatching.png")).atlas;
    ss::write_image(out + "/calibrated.png",
                    ss::synth::compose(ss::synth::synthesize(calibrated, gb, options), gb.mask, calibrated, paper));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
