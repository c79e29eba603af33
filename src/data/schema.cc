// Validation walks the raw JSON so that one pass reports every problem; the parser in
// episode.cc runs only on documents that passed and can therefore use unchecked accessors.
#include "safevln/data/schema.h"

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <unordered_set>

#include "py_json.h"
#include "safevln/core/printable.h"

namespace safevln {
namespace {

using nlohmann::json;

std::string TypeName(const json& j) {
  if (j.is_number_integer()) return "integer";
  if (j.is_number_float()) return "number";
  return j.type_name();  // "null", "boolean", "string", "array", "object"
}

// Python's spelling of non-finite numbers (nlohmann would print them as null).
std::string NumberText(const json& j) {
  const double v = j.get<double>();
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  return j.dump();
}

bool IsFiniteNumber(const json& j) { return j.is_number() && std::isfinite(j.get<double>()); }

class Checker {
 public:
  Checker(std::string file, std::vector<SchemaError>& errors)
      : file_(std::move(file)), errors_(errors) {}

  void SetEpisode(int index, const json* ep) {
    index_ = index;
    has_id_ = false;
    if (ep != nullptr && ep->is_object()) {
      const auto it = ep->find("episode_id");
      if (it != ep->end() && it->is_number_integer()) {
        has_id_ = true;
        id_ = it->get<long long>();
      }
    }
  }

  void Fail(const std::string& field, const std::string& problem) {
    errors_.push_back({file_, index_, has_id_, id_, field, problem});
  }

  // Returns the member or nullptr after reporting it missing.
  const json* Member(const json& obj, const std::string& key, const std::string& path) {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      Fail(path, "missing field");
      return nullptr;
    }
    return &*it;
  }

  bool Object(const json& j, const std::string& path) {
    if (j.is_object()) return true;
    Fail(path, "expected an object, got " + TypeName(j));
    return false;
  }

  // Our types hold ids in an int, so larger integers are rejected rather than wrapped.
  bool Integer(const json& j, const std::string& path) {
    if (!j.is_number_integer()) {
      Fail(path, "expected an integer, got " + TypeName(j));
      return false;
    }
    const bool fits =
        j.is_number_unsigned()
            ? j.get<unsigned long long>() <= static_cast<unsigned long long>(INT32_MAX)
            : j.get<long long>() >= INT32_MIN && j.get<long long>() <= INT32_MAX;
    if (!fits) {
      Fail(path, "integer " + PrintableExcerpt(j.dump()) + " does not fit in 32 bits");
      return false;
    }
    return true;
  }

  bool String(const json& j, const std::string& path) {
    if (j.is_string()) return true;
    Fail(path, "expected a string, got " + TypeName(j));
    return false;
  }

  bool Finite(const json& j, const std::string& path) {
    if (IsFiniteNumber(j)) return true;
    if (detail::IsPythonNonFinite(j)) {
      Fail(path, "expected a finite number, got " + j.get<std::string>());
      return false;
    }
    Fail(path, j.is_number() ? "expected a finite number, got " + NumberText(j)
                             : "expected a number, got " + TypeName(j));
    return false;
  }

  // A fixed-size array of finite numbers; `what` is e.g. "3 numbers [x, y, z]".
  bool Numbers(const json& j, size_t n, const std::string& what, const std::string& path) {
    if (!j.is_array()) {
      Fail(path, "expected " + what + ", got " + TypeName(j));
      return false;
    }
    if (j.size() != n) {
      Fail(path, "expected " + what + ", got " + std::to_string(j.size()));
      return false;
    }
    for (size_t k = 0; k < n; ++k) {
      if (detail::IsPythonNonFinite(j[k])) {
        Fail(path, "non-finite coordinate " + j[k].get<std::string>() + " at [" +
                       std::to_string(k) + "]");
        return false;
      }
      if (!j[k].is_number()) {
        Fail(path + "[" + std::to_string(k) + "]", "expected a number, got " + TypeName(j[k]));
        return false;
      }
      if (!IsFiniteNumber(j[k])) {
        Fail(path, "non-finite coordinate " + NumberText(j[k]) + " at [" + std::to_string(k) + "]");
        return false;
      }
    }
    return true;
  }

  // A position: 3 finite numbers no farther than kMaxCoordinateM from the origin on any axis.
  bool Vec3(const json& j, const std::string& path) {
    if (!Numbers(j, 3, "3 numbers [x, y, z]", path)) return false;
    for (size_t k = 0; k < 3; ++k) {
      if (std::abs(j[k].get<double>()) > kMaxCoordinateM) {
        Fail(path, "coordinate " + j[k].dump() + " at [" + std::to_string(k) + "] is more than " +
                       json(kMaxCoordinateM).dump() +
                       " m from the origin: not a position in a scene");
        return false;
      }
    }
    return true;
  }

