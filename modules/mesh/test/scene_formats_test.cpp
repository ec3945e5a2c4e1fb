// Loading through assimp: glTF 2.0 (GLB, and .gltf with its .bin) written here from generated
// meshes, FBX and COLLADA converted from them by assimp's exporter; node transforms; the refusals
// of hostile files; the up axis. assimp's log never reaches stdout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include "ss/core/check.hpp"
#include "ss/mesh/generate.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss_testing/gltf_writer.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::mesh {
namespace {

using ss::testing::GltfMesh;
using ss::testing::GltfNode;
using ss::testing::GltfScene;

// A generated mesh's triangles, as glTF holds them.
GltfMesh to_gltf(const PolygonSoup& soup) {
  const Mesh m = build(soup);
  GltfMesh g;
  for (const auto& p : m.positions) g.positions.push_back({p.x(), p.y(), p.z()});
  for (const auto& t : m.triangles) g.indices.insert(g.indices.end(), t.begin(), t.end());
  return g;
}

GltfScene single(const GltfMesh& mesh) {
  GltfScene s;
  s.meshes = {mesh};
  s.nodes.push_back({});
  s.nodes[0].mesh = 0;
  s.roots = {0};
  return s;
}

void expect_same_mesh(const Mesh& a, const Mesh& b, double tolerance) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(a.triangles, b.triangles);
  double worst = 0;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    worst = std::max(worst, double((a.positions[i] - b.positions[i]).norm()));
  EXPECT_LE(worst, tolerance);
  EXPECT_EQ(a.report.closed, b.report.closed);
}

TEST(SceneFormats, GlbAndGltfWithItsBinReadAsTheObj) {
  testing::TempDir dir;
  TorusKnotOptions o;
  o.segments = 64;
  o.sides = 8;
  const GltfMesh knot = to_gltf(torus_knot(o));
  PolygonSoup soup;
  for (const auto& p : knot.positions) soup.points.emplace_back(p[0], p[1], p[2]);
  for (std::size_t i = 0; i < knot.indices.size(); i += 3)
    soup.add_triangle(knot.indices[i], knot.indices[i + 1], knot.indices[i + 2]);
  save(soup, dir.file("knot.obj"));
  dir.write("knot.glb", testing::glb_bytes(single(knot)));
  testing::GltfFiles files = testing::gltf_files(single(knot));
  dir.write("knot.gltf", testing::gltf_text(files, "knot_buffer.bin"));
  dir.write("knot_buffer.bin", files.bin);
  const Mesh obj = load(dir.file("knot.obj"));
  EXPECT_TRUE(obj.report.closed);
  for (const char* name : {"knot.glb", "knot.gltf"}) {
    SCOPED_TRACE(name);
    const Mesh m = load(dir.file(name));
    expect_same_mesh(m, obj, 1e-5);  // the OBJ holds its coordinates in decimal
    EXPECT_EQ(m.report.source, dir.file(name));
  }
}

// Points sorted, to compare without depending on the order a reader numbers them in.
std::vector<Eigen::Vector3d> sorted(std::vector<Eigen::Vector3d> v) {
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return v;
}
std::vector<Eigen::Vector3d> sorted_points(const std::vector<Eigen::Vector3f>& points) {
  std::vector<Eigen::Vector3d> v;
  for (const auto& p : points) v.push_back(p.cast<double>());
  return sorted(v);
}

TEST(SceneFormats, FbxAndColladaReadAsTheGlb) {
  testing::TempDir dir;
  dir.write("ball.glb", testing::glb_bytes(single(to_gltf(icosphere(2)))));
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(dir.file("ball.glb"), 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, "fbxa", dir.file("ball.fbx")), AI_SUCCESS) << exporter.GetErrorString();
  ASSERT_EQ(exporter.Export(scene, "collada", dir.file("ball.dae")), AI_SUCCESS) << exporter.GetErrorString();
  const Mesh glb = load(dir.file("ball.glb"));
  for (const char* name : {"ball.fbx", "ball.dae"}) {
    SCOPED_TRACE(name);
    // assimp numbers the joined vertices in the order the faces first use them: the same mesh up
    // to that order.
    const Mesh m = load(dir.file(name));
    EXPECT_EQ(m.report.vertices, glb.report.vertices);
    EXPECT_EQ(m.report.faces, glb.report.faces);
    EXPECT_TRUE(m.report.closed);
    const auto a = sorted_points(m.positions), b = sorted_points(glb.positions);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_LT((a[i] - b[i]).norm(), 1e-5) << i;
  }
}


