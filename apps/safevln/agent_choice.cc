#include "agent_choice.h"

#include <cstdio>

#include "eval_args.h"
#include "safevln/agent/learned_candidate_policy.h"
#include "safevln/agent/learned_planner.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln::cli {
namespace {}  // namespace

nlohmann::json ResolvedAgentChoice::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  if (planner.empty()) return j;
  j["planner_resolved"] = planner;
  if (!planner_fallback_reason.empty()) j["planner_fallback_reason"] = planner_fallback_reason;
  j["waypoints_resolved"] = waypoints;
  if (!waypoints_fallback_reason.empty()) {
    j["waypoints_fallback_reason"] = waypoints_fallback_reason;
  }
  return j;
}

std::string MissingAgentModelFile(const std::string& dir, const AgentModelLayout& layout) {
  for (const std::string& f : layout.files) {
    if (!FileExists(dir + "/" + f)) return f;
  }
  return "";
}

AgentModelLayout EtpNavModelLayout() {
  return {DefaultAgentModelDir(),
          {kPlannerFile, kRgbEncoderFile, kDepthEncoderFile},
          "safevln train agent"};
}

AgentModelLayout CandidateModelLayout(const std::string& agent) {
  return {DefaultCandidateModelDir(agent),
          {kCandidatePolicyFile, kRgbEncoderFile, kDepthEncoderFile},
          "safevln train " + agent};
}

AgentModelLayout ModelLayoutOf(const std::string& agent) {
  return agent == "etpnav" ? EtpNavModelLayout() : CandidateModelLayout(agent);
}

void ResolvePlanner(const EtpNavArgs& e, const AgentModelLayout& layout, ResolvedAgentChoice* out) {
  if (e.planner != "auto" && e.planner != "learned" && e.planner != "teacher") {
    ThrowInput("", "--planner",
               "unknown value '" + e.planner + "' (expected learned, teacher or auto)");
  }
  out->planner_fallback_reason.clear();
  if (e.planner == "teacher") {
    if (!e.agent_model.empty()) {
      ThrowInput(e.agent_model, "--agent-model",
                 "not used by --planner teacher (drop one of the two)");
    }
    out->planner = "teacher";
    return;
  }
  const std::string dir = e.agent_model.empty() ? layout.default_dir : e.agent_model;
  const std::string missing = MissingAgentModelFile(dir, layout);
  if (missing.empty()) {
    out->planner = "learned";
    return;
  }
  if (e.planner == "learned" || !e.agent_model.empty()) {
    ThrowInput(dir + "/" + missing, "--agent-model",
               "model directory " + dir + " lacks " + missing + "; train with `" +
                   layout.train_command + "` or fix the path");
  }
  out->planner = "teacher";
  out->planner_fallback_reason = "--planner auto: no learned planner in " + dir + " (no " +
                                 missing + "); the privileged teacher planner ran instead";
}

void ResolveWaypoints(const EtpNavArgs& e, ResolvedAgentChoice* out) {
  out->waypoints_fallback_reason.clear();
  if (e.waypoints == "geometric" && !e.waypoint_model.empty()) {
    ThrowInput(e.waypoint_model, "--waypoint-model",
               "not used by --waypoints geometric (drop one of the two)");
  }
  if (e.waypoints != "auto") {
    out->waypoints = e.waypoints;
    return;
  }
  if (!e.waypoint_model.empty() || FileExists(DefaultWaypointModelPath())) {
    out->waypoints = "learned";
    return;
  }
  out->waypoints = "geometric";
  out->waypoints_fallback_reason = "--waypoints auto: no waypoint model at " +
                                   DefaultWaypointModelPath() +
                                   "; the geometric waypoint source ran instead";
}

std::string CheckVocabFitsPlanner(const ResolvedAgentChoice& c, const Vocab& episodes_vocab,
                                  const std::string& episodes_path) {
  if (c.planner_dir.empty()) return "";
  if (c.planner_vocab) {
    const std::string diff = VocabDifference(episodes_vocab, *c.planner_vocab);
    if (!diff.empty()) {
      ThrowInput(episodes_path, "instruction_vocab",
                 "not the vocabulary the learned planner in " + c.planner_dir +
                     " was trained on: " + diff + " (" + kVocabFile +
                     "); the token ids would name other words (evaluate it on episodes with its "
                     "training vocab, or use --planner teacher)");
    }
    return "words";
  }
  const int num_vocab = episodes_vocab.num_vocab;
  for (int planner_vocab : c.planner_vocab_sizes) {
    if (planner_vocab == num_vocab) continue;
    ThrowInput(episodes_path, "instruction_vocab",
               std::to_string(num_vocab) + " words, but the learned planner in " + c.planner_dir +
                   " reads a vocab of " + std::to_string(planner_vocab) +
                   " words: the token ids would name other words (evaluate it on episodes "
                   "with its training vocab, or use --planner teacher)");
  }
  std::fprintf(stderr, "note: instruction vocab checked by size only (%s has no %s)\n",
               c.planner_dir.c_str(), kVocabFile);
  return std::string("size only: ") + c.planner_dir + " has no " + kVocabFile;
}

void AnnounceFallbacks(const ResolvedAgentChoice& c) {
  if (!c.planner_fallback_reason.empty()) {
    std::fprintf(stderr, "note: %s\n", c.planner_fallback_reason.c_str());
  }
  if (!c.waypoints_fallback_reason.empty()) {
    std::fprintf(stderr, "note: %s\n", c.waypoints_fallback_reason.c_str());
  }
}

}  // namespace safevln::cli
