// OBJ and PLY writers. Coordinates are written in the Habitat frame (y up), which is what
// LoadMesh() assumes for .obj/.ply by default, so files round-trip unchanged.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "loader_internal.h"
#include "safevln/core/check.h"
#include "safevln/core/file_io.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

// %.9g round-trips every float exactly.
void AppendFloat(std::string* out, float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(v));
  *out += buf;
}

std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '#') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

// Unique, non-empty material names (MTL looks materials up by name).
std::vector<std::string> MaterialNames(const Mesh& mesh) {
  std::vector<std::string> names;
  std::set<std::string> used;
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    std::string n = OneLine(mesh.materials[i].name);
    if (n.empty() || used.count(n)) n += (n.empty() ? "material_" : "_") + std::to_string(i);
    used.insert(n);
    names.push_back(n);
  }
  return names;
}

std::string ClassName(const Mesh& mesh, int32_t class_id) {
  if (class_id < 0 || class_id >= static_cast<int32_t>(mesh.class_names.size())) return "object";
  const std::string n = OneLine(mesh.class_names[class_id]);
  return n.empty() ? "object" : n;
}

template <typename T>
void AppendBinary(std::string* out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian host
  out->append(b, sizeof(T));
}

}  // namespace

void SaveObj(const Mesh& mesh, const std::string& path) {
  mesh.CheckConsistent();
  const std::filesystem::path p(path);
  const std::string mtl_name = p.stem().string() + ".mtl";
  const auto names = MaterialNames(mesh);
  std::string mtl = "# safevln materials\n";
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    mtl += "newmtl " + names[i] + "\nKd ";
    for (int k = 0; k < 3; ++k) {
      AppendFloat(&mtl, mesh.materials[i].albedo[k]);
      mtl += k < 2 ? " " : "\n";
    }
  }
  std::string obj = "# safevln scene: " + std::to_string(mesh.vertices.size()) + " vertices, " +
                    std::to_string(mesh.triangles.size()) + " triangles\nmtllib " + mtl_name + "\n";
  for (const auto& v : mesh.vertices) {
    obj += "v ";
    for (int k = 0; k < 3; ++k) {
      AppendFloat(&obj, v[k]);
      obj += k < 2 ? " " : "\n";
    }
  }
  // "<class>.<instance>": ClassFromName() drops the numeric suffix again on load.
  TriangleLabel last{-2, -2, -2};
  int64_t last_material = -1;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const TriangleLabel& l = mesh.triangle_labels[t];
    if (l.instance_id != last.instance_id || l.class_id != last.class_id) {
      obj += "o " + ClassName(mesh, l.class_id);
      if (l.instance_id >= 0) obj += "." + std::to_string(l.instance_id);
      obj += "\n";
      last = l;
    }
    if (mesh.triangle_material[t] != last_material) {
      last_material = mesh.triangle_material[t];
      obj += "usemtl " + names[last_material] + "\n";
    }
    const auto& tri = mesh.triangles[t];
    obj += "f " + std::to_string(tri[0] + 1) + " " + std::to_string(tri[1] + 1) + " " +
           std::to_string(tri[2] + 1) + "\n";
  }
  WriteFileAtomic((p.parent_path() / mtl_name).string(), mtl);
  WriteFileAtomic(path, obj);
}

void SavePly(const Mesh& mesh, const std::string& path) {
  mesh.CheckConsistent();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by safevln\n";
  for (size_t i = 0; i < mesh.class_names.size(); ++i) {
    out += "comment safevln class " + std::to_string(i) + " " + ClassName(mesh, i) + "\n";
  }
  const auto names = MaterialNames(mesh);
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    out += "comment safevln material " + std::to_string(i);
    for (int k = 0; k < 3; ++k) {
      out += " ";
      AppendFloat(&out, mesh.materials[i].albedo[k]);
    }
    out += " " + names[i] + "\n";
  }
  out += "element vertex " + std::to_string(mesh.vertices.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\n";
  out += "element face " + std::to_string(mesh.triangles.size()) +
         "\nproperty list uchar uint vertex_indices\nproperty int instance_id\n"
         "property int class_id\nproperty int material_id\nend_header\n";
  for (const auto& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) AppendBinary(&out, v[k]);
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    AppendBinary<uint8_t>(&out, 3);
    for (uint32_t i : mesh.triangles[t]) AppendBinary(&out, i);
    AppendBinary<int32_t>(&out, mesh.triangle_labels[t].instance_id);
    AppendBinary<int32_t>(&out, mesh.triangle_labels[t].class_id);
    AppendBinary<int32_t>(&out, static_cast<int32_t>(mesh.triangle_material[t]));
  }
  WriteFileAtomic(path, out);
}

}  // namespace safevln
