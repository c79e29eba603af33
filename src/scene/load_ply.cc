// Stanford PLY (ascii, binary little/big endian). Our own parser for exact errors (assimp reads
// "nan" as 0). Face properties instance_id / object_id / segment_id, class_id / category_id
// and material_id become labels; "comment safevln class|material" lines (written by SavePly)
// carry class names and material albedos.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>

#include "loader_internal.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/printable.h"

namespace safevln::scene_internal {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> ParseType(const std::string& s) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [name, type] : kNames) {
    if (s == name) return type;
  }
  return std::nullopt;
}

size_t TypeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

// Whether an ASCII value fits its declared integer type (binary values fit by construction;
// float properties are checked where they are used).
bool FitsType(double v, PlyType t) {
  auto in = [v](double lo, double hi) { return v >= lo && v <= hi && v == std::floor(v); };
  switch (t) {
    case PlyType::kInt8:
      return in(-128, 127);
    case PlyType::kUint8:
      return in(0, 255);
    case PlyType::kInt16:
      return in(-32768, 32767);
    case PlyType::kUint16:
      return in(0, 65535);
    case PlyType::kInt32:
      return in(-2147483648.0, 2147483647.0);
    case PlyType::kUint32:
      return in(0, 4294967295.0);
    case PlyType::kFloat32:
    case PlyType::kFloat64:
      return true;
  }
  return false;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::map<int, std::string> class_names;  // from "comment safevln class"
  std::map<int, Material> materials;       // from "comment safevln material"
  size_t data_offset = 0;
  size_t header_lines = 0;
};

PlyHeader ParseHeader(const std::string& path, const std::string& bytes) {
  auto fail = [&](size_t line, const std::string& problem) {
    ThrowInput(path, "ply: header line " + std::to_string(line), problem);
  };
  if (bytes.compare(0, 3, "ply") != 0 || bytes.size() < 4 ||
      (bytes[3] != '\n' && bytes[3] != '\r')) {
    ThrowInput(path, "ply", "not a PLY file (expected 'ply' on the first line)");
  }
  PlyHeader h;
  size_t at = 0;
  bool has_format = false;
  for (size_t line_no = 1;; ++line_no) {
    const size_t end = bytes.find('\n', at);
    if (end == std::string::npos) ThrowInput(path, "ply", "truncated header (no end_header)");
    std::string line = bytes.substr(at, end - at);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    at = end + 1;
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (line_no == 1 || key.empty() || key == "obj_info") continue;
    if (key == "end_header") {
      h.header_lines = line_no;
      break;
    }
    if (key == "comment") {
      std::string tag, kind;
      int id;
      if (in >> tag >> kind >> id && tag == "safevln") {
        std::string rest;
        if (kind == "class") {
          std::getline(in >> std::ws, rest);
          h.class_names[id] = rest;
        } else if (kind == "material") {
          Material m;
          in >> m.albedo.x() >> m.albedo.y() >> m.albedo.z();
          std::getline(in >> std::ws, m.name);
          if (in.fail() || !AllFinite(m.albedo)) fail(line_no, "bad safevln material comment");
          h.materials[id] = m;
        }
      }
    } else if (key == "format") {
      std::string f;
      in >> f;
      if (f == "ascii") {
        h.format = PlyFormat::kAscii;
      } else if (f == "binary_little_endian") {
        h.format = PlyFormat::kBinaryLittle;
      } else if (f == "binary_big_endian") {
        h.format = PlyFormat::kBinaryBig;
      } else {
        fail(line_no, "unknown format '" + PrintableExcerpt(f) + "'");
      }
      has_format = true;
    } else if (key == "element") {
      PlyElement e;
      long long count = -1;
      if (!(in >> e.name >> count) || count < 0) fail(line_no, "expected 'element <name> <count>'");
      e.count = static_cast<size_t>(count);
      h.elements.push_back(e);
    } else if (key == "property") {
      if (h.elements.empty()) fail(line_no, "property before any element");
      PlyProperty p;
      std::string type;
      in >> type;
      if (type == "list") {
        std::string count_type, item_type;
        in >> count_type >> item_type >> p.name;
        const auto ct = ParseType(count_type), it = ParseType(item_type);
        if (!ct || !it || p.name.empty())
          fail(line_no, "expected 'property list <type> <type> <name>'");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
      } else {
        in >> p.name;
        const auto t = ParseType(type);
        if (!t || p.name.empty())
          fail(line_no, "unknown property type '" + PrintableExcerpt(type) + "'");
        p.type = *t;
      }
      h.elements.back().properties.push_back(p);
    } else {
      fail(line_no, "unknown header keyword '" + PrintableExcerpt(key, 32) + "'");
    }
  }
  if (!has_format) ThrowInput(path, "ply", "header has no format line");
  h.data_offset = at;
  h.header_lines += 1;  // the body's first line
  return h;
}

