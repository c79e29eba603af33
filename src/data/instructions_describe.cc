// What a path passes: rooms, landmarks, turns and the stop landmark (DescribePath), plus the
// lexicon that names them.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/data/instructions.h"
#include "safevln/data/vocab.h"

namespace safevln {
namespace {

struct Placed {
  double position;  // vertex index + fraction along the segment
  PathEvent event;
};

// Closest point parameter of segment a-b to (x, z).
float SegmentParam(const Vec3f& a, const Vec3f& b, float x, float z) {
  const float ux = b.x() - a.x(), uz = b.z() - a.z(), len2 = ux * ux + uz * uz;
  if (len2 <= 0) return 0;
  return std::clamp(((x - a.x()) * ux + (z - a.z()) * uz) / len2, 0.0f, 1.0f);
}

// +1 when c is left of the walking direction a -> b (yaw counter-clockwise), -1 right, 0 when
// it lies within 0.3 m of the walking line ahead.
int SideOf(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const Vec3f u = b - a, v = c - a;
  const float len = std::hypot(u.x(), u.z());
  if (len <= 0) return 0;
  // Habitat: yaw 0 looks along -z and left is -x, where u.z * v.x - u.x * v.z is positive.
  const float cross = (u.z() * v.x() - u.x() * v.z()) / len;
  if (std::abs(cross) < 0.3f) return 0;
  return cross > 0 ? 1 : -1;
}

void AddRoomEvents(const SceneSemantics& sem, const std::vector<Vec3f>& pts,
                   const InstructionConfig& cfg, PathDescription& out, std::vector<Placed>& ev) {
  int current = -1;
  for (size_t s = 0; s + 1 < pts.size(); ++s) {
    const float len = (pts[s + 1] - pts[s]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / cfg.sample_step_m)));
    for (int k = 0; k <= n; ++k) {
      const float t = static_cast<float>(k) / static_cast<float>(n);
      const std::optional<int> r =
          sem.RoomAt(pts[s] + t * (pts[s + 1] - pts[s]), cfg.room_margin_m);
      if (!r || *r == current) continue;
      if (current >= 0) {
        PathEvent leave{PathEvent::Kind::kLeaveRoom, static_cast<int>(s)};
        leave.room_id = current;
        ev.push_back({s + t - 1e-4, leave});
        PathEvent enter{PathEvent::Kind::kEnterRoom, static_cast<int>(s)};
        enter.room_id = *r;
        ev.push_back({s + t, enter});
      }
      current = *r;
      out.rooms.push_back(*r);
    }
  }
}

std::optional<int> StopObject(const SceneSemantics& sem, const Vec3f& goal,
                              const InstructionConfig& cfg) {
  const std::optional<int> room = sem.RoomAt(goal);
  std::optional<int> best;
  float best_d = cfg.stop_radius_m;
  for (size_t i = 0; i < sem.objects.size(); ++i) {
    const SceneObject& o = sem.objects[i];
    if (IsStructuralClass(o.class_name) || (room && o.room_id != *room)) continue;
    const float d = HorizontalDistanceToBox(goal, o.bounds);
    if (d <= best_d) best = static_cast<int>(i), best_d = d;
  }
  return best;
}

void AddObjectEvents(const SceneSemantics& sem, const std::vector<Vec3f>& pts,
                     const InstructionConfig& cfg, int stop_object, PathDescription& out,
                     std::vector<Placed>& ev) {
  std::map<std::string, double> first_of_class;  // one landmark per class: the first passed
  std::map<std::string, Placed> chosen;
  for (size_t i = 0; i < sem.objects.size(); ++i) {
    const SceneObject& o = sem.objects[i];
    if (IsStructuralClass(o.class_name)) continue;
    float best = INFINITY;
    size_t seg = 0;
    for (size_t s = 0; s + 1 < pts.size(); ++s) {
      const float d = HorizontalSegmentBoxDistance(pts[s], pts[s + 1], o.bounds);
      if (d < best) best = d, seg = s;
    }
    if (best > cfg.landmark_radius_m) continue;
    out.nearby_objects.push_back(static_cast<int>(i));
    if (static_cast<int>(i) == stop_object) continue;
    const Vec3f c = (o.bounds.min + o.bounds.max) / 2;
    const float t = SegmentParam(pts[seg], pts[seg + 1], c.x(), c.z());
    // Only landmarks in the room the agent is in there (not behind a wall).
    if (sem.RoomAt(pts[seg] + t * (pts[seg + 1] - pts[seg])) != o.room_id) continue;
    PathEvent e{PathEvent::Kind::kPassObject, static_cast<int>(seg)};
    e.object = static_cast<int>(i);
    e.side = SideOf(pts[seg], pts[seg + 1], c);
    const double pos = seg + t;
    auto it = chosen.find(o.class_name);
    if (it == chosen.end() || pos < it->second.position) chosen[o.class_name] = {pos, e};
  }
  for (auto& [name, placed] : chosen) ev.push_back(placed);
}

}  // namespace

std::optional<InstructionLanguage> ParseInstructionLanguage(const std::string& text) {
  if (text == "r2r") return InstructionLanguage::kR2r;
  if (text == "templated") return InstructionLanguage::kTemplated;
  return std::nullopt;
}

const char* InstructionLanguageName(InstructionLanguage l) {
  return l == InstructionLanguage::kR2r ? "r2r" : "templated";
}

