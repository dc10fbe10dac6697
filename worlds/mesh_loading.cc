// Reading mesh files with Assimp (LoadTriangleMesh, declared in worlds/triangle_mesh.h) and
// moving meshes rigidly. The only file that sees Assimp types.
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

#include "common/error.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::worlds {
namespace {

bool HasPolygon(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      if (mesh.mFaces[f].mNumIndices >= 3) return true;
    }
  }
  return false;
}

void AppendNodeMeshes(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                      TriangleMesh* out) {
  const aiMatrix4x4 node_to_world = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int first = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D w = node_to_world * mesh.mVertices[v];
      out->vertices.emplace_back(w.x, w.y, w.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      out->triangles.emplace_back(first + static_cast<int>(face.mIndices[0]),
                                  first + static_cast<int>(face.mIndices[1]),
                                  first + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AppendNodeMeshes(scene, *node.mChildren[c], node_to_world, out);
  }
}

}  // namespace

TriangleMesh LoadTriangleMesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (!((scale.array() > 0).all() && scale.allFinite())) {
    throw InputError(path + ": scale: expected 3 numbers > 0");
  }
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Keep COLLADA vertices in the file's own axes, as every other format (no Y-up conversion).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  auto cannot_read = [&] {
    return InputError(path + ": cannot read mesh (Assimp: " + importer.GetErrorString() + ")");
  };
  // Read first, post-process after: a file without polygons is told apart from a broken one
  // (post-processing fails on meshes it leaves empty).
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr || scene->mRootNode == nullptr) throw cannot_read();
  if (!HasPolygon(*scene)) throw InputError(path + ": expected at least one triangle");
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) throw cannot_read();
  TriangleMesh mesh;
  AppendNodeMeshes(*scene, *scene->mRootNode, aiMatrix4x4(), &mesh);
  if (mesh.triangles.empty()) throw InputError(path + ": expected at least one triangle");
  for (Eigen::Vector3d& v : mesh.vertices) v = v.cwiseProduct(scale);
  return mesh;
}

TriangleMesh Transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& T) {
  TriangleMesh out = mesh;
  for (Eigen::Vector3d& v : out.vertices) v = T * v;
  return out;
}

}  // namespace warmstart::worlds