// Reads scalars in file order from the ascii or binary body, with bounds checks.
class PlyBody {
 public:
  PlyBody(const std::string& path, const std::string& bytes, const PlyHeader& h)
      : path_(path), bytes_(bytes), pos_(h.data_offset), format_(h.format), line_(h.header_lines) {}

  void SetContext(const std::string* element, size_t item, size_t count) {
    element_ = element;
    item_ = item;
    count_ = count;
  }

  double Read(PlyType t) { return format_ == PlyFormat::kAscii ? ReadAscii(t) : ReadBinary(t); }

 private:
  [[noreturn]] void Truncated() const {
    ThrowInput(path_, "ply",
               "truncated file (" + *element_ + " " + std::to_string(item_) + " of " +
                   std::to_string(count_) + " is incomplete)");
  }

  double ReadAscii(PlyType t) {
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= bytes_.size()) Truncated();
    const size_t start = pos_;
    while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    double v = 0;
    const char* b = bytes_.data() + start;
    const char* e = bytes_.data() + pos_;
    if (*b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e) {
      ThrowInput(path_, "ply: line " + std::to_string(line_),
                 "bad number '" + PrintableExcerpt(bytes_.substr(start, pos_ - start), 32) + "'");
    }
    if (!FitsType(v, t)) {
      ThrowInput(path_, "ply: line " + std::to_string(line_),
                 "value " + std::string(b, e) + " does not fit its property type");
    }
    return v;
  }

  double ReadBinary(PlyType t) {
    const size_t n = TypeSize(t);
    if (pos_ + n > bytes_.size()) Truncated();
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    if (format_ == PlyFormat::kBinaryBig) std::reverse(b, b + n);
    switch (t) {
      case PlyType::kInt8:
        return static_cast<int8_t>(b[0]);
      case PlyType::kUint8:
        return b[0];
      case PlyType::kInt16: {
        int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::kUint16: {
        uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::kInt32: {
        int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kUint32: {
        uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kFloat32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kFloat64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0;
  }

  const std::string& path_;
  const std::string& bytes_;
  size_t pos_;
  PlyFormat format_;
  size_t line_;
  const std::string* element_ = nullptr;
  size_t item_ = 0, count_ = 0;
};

class PlyReader {
 public:
  PlyReader(const std::string& path, const std::string& bytes)
      : path_(path), header_(ParseHeader(path, bytes)), body_(path, bytes, header_) {}

  Mesh Read() {
    for (const auto& e : header_.elements) {
      for (size_t i = 0; i < e.count; ++i) {
        body_.SetContext(&e.name, i, e.count);
        if (e.name == "vertex") {
          ReadVertex(e, i);
        } else if (e.name == "face") {
          ReadFace(e, i);
        } else {
          for (const auto& p : e.properties) ReadProperty(p);
        }
      }
    }
    Finish();
    return std::move(mesh_);
  }

 private:
  std::vector<double> ReadProperty(const PlyProperty& p) {
    if (!p.is_list) return {body_.Read(p.type)};
    const double n = body_.Read(p.count_type);
    if (!(n >= 0 && n <= 1 << 16)) ThrowInput(path_, "ply", "bad list length " + std::to_string(n));
    std::vector<double> values(static_cast<size_t>(n));
    for (double& v : values) v = body_.Read(p.type);
    return values;
  }

  void ReadVertex(const PlyElement& e, size_t index) {
    Vec3f v(NAN, NAN, NAN);
    Vec3f color(-1, -1, -1);
    for (const auto& p : e.properties) {
      const auto values = ReadProperty(p);
      if (p.is_list) continue;
      const double x = values[0];
      const int axis = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
      if (axis >= 0) v[axis] = static_cast<float>(x);
      const int c = p.name == "red" ? 0 : p.name == "green" ? 1 : p.name == "blue" ? 2 : -1;
      if (c >= 0) {
        color[c] = p.type == PlyType::kUint8 ? SrgbToLinear(static_cast<uint8_t>(x))
                                             : static_cast<float>(x);
      }
    }
    if (!AllFinite(v)) {
      ThrowInput(path_, "ply: vertex " + std::to_string(index),
                 "missing or non-finite coordinate (x, y, z)");
    }
    mesh_.vertices.push_back(v);
    if (color.minCoeff() >= 0) {
      color_sum_ += color.cast<double>();
      ++color_count_;
    }
  }

  void ReadFace(const PlyElement& e, size_t index) {
    std::vector<double> idx;
    TriangleLabel label{0, -1, -1};
    int material = -1;
    for (const auto& p : e.properties) {
      auto values = ReadProperty(p);
      if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        idx = std::move(values);
      } else if (!p.is_list) {
        const bool used = p.name == "instance_id" || p.name == "object_id" ||
                          p.name == "segment_id" || p.name == "class_id" ||
                          p.name == "category_id" || p.name == "material_id";
        if (used && !(values[0] >= -2147483648.0 && values[0] <= 2147483647.0)) {
          ThrowInput(path_, "ply: face " + std::to_string(index), p.name + " out of range");
        }
        const int v = used ? static_cast<int>(values[0]) : 0;
        if (p.name == "instance_id" || p.name == "object_id" || p.name == "segment_id") {
          label.instance_id = v;
        } else if (p.name == "class_id" || p.name == "category_id") {
          if (v >= 0) label.class_id = ClassOf(v, p.name == "category_id" ? "category_" : "class_");
        } else if (p.name == "material_id") {
          material = v;
        }
      }
    }
    for (double i : idx) {
      if (!(i >= 0 && i < static_cast<double>(mesh_.vertices.size()))) {
        ThrowInput(path_, "ply: face " + std::to_string(index),
                   "vertex index " + std::to_string(static_cast<long long>(i)) + " out of range (" +
                       std::to_string(mesh_.vertices.size()) + " vertices)");
      }
    }
    if (label.class_id < 0) label.class_id = mesh_.ClassId("object");
    for (size_t k = 1; k + 1 < idx.size(); ++k) {
      faces_.push_back({static_cast<uint32_t>(idx[0]), static_cast<uint32_t>(idx[k]),
                        static_cast<uint32_t>(idx[k + 1])});
      face_material_.push_back(material);
      face_label_.push_back(label);
    }
  }

  int32_t ClassOf(int id, const char* prefix) {
    auto it = header_.class_names.find(id);
    return mesh_.ClassId(it != header_.class_names.end() ? it->second
                                                         : prefix + std::to_string(id));
  }

  // Materials are known only after all faces: ids from comments, else one default material
  // coloured by the mean vertex colour.
  void Finish() {
    std::map<int, uint32_t> material_of;
    for (size_t t = 0; t < faces_.size(); ++t) {
      const int id = face_material_[t];
      auto it = material_of.find(id);
      if (it == material_of.end()) {
        auto known = header_.materials.find(id);
        const uint32_t m =
            known != header_.materials.end()
                ? mesh_.AddMaterial(known->second.name, known->second.albedo)
                : mesh_.AddMaterial(id < 0 ? "default" : "material_" + std::to_string(id),
                                    DefaultAlbedo());
        it = material_of.emplace(id, m).first;
      }
      PushTriangle(&mesh_, faces_[t][0], faces_[t][1], faces_[t][2], it->second, face_label_[t]);
    }
  }

  Vec3f DefaultAlbedo() const {
    if (color_count_ == 0) return Vec3f(0.7f, 0.7f, 0.7f);
    return (color_sum_ / static_cast<double>(color_count_)).cast<float>();
  }

  const std::string& path_;
  PlyHeader header_;
  PlyBody body_;
  Mesh mesh_;
  std::vector<std::array<uint32_t, 3>> faces_;
  std::vector<int> face_material_;
  std::vector<TriangleLabel> face_label_;
  Vec3d color_sum_ = Vec3d::Zero();
  size_t color_count_ = 0;
};

}  // namespace

Mesh DecodePly(const std::string& path, const LoadOptions&) {
  const std::string bytes = ReadFileBytes(path);
  return PlyReader(path, bytes).Read();
}

}  // namespace safevln::scene_internal
