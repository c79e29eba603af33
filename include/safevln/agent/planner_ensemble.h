// Combining trained planners into one model directory: the members must share their encoders
// (the same rgb_encoder.ckpt and depth_encoder.ckpt bytes, e.g. planners trained with
// `--rgb-encoder` and `--reuse-buffers` from one run), so one set of view features feeds them
// all and LearnedPlanner averages their log-probabilities.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace safevln {

// Writes <out_dir>/{planner.ckpt, planner_2.ckpt, ..., rgb_encoder.ckpt, depth_encoder.ckpt,
// manifest.json} from the member model directories, in order (a member that is itself an
// ensemble contributes all its planners). Stale planner_<k>.ckpt files beyond the new count
// are removed; manifest.json is written last, so a directory without it is incomplete.
// `manifest` gets "members" (each member's directory and manifest) and "planners" added.
// Throws InputError naming the member file that is missing, corrupt or differs from the first
// member's encoders. Returns the number of planners written.
int WritePlannerEnsemble(const std::vector<std::string>& member_dirs, const std::string& out_dir,
                         nlohmann::json manifest);

}  // namespace safevln
