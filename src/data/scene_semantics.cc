#include "safevln/data/scene_semantics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "py_json.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

ordered_json VecJson(const Vec3f& v) {
  return ordered_json::array({detail::Widen(v.x()), detail::Widen(v.y()), detail::Widen(v.z())});
}

class Parser {
 public:
  explicit Parser(const std::string& file) : file_(file) {}
  const json& Get(const json& j, const char* key, const std::string& where) const {
    if (!j.is_object()) Fail(where, "expected an object");
    const auto it = j.find(key);
    if (it == j.end()) Fail(where + "." + key, "missing field");
    return *it;
  }
  std::string String(const json& j, const char* key, const std::string& where) const {
    const json& v = Get(j, key, where);
    if (!v.is_string()) Fail(where + "." + key, "expected a string");
    return v.get<std::string>();
  }
  int Int(const json& j, const char* key, const std::string& where) const {
    const json& v = Get(j, key, where);
    if (!v.is_number_integer()) Fail(where + "." + key, "expected an integer");
    return v.get<int>();
  }
  Vec3f Vec(const json& j, const char* key, const std::string& where) const {
    const json& v = Get(j, key, where);
    if (!v.is_array() || v.size() != 3) Fail(where + "." + key, "expected [x, y, z]");
    Vec3f out;
    for (int k = 0; k < 3; ++k) {
      if (!v[k].is_number()) Fail(where + "." + key, "expected finite numbers");
      out[k] = v[k].get<float>();
    }
    if (!AllFinite(out)) Fail(where + "." + key, "expected finite numbers");
    return out;
  }
  const json& Array(const json& j, const char* key) const {
    const json& v = Get(j, key, "");
    if (!v.is_array()) Fail(key, "expected an array");
    return v;
  }
  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    ThrowInput(file_, field, problem);
  }

 private:
  const std::string& file_;
};

float PointRectDistance2D(float x, float z, const Aabb& b) {
  const float dx = std::max({b.min.x() - x, 0.0f, x - b.max.x()});
  const float dz = std::max({b.min.z() - z, 0.0f, z - b.max.z()});
  return std::hypot(dx, dz);
}

float PointSegmentDistance2D(float px, float pz, const Vec3f& a, const Vec3f& b) {
  const float ux = b.x() - a.x(), uz = b.z() - a.z();
  const float len2 = ux * ux + uz * uz;
  float t = len2 > 0 ? ((px - a.x()) * ux + (pz - a.z()) * uz) / len2 : 0.0f;
  t = std::clamp(t, 0.0f, 1.0f);
  return std::hypot(px - (a.x() + t * ux), pz - (a.z() + t * uz));
}