void InstructionConfig::Validate() const {
  if (!(landmark_radius_m > 0)) throw ConfigError("instructions.landmark_radius_m", "must be > 0");
  if (!(stop_radius_m > 0)) throw ConfigError("instructions.stop_radius_m", "must be > 0");
  if (!(sample_step_m > 0)) throw ConfigError("instructions.sample_step_m", "must be > 0");
  if (!(room_margin_m >= 0)) throw ConfigError("instructions.room_margin_m", "must be >= 0");
  if (!(r2r_mean_words > 0 && r2r_sd_words >= 0) || r2r_max_words < min_words) {
    throw ConfigError("instructions.r2r_words", "need mean > 0, sd >= 0, max >= min_words");
  }
  if (min_words < 1 || max_words < min_words + 8) {
    throw ConfigError("instructions.max_words", "need 1 <= min_words and max_words >= min + 8");
  }
}

TurnKind ClassifyTurn(double a) {
  const double deg = std::abs(RadToDeg(WrapAngle(a)));
  const bool left = WrapAngle(a) > 0;
  if (deg < 20) return TurnKind::kStraight;
  if (deg < 50) return left ? TurnKind::kSlightLeft : TurnKind::kSlightRight;
  if (deg < 140) return left ? TurnKind::kLeft : TurnKind::kRight;
  return TurnKind::kAround;
}

PathDescription DescribePath(const SceneSemantics& sem, const std::vector<Vec3f>& pts,
                             float start_yaw, const InstructionConfig& cfg) {
  cfg.Validate();
  SAFEVLN_CHECK(pts.size() >= 2);
  PathDescription out;
  out.points = pts;
  std::vector<Placed> ev;
  PathEvent start{PathEvent::Kind::kStartTurn, 0};
  start.turn = ClassifyTurn(YawTowards(pts[0], pts[1]) - start_yaw);
  ev.push_back({-1.0, start});
  for (size_t i = 1; i + 1 < pts.size(); ++i) {
    PathEvent turn{PathEvent::Kind::kTurn, static_cast<int>(i)};
    turn.turn = ClassifyTurn(YawTowards(pts[i], pts[i + 1]) - YawTowards(pts[i - 1], pts[i]));
    if (turn.turn != TurnKind::kStraight) ev.push_back({static_cast<double>(i), turn});
  }
  AddRoomEvents(sem, pts, cfg, out, ev);
  const std::optional<int> stop_object = StopObject(sem, pts.back(), cfg);
  AddObjectEvents(sem, pts, cfg, stop_object.value_or(-1), out, ev);
  PathEvent stop{PathEvent::Kind::kStop, static_cast<int>(pts.size()) - 1};
  stop.object = stop_object.value_or(-1);
  stop.room_id = sem.RoomAt(pts.back()).value_or(-1);
  ev.push_back({INFINITY, stop});
  std::stable_sort(ev.begin(), ev.end(),
                   [](const Placed& a, const Placed& b) { return a.position < b.position; });
  for (const Placed& p : ev) out.events.push_back(p.event);
  return out;
}

int CountWords(const std::string& text) {
  int n = 0;
  for (const std::string& t : Tokenize(text)) {
    n += std::any_of(t.begin(), t.end(), [](unsigned char c) { return std::isalnum(c); });
  }
  return n;
}

std::vector<LexiconEntry> InstructionLexicon(const std::vector<std::string>& room_types,
                                             const std::vector<std::string>& object_classes) {
  static const std::map<std::string, std::vector<std::string>> kSynonyms = {
      {"living room", {"living room", "lounge"}},
      {"office", {"office", "study"}},
      {"hallway", {"hallway", "hall", "corridor"}},
      {"bathroom", {"bathroom", "washroom"}},
      {"laundry", {"laundry room"}},
      {"sofa", {"sofa", "couch"}},
      {"tv stand", {"tv stand", "television stand"}}};
  std::vector<LexiconEntry> out;
  auto add = [&](const std::string& name, bool room) {
    const auto it = kSynonyms.find(name);
    std::vector<std::string> phrases =
        it == kSynonyms.end() ? std::vector<std::string>{name} : it->second;
    for (const std::string& p : R2rNames(name)) {
      if (std::find(phrases.begin(), phrases.end(), p) == phrases.end()) phrases.push_back(p);
    }
    for (const std::string& p : phrases) out.push_back({p, name, room});
  };
  for (const std::string& r : room_types) add(r, true);
  for (const std::string& c : object_classes) {
    if (!IsStructuralClass(c)) add(c, false);
  }
  return out;
}

std::vector<LexiconEntry> FindMentions(const std::string& text,
                                       const std::vector<LexiconEntry>& lexicon) {
  std::vector<std::string> words;
  for (const std::string& t : Tokenize(text)) words.push_back(t);
  // Phrases as token sequences, longest first.
  std::vector<std::pair<std::vector<std::string>, const LexiconEntry*>> phrases;
  for (const LexiconEntry& e : lexicon) phrases.push_back({Tokenize(e.phrase), &e});
  std::stable_sort(phrases.begin(), phrases.end(),
                   [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  std::vector<LexiconEntry> found;
  for (size_t i = 0; i < words.size();) {
    size_t matched = 0;
    for (const auto& [toks, entry] : phrases) {
      if (toks.empty() || i + toks.size() > words.size()) continue;
      if (std::equal(toks.begin(), toks.end(), words.begin() + static_cast<long>(i))) {
        found.push_back(*entry);
        matched = toks.size();
        break;
      }
    }
    i += matched ? matched : 1;
  }
  return found;
}

}  // namespace safevln
