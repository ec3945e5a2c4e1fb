#include "ss/mesh/sequence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ss/core/check.hpp"
#include "ss/mesh/generate.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::mesh {
namespace {

// The soup moved by a smooth deformation that changes with t: a bend about z and a squash in y.
PolygonSoup deformed(const PolygonSoup& soup, double t) {
  PolygonSoup out = soup;
  for (Eigen::Vector3f& p : out.points) {
    const double a = 0.4 * t * p.y();
    const double x = p.x() * std::cos(a) - p.y() * std::sin(a), y = p.x() * std::sin(a) + p.y() * std::cos(a);
    p = Eigen::Vector3f(float(x), float(y * (1 - 0.2 * t)), float(p.z() * (1 + 0.1 * t)));
  }
  return out;
}

// A soup as OBJ text, written here (not by OpenMesh, which writes manifold meshes only and may
// start a face at another corner), so that a frame holds exactly the faces the test gives it.
std::string obj_text(const PolygonSoup& soup) {
  std::string s;
  char line[128];
  for (const Eigen::Vector3f& p : soup.points) {
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
    s += line;
  }
  for (std::size_t f = 0, k = 0; f < soup.face_sizes.size(); k += soup.face_sizes[f], ++f) {
    s += "f";
    for (std::uint32_t j = 0; j < soup.face_sizes[f]; ++j) s += " " + std::to_string(soup.face_indices[k + j] + 1);
    s += "\n";
  }
  return s;
}

// Writes frames as walk_0000.obj, walk_0001.obj, ... (from `first`) and returns the pattern.
std::string write_frames(const testing::TempDir& dir, const std::vector<PolygonSoup>& frames, int first = 0) {
  char name[64];
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::snprintf(name, sizeof name, "walk_%04d.obj", first + int(i));
    dir.write(name, obj_text(frames[i]));
  }
  return dir.file("walk_%04d.obj");
}

void expect_same_mesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  ASSERT_EQ(a.triangles, b.triangles);
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    ASSERT_EQ(a.positions[i], b.positions[i]) << i;
    ASSERT_EQ(a.normals[i], b.normals[i]) << i;  // bit for bit: the same arithmetic in the same order
  }
}

