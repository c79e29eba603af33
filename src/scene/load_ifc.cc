// IFC through assimp. Assimp's IFC importer already rotates the z-up building into y-up with
// its root node transform; the decoder undoes that so that, like every other decoder, it
// returns file coordinates and LoadMesh() applies the one up-axis conversion.
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

#include "loader_internal.h"
#include "safevln/core/error.h"

namespace safevln::scene_internal {
namespace {

Vec3f MaterialAlbedo(const aiMaterial& m) {
  aiColor4D c;
  if (m.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS ||
      m.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
    return Vec3f(c.r, c.g, c.b).cwiseMax(0.0f).cwiseMin(1.0f);
  }
  return Vec3f(0.7f, 0.7f, 0.7f);
}

class AssimpFlattener {
 public:
  explicit AssimpFlattener(const aiScene& scene) : scene_(scene) {}

  Mesh Flatten() {
    for (unsigned i = 0; i < scene_.mNumMaterials; ++i) {
      aiString name;
      scene_.mMaterials[i]->Get(AI_MATKEY_NAME, name);
      mesh_.AddMaterial(name.length ? name.C_Str() : "material_" + std::to_string(i),
                        MaterialAlbedo(*scene_.mMaterials[i]));
    }
    if (scene_.mRootNode != nullptr) Visit(*scene_.mRootNode, aiMatrix4x4(), -1, "");
    return std::move(mesh_);
  }

 private:
  void Visit(const aiNode& node, const aiMatrix4x4& parent, int32_t parent_instance,
             const std::string& parent_class) {
    const aiMatrix4x4 world = parent * node.mTransformation;
    const std::string name = node.mName.C_Str();
    std::string cls = ClassFromName(name);
    int32_t instance = parent_instance;
    if (!IsHelperNodeName(name) || parent_instance < 0) instance = next_instance_++;
    if (cls.empty()) cls = parent_class.empty() ? "object" : parent_class;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      AddMesh(*scene_.mMeshes[node.mMeshes[k]], world, {instance, mesh_.ClassId(cls), -1});
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) {
      Visit(*node.mChildren[c], world, instance, cls);
    }
  }

  void AddMesh(const aiMesh& src, const aiMatrix4x4& world, const TriangleLabel& label) {
    const uint32_t base = static_cast<uint32_t>(mesh_.vertices.size());
    for (unsigned v = 0; v < src.mNumVertices; ++v) {
      const aiVector3D p = world * src.mVertices[v];
      // Undo assimp's z-up -> y-up root rotation: file (x, y, z) = assimp (x, -z, y).
      mesh_.vertices.emplace_back(p.x, -p.z, p.y);
    }
    const bool flip = world.Determinant() < 0;
    for (unsigned f = 0; f < src.mNumFaces; ++f) {
      const aiFace& face = src.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points/lines left after triangulation
      uint32_t a = face.mIndices[0], b = face.mIndices[1], c = face.mIndices[2];
      if (flip) std::swap(b, c);
      PushTriangle(&mesh_, base + a, base + b, base + c, src.mMaterialIndex, label);
    }
  }

  const aiScene& scene_;
  Mesh mesh_;
  int32_t next_instance_ = 0;
};

}  // namespace

Mesh DecodeIfc(const std::string& path, const LoadOptions&) {
  Assimp::Importer importer;
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    std::string err = importer.GetErrorString();
    for (char& c : err) {
      if (c == '\n' || c == '\r') c = ' ';  // InputError is one line
    }
    ThrowInput(path, "ifc", err.empty() ? "assimp could not read the file" : err);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) ThrowInput(path, "ifc", "incomplete scene");
  return AssimpFlattener(*scene).Flatten();
}

}  // namespace safevln::scene_internal
