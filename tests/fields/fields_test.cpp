// The camera's and the mesh loader's registries: one entry per member, each reaching its own, and
// ranges that are exactly what CameraOptions::check() and LoadOptions::check() enforce.
#include <gtest/gtest.h>

#include "ss/mesh/load_fields.hpp"
#include "ss/render/camera_fields.hpp"
#include "ss_testing/fields_contract.hpp"

namespace ss {
namespace {

TEST(Registries, CameraOptionsEveryFieldOnce) { testing::expect_registry_covers_struct(render::camera_fields()); }

TEST(Registries, CameraOptionsRangesAreWhatCheckEnforces) {
  testing::expect_check_follows_ranges<render::CameraOptions>(render::camera_fields(),
                                                              [](const render::CameraOptions& o) { o.check(); });
}

TEST(Registries, LoadOptionsEveryFieldOnce) { testing::expect_registry_covers_struct(mesh::load_fields()); }

TEST(Registries, LoadOptionsRangesAreWhatCheckEnforces) {
  testing::expect_check_follows_ranges<mesh::LoadOptions>(mesh::load_fields(), [](const mesh::LoadOptions& o) { o.check(); });
}

TEST(Registries, VertexNormalModesAreTheLoadersNames) {
  for (const auto m : {mesh::NormalMode::Angle, mesh::NormalMode::Area, mesh::NormalMode::Face}) {
    EXPECT_EQ(mesh::kNormalModeNames[static_cast<std::size_t>(m)], mesh::to_string(m));
  }
  // The flag is not --normals: that names an input normal map in analogy_render.
  EXPECT_EQ(mesh::load_fields()[2].flag_name(), "vertex-normals");
}

}  // namespace
}  // namespace ss