TEST(SceneFormats, NodeTransformsAreAppliedDownTheTree) {
  // Two meshes: a triangle and a grid. Root A (scale 2, then translation) holds child B (a
  // rotation of 90 degrees about z) drawing the triangle; root C draws the grid through a matrix;
  // child D of A draws the triangle again, translated: one mesh, two instances.
  GltfScene s;
  GltfMesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.indices = {0, 1, 2};
  s.meshes = {tri, ss::testing::gltf_grid(2)};
  s.nodes.resize(4);
  s.nodes[0].scale = std::array<double, 3>{2, 2, 2};
  s.nodes[0].translation = std::array<double, 3>{5, 0, 0};
  s.nodes[0].children = {1, 3};
  s.nodes[1].mesh = 0;
  s.nodes[1].rotation = std::array<double, 4>{0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)};
  s.nodes[2].mesh = 1;
  s.nodes[2].matrix = std::array<double, 16>{1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, -3, 1};  // x, z, -y; then z -= 3
  s.nodes[3].mesh = 0;
  s.nodes[3].translation = std::array<double, 3>{0, 0, 1};
  s.roots = {0, 2};
  testing::TempDir dir;
  const PolygonSoup soup = read_soup(dir.write("tree.glb", testing::glb_bytes(s)));
  // By hand: A = T(5,0,0) S(2); B = Rz(90); D = T(0,0,1); C maps (x, y, z) to (x, -z, y - 3)... as
  // its columns say: x -> x, y -> z, z -> -y, plus (0, 0, -3).
  const Eigen::Affine3d A = Eigen::Translation3d(5, 0, 0) * Eigen::Scaling(2.0);
  const Eigen::Affine3d B(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Affine3d D(Eigen::Translation3d(0, 0, 1));
  std::vector<Eigen::Vector3d> want;
  for (const auto& p : tri.positions) {
    const Eigen::Vector3d q(p[0], p[1], p[2]);
    want.push_back(A * B * q);
    want.push_back(A * D * q);
  }
  for (const auto& p : s.meshes[1].positions) want.push_back({p[0], -double(p[2]), double(p[1]) - 3});
  std::vector<Eigen::Vector3d> got;
  for (const auto& p : soup.points) got.push_back(p.cast<double>());
  ASSERT_EQ(got.size(), want.size());
  const auto a = sorted(got), b = sorted(want);
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_LT((a[i] - b[i]).norm(), 1e-5) << a[i].transpose() << " vs " << b[i].transpose();
  EXPECT_EQ(soup.face_count(), 1 + 1 + 8u);
  EXPECT_EQ(build(soup).report.faces, 10u);
}

TEST(SceneFormats, HostileFilesAreRefusedWithOneLine) {
  testing::TempDir dir;
  for (const auto& [name, bytes] : ss::testing::hostile_scene_files()) {
    SCOPED_TRACE(name);
    const std::string path = dir.write(name, bytes);
    std::string message;
    try {
      load(path);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      message = e.what();
    }
    std::printf("[ %s ] %s\n", name.c_str(), message.substr(message.find("': ") + 3).c_str());
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(SceneFormats, LimitsAndRefusalsSayWhat) {
  testing::TempDir dir;
  const auto refusal = [&](const std::string& name) {
    for (const auto& [n, bytes] : ss::testing::hostile_scene_files()) {
      if (n != name) continue;
      try {
        load(dir.write(n, bytes));
      } catch (const InputError& e) {
        return std::string(e.what());
      }
    }
    return std::string("not refused");
  };
  EXPECT_NE(refusal("huge_count.glb").find("declares 4000000000 elements; the limit is 60000000"), std::string::npos);
  EXPECT_NE(refusal("instancing_bomb.glb").find("instance 20002500 vertices; the limit is 20000000"), std::string::npos);
  EXPECT_NE(refusal("truncated.glb").find("truncated"), std::string::npos);
  EXPECT_NE(refusal("version_1.glb").find("only glTF 2.0"), std::string::npos);
  EXPECT_NE(refusal("past_view.glb").find("accessor 1 needs 400000 bytes but bufferView 1 has"), std::string::npos);
  EXPECT_NE(refusal("escaping_buffer.gltf").find("inside the glTF's folder"), std::string::npos);
  EXPECT_NE(refusal("garbage.fbx").find("assimp cannot read it as .fbx"), std::string::npos);
  // An extension nobody reads: the message lists the ones we do.
  std::string unknown = "not refused";
  try {
    load(dir.write("model.blend", "BLENDER"));
  } catch (const InputError& e) {
    unknown = e.what();
  }
  EXPECT_NE(unknown.find("expected .obj, .off, .ply, .stl, .om, .gltf, .glb, .fbx or .dae"), std::string::npos) << unknown;
}

TEST(SceneFormats, NothingReachesStdout) {
  testing::TempDir dir;
  const std::string good = dir.write("ball.glb", testing::glb_bytes(single(to_gltf(icosphere(1)))));
  std::fflush(stdout);
  const int saved = ::dup(1);
  const int file = ::open(dir.file("stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(file, 1);
  (void)load(good);
  for (const auto& [name, bytes] : ss::testing::hostile_scene_files()) {
    try {
      (void)load(dir.write(name, bytes));
    } catch (const InputError&) {
    }
  }
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  ::close(file);
  std::ifstream in(dir.file("stdout.txt"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "");
}

TEST(SceneFormats, UpAxisZTurnsAZUpFileUpright) {
  // The torus knot made z-up (y -> z, z -> -y), read with up_axis z, is the y-up one again.
  const PolygonSoup y_up = torus_knot();
  PolygonSoup z_up = y_up;
  for (auto& p : z_up.points) p = Eigen::Vector3f(p.x(), -p.z(), p.y());
  LoadOptions o;
  o.up_axis = UpAxis::Z;
  expect_same_mesh(build(z_up, o), build(y_up), 1e-6);
  EXPECT_EQ(parse_up_axis("z"), UpAxis::Z);
  EXPECT_THROW(parse_up_axis("x"), std::invalid_argument);
}

}  // namespace
}  // namespace ss::mesh