  void Quaternion(const json& j, const std::string& path) {
    if (!Numbers(j, 4, "4 numbers [x, y, z, w]", path)) return;
    double n2 = 0;
    for (const auto& v : j) n2 += v.get<double>() * v.get<double>();
    const double norm = std::sqrt(n2);
    if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
      Fail(path, "expected a unit quaternion [x, y, z, w], got norm " + json(norm).dump());
    }
  }

 private:
  std::string file_;
  std::vector<SchemaError>& errors_;
  int index_ = -1;
  bool has_id_ = false;
  long long id_ = 0;
};

// Returns num_vocab when the vocab is usable for token range checks, else -1.
int CheckVocab(Checker& c, const json& v) {
  const std::string p = "instruction_vocab";
  if (!c.Object(v, p)) return -1;
  const json* words = c.Member(v, "word_list", p + ".word_list");
  const json* w2i = c.Member(v, "word2idx_dict", p + ".word2idx_dict");
  bool usable = words != nullptr && w2i != nullptr;
  if (words != nullptr && !words->is_array()) {
    c.Fail(p + ".word_list", "expected an array of strings, got " + TypeName(*words));
    usable = false;
  }
  if (w2i != nullptr && !c.Object(*w2i, p + ".word2idx_dict")) usable = false;
  if (!usable) return -1;
  const int n = static_cast<int>(words->size());
  std::unordered_set<std::string> seen;
  for (int i = 0; i < n; ++i) {
    const std::string wp = p + ".word_list[" + std::to_string(i) + "]";
    if (!c.String((*words)[i], wp)) return -1;
    const auto& w = (*words)[i].get_ref<const std::string&>();
    if (!seen.insert(w).second) c.Fail(wp, "duplicate word \"" + w + "\"");
    const auto it = w2i->find(w);
    if (it == w2i->end() || !it->is_number_integer() || it->get<long long>() != i) {
      c.Fail(p + ".word2idx_dict",
             "expected \"" + PrintableExcerpt(w) + "\" -> " + std::to_string(i) +
                 (it == w2i->end() ? ", missing" : ", got " + PrintableExcerpt(it->dump())));
      return -1;
    }
  }
  if (static_cast<int>(w2i->size()) != n) {
    c.Fail(p + ".word2idx_dict", "expected " + std::to_string(n) + " entries like word_list, got " +
                                     std::to_string(w2i->size()));
  }
  // itos / stoi are aliases in VocabDict; when present they must agree.
  if (const auto it = v.find("itos"); it != v.end() && *it != *words) {
    c.Fail(p + ".itos", "expected the same list as word_list");
  }
  if (const auto it = v.find("stoi"); it != v.end() && *it != *w2i) {
    c.Fail(p + ".stoi", "expected the same mapping as word2idx_dict");
  }
  if (const json* nv = c.Member(v, "num_vocab", p + ".num_vocab");
      nv != nullptr && c.Integer(*nv, p + ".num_vocab") && nv->get<long long>() != n) {
    c.Fail(p + ".num_vocab", "expected " + std::to_string(n) + " (size of word_list), got " +
                                 PrintableExcerpt(nv->dump()));
  }
  const auto special = [&](const char* key, const char* token) {
    const json* s = c.Member(v, key, p + "." + key);
    if (s == nullptr || !c.Integer(*s, p + "." + key)) return;
    const long long k = s->get<long long>();
    if (k < 0 || k >= n || (*words)[static_cast<size_t>(k)] != token) {
      c.Fail(p + "." + key, std::string("expected the index of \"") + token + "\", got " +
                                PrintableExcerpt(s->dump()));
    }
  };
  special("UNK_INDEX", "<unk>");
  special("PAD_INDEX", "<pad>");
  return n;
}

void CheckInstruction(Checker& c, const json& ins, int num_vocab) {
  if (!c.Object(ins, "instruction")) return;
  if (const json* t = c.Member(ins, "instruction_text", "instruction.instruction_text")) {
    c.String(*t, "instruction.instruction_text");
  }
  const std::string tp = "instruction.instruction_tokens";
  const json* toks = c.Member(ins, "instruction_tokens", tp);
  if (toks == nullptr) return;
  if (!toks->is_array()) {
    c.Fail(tp, "expected an array of integers, got " + TypeName(*toks));
    return;
  }
  for (size_t k = 0; k < toks->size(); ++k) {
    const json& t = (*toks)[k];
    const std::string kp = tp + "[" + std::to_string(k) + "]";
    if (!c.Integer(t, kp)) return;
    const long long id = t.get<long long>();
    if (num_vocab >= 0 && (id < 0 || id >= num_vocab)) {
      c.Fail(kp, "token id " + std::to_string(id) + " outside the vocab [0, " +
                     std::to_string(num_vocab) + ")");
      return;
    }
  }
}

