// The grounding checker of the r2r language: every claim an instruction makes, as recorded in
// the split's `_meta.json.gz` (objects_named, rooms_named, turns_named, sides_named,
// stop_object), is checked against the scene and the episode's reference path, and the text
// against the claims:
//   - a named landmark is visible from the path: from some path point within
//     InstructionConfig::landmark_radius_m (1.5 m, horizontally) of its box, a ray from the
//     camera height (1.25 m) to the box's centre or its nearest point reaches it unoccluded;
//   - the stop landmark lies within stop_radius_m (1.5 m) of the goal;
//   - a named turn is the path's turn at that vertex (ClassifyTurn: left / slightly left count
//     as left), and a named side is the side of the walking direction the landmark is on;
//   - every "left" and "right" of the text is one of those claims, and every room or landmark
//     name the text contains (FindMentions) is a claimed room or landmark.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/data/episode.h"
#include "safevln/data/instructions.h"
#include "safevln/data/scene_semantics.h"

namespace safevln {

class RayScene;

// Drops the landmark events of `description` that the checker's visibility rule rejects (the
// stop landmark is checked from the goal with `config.stop_radius_m`, and the stop then names
// the room), so that the r2r generator names only what the checker accepts.
void KeepVisibleLandmarks(const SceneSemantics& semantics, const RayScene& rays,
                          const InstructionConfig& config, PathDescription* description);

struct GroundingReport {
  int instructions = 0;               // instructions checked
  int instructions_grounded = 0;      // with no problem
  int claims = 0;                     // claims checked
  std::vector<std::string> problems;  // "episode <id>: <what>"
};

// `meta`: the split's _meta.json.gz document ({episode id: entry}); `scenes_dir`: the root that
// the episodes' scene_id paths are relative to (the benchmark directory). Episodes whose meta
// entry has no r2r claims (a templated benchmark) are not counted. Throws InputError for a
// missing meta entry or scene file.
GroundingReport CheckInstructionGrounding(const EpisodeFile& episodes, const nlohmann::json& meta,
                                          const std::string& meta_file,
                                          const std::string& scenes_dir,
                                          const InstructionConfig& config = {});

}  // namespace safevln