std::string refusal(const std::string& pattern, const SequenceOptions& options = {}) {
  try {
    MeshSequence::load(pattern, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MeshSequence, EachFrameIsWhatLoadingItsFileGivesWhenNothingHangsOnPositions) {
  testing::TempDir dir;
  const PolygonSoup rest = icosphere(2);
  std::vector<PolygonSoup> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(deformed(rest, i / 3.0));
  const std::string pattern = write_frames(dir, frames);
  LoadOptions area;
  area.normals = NormalMode::Area;
  LoadOptions face;
  face.normals = NormalMode::Face;
  LoadOptions z_up;
  z_up.up_axis = UpAxis::Z;
  for (const LoadOptions& lo : {LoadOptions{}, area, face, z_up}) {
    const MeshSequence seq = MeshSequence::load(pattern, {}, lo);
    ASSERT_EQ(seq.size(), 4);
    for (int i = 0; i < 4; ++i) {
      SCOPED_TRACE(i);
      EXPECT_EQ(seq.sources()[std::size_t(i)], dir.file("walk_000" + std::to_string(i) + ".obj"));
      const Mesh m = seq.frame(i);
      m.check();
      expect_same_mesh(m, load(seq.sources()[std::size_t(i)], lo));
      EXPECT_EQ(m.report.source, seq.sources()[std::size_t(i)]);
    }
  }
}

TEST(MeshSequence, WeldingAndCreasesAreDecidedOnTheFirstFrameSoTheOrderHolds) {
  // A box whose six quads have their own corners (24 vertices: split seams). Welded, the first
  // frame has 8 vertices. In the second frame one face has come away from the rest by more than the
  // weld tolerance: loaded alone it welds into more vertices, and with creases it splits other
  // normals. The sequence keeps the first frame's render vertices, so that frames can be compared.
  PolygonSoup split;
  const PolygonSoup cube = box();
  for (std::size_t f = 0, k = 0; f < cube.face_sizes.size(); k += cube.face_sizes[f], ++f) {
    for (std::uint32_t j = 0; j < cube.face_sizes[f]; ++j) split.points.push_back(cube.points[std::size_t(cube.face_indices[k + j])]);
    const auto b = std::int64_t(split.points.size()) - 4;
    split.add_face({b, b + 1, b + 2, b + 3});
  }
  PolygonSoup apart = split;
  for (int j = 0; j < 4; ++j) apart.points[std::size_t(j)] += Eigen::Vector3f(0.01f, 0.02f, 0.03f);
  LoadOptions lo;
  lo.weld = true;
  lo.crease_angle_deg = 30;
  const MeshSequence seq = MeshSequence::from_soups({split, apart}, {"rest", "apart"}, lo);
  const Mesh first = seq.frame(0), second = seq.frame(1);
  expect_same_mesh(first, build(split, lo, "rest"));
  EXPECT_EQ(first.report.vertices, 8u);
  EXPECT_NE(build(apart, lo, "apart").report.vertices, first.report.vertices);  // why it cannot be rebuilt per frame
  EXPECT_EQ(second.triangles, first.triangles);
  ASSERT_EQ(second.positions.size(), first.positions.size());
  // Every render vertex is the file vertex it was made from in the first frame, moved.
  std::vector<std::uint32_t> input_vertex;
  build(split, lo, "rest", input_vertex);
  for (std::size_t r = 0; r < second.positions.size(); ++r) {
    EXPECT_EQ(second.positions[r], apart.points[input_vertex[r]]);
    EXPECT_NEAR(second.normals[r].norm(), 1.0f, 1e-5f);
  }
  // A face's normal follows the face: the creased cube's corners keep one normal per face, and
  // the moved face's normal is its own face's normal in the moved frame.
  for (const auto& tri : second.triangles) {
    const Eigen::Vector3f n = (second.positions[tri[1]] - second.positions[tri[0]])
                                  .cross(second.positions[tri[2]] - second.positions[tri[0]]).normalized();
    for (const std::uint32_t v : tri) EXPECT_GT(second.normals[v].dot(n), 0.99f);
  }
}

TEST(DeformingMesh, FramesGivenOneAtATimeAreTheMeshSequencesAndOtherFacesRebuild) {
  const PolygonSoup rest = icosphere(2);
  const std::vector<PolygonSoup> frames = {rest, deformed(rest, 0.5), deformed(rest, 1)};
  LoadOptions lo;
  lo.crease_angle_deg = 20;  // creases decided on the first frame, not again per frame
  const MeshSequence seq = MeshSequence::from_soups(frames, {"a", "b", "c"}, lo);
  DeformingMesh deforming(lo);
  for (int i = 0; i < 3; ++i) {
    const Mesh m = deforming.frame(frames[std::size_t(i)], "frame");
    EXPECT_EQ(deforming.rebuilt(), i == 0);
    const Mesh want = seq.frame(i);
    EXPECT_EQ(m.triangles, want.triangles);
    EXPECT_EQ(m.positions, want.positions);
    EXPECT_EQ(m.normals, want.normals);
  }
  PolygonSoup fewer = frames[2];  // one face less: built anew, and the frames after it pose on it
  fewer.face_sizes.pop_back();
  fewer.face_indices.resize(fewer.face_indices.size() - 3);
  expect_same_mesh(deforming.frame(fewer, "fewer"), build(fewer, lo, "fewer"));
  EXPECT_TRUE(deforming.rebuilt());
  deforming.frame(fewer, "again");
  EXPECT_FALSE(deforming.rebuilt());
  PolygonSoup broken = fewer;
  broken.points[0].x() = std::nanf("");
  EXPECT_THROW(deforming.frame(broken, "broken"), ss::InputError);
}

TEST(MeshSequence, AFaceWithNoAreaLeftKeepsTheFirstFramesNormal) {
  PolygonSoup flat = box();
  PolygonSoup squashed = flat;
  for (Eigen::Vector3f& p : squashed.points) p.y() = 0;  // every face has no area, or lies in the plane
  LoadOptions face;
  face.normals = NormalMode::Face;
  for (const LoadOptions& lo : {LoadOptions{}, face}) {
    const MeshSequence seq = MeshSequence::from_soups({flat, squashed}, {"a", "b"}, lo);
    const Mesh m = seq.frame(1);
    m.check();  // unit normals everywhere
  }
}

TEST(MeshSequence, FilesAreFoundFromZeroOrOneUpToTheFirstGap) {
  testing::TempDir dir;
  const PolygonSoup rest = icosphere(1);
  const std::vector<PolygonSoup> three = {rest, deformed(rest, 0.5), deformed(rest, 1)};
  const std::string pattern = write_frames(dir, three, 1);  // walk_0001 .. walk_0003
  dir.write("walk_0005.obj", obj_text(rest));              // after a gap: not part of it
  const auto files = sequence_files(pattern);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0], dir.file("walk_0001.obj"));
  EXPECT_EQ(files[2], dir.file("walk_0003.obj"));
  EXPECT_EQ(sequence_files(pattern, {.start = 2, .frames = 0}).size(), 2u);
  EXPECT_EQ(sequence_files(pattern, {.start = -1, .frames = 2}).size(), 2u);
  EXPECT_EQ(MeshSequence::load(pattern).size(), 3);
  dir.write("walk_0000.obj", obj_text(rest));  // now the sequence starts at 0
  EXPECT_EQ(sequence_files(pattern).front(), dir.file("walk_0000.obj"));
  EXPECT_EQ(sequence_files(pattern).size(), 4u);
}

