// glTF 2.0 / GLB via tinygltf (Debian's compiled library: no TINYGLTF_IMPLEMENTATION here).
// tinygltf trusts sizes in the file, so the GLB container and every accessor are checked here
// before any byte is read.
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cstring>
#include <optional>

#include "loader_internal.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln::scene_internal {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;
constexpr int kMaxNodeDepth = 256;

uint32_t ReadU32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // GLB is little-endian, like every platform we build on
}

void CheckGlbContainer(const std::string& path, const std::string& bytes) {
  const size_t size = bytes.size();
  auto fail = [&](const std::string& problem) { ThrowInput(path, "glb", problem); };
  if (size < 12) {
    fail("truncated file (expected a 12-byte header, got " + std::to_string(size) + " bytes)");
  }
  if (ReadU32(bytes, 0) != kGlbMagic) fail("not a GLB file (bad magic, expected 'glTF')");
  if (ReadU32(bytes, 4) != 2) {
    fail("unsupported GLB version " + std::to_string(ReadU32(bytes, 4)) + " (expected 2)");
  }
  const size_t length = ReadU32(bytes, 8);
  if (length > size) {
    fail("truncated file (expected " + std::to_string(length) + " bytes, got " +
         std::to_string(size) + ")");
  }
  size_t at = 12;
  for (int chunk = 0; at < length; ++chunk) {
    if (at + 8 > length) fail("truncated chunk header at byte " + std::to_string(at));
    const size_t chunk_length = ReadU32(bytes, at);
    const uint32_t type = ReadU32(bytes, at + 4);
    if (chunk == 0 && type != kChunkJson) fail("first chunk is not JSON");
    if (at + 8 + chunk_length > length) {
      fail("truncated " + std::string(type == kChunkBin ? "BIN" : "JSON") + " chunk (needs " +
           std::to_string(at + 8 + chunk_length) + " bytes, file has " + std::to_string(length) +
           ")");
    }
    at += 8 + chunk_length;
  }
  if (at == 12) fail("no JSON chunk");
}

// Images are decoded only to get their mean colour; pixels are not kept.
struct ImageColors {
  bool decode = true;
  std::vector<std::optional<Vec3f>> mean;
};

bool DecodeImageMean(tinygltf::Image* image, const int image_idx, std::string*, std::string*, int,
                     int, const unsigned char* bytes, int size, void* user) {
  auto* colors = static_cast<ImageColors*>(user);
  if (!colors->decode || image_idx < 0 || size <= 0) return true;
  if (static_cast<size_t>(image_idx) >= colors->mean.size()) colors->mean.resize(image_idx + 1);
  Vec3f mean;
  if (MeanColorOfEncodedImage(bytes, static_cast<size_t>(size), &mean)) {
    colors->mean[image_idx] = mean;
  }
  image->image.clear();
  return true;  // an undecodable texture only costs its colour, not the scene
}

class GltfReader {
 public:
  GltfReader(const std::string& path, const tinygltf::Model& model, const ImageColors& colors)
      : path_(path), model_(model), colors_(colors) {}

  Mesh Read() {
    AddMaterials();
    std::vector<int> roots;
    const int scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (scene < static_cast<int>(model_.scenes.size())) {
      roots = model_.scenes[scene].nodes;
    } else {
      roots = RootNodes();  // no scenes: every node that is nobody's child
    }
    std::vector<bool> on_path(model_.nodes.size(), false);
    for (int n : roots) VisitNode(n, Eigen::Matrix4d::Identity(), -1, "", 0, &on_path);
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    ThrowInput(path_, field, problem);
  }

  std::vector<int> RootNodes() const {
    std::vector<bool> is_child(model_.nodes.size(), false);
    for (const auto& n : model_.nodes) {
      for (int c : n.children) {
        if (c >= 0 && c < static_cast<int>(is_child.size())) is_child[c] = true;
      }
    }
    std::vector<int> roots;
    for (size_t i = 0; i < is_child.size(); ++i) {
      if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }
    return roots;
  }

  void AddMaterials() {
    for (size_t i = 0; i < model_.materials.size(); ++i) {
      const auto& m = model_.materials[i];
      const auto& pbr = m.pbrMetallicRoughness;
      Vec3f albedo(1, 1, 1);
      if (pbr.baseColorFactor.size() >= 3) {
        albedo = Vec3f(static_cast<float>(pbr.baseColorFactor[0]),
                       static_cast<float>(pbr.baseColorFactor[1]),
                       static_cast<float>(pbr.baseColorFactor[2]));
      }
      if (pbr.baseColorTexture.index >= 0)
        albedo = albedo.cwiseProduct(TextureMean(pbr.baseColorTexture.index));
      mesh_.AddMaterial(m.name.empty() ? "material_" + std::to_string(i) : m.name,
                        albedo.cwiseMax(0.0f).cwiseMin(1.0f));
    }
  }

