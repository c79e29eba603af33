#include "safevln/data/ground_truth.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "py_json.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/printable.h"

namespace safevln {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

std::optional<int> ParseId(const std::string& key) {
  int v = 0;
  const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), v);
  if (ec != std::errc() || end != key.data() + key.size() || key.empty()) return std::nullopt;
  return v;
}

const json& Require(const json& obj, const char* key, const std::string& file,
                    const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) ThrowInput(file, where + ": " + key, "missing field");
  return *it;
}

GtEntry ParseEntry(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_object())
    ThrowInput(file, where, std::string("expected an object, got ") + j.type_name());
  GtEntry e;
  const json& acts = Require(j, "actions", file, where);
  if (!acts.is_array()) ThrowInput(file, where + ": actions", "expected an array of action ids");
  for (size_t k = 0; k < acts.size(); ++k) {
    const json& a = acts[k];
    if (!a.is_number_integer() || a.get<long long>() < 0 || a.get<long long>() >= kNumR2rActions) {
      ThrowInput(file, where + ": actions[" + std::to_string(k) + "]",
                 "expected an action id 0..3 (STOP, MOVE_FORWARD, TURN_LEFT, TURN_RIGHT), got " +
                     a.dump());
    }
    e.actions.push_back(a.get<int>());
  }
  const json& fs = Require(j, "forward_steps", file, where);
  if (!fs.is_number_integer() || fs.get<long long>() < 0 || fs.get<long long>() > INT32_MAX) {
    ThrowInput(file, where + ": forward_steps",
               "expected a non-negative integer, got " + PrintableExcerpt(fs.dump()));
  }
  e.forward_steps = fs.get<int>();
  const json& locs = Require(j, "locations", file, where);
  if (!locs.is_array()) ThrowInput(file, where + ": locations", "expected an array of [x, y, z]");
  for (size_t k = 0; k < locs.size(); ++k) {
    const json& p = locs[k];
    const std::string field = where + ": locations[" + std::to_string(k) + "]";
    if (!p.is_array() || p.size() != 3 || !std::all_of(p.begin(), p.end(), [](const json& v) {
          return v.is_number() && std::isfinite(v.get<double>());
        })) {
      ThrowInput(file, field,
                 "expected 3 finite numbers [x, y, z], got " + PrintableExcerpt(p.dump()));
    }
    e.locations.emplace_back(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
  }
  return e;
}

}  // namespace

int CountForwardSteps(const std::vector<int>& actions) {
  return static_cast<int>(
      std::count(actions.begin(), actions.end(), static_cast<int>(R2rAction::kMoveForward)));
}

void CheckGroundTruthMatches(const EpisodeFile& episodes, const std::string& episodes_path,
                             const GroundTruth& gt, const std::string& gt_path) {
  for (const Episode& e : episodes.episodes) {
    const std::string where = "episode " + std::to_string(e.episode_id);
    const auto it = gt.find(e.episode_id);
    if (it == gt.end()) {
      ThrowInput(gt_path, where,
                 "no ground truth for this episode of " + episodes_path +
                     " (a ground truth of another split?)");
    }
    if (it->second.locations.empty()) ThrowInput(gt_path, where + ": locations", "empty");
    const float offset = (it->second.locations.front() - e.start_position).norm();
    if (!(offset <= kGtStartToleranceM)) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.3g", offset);
      ThrowInput(gt_path, where + ": locations[0]",
                 std::string("starts ") + buf + " m from the episode's start_position in " +
                     episodes_path + " (scene " + e.scene_id +
                     "): a ground truth of another split or scene?");
    }
  }
}

std::string GtInvariantProblem(const GtEntry& e) {
  const int stop = static_cast<int>(R2rAction::kStop);
  if (e.actions.empty() || e.actions.back() != stop) return "actions do not end in STOP (0)";
  if (std::count(e.actions.begin(), e.actions.end(), stop) != 1) {
    return "STOP (0) occurs before the last action";
  }
  const int n = CountForwardSteps(e.actions);
  if (e.forward_steps != n) {
    return "forward_steps is " + std::to_string(e.forward_steps) + " but actions contain " +
           std::to_string(n) + " MOVE_FORWARD";
  }
  if (static_cast<int>(e.locations.size()) != n + 1) {
    return "expected " + std::to_string(n + 1) + " locations (start + one per MOVE_FORWARD), got " +
           std::to_string(e.locations.size());
  }
  return "";
}

GroundTruth GroundTruthFromJson(const json& doc, const std::string& file) {
  if (!doc.is_object()) {
    ThrowInput(file, "",
               std::string("expected an object keyed by episode id, got ") + doc.type_name());
  }
  GroundTruth gt;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const auto id = ParseId(it.key());
    if (!id) ThrowInput(file, "\"" + it.key() + "\"", "expected an integer episode id as key");
    gt.emplace(*id, ParseEntry(it.value(), file, "episode " + it.key()));
  }
  return gt;
}

GroundTruth ReadGroundTruth(const std::string& path) {
  return GroundTruthFromJson(ReadJsonFile(path), path);
}

std::string GroundTruthToText(const GroundTruth& gt) {
  ordered_json doc = ordered_json::object();
  for (const auto& [id, e] : gt) {
    ordered_json j;
    j["locations"] = ordered_json::array();
    for (const Vec3f& p : e.locations) {
      j["locations"].push_back(
          ordered_json::array({detail::Widen(p.x()), detail::Widen(p.y()), detail::Widen(p.z())}));
    }
    j["actions"] = e.actions;
    j["forward_steps"] = e.forward_steps;
    doc[std::to_string(id)] = std::move(j);
  }
  return detail::DumpPython(doc);
}

void WriteGroundTruth(const std::string& path, const GroundTruth& gt) {
  WriteFileAtomic(path, GroundTruthToText(gt));
}

}  // namespace safevln