void CheckEpisode(Checker& c, const json& ep, int num_vocab) {
  if (!c.Object(ep, "episode")) return;
  if (const json* j = c.Member(ep, "episode_id", "episode_id")) c.Integer(*j, "episode_id");
  if (const json* j = c.Member(ep, "trajectory_id", "trajectory_id")) {
    c.Integer(*j, "trajectory_id");
  }
  if (const json* j = c.Member(ep, "scene_id", "scene_id");
      j != nullptr && c.String(*j, "scene_id") && j->get_ref<const std::string&>().empty()) {
    c.Fail("scene_id", "expected a scene path, got an empty string");
  }
  if (const json* j = c.Member(ep, "start_position", "start_position")) {
    c.Vec3(*j, "start_position");
  }
  if (const json* j = c.Member(ep, "start_rotation", "start_rotation")) {
    c.Quaternion(*j, "start_rotation");
  }
  if (const json* info = c.Member(ep, "info", "info"); info != nullptr && c.Object(*info, "info")) {
    if (const json* g = c.Member(*info, "geodesic_distance", "info.geodesic_distance");
        g != nullptr && c.Finite(*g, "info.geodesic_distance") && g->get<double>() < 0) {
      c.Fail("info.geodesic_distance", "expected a distance >= 0 m, got " + g->dump());
    }
  }
  if (const json* goals = c.Member(ep, "goals", "goals")) {
    if (!goals->is_array()) {
      c.Fail("goals", "expected an array of {position, radius}, got " + TypeName(*goals));
    } else if (goals->empty()) {
      c.Fail("goals", "expected at least one goal, got an empty array");
    }
    for (size_t k = 0; goals->is_array() && k < goals->size(); ++k) {
      const std::string gp = "goals[" + std::to_string(k) + "]";
      const json& g = (*goals)[k];
      if (!c.Object(g, gp)) continue;
      if (const json* p = c.Member(g, "position", gp + ".position")) c.Vec3(*p, gp + ".position");
      if (const json* r = c.Member(g, "radius", gp + ".radius");
          r != nullptr && c.Finite(*r, gp + ".radius") && !(r->get<double>() > 0)) {
        c.Fail(gp + ".radius", "expected a radius > 0 m, got " + r->dump());
      }
    }
  }
  if (const json* ins = c.Member(ep, "instruction", "instruction")) {
    CheckInstruction(c, *ins, num_vocab);
  }
  if (const json* path = c.Member(ep, "reference_path", "reference_path")) {
    if (!path->is_array()) {
      c.Fail("reference_path", "expected an array of [x, y, z], got " + TypeName(*path));
    } else if (path->empty()) {
      c.Fail("reference_path", "expected at least one point, got an empty array");
    }
    for (size_t k = 0; path->is_array() && k < path->size(); ++k) {
      if (!c.Vec3((*path)[k], "reference_path[" + std::to_string(k) + "]")) break;
    }
  }
}

}  // namespace

std::string SchemaError::Where() const {
  std::string s;
  if (episode_index >= 0) {
    s = has_episode_id ? "episode " + std::to_string(episode_id) + " (index " +
                             std::to_string(episode_index) + ")"
                       : "episode at index " + std::to_string(episode_index);
  }
  if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
  return s;
}

std::string SchemaError::Message() const {
  const std::string where = Where();
  return (file.empty() ? std::string("<input>") : file) + ": " +
         (where.empty() ? "" : where + ": ") + problem;
}

std::vector<SchemaError> ValidateEpisodes(const nlohmann::json& doc, const std::string& file) {
  std::vector<SchemaError> errors;
  Checker c(file, errors);
  if (!c.Object(doc, "")) return errors;
  int num_vocab = -1;
  if (const json* v = c.Member(doc, "instruction_vocab", "instruction_vocab")) {
    num_vocab = CheckVocab(c, *v);
  }
  const json* eps = c.Member(doc, "episodes", "episodes");
  if (eps == nullptr) return errors;
  if (!eps->is_array()) {
    c.Fail("episodes", "expected an array of episodes, got " + TypeName(*eps));
    return errors;
  }
  std::unordered_set<long long> ids;
  for (size_t i = 0; i < eps->size(); ++i) {
    const json& ep = (*eps)[i];
    c.SetEpisode(static_cast<int>(i), &ep);
    CheckEpisode(c, ep, num_vocab);
    if (ep.is_object() && ep.contains("episode_id") && ep["episode_id"].is_number_integer() &&
        !ids.insert(ep["episode_id"].get<long long>()).second) {
      c.Fail("episode_id", "duplicate episode id");
    }
  }
  return errors;
}

}  // namespace safevln
