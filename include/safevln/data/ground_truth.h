// R2R-CE ground-truth files ({split}_gt.json.gz): the teacher action sequence of each episode,
// {"<episode_id>": {"locations": [[x,y,z], ...], "actions": [...], "forward_steps": n}}.
// On the real val_unseen file: actions end in STOP (and contain it only there), forward_steps is
// the number of MOVE_FORWARD actions, and locations holds the start plus the position after
// every MOVE_FORWARD, so locations.size() == forward_steps + 1 (not actions.size()).
#pragma once

#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/data/episode.h"

namespace safevln {

// Action ids of the R2R-CE files (habitat's HabitatSimActions order).
enum class R2rAction : int { kStop = 0, kMoveForward = 1, kTurnLeft = 2, kTurnRight = 3 };
constexpr int kNumR2rActions = 4;

struct GtEntry {
  std::vector<Vec3f> locations;
  std::vector<int> actions;
  int forward_steps = 0;
  bool operator==(const GtEntry& o) const {
    return locations == o.locations && actions == o.actions && forward_steps == o.forward_steps;
  }
};

// Keyed by episode id; std::map keeps the writer's output in ascending id order.
using GroundTruth = std::map<int, GtEntry>;

// Number of MOVE_FORWARD actions (what forward_steps must equal).
int CountForwardSteps(const std::vector<int>& actions);

// Throws InputError ("<file>: episode <id>: <field>: <problem>") on a key that is not an integer,
// a missing or mistyped field, non-finite locations or an action id outside 0..3. The
// invariants above are not enforced here (see GtInvariantProblem).
GroundTruth ReadGroundTruth(const std::string& path);
GroundTruth GroundTruthFromJson(const nlohmann::json& doc, const std::string& file);

// Empty when the entry satisfies the R2R-CE invariants, else a description of the first
// violation (e.g. "forward_steps is 20 but actions contain 21 MOVE_FORWARD").
std::string GtInvariantProblem(const GtEntry& e);

// The start of an episode's ground truth (locations[0]) may lie this far (m) from the episode's
// start_position (both are the same float32 point in the real and the generated files).
constexpr float kGtStartToleranceM = 0.01f;

// Throws InputError(gt_path, "episode <id>", ...) for the first episode of `episodes` (file
// `episodes_path`) that `gt` has no entry for, or whose entry does not start at its
// start_position (a ground truth of another split or scene would silently change nDTW).
// Entries of other episodes are allowed.
void CheckGroundTruthMatches(const EpisodeFile& episodes, const std::string& episodes_path,
                             const GroundTruth& gt, const std::string& gt_path);

// Same layout and key order as the real files, ascending episode id, deterministic bytes.
std::string GroundTruthToText(const GroundTruth& gt);
void WriteGroundTruth(const std::string& path, const GroundTruth& gt);

}  // namespace safevln
