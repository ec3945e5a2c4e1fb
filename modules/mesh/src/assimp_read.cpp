// Scenes read through assimp (glTF 2.0, FBX, COLLADA), flattened into one polygon soup.
//
// assimp keeps one global logger; while an import runs ours is installed, keeping the errors for
// the message and dropping the rest, so nothing reaches stdout or stderr (one import at a time).
#include <cstdint>
#include <mutex>
#include <string>

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/Logger.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "formats.hpp"
#include "ss/core/check.hpp"

namespace ss::mesh::detail {

namespace {

// assimp deletes the logger it is given when the next one is set, so the text lives outside it.
class ErrorsInto : public Assimp::Logger {
 public:
  explicit ErrorsInto(std::string& errors) : errors_(errors) {}
  bool attachStream(Assimp::LogStream*, unsigned int) override { return false; }
  bool detachStream(Assimp::LogStream*, unsigned int) override { return false; }

 private:
  void OnDebug(const char*) override {}
  void OnVerboseDebug(const char*) override {}
  void OnInfo(const char*) override {}
  void OnWarn(const char*) override {}
  void OnError(const char* message) override {
    if (!errors_.empty()) errors_ += "; ";
    errors_ += message;
  }
  std::string& errors_;
};

class LogCapture {
 public:
  explicit LogCapture(std::string& errors) : lock_(mutex()) { Assimp::DefaultLogger::set(new ErrorsInto(errors)); }
  ~LogCapture() { Assimp::DefaultLogger::set(nullptr); }  // back to assimp's silent NullLogger
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
};

// Vertices and faces the scene would give with every node's instances, counted before copying.
void count_instances(const aiScene& scene, const aiNode& node, std::uint64_t& vertices, std::uint64_t& faces, int depth,
                     const std::string& path) {
  if (depth > int(kMaxSceneDepth)) {  // the files were checked; this guards assimp's own tree
    fail_input("mesh", path, "the scene's node tree is more than " + std::to_string(kMaxSceneDepth) + " levels deep");
  }
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[node.mMeshes[i]];
    vertices += m.mNumVertices;
    faces += m.mNumFaces;
  }
  for (unsigned i = 0; i < node.mNumChildren; ++i) count_instances(scene, *node.mChildren[i], vertices, faces, depth + 1, path);
}

void append(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, PolygonSoup& soup) {
  const aiMatrix4x4 world = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[node.mMeshes[i]];
    const std::int64_t base = std::int64_t(soup.points.size());
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D p = world * m.mVertices[v];
      soup.points.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices < 3) {  // points and lines draw nothing
        ++soup.parser_dropped;
        continue;
      }
      soup.face_sizes.push_back(face.mNumIndices);
      for (unsigned k = 0; k < face.mNumIndices; ++k) soup.face_indices.push_back(base + face.mIndices[k]);
    }
  }
  for (unsigned i = 0; i < node.mNumChildren; ++i) append(scene, *node.mChildren[i], world, soup);
}

}  // namespace

bool read_by_assimp(const std::string& ext) { return ext == "gltf" || ext == "glb" || ext == "fbx" || ext == "dae"; }

PolygonSoup read_with_assimp(const std::string& path, const std::string& ext) {
  std::string errors;
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);  // no meshes drawn for FBX bones
  unsigned steps = aiProcess_ValidateDataStructure;
  if (ext == "fbx" || ext == "dae") {
    // These files index shared positions, but assimp gives every face corner its own vertex; joining
    // identical positions (and nothing else: the other attributes are dropped first) restores the
    // file's sharing, as glTF, OBJ and PLY state it themselves.
    importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                            aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                            aiComponent_BONEWEIGHTS);
    steps |= aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices;
  }
  const aiScene* scene = nullptr;
  {
    const LogCapture capture(errors);
    scene = importer.ReadFile(path, steps);
  }
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = errors;
    fail_input("mesh", path, "assimp cannot read it as ." + ext + (why.empty() ? std::string() : " (" + why + ")"));
  }
  std::uint64_t vertices = 0, faces = 0;
  count_instances(*scene, *scene->mRootNode, vertices, faces, 0, path);
  if (vertices > kMaxMeshVertices) {
    fail_input("mesh", path, "the scene's nodes instance " + std::to_string(vertices) + " vertices; the limit is " +
                                 std::to_string(kMaxMeshVertices));
  }
  if (faces > kMaxMeshFaces) {
    fail_input("mesh", path, "the scene's nodes instance " + std::to_string(faces) + " faces; the limit is " +
                                 std::to_string(kMaxMeshFaces));
  }
  PolygonSoup soup;
  soup.points.reserve(vertices);
  append(*scene, *scene->mRootNode, aiMatrix4x4(), soup);
  return soup;
}

}  // namespace ss::mesh::detail