TEST(MeshSequence, ASphereAroundEveryFrame) {
  const PolygonSoup rest = icosphere(2);
  std::vector<PolygonSoup> soups;
  for (int i = 0; i < 3; ++i) {
    soups.push_back(rest);
    for (Eigen::Vector3f& p : soups.back().points) p += Eigen::Vector3f(float(i), 0, 0);  // slides along x
  }
  const MeshSequence seq = MeshSequence::from_soups(soups, {"0", "1", "2"});
  const Sphere s = seq.bounding_sphere();
  EXPECT_NEAR(s.center.x(), 1.0f, 1e-5f);
  EXPECT_NEAR(s.radius, 2.0f, 1e-4f);
  for (int i = 0; i < 3; ++i) {
    for (const auto& p : seq.frame(i).positions) EXPECT_LE((p - s.center).norm(), s.radius + 1e-5f);
  }
  const MeshSequence one = MeshSequence::from_soups({rest}, {"0"});
  EXPECT_EQ(one.bounding_sphere().center, one.frame(0).bounding_sphere().center);
  EXPECT_EQ(one.bounding_sphere().radius, one.frame(0).bounding_sphere().radius);
  EXPECT_THROW(one.frame(1), std::invalid_argument);
}

TEST(MeshSequence, EachBadSequenceGetsOneLineNamingTheFrame) {
  testing::TempDir dir;
  const PolygonSoup rest = icosphere(1);
  PolygonSoup extra = rest;
  extra.points.push_back(Eigen::Vector3f(2, 0, 0));  // one more vertex, which no face uses
  PolygonSoup fewer_faces = rest;  // a hole: the last face gone
  fewer_faces.face_sizes.pop_back();
  fewer_faces.face_indices.resize(fewer_faces.face_indices.size() - 3);
  PolygonSoup other_corners = rest;
  std::swap(other_corners.face_indices[7], other_corners.face_indices[8]);  // face 2 runs the other way
  const std::string v = std::to_string(rest.points.size()), f = std::to_string(rest.face_count());
  struct Case {
    std::vector<PolygonSoup> frames;
    std::string file, rest_of_message;
  };
  const Case cases[] = {
      {{rest, rest, extra}, "walk_0002.obj", " has " + std::to_string(rest.points.size() + 1) + " vertices; the first frame ("},
      {{rest, fewer_faces}, "walk_0001.obj", " has " + std::to_string(rest.face_count() - 1) + " faces; the first frame ("},
      {{rest, other_corners}, "walk_0001.obj", ": face 2 has corners "},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file + c.rest_of_message);
    testing::TempDir d;
    const std::string pattern = write_frames(d, c.frames);
    const std::string got = refusal(pattern);
    EXPECT_EQ(got.rfind("mesh sequence '" + pattern + "': " + d.file(c.file) + c.rest_of_message, 0), 0u) << got;
    EXPECT_NE(got.find(d.file("walk_0000.obj")), std::string::npos) << got;  // and the first frame's file
    EXPECT_EQ(got.find('\n'), std::string::npos) << got;
  }
  // Two messages in full.
  {
    testing::TempDir d;
    const std::string pattern = write_frames(d, {rest, extra});
    EXPECT_EQ(refusal(pattern), "mesh sequence '" + pattern + "': " + d.file("walk_0001.obj") + " has " +
                                    std::to_string(extra.points.size()) + " vertices; the first frame (" +
                                    d.file("walk_0000.obj") + ") has " + v +
                                    " (every frame needs the same vertices in the same order)");
    const std::string corners = refusal(write_frames(d, {rest, other_corners}));
    const auto& i = rest.face_indices;
    EXPECT_NE(corners.find(": face 2 has corners " + std::to_string(i[6]) + " " + std::to_string(i[8]) + " " +
                           std::to_string(i[7]) + "; the first frame (" + d.file("walk_0000.obj") + ") has corners " +
                           std::to_string(i[6]) + " " + std::to_string(i[7]) + " " + std::to_string(i[8]) +
                           " (every frame needs the same faces)"),
              std::string::npos)
        << corners;
  }
  // Missing files, a bad pattern, bad options.
  const std::string none = dir.file("none_%04d.obj");
  EXPECT_EQ(refusal(none), "mesh sequence '" + none + "': no first frame: neither " + dir.file("none_0000.obj") + " nor " +
                               dir.file("none_0001.obj") + " exists");
  const std::string two = write_frames(dir, {rest, rest});
  EXPECT_EQ(refusal(two, {.start = -1, .frames = 3}),
            "mesh sequence '" + two + "': " + dir.file("walk_0002.obj") + " (frame 2 of 3) does not exist");
  EXPECT_EQ(refusal(two, {.start = 4, .frames = 0}),
            "mesh sequence '" + two + "': the first frame " + dir.file("walk_0004.obj") + " does not exist");
  std::filesystem::create_directory(dir.file("walk_0002.obj"));
  EXPECT_EQ(refusal(two, {.start = 0, .frames = 3}),
            "mesh sequence '" + two + "': " + dir.file("walk_0002.obj") + " (frame 2 of 3) is not a regular file");
  EXPECT_EQ(refusal(dir.file("walk.obj")), "mesh sequence = '" + dir.file("walk.obj") +
                                               "': expected a file name with one frame number conversion such as %04d or "
                                               "%d (%% for a literal %)");
  EXPECT_EQ(refusal(two, {.start = -2}), "start = -2: expected a frame number, 0 or more (or -1: 0 if its file exists, else 1)");
  EXPECT_EQ(refusal(two, {.start = 0, .frames = -1}), "frames = -1: expected 0 (every file there is) or more");
  // A frame the parser refuses is named by the mesh loader.
  testing::TempDir d;
  const std::string pattern = write_frames(d, {rest, rest});
  d.write("walk_0002.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
  EXPECT_NE(refusal(pattern).find("mesh '" + d.file("walk_0002.obj") + "'"), std::string::npos) << refusal(pattern);
}

}  // namespace
}  // namespace ss::mesh
