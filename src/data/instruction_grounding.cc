#include "safevln/data/instruction_grounding.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/scene_semantics.h"
#include "safevln/data/vocab.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

constexpr float kCameraHeightM = 1.25f;  // R2R-CE's camera height above the floor
constexpr float kSampleStepM = 0.25f;

struct LoadedScene {
  SceneSemantics semantics;
  std::unique_ptr<RayScene> rays;
  std::map<int, const SceneObject*> by_instance;
  std::vector<LexiconEntry> lexicon;
};

std::unique_ptr<LoadedScene> LoadScene(const std::string& scenes_dir, const std::string& scene_id) {
  const std::string mesh_path = scenes_dir + "/" + scene_id;
  const std::string stem = mesh_path.substr(0, mesh_path.find_last_of('.'));
  auto s = std::make_unique<LoadedScene>();
  s->semantics = ReadSceneSemantics(stem + ".semantic.json");
  s->rays = std::make_unique<RayScene>(LoadMesh(mesh_path));
  for (const SceneObject& o : s->semantics.objects) s->by_instance[o.instance_id] = &o;
  std::vector<std::string> room_types;
  for (const Room& r : s->semantics.rooms) room_types.push_back(r.type);
  s->lexicon = InstructionLexicon(room_types, s->semantics.class_names);
  return s;
}

// Points along the path every kSampleStepM (start and goal included).
std::vector<Vec3f> SamplePath(const std::vector<Vec3f>& p) {
  std::vector<Vec3f> out;
  for (size_t s = 0; s + 1 < p.size(); ++s) {
    const float len = (p[s + 1] - p[s]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / kSampleStepM)));
    for (int k = 0; k < n; ++k)
      out.push_back(p[s] + (static_cast<float>(k) / n) * (p[s + 1] - p[s]));
  }
  out.push_back(p.back());
  return out;
}

Vec3f ClosestPointOfBox(const Aabb& b, const Vec3f& p) { return p.cwiseMax(b.min).cwiseMin(b.max); }

// Unoccluded line of sight from the camera above `floor_point` to the object's box.
bool Sees(const RayScene& rays, const Vec3f& floor_point, const SceneObject& o) {
  const Vec3f eye = floor_point + Vec3f(0, kCameraHeightM, 0);
  for (const Vec3f& target :
       {Vec3f((o.bounds.min + o.bounds.max) / 2), ClosestPointOfBox(o.bounds, eye)}) {
    const Vec3f d = target - eye;
    const float dist = d.norm();
    if (dist < 1e-3f) return true;
    const auto hit = rays.Cast(eye, d / dist, dist + 0.05f);
    if (!hit || hit->label.instance_id == o.instance_id || hit->distance >= dist - 0.02f)
      return true;
  }
  return false;
}

bool VisibleFromPoints(const RayScene& rays, const std::vector<Vec3f>& points, const SceneObject& o,
                       float radius_m) {
  for (const Vec3f& p : points) {
    if (HorizontalDistanceToBox(p, o.bounds) <= radius_m + 1e-3f && Sees(rays, p, o)) return true;
  }
  return false;
}

bool TurnMatches(const std::string& direction, TurnKind k) {
  if (direction == "around") return k == TurnKind::kAround;
  if (direction == "left") return k == TurnKind::kLeft || k == TurnKind::kSlightLeft;
  if (direction == "right") return k == TurnKind::kRight || k == TurnKind::kSlightRight;
  return false;
}

// "left" / "right": the side of the walking direction on the path segment nearest the object.
std::string SideOfPath(const std::vector<Vec3f>& p, const SceneObject& o) {
  size_t seg = 0;
  float best = INFINITY;
  for (size_t k = 0; k + 1 < p.size(); ++k) {
    const float d = HorizontalSegmentBoxDistance(p[k], p[k + 1], o.bounds);
    if (d < best) best = d, seg = k;
  }
  const Vec3f c = (o.bounds.min + o.bounds.max) / 2;
  const Vec3f u = p[seg + 1] - p[seg], w = c - p[seg];
  return u.z() * w.x() - u.x() * w.z() > 0 ? "left" : "right";  // Habitat: left is +cross
}

int CountToken(const std::string& text, const char* word) {
  int n = 0;
  for (const std::string& t : Tokenize(text)) n += t == word;
  return n;
}

