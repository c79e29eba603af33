#include "safevln/scene/loader.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <unordered_map>

#include "loader_internal.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/printable.h"

namespace safevln {
namespace scene_internal {

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string DirName(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

bool IsHelperNodeName(const std::string& name) {
  return (!name.empty() && name[0] == '$') || name == "IfcMappedItem";
}

std::string ClassFromName(const std::string& name) {
  if (IsHelperNodeName(name)) return "";
  if (name.size() > 3 && name.compare(0, 3, "Ifc") == 0) return name.substr(0, name.find('_'));
  // Blender names duplicates "Cube.001", "Cube.002": they are the same kind of thing.
  const size_t dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0 && dot + 1 < name.size() &&
      std::all_of(name.begin() + dot + 1, name.end(),
                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    return name.substr(0, dot);
  }
  return name;
}

void WeldVertices(Mesh* mesh) {
  struct KeyHash {
    size_t operator()(const std::array<uint32_t, 3>& k) const {
      return (static_cast<size_t>(k[0]) * 73856093u) ^ (static_cast<size_t>(k[1]) * 19349663u) ^
             (static_cast<size_t>(k[2]) * 83492791u);
    }
  };
  std::unordered_map<std::array<uint32_t, 3>, uint32_t, KeyHash> index_of;
  index_of.reserve(mesh->vertices.size());
  std::vector<Vec3f> welded;
  std::vector<uint32_t> remap(mesh->vertices.size(), UINT32_MAX);
  auto map_vertex = [&](uint32_t i) {
    if (remap[i] != UINT32_MAX) return remap[i];
    Vec3f v = mesh->vertices[i];
    if (v.x() == 0.0f) v.x() = 0.0f;  // -0 and +0 are the same point
    if (v.y() == 0.0f) v.y() = 0.0f;
    if (v.z() == 0.0f) v.z() = 0.0f;
    std::array<uint32_t, 3> key;
    std::memcpy(key.data(), v.data(), sizeof(key));
    auto [it, inserted] = index_of.emplace(key, static_cast<uint32_t>(welded.size()));
    if (inserted) welded.push_back(v);
    return remap[i] = it->second;
  };
  size_t out = 0;
  for (size_t t = 0; t < mesh->triangles.size(); ++t) {
    std::array<uint32_t, 3> tri;
    for (int k = 0; k < 3; ++k) tri[k] = map_vertex(mesh->triangles[t][k]);
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
    mesh->triangles[out] = tri;
    mesh->triangle_material[out] = mesh->triangle_material[t];
    mesh->triangle_labels[out] = mesh->triangle_labels[t];
    ++out;
  }
  mesh->triangles.resize(out);
  mesh->triangle_material.resize(out);
  mesh->triangle_labels.resize(out);
  mesh->vertices = std::move(welded);
}

void CompactInstanceIds(Mesh* mesh) {
  std::unordered_map<int32_t, int32_t> dense;
  for (auto& l : mesh->triangle_labels) {
    if (l.instance_id < 0) continue;
    auto [it, inserted] = dense.emplace(l.instance_id, static_cast<int32_t>(dense.size()));
    l.instance_id = it->second;
  }
}

}  // namespace scene_internal

namespace {

using scene_internal::LowerExtension;

std::string StageConfigPath(const std::string& path) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ".stage_config.json")).string();
}

// Habitat stage configs give the asset's up and front; only the two conventions that have an
// UpAxis are accepted so that a surprising rotation is never applied silently.
std::optional<UpAxis> UpFromStageConfig(const std::string& config_path) {
  if (!FileExists(config_path)) return std::nullopt;
  const nlohmann::json j = ReadJsonFile(config_path);
  if (!j.is_object() || !j.contains("up")) return std::nullopt;
  auto vec = [&](const char* key) {
    const auto& v = j.at(key);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number()) {
      ThrowInput(config_path, key, "expected an array of 3 numbers");
    }
    return Vec3f(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
  };
  const Vec3f up = vec("up");
  const bool has_front = j.contains("front");
  const Vec3f front = has_front ? vec("front") : Vec3f::Zero();
  if (up == Vec3f(0, 1, 0) && (!has_front || front == Vec3f(0, 0, -1))) return UpAxis::kYUp;
  if (up == Vec3f(0, 0, 1) && (!has_front || front == Vec3f(0, 1, 0))) return UpAxis::kZUp;
  ThrowInput(config_path, "up",
             "only up [0,1,0] (front [0,0,-1]) or up [0,0,1] (front [0,1,0]) are supported");
}

void ConvertZUpToYUp(Mesh* mesh) {
  for (auto& v : mesh->vertices) v = MatterportToHabitat(v);
}

}  // namespace

UpAxisChoice ResolveUpAxis(const std::string& path, const LoadOptions& options) {
  if (options.up != UpAxis::kAuto) return {options.up, "forced by options"};
  if (path.find("mp3d/") != std::string::npos) return {UpAxis::kZUp, "path contains mp3d/"};
  if (options.use_stage_config) {
    const std::string config = StageConfigPath(path);
    if (auto up = UpFromStageConfig(config)) return {*up, "stage config " + config};
  }
  const std::string ext = LowerExtension(path);
  if (ext == ".ifc") return {UpAxis::kZUp, "IFC is z-up"};
  return {UpAxis::kYUp, ext.empty() ? "default y-up" : ext.substr(1) + " default y-up"};
}

Mesh LoadMesh(const std::string& path, const LoadOptions& options) {
  namespace si = scene_internal;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) ThrowInput(path, "", "is a directory");
  if (!std::filesystem::is_regular_file(path, ec)) {
    const bool missing = !ec || ec == std::errc::no_such_file_or_directory;
    ThrowInput(path, "file",
               missing ? std::string("no such file") : "cannot be read: " + ec.message());
  }
  const std::string ext = LowerExtension(path);
  Mesh mesh;
  if (ext == ".glb" || ext == ".gltf") {
    mesh = si::DecodeGltf(path, ext == ".glb", options);
  } else if (ext == ".obj") {
    mesh = si::DecodeObj(path, options);
  } else if (ext == ".ply") {
    mesh = si::DecodePly(path, options);
  } else if (ext == ".ifc") {
    mesh = si::DecodeIfc(path, options);
  } else {
    ThrowInput(path, "extension",
               "unknown scene format '" + PrintableExcerpt(ext) +
                   "' (expected .glb, .gltf, .obj, .ply or .ifc)");
  }
  mesh.Validate(path);  // before welding, so that NaN vertices are reported, not merged away
  if (ResolveUpAxis(path, options).up == UpAxis::kZUp) ConvertZUpToYUp(&mesh);
  si::WeldVertices(&mesh);
  si::CompactInstanceIds(&mesh);
  mesh.Validate(path);
  return mesh;
}

}  // namespace safevln
