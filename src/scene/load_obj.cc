// Wavefront OBJ (+ MTL). Our own parser: assimp's silently reads "nan" and garbage as 0, and a
// scene with a wrong vertex is worse than a clear error with the line number.
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <unordered_map>

#include "loader_internal.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/printable.h"

namespace safevln::scene_internal {
namespace {

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// Calls fn(line_number, line) for each line; comments and blank lines are skipped.
template <typename Fn>
void ForEachLine(const std::string& path, const std::string& text, const char* format, Fn fn) {
  size_t start = 0;
  for (size_t line_no = 1; start < text.size(); ++line_no) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    for (char c : line) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
        ThrowInput(path, std::string(format) + ": line " + std::to_string(line_no),
                   "not a text file (control byte " + std::to_string(u) + ")");
      }
    }
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const auto words = SplitWords(line);
    if (!words.empty()) fn(line_no, words);
    start = end + 1;
  }
}

bool ParseFloat(std::string_view s, float* out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

struct MtlMaterial {
  std::string name;
  Vec3f albedo;
};

std::vector<MtlMaterial> ReadMtl(const std::string& path, const LoadOptions& options) {
  std::vector<MtlMaterial> out;
  if (!FileExists(path)) return out;  // a missing .mtl only costs colours
  const std::string text = ReadFileBytes(path);
  std::vector<bool> has_kd;
  ForEachLine(path, text, "mtl", [&](size_t line_no, const std::vector<std::string_view>& w) {
    if (w[0] == "newmtl") {
      std::string name = w.size() > 1 ? std::string(w[1]) : "";
      for (size_t i = 2; i < w.size(); ++i) name += " " + std::string(w[i]);
      out.push_back({name, Vec3f(0.8f, 0.8f, 0.8f)});
      has_kd.push_back(false);
    } else if (!out.empty() && w[0] == "Kd" && w.size() >= 4) {
      Vec3f kd;
      if (!ParseFloat(w[1], &kd.x()) || !ParseFloat(w[2], &kd.y()) || !ParseFloat(w[3], &kd.z()) ||
          !AllFinite(kd)) {
        ThrowInput(path, "mtl: line " + std::to_string(line_no), "Kd needs 3 finite numbers");
      }
      out.back().albedo = has_kd.back() ? out.back().albedo.cwiseProduct(kd) : kd;
      has_kd.back() = true;
    } else if (!out.empty() && w[0] == "map_Kd" && w.size() >= 2 && options.texture_colors) {
      Vec3f mean;
      const std::string tex = DirName(path) + "/" + std::string(w.back());
      if (MeanColorOfImageFile(tex, &mean)) {
        out.back().albedo = has_kd.back() ? out.back().albedo.cwiseProduct(mean) : mean;
        has_kd.back() = true;
      }
    }
  });
  for (auto& m : out) m.albedo = m.albedo.cwiseMax(0.0f).cwiseMin(1.0f);
  return out;
}

bool IsIgnoredStatement(std::string_view w) {
  static const char* const kIgnored[] = {
      "vt",    "vn",       "vp",       "s",          "l",         "p",     "cstype",
      "deg",   "bmat",     "step",     "curv",       "curv2",     "surf",  "parm",
      "trim",  "hole",     "scrv",     "sp",         "end",       "con",   "mg",
      "lod",   "usemap",   "maplib",   "shadow_obj", "trace_obj", "ctech", "stech",
      "bevel", "c_interp", "d_interp", "call",       "csh",       "res"};
  for (const char* k : kIgnored) {
    if (w == k) return true;
  }
  return false;
}

class ObjParser {
 public:
  ObjParser(const std::string& path, const LoadOptions& options) : path_(path), options_(options) {}

  Mesh Parse() {
    const std::string text = ReadFileBytes(path_);
    ForEachLine(path_, text, "obj", [&](size_t line_no, const std::vector<std::string_view>& w) {
      line_no_ = line_no;
      Statement(w);
    });
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void Fail(const std::string& problem) const {
    ThrowInput(path_, "obj: line " + std::to_string(line_no_), problem);
  }

  void Statement(const std::vector<std::string_view>& w) {
    if (w[0] == "v") {
      Vertex(w);
    } else if (w[0] == "f") {
      Face(w);
    } else if (w[0] == "o" || w[0] == "g") {
      if (w.size() > 1) BeginObject(JoinRest(w));
    } else if (w[0] == "usemtl") {
      material_ = w.size() > 1 ? MaterialIndex(JoinRest(w)) : DefaultMaterial();
    } else if (w[0] == "mtllib") {
      for (size_t i = 1; i < w.size(); ++i) {
        for (auto& m : ReadMtl(DirName(path_) + "/" + std::string(w[i]), options_)) {
          mtl_[m.name] = m.albedo;
        }
      }
    } else if (!IsIgnoredStatement(w[0])) {
      Fail("unknown statement '" + PrintableExcerpt(w[0], 32) + "'");
    }
  }

  static std::string JoinRest(const std::vector<std::string_view>& w) {
    std::string s(w[1]);
    for (size_t i = 2; i < w.size(); ++i) s += " " + std::string(w[i]);
    return s;
  }

  void Vertex(const std::vector<std::string_view>& w) {
    if (w.size() < 4) Fail("vertex needs 3 coordinates, got " + std::to_string(w.size() - 1));
    Vec3f v;
    for (int k = 0; k < 3; ++k) {
      if (!ParseFloat(w[k + 1], &v[k])) {
        Fail("bad vertex coordinate '" + PrintableExcerpt(w[k + 1], 32) + "'");
      }
      if (!std::isfinite(v[k])) {
        Fail("non-finite vertex coordinate '" + PrintableExcerpt(w[k + 1], 32) + "'");
      }
    }
    mesh_.vertices.push_back(v);
  }

  uint32_t FaceIndex(std::string_view token) const {
    const std::string_view head = token.substr(0, token.find('/'));
    long long i = 0;
    const auto r = std::from_chars(head.data(), head.data() + head.size(), i);
    if (r.ec != std::errc() || r.ptr != head.data() + head.size()) {
      Fail("bad face index '" + PrintableExcerpt(token, 32) + "'");
    }
    const long long n = static_cast<long long>(mesh_.vertices.size());
    const long long resolved = i < 0 ? n + i : i - 1;  // negative = relative to the last vertex
    if (i == 0 || resolved < 0 || resolved >= n) {
      Fail("face index " + std::to_string(i) + " out of range (" + std::to_string(n) +
           " vertices so far)");
    }
    return static_cast<uint32_t>(resolved);
  }

  void Face(const std::vector<std::string_view>& w) {
    if (w.size() < 4) Fail("face needs at least 3 vertices");
    std::vector<uint32_t> idx;
    for (size_t i = 1; i < w.size(); ++i) idx.push_back(FaceIndex(w[i]));
    if (object_ < 0) BeginObject("");
    if (!material_) material_ = DefaultMaterial();
    for (size_t i = 1; i + 1 < idx.size(); ++i) {
      PushTriangle(&mesh_, idx[0], idx[i], idx[i + 1], *material_, {object_, class_, -1});
    }
  }

  // Groups with the same name are one object ("o X" then "g X", or X split by materials).
  void BeginObject(const std::string& name) {
    auto it = objects_.find(name);
    if (it == objects_.end()) {
      const std::string cls = ClassFromName(name);
      const int32_t class_id = mesh_.ClassId(cls.empty() ? "object" : cls);
      it = objects_.emplace(name, std::make_pair(next_object_++, class_id)).first;
    }
    object_ = it->second.first;
    class_ = it->second.second;
  }

  uint32_t MaterialIndex(const std::string& name) {
    auto it = material_index_.find(name);
    if (it != material_index_.end()) return it->second;
    auto kd = mtl_.find(name);
    const uint32_t m =
        mesh_.AddMaterial(name, kd != mtl_.end() ? kd->second : Vec3f(0.7f, 0.7f, 0.7f));
    material_index_[name] = m;
    return m;
  }

  uint32_t DefaultMaterial() { return MaterialIndex("default"); }

  const std::string& path_;
  const LoadOptions& options_;
  Mesh mesh_;
  size_t line_no_ = 0;
  std::unordered_map<std::string, Vec3f> mtl_;
  std::unordered_map<std::string, uint32_t> material_index_;
  std::optional<uint32_t> material_;
  std::unordered_map<std::string, std::pair<int32_t, int32_t>>
      objects_;  // name -> (instance, class)
  int32_t object_ = -1;
  int32_t class_ = -1;
  int32_t next_object_ = 0;
};

}  // namespace

Mesh DecodeObj(const std::string& path, const LoadOptions& options) {
  return ObjParser(path, options).Parse();
}

}  // namespace safevln::scene_internal