// Liang-Barsky clip of the segment against the rectangle: true when they share a point.
bool SegmentHitsRect(const Vec3f& a, const Vec3f& b, const Aabb& r) {
  float t0 = 0, t1 = 1;
  const float d[2] = {b.x() - a.x(), b.z() - a.z()};
  const float p0[2] = {a.x(), a.z()};
  const float lo[2] = {r.min.x(), r.min.z()}, hi[2] = {r.max.x(), r.max.z()};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (p0[k] < lo[k] || p0[k] > hi[k]) return false;
      continue;
    }
    float ta = (lo[k] - p0[k]) / d[k], tb = (hi[k] - p0[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

std::optional<int> SceneSemantics::RoomAt(const Vec3f& p, float margin) const {
  for (size_t i = 0; i < rooms.size(); ++i) {
    const Aabb& b = rooms[i].bounds;
    if (p.x() >= b.min.x() + margin && p.x() <= b.max.x() - margin && p.z() >= b.min.z() + margin &&
        p.z() <= b.max.z() - margin) {
      return static_cast<int>(i);
    }
  }
  return std::nullopt;
}

bool SceneSemantics::operator==(const SceneSemantics& o) const {
  if (class_names != o.class_names || rooms.size() != o.rooms.size() ||
      objects.size() != o.objects.size()) {
    return false;
  }
  for (size_t i = 0; i < rooms.size(); ++i) {
    const Room &a = rooms[i], &b = o.rooms[i];
    if (a.type != b.type || a.bounds.min != b.bounds.min || a.bounds.max != b.bounds.max) {
      return false;
    }
  }
  for (size_t i = 0; i < objects.size(); ++i) {
    const SceneObject &a = objects[i], &b = o.objects[i];
    if (a.instance_id != b.instance_id || a.class_name != b.class_name || a.room_id != b.room_id ||
        a.colour != b.colour || a.bounds.min != b.bounds.min || a.bounds.max != b.bounds.max) {
      return false;
    }
  }
  return true;
}

bool IsStructuralClass(const std::string& c) {
  return c == "wall" || c == "floor" || c == "ceiling" || c == "pit" || c.empty();
}

std::string ColourName(const Vec3f& c) {
  struct Named {
    const char* name;
    Vec3f rgb;
  };
  // Palette of the house generator's materials (furniture.cc), named as people name them.
  static const Named kNames[] = {
      {"white", {0.92f, 0.92f, 0.9f}},        {"black", {0.08f, 0.08f, 0.09f}},
      {"gray", {0.5f, 0.52f, 0.55f}},         {"dark gray", {0.3f, 0.3f, 0.33f}},
      {"silver", {0.78f, 0.83f, 0.9f}},       {"wooden", {0.55f, 0.38f, 0.22f}},
      {"light wooden", {0.75f, 0.6f, 0.42f}}, {"dark wooden", {0.3f, 0.2f, 0.12f}},
      {"red", {0.75f, 0.2f, 0.15f}},          {"maroon", {0.55f, 0.3f, 0.25f}},
      {"blue", {0.2f, 0.32f, 0.7f}},          {"light blue", {0.55f, 0.65f, 0.8f}},
      {"green", {0.25f, 0.55f, 0.25f}},       {"dark green", {0.3f, 0.45f, 0.35f}},
      {"yellow", {0.85f, 0.7f, 0.2f}},        {"beige", {0.85f, 0.72f, 0.6f}},
      {"brick", {0.6f, 0.3f, 0.22f}},         {"teal", {0.35f, 0.6f, 0.75f}},
  };
  const Named* best = &kNames[0];
  for (const Named& n : kNames) {
    if ((n.rgb - c).squaredNorm() < (best->rgb - c).squaredNorm()) best = &n;
  }
  return best->name;
}

SceneSemantics ExtractSemantics(const Mesh& mesh, bool colours) {
  SceneSemantics s;
  s.class_names = mesh.class_names;
  s.rooms = mesh.rooms;
  std::map<int, SceneObject> by_instance;
  for (size_t t = 0; t < mesh.NumTriangles(); ++t) {
    const TriangleLabel& l = mesh.triangle_labels[t];
    if (l.instance_id < 0) continue;
    SceneObject& o = by_instance[l.instance_id];
    if (o.instance_id < 0) {
      o.instance_id = l.instance_id;
      o.class_name = l.class_id >= 0 && l.class_id < static_cast<int>(mesh.class_names.size())
                         ? mesh.class_names[static_cast<size_t>(l.class_id)]
                         : "";
      o.room_id = l.room_id;
    }
    for (uint32_t v : mesh.triangles[t]) o.bounds.Extend(mesh.vertices[v]);
  }
  std::map<int, std::map<uint32_t, double>> material_area;  // instance -> material -> m2
  if (colours) {
    for (size_t t = 0; t < mesh.NumTriangles(); ++t) {
      const int id = mesh.triangle_labels[t].instance_id;
      if (id < 0) continue;
      const auto& tri = mesh.triangles[t];
      const Vec3f& a = mesh.vertices[tri[0]];
      material_area[id][mesh.triangle_material[t]] +=
          0.5 * (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a).norm();
    }
  }
  for (auto& [id, o] : by_instance) {
    if (colours && !IsStructuralClass(o.class_name)) {
      const auto& areas = material_area[id];
      const auto largest =
          std::max_element(areas.begin(), areas.end(),
                           [](const auto& x, const auto& y) { return x.second < y.second; });
      if (largest != areas.end()) o.colour = ColourName(mesh.materials[largest->first].albedo);
    }
    s.objects.push_back(std::move(o));
  }
  return s;
}

float HorizontalDistanceToBox(const Vec3f& p, const Aabb& box) {
  return PointRectDistance2D(p.x(), p.z(), box);
}

float HorizontalSegmentBoxDistance(const Vec3f& a, const Vec3f& b, const Aabb& box) {
  if (SegmentHitsRect(a, b, box)) return 0.0f;
  float d =
      std::min(PointRectDistance2D(a.x(), a.z(), box), PointRectDistance2D(b.x(), b.z(), box));
  for (float x : {box.min.x(), box.max.x()}) {
    for (float z : {box.min.z(), box.max.z()}) d = std::min(d, PointSegmentDistance2D(x, z, a, b));
  }
  return d;
}

ordered_json SemanticsToJson(const SceneSemantics& s) {
  ordered_json j;
  j["class_names"] = s.class_names;
  j["rooms"] = ordered_json::array();
  for (size_t i = 0; i < s.rooms.size(); ++i) {
    const Room& r = s.rooms[i];
    j["rooms"].push_back({{"id", i},
                          {"type", r.type},
                          {"min", VecJson(r.bounds.min)},
                          {"max", VecJson(r.bounds.max)}});
  }
  j["objects"] = ordered_json::array();
  for (const SceneObject& o : s.objects) {
    j["objects"].push_back({{"instance_id", o.instance_id},
                            {"class", o.class_name},
                            {"room_id", o.room_id},
                            {"min", VecJson(o.bounds.min)},
                            {"max", VecJson(o.bounds.max)}});
    if (!o.colour.empty()) j["objects"].back()["colour"] = o.colour;
  }
  return j;
}

SceneSemantics SemanticsFromJson(const json& j, const std::string& file) {
  const Parser p(file);
  SceneSemantics s;
  for (const json& c : p.Array(j, "class_names")) {
    if (!c.is_string()) p.Fail("class_names", "expected strings");
    s.class_names.push_back(c.get<std::string>());
  }
  const json& rooms = p.Array(j, "rooms");
  for (size_t i = 0; i < rooms.size(); ++i) {
    const std::string where = "rooms[" + std::to_string(i) + "]";
    if (p.Int(rooms[i], "id", where) != static_cast<int>(i))
      p.Fail(where + ".id", "expected " + std::to_string(i));
    Room r;
    r.type = p.String(rooms[i], "type", where);
    r.bounds.min = p.Vec(rooms[i], "min", where);
    r.bounds.max = p.Vec(rooms[i], "max", where);
    s.rooms.push_back(r);
  }
  const json& objects = p.Array(j, "objects");
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string where = "objects[" + std::to_string(i) + "]";
    SceneObject o;
    o.instance_id = p.Int(objects[i], "instance_id", where);
    o.class_name = p.String(objects[i], "class", where);
    o.room_id = p.Int(objects[i], "room_id", where);
    if (o.room_id < -1 || o.room_id >= static_cast<int>(s.rooms.size())) {
      p.Fail(where + ".room_id", "expected -1 or a room index");
    }
    o.bounds.min = p.Vec(objects[i], "min", where);
    o.bounds.max = p.Vec(objects[i], "max", where);
    if (objects[i].contains("colour")) o.colour = p.String(objects[i], "colour", where);
    s.objects.push_back(o);
  }
  return s;
}

void WriteSceneSemantics(const std::string& path, const SceneSemantics& s) {
  WriteFileAtomic(path, detail::DumpPython(SemanticsToJson(s)) + "\n");
}

SceneSemantics ReadSceneSemantics(const std::string& path) {
  return SemanticsFromJson(ReadJsonFile(path), path);
}

}  // namespace safevln
