// Flags shared by the commands that run agents over episodes (`eval`, `viz episode`).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "agent_choice.h"
#include "flag_checks.h"
#include "safevln/agent/reselection.h"
#include "safevln/data/episode.h"
#include "safevln/data/ground_truth.h"
#include "safevln/data/instruction_swap.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/waypoint_eval.h"

namespace safevln::cli {

// The agent's default mask: the paper's 2-D LiDAR at 1.0 m, no clearance.
inline constexpr const char* kDefaultAgentMask = "2d@1.0";

// Flags of `--agent etpnav`, parsed into EtpNavConfig by AgentByName.
struct EtpNavArgs {
  std::string safe_vln = "off";              // off | mask | reselect | full
  double dynamic = -1.0;                     // --dynamic P; < 0 = no dynamic obstacles
  std::string dynamic_mode = "physical";     // physical | logical | invisible
  float dynamic_max_route_increase = -1.0f;  // m; < 0 = no limit
  // The occupancy mask (MaskSpec grammar of waypoint_eval.h): LiDAR kinds, height, clearance.
  std::string mask = std::string(kDefaultAgentMask);
  std::string controller = "straight";  // straight | jps (the "ETPNav w/ JPS" row)
  float delta = 1e-4f;
  std::string tryout = "auto";           // auto | collision | motion | off (TryoutModeName)
  std::string reselect_after = "stall";  // stall | trapped (ReselectTriggerName; etpnav only)
  std::string preset = "paper";          // preset.h; ApplyPreset fills preset_record
  nlohmann::json preset_record;
  // Re-selections after stalls within one planning step (0 = plan again where it stalled).
  int reselections_per_step = ReselectionConfig().max_per_planning_step;
  float detour_beyond_m = ReselectionConfig().detour_beyond_m;  // > 0 = rule 5 on
  int detour_actions = ReselectionConfig().detour_max_actions;
  // learned | teacher | auto (= learned when the model directory holds the models).
  std::string planner = "auto";
  std::string agent_model;         // learned planner models (default: DefaultAgentModelDir())
  std::string waypoints = "auto";  // learned | geometric | auto (learned when the model exists)
  std::string waypoint_model;      // default: DefaultWaypointModelPath()
  float waypoint_logit_scale = 0;  // > 0 replaces the model's logit scale (TorchScript modules)
};

// The agents that choose among candidates without a graph: cwp and gridmm.
inline bool IsCandidateAgent(const std::string& agent) {
  return agent == "cwp" || agent == "gridmm";
}
// The agents that propose waypoints and take the Safe-VLN flags: etpnav, cwp, gridmm.
inline bool IsWaypointAgent(const std::string& agent) {
  return agent == "etpnav" || IsCandidateAgent(agent);
}

inline RunConfig WithSeed(uint64_t seed) {
  RunConfig c;
  c.seed = seed;
  return c;
}

struct EvalArgs {
  std::string agent = "oracle";
  EtpNavArgs etpnav;
  std::string split = "val_unseen";
  std::string data_dir = "data/benchmark";
  std::string episodes;                   // explicit episode file (real R2R-CE)
  std::string scenes_dir;                 // with --episodes
  std::string gt;                         // explicit gt file
  std::string instructions = "original";  // original | shuffled | blank (language diagnostics)
  RunConfig run = WithSeed(kDefaultSeed);
  ResolvedAgentChoice resolved;  // set by AgentByName (etpnav: what the `auto` flags chose)
};

void AddEvalFlags(CLI::App* c, EvalArgs& a);
// An etpnav --mask SPEC (MaskSpec grammar); throws InputError naming `flag`.
MaskSpec ParseAgentMask(const std::string& text, const char* flag = "--mask");
// The model files an etpnav run reads and their sha256: agent_model (directory),
// agent_model_sha256 ({file: hash} of its .ckpt files), waypoint_model, waypoint_model_sha256.
nlohmann::json EtpNavModelRecord(const EtpNavArgs& e, const AgentModelLayout& layout);
// Throws InputError naming `flag` unless the logit-scale override `scale` is finite and >= 0
// (0 = the model's own); for every command that takes one, before anything is loaded.
void CheckLogitScaleFlag(float scale, const char* flag);

struct LoadedEpisodes {
  EpisodeFile file;
  std::optional<GroundTruth> gt;
  SceneResolver scenes;
  std::string source;
  std::string gt_source;  // "" when no ground-truth file is used
  // How the episodes' vocab was checked against the learned planner's ("" without one).
  std::string vocab_check;
  // --instructions other than original: how many episodes got another instruction.
  InstructionSwapStats instruction_swap;
};
// Resolves --split/--data-dir or --episodes/--scenes-dir; throws InputError for missing files.
LoadedEpisodes LoadEvalEpisodes(const EvalArgs& a);
// Baseline agents by name; throws InputError(field "--agent") for an unknown one.
AgentFactory AgentByName(const std::string& name);
// Baseline agents and "etpnav" (configured from a.etpnav); throws InputError naming the flag
// of an unknown or out-of-range value. With the learned planner it also sets a.run.sim's
// panorama to what the encoders expect (RGB on, low resolution) and torch to one thread per
// worker. Fills a.resolved and prints a fallback of `--planner auto` / `--waypoints auto` as one
// stderr line; a model the user named must exist.
AgentFactory AgentByName(EvalArgs& a);

}  // namespace safevln::cli