// The problems of one instruction; `claims` counts what was checked.
std::vector<std::string> CheckOne(const Episode& e, const nlohmann::json& m, const LoadedScene& s,
                                  const InstructionConfig& cfg, int* claims) {
  std::vector<std::string> out;
  const std::vector<Vec3f>& p = e.reference_path;
  const std::vector<Vec3f> samples = SamplePath(p);
  const std::string& text = e.instruction.instruction_text;
  auto object = [&](const nlohmann::json& id) -> const SceneObject* {
    const auto it = s.by_instance.find(id.get<int>());
    if (it == s.by_instance.end())
      out.push_back("names instance " + id.dump() + ", not in the scene");
    return it == s.by_instance.end() ? nullptr : it->second;
  };
  std::set<std::string> named_classes, named_rooms;
  const int stop_id = m.at("stop_object").is_null() ? -1 : m.at("stop_object").get<int>();
  for (const auto& o : m.at("objects_named")) {
    ++*claims;
    const SceneObject* obj = object(o.at("instance_id"));
    if (!obj) continue;
    named_classes.insert(obj->class_name);
    const bool stop = obj->instance_id == stop_id;
    const bool seen = stop ? VisibleFromPoints(*s.rays, {p.back()}, *obj, cfg.stop_radius_m)
                           : VisibleFromPoints(*s.rays, samples, *obj, cfg.landmark_radius_m);
    if (!seen) {
      out.push_back("the " + obj->class_name + " (instance " + std::to_string(obj->instance_id) +
                    (stop ? ") is not visible within 1.5 m of the goal"
                          : ") is not visible within 1.5 m of the path"));
    }
  }
  for (const auto& r : m.at("rooms_named")) named_rooms.insert(r.at("type").get<std::string>());
  int left = 0, right = 0;
  for (const auto& t : m.at("turns_named")) {
    ++*claims;
    const int v = t.at("vertex").get<int>();
    const std::string d = t.at("direction").get<std::string>();
    left += d == "left", right += d == "right";
    if (v < 0 || v + 1 >= static_cast<int>(p.size())) {
      out.push_back("turn at vertex " + std::to_string(v) + " outside the path");
      continue;
    }
    const double before = v == 0 ? YawFromQuat(e.start_rotation) : YawTowards(p[v - 1], p[v]);
    if (!TurnMatches(d, ClassifyTurn(YawTowards(p[v], p[v + 1]) - before))) {
      out.push_back("says turn " + d + " at path point " + std::to_string(v) +
                    ", where the path does not");
    }
  }
  for (const auto& sd : m.at("sides_named")) {
    ++*claims;
    const std::string side = sd.at("side").get<std::string>();
    left += side == "left", right += side == "right";
    const SceneObject* obj = object(sd.at("instance_id"));
    if (obj && SideOfPath(p, *obj) != side) {
      out.push_back("puts the " + obj->class_name + " on the " + side +
                    ", it is on the other side");
    }
  }
  if (CountToken(text, "left") != left || CountToken(text, "right") != right) {
    out.push_back("says left/right " + std::to_string(CountToken(text, "left")) + "/" +
                  std::to_string(CountToken(text, "right")) + " times, claims " +
                  std::to_string(left) + "/" + std::to_string(right));
  }
  for (const LexiconEntry& mention : FindMentions(text, s.lexicon)) {
    const auto& claimed = mention.is_room ? named_rooms : named_classes;
    if (!claimed.count(mention.canonical)) {
      out.push_back("names '" + mention.phrase + "' (" + mention.canonical + "), not a claim");
    }
  }
  return out;
}

}  // namespace

void KeepVisibleLandmarks(const SceneSemantics& sem, const RayScene& rays,
                          const InstructionConfig& cfg, PathDescription* d) {
  const std::vector<Vec3f> samples = SamplePath(d->points);
  std::vector<PathEvent> kept;
  for (PathEvent e : d->events) {
    if (e.object >= 0) {
      const SceneObject& o = sem.objects[static_cast<size_t>(e.object)];
      const bool stop = e.kind == PathEvent::Kind::kStop;
      const bool visible = stop ? VisibleFromPoints(rays, {d->points.back()}, o, cfg.stop_radius_m)
                                : VisibleFromPoints(rays, samples, o, cfg.landmark_radius_m);
      if (!visible) {
        if (!stop) continue;
        e.object = -1;  // stop in the room instead
      }
    }
    kept.push_back(e);
  }
  d->events = std::move(kept);
}

GroundingReport CheckInstructionGrounding(const EpisodeFile& episodes, const nlohmann::json& meta,
                                          const std::string& meta_file,
                                          const std::string& scenes_dir,
                                          const InstructionConfig& config) {
  GroundingReport r;
  std::map<std::string, std::unique_ptr<LoadedScene>> scenes;
  for (const Episode& e : episodes.episodes) {
    const std::string id = std::to_string(e.episode_id);
    if (!meta.is_object() || !meta.contains(id))
      ThrowInput(meta_file, id, "no entry for episode " + id);
    const nlohmann::json& m = meta.at(id);
    if (!m.contains("turns_named")) continue;  // templated: no claims recorded
    auto& scene = scenes[e.scene_id];
    if (!scene) scene = LoadScene(scenes_dir, e.scene_id);
    ++r.instructions;
    std::vector<std::string> problems;
    try {
      problems = CheckOne(e, m, *scene, config, &r.claims);
    } catch (const nlohmann::json::exception& ex) {
      ThrowInput(meta_file, id, std::string("malformed claims: ") + ex.what());
    }
    if (problems.empty()) ++r.instructions_grounded;
    for (const std::string& p : problems) r.problems.push_back("episode " + id + ": " + p);
  }
  return r;
}

}  // namespace safevln