  // Grey when the texture could not be decoded (or decoding was switched off).
  Vec3f TextureMean(int texture) const {
    const Vec3f grey(0.5f, 0.5f, 0.5f);
    if (texture >= static_cast<int>(model_.textures.size())) return grey;
    const int source = model_.textures[texture].source;
    if (source < 0 || source >= static_cast<int>(colors_.mean.size())) return grey;
    return colors_.mean[source].value_or(grey);
  }

  uint32_t DefaultMaterial() {
    if (!default_material_)
      default_material_ = mesh_.AddMaterial("default", Vec3f(0.7f, 0.7f, 0.7f));
    return *default_material_;
  }

  static Eigen::Matrix4d LocalTransform(const tinygltf::Node& n) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (n.matrix.size() == 16) {
      for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = n.matrix[i];  // column-major
      return m;
    }
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (n.translation.size() == 3) {
      t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
    }
    if (n.rotation.size() == 4) {
      // glTF stores (x, y, z, w); Eigen's constructor takes (w, x, y, z).
      t.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])
                   .normalized());
    }
    if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
    return t.matrix();
  }

  void VisitNode(int index, const Eigen::Matrix4d& parent, int32_t parent_instance,
                 const std::string& parent_class, int depth, std::vector<bool>* on_path) {
    const std::string field = "nodes[" + std::to_string(index) + "]";
    if (index < 0 || index >= static_cast<int>(model_.nodes.size())) {
      Fail(field, "node index out of range");
    }
    if ((*on_path)[index] || depth > kMaxNodeDepth) Fail(field, "node hierarchy has a cycle");
    (*on_path)[index] = true;
    const auto& node = model_.nodes[index];
    const Eigen::Matrix4d world = parent * LocalTransform(node);
    std::string cls = ClassFromName(node.name);
    int32_t instance = parent_instance;
    if (!cls.empty() || parent_instance < 0) instance = next_instance_++;
    if (node.mesh >= 0) {
      if (cls.empty() && node.mesh < static_cast<int>(model_.meshes.size())) {
        cls = ClassFromName(model_.meshes[node.mesh].name);
      }
      if (cls.empty()) cls = parent_class.empty() ? "object" : parent_class;
      AddMesh(node.mesh, world, {instance, mesh_.ClassId(cls), -1});
    }
    for (int c : node.children) {
      VisitNode(c, world, instance, cls.empty() ? parent_class : cls, depth + 1, on_path);
    }
    (*on_path)[index] = false;
  }

  void AddMesh(int mesh_index, const Eigen::Matrix4d& world, const TriangleLabel& label) {
    if (mesh_index >= static_cast<int>(model_.meshes.size())) {
      Fail("meshes", "mesh index " + std::to_string(mesh_index) + " out of range");
    }
    const auto& src = model_.meshes[mesh_index];
    for (size_t p = 0; p < src.primitives.size(); ++p) {
      AddPrimitive(
          src.primitives[p], world, label,
          "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(p) + "]");
    }
  }

  void AddPrimitive(const tinygltf::Primitive& prim, const Eigen::Matrix4d& world,
                    const TriangleLabel& label, const std::string& field) {
    const int mode = prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      return;  // points and lines have no surface
    }
    if (prim.extensions.count("KHR_draco_mesh_compression")) {
      Fail(field, "Draco-compressed meshes are not supported");
    }
    const auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) Fail(field, "primitive has no POSITION attribute");
    const std::vector<Vec3f> local = ReadPositions(pos->second, field + ".POSITION");
    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
      idx = ReadIndices(prim.indices, field + ".indices");
    } else {
      idx.resize(local.size());
      for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<uint32_t>(i);
    }
    for (uint32_t i : idx) {
      if (i >= local.size()) {
        Fail(field + ".indices", "vertex index " + std::to_string(i) + " out of range (" +
                                     std::to_string(local.size()) + " vertices)");
      }
    }
    uint32_t material;
    if (prim.material < 0) {
      material = DefaultMaterial();
    } else if (prim.material < static_cast<int>(model_.materials.size())) {
      material = static_cast<uint32_t>(prim.material);
    } else {
      Fail(field + ".material", "material index out of range");
    }
    const uint32_t base = static_cast<uint32_t>(mesh_.vertices.size());
    for (const Vec3f& v : local) {
      const Eigen::Vector4d w = world * Eigen::Vector4d(v.x(), v.y(), v.z(), 1.0);
      mesh_.vertices.emplace_back(static_cast<float>(w.x()), static_cast<float>(w.y()),
                                  static_cast<float>(w.z()));
    }
    // A mirroring transform turns counter-clockwise into clockwise: swap to keep front faces.
    const bool flip = world.topLeftCorner<3, 3>().determinant() < 0;
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
      if (flip) std::swap(b, c);
      PushTriangle(&mesh_, base + a, base + b, base + c, material, label);
    };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      for (size_t i = 0; i + 2 < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 0; i + 2 < idx.size(); ++i) {
        if (i % 2 == 0) {
          add(idx[i], idx[i + 1], idx[i + 2]);
        } else {
          add(idx[i + 1], idx[i], idx[i + 2]);
        }
      }
    } else {
      for (size_t i = 1; i + 1 < idx.size(); ++i) add(idx[0], idx[i], idx[i + 1]);
    }
  }

  // Start of element 0 and the stride, after checking that all `count` elements of
  // `element_size` bytes lie inside the buffer.
  const unsigned char* AccessorData(const tinygltf::Accessor& a, size_t element_size,
                                    const std::string& field, size_t* stride) const {
    if (a.sparse.isSparse) Fail(field, "sparse accessors are not supported");
    if (a.bufferView < 0 || a.bufferView >= static_cast<int>(model_.bufferViews.size())) {
      Fail(field, "accessor has no valid bufferView");
    }
    const auto& view = model_.bufferViews[a.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size())) {
      Fail(field, "bufferView has no valid buffer");
    }
    const auto& buffer = model_.buffers[view.buffer].data;
    if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset) {
      Fail(field, "bufferView (offset " + std::to_string(view.byteOffset) + ", length " +
                      std::to_string(view.byteLength) + ") exceeds buffer of " +
                      std::to_string(buffer.size()) + " bytes");
    }
    *stride = view.byteStride > 0 ? view.byteStride : element_size;
    if (*stride > 252) Fail(field, "bufferView byteStride " + std::to_string(*stride) + " > 252");
    if (a.count == 0) return buffer.data();
    if (a.count >
        view.byteLength / element_size) {  // also keeps the product below from overflowing
      Fail(field, "accessor count " + std::to_string(a.count) + " exceeds its bufferView (" +
                      std::to_string(view.byteLength) + " bytes)");
    }
    const size_t needed = a.byteOffset + (a.count - 1) * *stride + element_size;
    if (*stride < element_size || a.byteOffset > view.byteLength || needed > view.byteLength) {
      Fail(field, "accessor of " + std::to_string(a.count) + " elements exceeds its bufferView (" +
                      std::to_string(view.byteLength) + " bytes)");
    }
    return buffer.data() + view.byteOffset + a.byteOffset;
  }

  const tinygltf::Accessor& GetAccessor(int index, const std::string& field) const {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size())) {
      Fail(field, "accessor index out of range");
    }
    return model_.accessors[index];
  }

  std::vector<Vec3f> ReadPositions(int accessor, const std::string& field) const {
    const auto& a = GetAccessor(accessor, field);
    if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
      Fail(field, "expected VEC3 of float");
    }
    size_t stride;
    const unsigned char* data = AccessorData(a, 12, field, &stride);
    std::vector<Vec3f> out(a.count);
    for (size_t i = 0; i < a.count; ++i) std::memcpy(out[i].data(), data + i * stride, 12);
    return out;
  }

  std::vector<uint32_t> ReadIndices(int accessor, const std::string& field) const {
    const auto& a = GetAccessor(accessor, field);
    size_t size = 0;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        size = 1;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        size = 2;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        size = 4;
        break;
      default:
        Fail(field, "index component type must be unsigned byte, short or int");
    }
    if (a.type != TINYGLTF_TYPE_SCALAR) Fail(field, "indices must be SCALAR");
    size_t stride;
    const unsigned char* data = AccessorData(a, size, field, &stride);
    std::vector<uint32_t> out(a.count);
    for (size_t i = 0; i < a.count; ++i) {
      const unsigned char* p = data + i * stride;
      if (size == 1) {
        out[i] = p[0];
      } else if (size == 2) {
        uint16_t v;
        std::memcpy(&v, p, 2);
        out[i] = v;
      } else {
        std::memcpy(&out[i], p, 4);
      }
    }
    return out;
  }

  const std::string& path_;
  const tinygltf::Model& model_;
  const ImageColors& colors_;
  Mesh mesh_;
  std::optional<uint32_t> default_material_;
  int32_t next_instance_ = 0;
};

}  // namespace

Mesh DecodeGltf(const std::string& path, bool binary, const LoadOptions& options) {
  const std::string bytes = ReadFileBytes(path);
  if (bytes.size() > UINT32_MAX) ThrowInput(path, binary ? "glb" : "gltf", "file larger than 4 GB");
  if (binary) CheckGlbContainer(path, bytes);
  ImageColors colors;
  colors.decode = options.texture_colors;
  tinygltf::TinyGLTF ctx;
  ctx.SetImageLoader(&DecodeImageMean, &colors);
  tinygltf::Model model;
  std::string err, warn;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const unsigned int size = static_cast<unsigned int>(bytes.size());
  const bool ok =
      binary ? ctx.LoadBinaryFromMemory(&model, &err, &warn, data, size, DirName(path))
             : ctx.LoadASCIIFromString(&model, &err, &warn, bytes.data(), size, DirName(path));
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    for (char& c : err) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    ThrowInput(path, binary ? "glb" : "gltf", err.empty() ? "cannot parse glTF" : err);
  }
  return GltfReader(path, model, colors).Read();
}

}  // namespace safevln::scene_internal
