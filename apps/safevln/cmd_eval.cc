// `safevln eval`, `safevln viz episode` and `safevln viz video`: agents over R2R-CE episode
// files.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

#include "command_registry.h"
#include "eval_args.h"
#include "figure_path.h"
#include "flag_checks.h"
#include "preset.h"
#include "rank_output_path.h"
#include "run_manifest.h"
#include "safevln/agent/candidate_teacher.h"
#include "safevln/agent/etpnav_agent.h"
#include "safevln/agent/learned_candidate_policy.h"
#include "safevln/agent/learned_planner.h"
#include "safevln/cluster/cluster.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/number_text.h"
#include "safevln/core/output_path.h"
#include "safevln/core/peak_memory.h"
#include "safevln/core/sha256.h"
#include "safevln/eval/cluster_run.h"
#include "safevln/eval/episode_source.h"
#include "safevln/eval/episode_validation.h"
#include "safevln/eval/episode_video.h"
#include "safevln/eval/episode_viz.h"
#include "safevln/eval/run_journal.h"
#include "safevln/eval/waypoint_eval.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln::cli {

void AddEvalFlags(CLI::App* c, EvalArgs& a) {
  c->add_option("--agent", a.agent,
                "oracle | random | forward | etpnav (graph) | cwp (CWP-style recurrent) | gridmm "
                "(GridMM-style grid memory); flags marked etpnav apply to cwp and gridmm too "
                "unless they say etpnav only")
      ->capture_default_str();
  c->add_option("--safe-vln", a.etpnav.safe_vln,
                "etpnav: Safe-VLN parts on: off | mask | reselect | full")
      ->capture_default_str();
  c->add_option("--dynamic", a.etpnav.dynamic,
                "etpnav: probability that a selected waypoint becomes blocked (D-C SR runs; "
                "the paper uses 0.1); off when not given")
      ->default_str("off")
      ->check(RealRange(0.0, 1.0));
  c->add_option("--dynamic-mode", a.etpnav.dynamic_mode,
                "etpnav: physical (an obstacle appears) | logical (only marked unreachable) | "
                "invisible (physical, but no sensor sees it: a diagnostic; the teacher planner "
                "still does)")
      ->capture_default_str();
  c->add_option("--dynamic-max-route-increase", a.etpnav.dynamic_max_route_increase,
                "etpnav, physical obstacles: take away a person that would lengthen the agent's "
                "route to the goal by more than M m (a protocol variant; default: no limit, "
                "only a person that cuts the route off is taken away)")
      ->default_str("no limit")
      ->check(RealRange(0.0, INFINITY));
  c->add_option(
      "--mask", a.etpnav.mask,
      "etpnav: occupancy mask SPEC: 2d@H | 3d@H | 2d+3d | 2d@H+3d@H (H = LiDAR height "
      "in m; 2d@1.0+3d@1.5 puts them at two heights, each on its own rig; M = norm(M2D + M3D) "
      "when fused), optionally with "
      ",c=<m> (also mask cells within this many m of a LiDAR hit: a configuration-space "
      "mask), ,bin=median (a heading row's range is the median of its beams, not the "
      "nearest hit) and ,unseen=blocked (rows without a valid beam are occupied): the "
      "authors' released scan is 2d@0.24,bin=median,unseen=blocked; or none (no LiDAR, "
      "no p_o; not with --safe-vln mask|full). --safe-vln "
      "mask|full fuses it into the heatmap; otherwise it is only measured (p_o)");
  c->add_option(
       "--controller", a.etpnav.controller,
       "etpnav only: low-level controller: straight (rotate-then-forward) | jps (JPS on the "
       "50 x 50 egocentric depth grid, the \"ETPNav w/ JPS\" baseline)")
      ->capture_default_str();
  c->add_option("--delta", a.etpnav.delta, "etpnav: mask weight in H* = norm(H + delta M)")
      ->capture_default_str()
      ->check(RealRange(0.0, INFINITY));
  c->add_option("--tryout", a.etpnav.tryout,
                "etpnav: Tryout (probe sideways after a blocked step): auto (on without sliding, "
                "started by a colliding step: ETPNav) | collision (always on, so started by a "
                "colliding step) | motion (always on, started by a step that moved less than "
                "half a step: works with sliding, the released code) | off")
      ->capture_default_str();
  c->add_option("--reselect-after", a.etpnav.reselect_after,
                "etpnav only, --safe-vln reselect|full: what gives up the chosen waypoint: stall "
                "(no progress while colliding; the waypoint is blocked for that route) | trapped "
                "(a Tryout in which no probe moved; the waypoint is deleted, the released code; "
                "needs Tryout on)")
      ->capture_default_str();
  c->add_option("--reselections-per-step", a.etpnav.reselections_per_step,
                "etpnav, --safe-vln reselect|full: re-selections from the same scores within one "
                "planning step after a stall or a logical dynamic failure; then (or at once "
                "with 0) the agent plans again where it stands")
      ->capture_default_str()
      ->check(IntRange(0, 1000));
  c->add_option(
       "--detour-beyond", a.etpnav.detour_beyond_m,
       "etpnav only, --safe-vln reselect|full: after a stall on the leg into the ghost, first "
       "try to get this many m beyond the ghost with the JPS local planner (0 = off, "
       "else >= 0.5, the arrival radius)")
      ->capture_default_str()
      ->check(RealRange(0.0, kMaxDetourBeyondM));
  c->add_option("--detour-actions", a.etpnav.detour_actions,
                "etpnav, with --detour-beyond: action budget of one detour (turns included)")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  c->add_option("--planner", a.etpnav.planner,
                "etpnav: learned | teacher | auto (learned when the agent model exists)")
      ->capture_default_str();
  c->add_option("--agent-model", a.etpnav.agent_model,
                "etpnav: learned planner model directory (default models/agent; cwp, gridmm: "
                "models/<agent>)");
  c->add_option("--waypoints", a.etpnav.waypoints,
                "etpnav: waypoint source: learned | geometric | auto (learned when "
                "models/waypoint exists)")
      ->capture_default_str();
  c->add_option("--waypoint-model", a.etpnav.waypoint_model,
                "etpnav: waypoint predictor checkpoint or TorchScript file");
  c->add_option("--waypoint-logit-scale", a.etpnav.waypoint_logit_scale,
                "etpnav: replace the waypoint predictor's logit scale (0 = the model's own; "
                "for TorchScript modules use the scale `safevln calibrate waypoint` prints)")
      ->check(RealRange(0.0, INFINITY));
  AddPresetFlag(c, &a.etpnav);
  c->add_flag("--build-navmesh", a.run.build_navmesh,
              "Build navmeshes from the meshes instead of loading .navmesh files");
  c->add_option("--split", a.split, "Split of the benchmark in --data-dir")->capture_default_str();
  c->add_option("--data-dir", a.data_dir, "Benchmark root (from `safevln gen benchmark`)")
      ->capture_default_str();
  c->add_option("--episodes", a.episodes, "An R2R-CE episode file (.json or .json.gz)");
  c->add_option("--scenes-dir", a.scenes_dir,
                "Root that scene_id paths are relative to (e.g. the folder holding mp3d/)");
  c->add_option("--gt", a.gt, "Ground-truth file for nDTW (default: <split>_gt.json.gz beside)");
  c->add_option("--instructions", a.instructions,
                "Language diagnostic: original | shuffled (each episode gets the instruction of "
                "another path in its scene) | blank (no instruction)")
      ->capture_default_str()
      ->check(CLI::IsMember({"original", "shuffled", "blank"}));
  c->add_option("--threads", a.run.num_threads, "Worker threads")
      ->capture_default_str()
      ->check(IntRange(1, kMaxThreads));
  c->add_option("--seed", a.run.seed, "Seed of agent randomness")
      ->capture_default_str()
      ->check(IntRange(0));
  c->add_option("--max-episodes", a.run.max_episodes,
                "Only the first N episodes (by id); default: all")
      ->default_str("all")
      ->check(IntRange(1));
  c->add_flag(
      "--no-sliding", [&a](int64_t) { a.run.sim.allow_sliding = false; },
      "Stop at walls instead of sliding (RxR-CE)");
}

LoadedEpisodes LoadEvalEpisodes(const EvalArgs& a) {
  LoadedEpisodeSource source =
      LoadEpisodeSource(ResolveEpisodeSource({a.data_dir, a.split, a.episodes, a.scenes_dir, a.gt}),
                        a.run.max_episodes);
  LoadedEpisodes out;
  out.source = source.paths.episodes;
  out.scenes = source.paths.scenes;
  out.gt_source = source.paths.gt;
  out.file = std::move(source.file);
  out.gt = std::move(source.gt);
  out.instruction_swap = ApplyInstructionSource(*ParseInstructionSource(a.instructions), &out.file);
  if (a.instructions == "shuffled") {
    std::fprintf(stderr,
                 "--instructions shuffled: %d episodes got another path's instruction; %d kept "
                 "their own (a scene with a single path)\n",
                 out.instruction_swap.changed, out.instruction_swap.unchanged);
  }
  out.vocab_check = CheckVocabFitsPlanner(a.resolved, out.file.vocab, out.source);
  return out;
}

namespace {

// {file name: sha256} of the model files in an agent model directory.
nlohmann::json ModelDirHashes(const std::string& dir) {
  nlohmann::json out = nlohmann::json::object();
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = f.path().filename().string();
    if (f.is_regular_file() && name.size() > 5 && name.substr(name.size() - 5) == ".ckpt") {
      out[name] = FileSha256(f.path().string());
    }
  }
  return out;
}

}  // namespace

nlohmann::json EtpNavModelRecord(const EtpNavArgs& e, const AgentModelLayout& layout) {
  nlohmann::json m;
  const std::string agent_dir = e.agent_model.empty() ? layout.default_dir : e.agent_model;
  m["agent_model"] = agent_dir;
  m["agent_model_sha256"] = ModelDirHashes(agent_dir);
  const std::string waypoint_model =
      e.waypoint_model.empty() ? DefaultWaypointModelPath() : e.waypoint_model;
  m["waypoint_model"] = waypoint_model;
  if (FileExists(waypoint_model)) m["waypoint_model_sha256"] = FileSha256(waypoint_model);
  return m;
}

AgentFactory AgentByName(const std::string& name) {
  if (!MakeBaselineAgent(name)) {
    ThrowInput("", "--agent", "unknown agent '" + name + "' (expected oracle, random or forward)");
  }
  return [name] { return MakeBaselineAgent(name); };
}

namespace {}  // namespace

MaskSpec ParseAgentMask(const std::string& text, const char* flag) {
  MaskSpec m;
  try {
    m = ParseMaskSpec(text);
  } catch (const ConfigError& e) {
    ThrowInput("", flag, e.problem());
  }
  return m;
}

namespace {

void ApplyAgentMask(const std::string& text, SafeVlnMode mode, EtpNavConfig* c) {
  const MaskSpec m = ParseAgentMask(text);
  if (m.none()) {
    if (MaskOn(mode)) {
      ThrowInput("", "--mask", "none, but --safe-vln mask|full fuses the mask (drop one)");
    }
    c->track_occupancy = false;
    return;
  }
  m.ApplyTo(&c->occupancy);
}

// A name for the mask in a default directory: "" for the default mask.
std::string MaskDirSuffix(const std::string& text) {
  const MaskSpec m = ParseAgentMask(text);
  const MaskSpec d = ParseMaskSpec(kDefaultAgentMask);
  const bool is_default = m.use_2d == d.use_2d && m.use_3d == d.use_3d &&
                          m.height_2d_m == d.height_2d_m && m.height_3d_m == d.height_3d_m &&
                          m.clearance_m == d.clearance_m && m.row_range == d.row_range &&
                          m.block_unseen_rows == d.block_unseen_rows;
  return is_default ? "" : "_" + text;
}

EtpNavConfig EtpNavConfigFromArgs(const EtpNavArgs& e) {
  EtpNavConfig c;
  const auto mode = ParseSafeVlnMode(e.safe_vln);
  if (!mode) {
    ThrowInput("", "--safe-vln",
               "unknown value '" + e.safe_vln + "' (expected off, mask, reselect or full)");
  }
  c.safe_vln = *mode;
  if (e.dynamic_mode != "physical" && e.dynamic_mode != "logical" &&
      e.dynamic_mode != "invisible") {
    ThrowInput("", "--dynamic-mode",
               "unknown value '" + e.dynamic_mode + "' (expected physical, logical or invisible)");
  }
  c.dynamic.mode = e.dynamic_mode == "logical" ? DynamicMode::kLogical : DynamicMode::kPhysical;
  c.dynamic.visible = e.dynamic_mode != "invisible";
  if (e.dynamic >= 0.0) {  // < 0: --dynamic not given
    c.dynamic.enabled = e.dynamic > 0.0;
    c.dynamic.probability = e.dynamic;
  }
  if (e.dynamic_max_route_increase >= 0.0f) {
    c.dynamic.max_route_increase_m = e.dynamic_max_route_increase;
  }
  ApplyAgentMask(e.mask, c.safe_vln, &c);
  const auto controller = ParseLowLevelController(e.controller);
  if (!controller) {
    ThrowInput("", "--controller",
               "unknown value '" + e.controller + "' (expected straight or jps)");
  }
  c.low_level = *controller;
  c.waypoints.delta = e.delta;
  c.reselection.max_per_planning_step = e.reselections_per_step;
  const auto tryout = ParseTryoutMode(e.tryout);
  if (!tryout) {
    ThrowInput("", "--tryout",
               "unknown value '" + e.tryout + "' (expected auto, collision, motion or off)");
  }
  c.controller.tryout = *tryout;
  const auto trigger = ParseReselectTrigger(e.reselect_after);
  if (!trigger) {
    ThrowInput("", "--reselect-after",
               "unknown value '" + e.reselect_after + "' (expected stall or trapped)");
  }
  c.reselection.trigger = *trigger;
  if (e.detour_beyond_m > 0.0f && e.detour_beyond_m < c.reselection.detour_radius_m) {
    ThrowInput("", "--detour-beyond", "must be 0 (off) or >= the arrival radius 0.5 m");
  }
  c.reselection.detour_beyond_m = e.detour_beyond_m;
  c.reselection.detour_max_actions = e.detour_actions;
  c.Validate();
  return c;
}

}  // namespace

void CheckLogitScaleFlag(float scale, const char* flag) {
  if (!(scale >= 0 && std::isfinite(scale))) {
    ThrowInput("", flag, "expected a finite value >= 0 (0 = the model's own)");
  }
}

// The learned predictor is shared read-only by all workers (inference is const).
HeatmapPredictorFactory WaypointSourceFromArgs(const EtpNavArgs& e) {
  CheckLogitScaleFlag(e.waypoint_logit_scale, "--waypoint-logit-scale");
  if (e.waypoints != "auto" && e.waypoints != "learned" && e.waypoints != "geometric") {
    ThrowInput("", "--waypoints",
               "unknown value '" + e.waypoints + "' (expected learned, geometric or auto)");
  }
  const bool learned = e.waypoints == "learned" ||
                       (e.waypoints == "auto" &&
                        (!e.waypoint_model.empty() || FileExists(DefaultWaypointModelPath())));
  if (!learned) return {};
  const std::shared_ptr<const WaypointPredictor> model =
      LoadWaypointModel(e.waypoint_model, e.waypoint_logit_scale);
  return [model]() -> std::unique_ptr<HeatmapPredictor> {
    return std::make_unique<LearnedHeatmapPredictor>(model, true);
  };
}

namespace {

// The models in `dir`, loaded once per process: the experiments build an agent for every run,
// most of them on the same models (they are immutable and already shared by the workers).
template <typename Models>
const Models& LoadedOnce(const std::string& dir, Models (*load)(const std::string&)) {
  static std::map<std::string, Models> loaded;
  auto it = loaded.find(dir);
  if (it == loaded.end()) it = loaded.emplace(dir, load(dir)).first;
  return it->second;
}

// The waypoint source `--waypoints` resolves to (learned or geometric) for the agents that
// propose waypoints; records the choice in a.resolved.
HeatmapPredictorFactory ResolvedWaypointSource(EvalArgs& a) {
  ResolveWaypoints(a.etpnav, &a.resolved);
  EtpNavArgs resolved_args = a.etpnav;
  if (a.resolved.waypoints == "geometric") resolved_args.waypoints = "geometric";
  return WaypointSourceFromArgs(resolved_args);
}

// Throws InputError unless a trapped re-selection trigger can fire: Tryout on with the straight
// controller (EtpNavAgent::Reset checks it again).
void CheckTrappedTrigger(const EtpNavConfig& c, bool allow_sliding) {
  if (!ReselectOn(c.safe_vln) || c.reselection.trigger != ReselectTrigger::kTrapped) return;
  if (c.low_level != LowLevelController::kStraight) {
    ThrowInput("", "--reselect-after", "trapped needs the straight controller (JPS has no Tryout)");
  }
  if (!TryoutEnabled(c.controller.tryout, allow_sliding)) {
    ThrowInput("", "--reselect-after",
               std::string("trapped needs Tryout on, but --tryout ") +
                   TryoutModeName(c.controller.tryout) +
                   (allow_sliding ? " is off with sliding (use --tryout motion)" : " is off"));
  }
}

// The CWP-style agent's settings from the flags it shares with etpnav.
CandidateAgentConfig CandidateConfigFromArgs(const EtpNavArgs& e) {
  if (e.controller != "straight") {
    ThrowInput("", "--controller",
               "'" + e.controller + "' is etpnav's; cwp and gridmm walk rotate-then-forward");
  }
  if (e.detour_beyond_m > 0.0f) {
    ThrowInput("", "--detour-beyond", "etpnav only (rule 5 of its graph re-selection)");
  }
  if (e.reselect_after != "stall") {
    if (!PresetSet(e, "--reselect-after")) {
      ThrowInput("", "--reselect-after",
                 "etpnav only (cwp and gridmm re-select after a stall of their safety layer)");
    }
    static bool said = false;  // once per process: table1 builds several such runs
    if (!said) {
      std::fprintf(stderr, "--preset %s: cwp and gridmm re-select after a stall (%s is etpnav's)\n",
                   e.preset.c_str(), e.reselect_after.c_str());
    }
    said = true;
  }
  const EtpNavConfig g = EtpNavConfigFromArgs(e);
  CandidateAgentConfig c;
  if (e.tryout != "auto") c.controller.tryout = g.controller.tryout;  // auto = their own (off)
  c.safe_vln = g.safe_vln;
  c.occupancy = g.occupancy;
  c.track_occupancy = g.track_occupancy;
  c.dynamic = g.dynamic;
  c.safety.waypoints = g.waypoints;
  c.safety.stall = g.reselection.stall;
  c.safety.max_reselections_per_step = g.reselection.max_per_planning_step;
  c.Validate();
  return c;
}

AgentFactory CandidateAgentByName(EvalArgs& a) {
  const CandidateAgentConfig config = CandidateConfigFromArgs(a.etpnav);
  ResolvePlanner(a.etpnav, CandidateModelLayout(a.agent), &a.resolved);
  const HeatmapPredictorFactory waypoints = ResolvedWaypointSource(a);
  SetTorchThreads(1);  // the runner parallelises over episodes
  AnnounceFallbacks(a.resolved);
  if (a.resolved.planner == "learned") {
    const std::string dir =
        a.etpnav.agent_model.empty() ? DefaultCandidateModelDir(a.agent) : a.etpnav.agent_model;
    const CandidateAgentModels models = LoadedOnce(dir, &LoadCandidateAgentModels);
    if (models.policy->config().architecture != a.agent) {
      ThrowInput(dir + "/" + kCandidatePolicyFile, "--agent-model",
                 "a " + models.policy->config().architecture + " policy, but --agent " + a.agent);
    }
    a.resolved.planner_dir = dir;
    a.resolved.planner_vocab_sizes = {models.policy->config().vocab_size};
    a.resolved.planner_vocab = models.encoders.vocab;
    ConfigureSimForLearnedAgent(models.encoders, &a.run.sim);
    return [config, models, waypoints]() -> std::unique_ptr<NavigationAgent> {
      return MakeCandidateAgent(
          config, models.encoders,
          std::make_unique<LearnedCandidatePolicy>(models.policy, models.encoders.rgb), waypoints);
    };
  }
  return [config, waypoints]() -> std::unique_ptr<NavigationAgent> {
    return std::make_unique<CandidateAgent>(
        config, std::make_unique<CandidateTeacher>(),
        waypoints ? waypoints() : std::make_unique<GeometricHeatmapPredictor>());
  };
}

}  // namespace

AgentFactory AgentByName(EvalArgs& a) {
  a.resolved = {};
  if (IsCandidateAgent(a.agent)) return CandidateAgentByName(a);
  if (a.agent != "etpnav") {
    if (!MakeBaselineAgent(a.agent)) {
      ThrowInput(
          "", "--agent",
          "unknown agent '" + a.agent + "' (expected oracle, random, forward, etpnav or cwp)");
    }
    return AgentByName(a.agent);
  }
  const EtpNavConfig config = EtpNavConfigFromArgs(a.etpnav);
  CheckTrappedTrigger(config, a.run.sim.allow_sliding);
  ResolvePlanner(a.etpnav, EtpNavModelLayout(), &a.resolved);
  const HeatmapPredictorFactory waypoints = ResolvedWaypointSource(a);
  SetTorchThreads(1);  // the runner parallelises over episodes
  AnnounceFallbacks(a.resolved);
  if (a.resolved.planner == "learned") {
    const std::string dir =
        a.etpnav.agent_model.empty() ? DefaultAgentModelDir() : a.etpnav.agent_model;
    const LearnedAgentModels models = LoadedOnce(dir, &LoadLearnedAgentModels);
    a.resolved.planner_dir = dir;
    for (const auto& p : models.planners()) {
      a.resolved.planner_vocab_sizes.push_back(p->config().vocab_size);
    }
    a.resolved.planner_vocab = models.vocab;
    ConfigureSimForLearnedAgent(models, &a.run.sim);
    return [config, models, waypoints]() -> std::unique_ptr<NavigationAgent> {
      return MakeLearnedEtpNavAgent(config, models, waypoints);
    };
  }
  return [config, waypoints]() -> std::unique_ptr<NavigationAgent> {
    return MakeEtpNavAgent(config, {}, waypoints);
  };
}

namespace {

// The episode set's short name: the split, or the episode file's name without extensions.
std::string EpisodeSetName(const EvalArgs& a) {
  if (a.episodes.empty()) return a.split;
  std::string base = a.episodes.substr(a.episodes.find_last_of('/') + 1);
  return base.substr(0, base.find('.'));
}

// Short text of a number for a directory name: 0.1 -> "0.1", 2 -> "2".
std::string NameNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// out/eval/<episodes>_<agent>[_<safe-vln>][_dyn<P>[<mode>]][_<lidar>][_<controller>]
// [_<planner>][_<waypoints>]_seed<S>[_max<N>]: the settings that change results most, so that
// runs with different ones never share a default directory (FreeOutputPath separates the
// rest).
std::string DefaultEvalDir(const EvalArgs& a) {
  std::string name = "out/eval/" + EpisodeSetName(a) + "_" + a.agent;
  if (IsWaypointAgent(a.agent)) {
    const EtpNavArgs& e = a.etpnav;
    name += "_" + e.safe_vln;
    if (e.dynamic >= 0) {
      name += "_dyn" + NameNumber(e.dynamic) + (e.dynamic_mode == "physical" ? "" : e.dynamic_mode);
    }
    if (e.preset != kDefaultPreset) name += "_" + e.preset;
    if (!PresetSet(e, "--mask")) name += MaskDirSuffix(e.mask);
    if (e.controller != "straight") name += "_" + e.controller;
    if (e.planner != "auto") name += "_" + e.planner;
    if (e.waypoints != "auto") name += "_" + e.waypoints;
  }
  if (a.instructions != "original") name += "_instr-" + a.instructions;
  name += "_seed" + std::to_string(a.run.seed);
  if (a.run.max_episodes >= 0) name += "_max" + std::to_string(a.run.max_episodes);
  return name;
}

// Everything that changes an eval run's results (and what does not and is ignored when a run
// is resumed: kResumeIgnored), recorded in run_config.json and in metrics.json's "meta": every
// flag's value after defaults ("flags"), the settings they give, the source commit, and the
// sha256 of the episode, ground-truth and model files read.
nlohmann::json EvalRunConfig(const EvalArgs& a, const LoadedEpisodes& eps, const CLI::App* c) {
  nlohmann::json m = {{"agent", a.agent},
                      {"flags", FlagValues(c)},
                      {"git_commit", GitCommit()},
                      {"episodes_file", eps.source},
                      {"episodes_sha256", FileSha256(eps.source)},
                      {"gt", eps.gt.has_value()},
                      {"seed", a.run.seed},
                      {"threads", a.run.num_threads},
                      {"sliding", a.run.sim.allow_sliding},
                      {"build_navmesh", a.run.build_navmesh},
                      {"max_episodes", a.run.max_episodes}};
  if (eps.gt) m["gt_sha256"] = FileSha256(eps.gt_source);
  if (a.instructions != "original") {  // default runs keep their metadata
    m["instructions"] = a.instructions;
    m["instructions_changed"] = eps.instruction_swap.changed;
    m["instructions_unchanged"] = eps.instruction_swap.unchanged;
  }
  if (!IsWaypointAgent(a.agent)) return m;
  const EtpNavArgs& e = a.etpnav;
  m["safe_vln"] = e.safe_vln;
  m["dynamic"] = e.dynamic;
  m["dynamic_mode"] = e.dynamic_mode;
  if (e.dynamic_max_route_increase >= 0.0f) {
    m["dynamic_max_route_increase"] = e.dynamic_max_route_increase;
  }
  const MaskSpec mask = ParseAgentMask(e.mask);
  m["mask"] = e.mask;
  m["lidar_height"] = mask.use_2d ? mask.height_2d_m : mask.height_3d_m;
  if (mask.use_2d && mask.use_3d) m["lidar_3d_height"] = mask.height_3d_m;
  m["lidar"] = mask.none()                  ? "none"
               : mask.use_2d && mask.use_3d ? "2d+3d"
               : mask.use_2d                ? "2d"
                                            : "3d";
  m["controller"] = e.controller;
  m["delta"] = e.delta;
  m["mask_clearance"] = mask.clearance_m;
  m["reselections_per_step"] = e.reselections_per_step;
  m["tryout"] = e.tryout;
  m["reselect_after"] = EffectiveReselectAfter(a.agent, e);
  m["preset"] = e.preset_record;
  if (e.detour_beyond_m > 0.0f) {  // rule 5 on; default runs keep their metadata
    m["detour_beyond_m"] = e.detour_beyond_m;
    m["detour_actions"] = e.detour_actions;
  }
  m["planner"] = e.planner;
  m["waypoints"] = e.waypoints;
  m.update(EtpNavModelRecord(e, ModelLayoutOf(a.agent)));
  m["waypoint_logit_scale_override"] = e.waypoint_logit_scale;
  m.update(a.resolved.ToJson());  // what --planner / --waypoints auto chose, and why
  if (!eps.vocab_check.empty()) m["planner_vocab_check"] = eps.vocab_check;
  return m;
}

std::string RunLabel(const EvalArgs& a);

// The episode as `viz video` and `eval --video` film it.
EpisodeVideoOptions VideoOptionsFor(const EvalArgs& a) {
  EpisodeVideoOptions o;
  o.run_label = RunLabel(a);
  o.success_radius_m = a.run.metrics.success_distance_m;
  return o;
}

// `eval --video N`: films the N most colliding episodes again. The agents are deterministic per
// episode, so each video shows the run's episode; a differing result is reported, not hidden.
void WriteRunVideos(const EvalArgs& a, const AgentFactory& factory, const LoadedEpisodes& eps,
                    const RunResult& run, int n, const std::string& dir) {
  if (n <= 0) return;
  MakeDirs(dir);
  for (int id : MostCollidingEpisodes(run, n)) {
    const std::string path = dir + "/episode_" + std::to_string(id) + ".png";
    int frames = 0;
    const EpisodeResult r = WriteEpisodeVideo(eps.file, id, eps.gt ? &*eps.gt : nullptr, eps.scenes,
                                              factory, a.run, VideoOptionsFor(a), path, &frames);
    const auto in_run = std::find_if(run.episodes.begin(), run.episodes.end(),
                                     [id](const EpisodeResult& e) { return e.episode_id == id; });
    if (in_run != run.episodes.end() && (in_run->metrics.collisions != r.metrics.collisions ||
                                         in_run->metrics.success != r.metrics.success)) {
      std::fprintf(
          stderr, "warning: the video of episode %d differs from the run (%d vs %d collisions)\n",
          id, static_cast<int>(r.metrics.collisions), static_cast<int>(in_run->metrics.collisions));
    }
    std::fprintf(stderr, "wrote %s (%d frames, %d collisions)\n", path.c_str(), frames,
                 static_cast<int>(r.metrics.collisions));
  }
}

// Configuration keys a resumed run may change: they do not change results.
const std::set<std::string> kResumeIgnored = {"threads", "--threads",     "--resume",   "--json",
                                              "--out",   "--no-progress", "git_commit", "ranks"};

void AddEval(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto resume = std::make_shared<bool>(false);
  auto videos = std::make_shared<int>(0);
  CLI::App* c = app.add_subcommand(
      "eval", "Run an agent over a split: per-episode JSON, aggregate table, CSV and JSON");
  AddEvalFlags(c, *a);
  c->add_option("--out", *out,
                "Output directory. Default out/eval/<split>_<agent>_<settings>_seed<S>, or its "
                "first free -2, -3, ... variant when that already holds a run, so a default "
                "never replaces results; an explicit --out holding a run (finished or not) is "
                "replaced unless --resume");
  c->add_flag("--json", *json, "Print the aggregate as one JSON object");
  c->add_flag("--resume", *resume,
              "Continue the interrupted run in --out (default: the default directory itself): "
              "finished episodes (episodes.jsonl) are kept, the rest run; refused when the "
              "recorded configuration differs. Results equal an uninterrupted run's except "
              "the wall-clock fields (metrics.json seconds, threads used, episodes_per_second, "
              "peak_memory_mib and git_commit, the agent stats decision_ms_median, "
              "decision_ms_total and sensor_ms_median); trajectories.jsonl is byte-identical");
  c->add_option("--video", *videos,
                "After the run, write episode videos (animated PNG, `viz video`) of the N "
                "episodes with the most collisions to <out>/videos/episode_<id>.png")
      ->capture_default_str()
      ->check(IntRange(0, 1000));
  c->callback([a, out, json, resume, videos, c] {
    ApplyPreset(c, &a->etpnav);
    const std::string base = out->empty() ? DefaultEvalDir(*a) : *out;
    CheckOutputWritable(base, OutputKind::kDirectory, "--out");
    const AgentFactory factory = AgentByName(*a);
    const LoadedEpisodes eps = LoadEvalEpisodes(*a);
    CheckSceneFiles(eps.file, eps.scenes, a->run.max_episodes);  // before anything is written
    const Cluster& cluster = Cluster::Get();
    nlohmann::json meta = EvalRunConfig(*a, eps, c);
    meta["ranks"] = cluster.size();
    // Rank 0 chooses the directory and prepares it; every rank then journals into it.
    const std::string dir =
        !out->empty() || *resume ? base : FreeOutputPathOnRanks(base, OutputKind::kDirectory);
    CheckOutputWritable(dir, OutputKind::kDirectory, "--out");
    std::map<int, EpisodeResult> done;
    if (cluster.is_root()) done = BeginRun(dir, meta, *resume, kResumeIgnored);
    done = BroadcastEpisodes(cluster, done);
    if (*resume && cluster.is_root()) {
      std::fprintf(stderr, "resuming %s: %zu episodes already finished\n", dir.c_str(),
                   done.size());
    }
    EpisodeJournal journal(dir, cluster.rank());
    a->run.progress = !*json;
    a->run.done = &done;
    a->run.on_finished = [&journal](const EpisodeResult& r) { journal.Append(r); };
    const RunResult run = RunEpisodesOnCluster(cluster, eps.file, eps.gt ? &*eps.gt : nullptr,
                                               eps.scenes, factory, a->run);
    if (!cluster.is_root()) return;
    MergeRankJournals(dir);
    const std::string name = EpisodeSetName(*a);
    WriteRunOutputs(dir, a->agent, run, meta);
    WriteRunVideos(*a, factory, eps, run, *videos, dir + "/videos");
    if (*json) {
      std::printf("%s\n", ReadJsonFile(dir + "/metrics.json").dump().c_str());
      return;
    }
    std::printf("%s\n", MetricsTable({{a->agent + " / " + name, run.mean}}).c_str());
    if (!run.agent_means.empty()) {
      std::printf("%s\n",
                  SafetyTable({{a->agent + " / " + name, run.mean, run.agent_means}}).c_str());
    }
    std::printf(
        "%zu episodes (%zu run now) in %.1f s on %d threads (%s episodes/s, peak memory "
        "%.0f MiB); wrote %s/\n",
        run.episodes.size(), run.episodes_run, run.seconds, run.num_threads,
        TableCell(run.EpisodesPerSecond(), 1).c_str(), PeakMemoryMiB(), dir.c_str());
  });
}

// <split or episode-file stem>_<id>_<agent>: the file name of an episode's figure or video.
std::string EpisodeFigureStem(const EvalArgs& a, int id) {
  const std::string source =
      a.episodes.empty() ? a.split : std::filesystem::path(a.episodes).stem().stem().string();
  return source + "_" + std::to_string(id) + "_" + a.agent;
}

// The run as a figure title names it: the agent, and for etpnav its Safe-VLN mode and dynamic
// obstacles.
std::string RunLabel(const EvalArgs& a) {
  std::string label = a.agent;
  if (IsWaypointAgent(a.agent)) {
    label += ", safe-vln " + a.etpnav.safe_vln;
    if (a.etpnav.dynamic >= 0) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), ", dynamic %g (%s)", a.etpnav.dynamic,
                    a.etpnav.dynamic_mode.c_str());
      label += buf;
    }
  }
  return label;
}

struct FigureFlags {
  std::string out;
  std::string format = "png";
  EpisodeFigureOptions options;
};

void AddFigureFlags(CLI::App* c, FigureFlags& f) {
  c->add_option("--width", f.options.width_px, "figure width in pixels (300 - 8000)")
      ->capture_default_str();
  c->add_option("--dpi", f.options.dpi,
                "resolution recorded in the file (PNG pHYs, SVG size in inches)")
      ->capture_default_str();
  c->add_option("--format", f.format, "png | svg")->capture_default_str();
}

void AddVizEpisode(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  auto id = std::make_shared<int>(0);
  auto fig = std::make_shared<FigureFlags>();
  CLI::App* viz = GetOrAddSubcommand(app, "viz", "Pictures of scenes, episodes and heatmaps");
  CLI::App* c = viz->add_subcommand(
      "episode",
      "Top-down figure of one episode: graph, reference path, trajectory, collisions, "
      "re-selections, with title, legend and scale bar (PNG or SVG)");
  AddEvalFlags(c, *a);
  c->add_option("--episode-id", *id, "Episode id")->required()->check(IntRange(0));
  c->add_option("--out", fig->out,
                "Output directory; the figure is <split>_<id>_<agent>.png (.svg) in it (default "
                "out/viz/episode/, where a taken name becomes ...-2.png, -3, ...)");
  AddFigureFlags(c, *fig);
  c->callback([a, c, id, fig] {
    ApplyPreset(c, &a->etpnav);
    fig->options.Validate();
    const FigureFormat format = ResolveFigureFormat("", fig->format, "--format");
    fig->options.format = format;
    fig->options.run_label = RunLabel(*a);
    fig->options.success_radius_m = a->run.metrics.success_distance_m;
    const std::string out = FigurePath(fig->out, "out/viz/episode", EpisodeFigureStem(*a, *id),
                                       format == FigureFormat::kSvg ? "svg" : "png");
    CheckOutputWritable(out, OutputKind::kFile, "--out");
    const AgentFactory factory = AgentByName(*a);
    const LoadedEpisodes eps = LoadEvalEpisodes(*a);
    FindEpisode(eps.file, *id);  // before any directory is made
    const size_t slash = out.find_last_of('/');
    if (slash != std::string::npos && slash > 0) MakeDirs(out.substr(0, slash));
    const EpisodeResult r = VisualizeEpisode(eps.file, *id, eps.gt ? &*eps.gt : nullptr, eps.scenes,
                                             factory, a->run, fig->options, out);
    std::printf("episode %d (%s): success %.0f, NE %.2f m, TL %.2f m, %d collisions; wrote %s\n",
                r.episode_id, RunLabel(*a).c_str(), r.metrics.success, r.metrics.distance_to_goal,
                r.metrics.path_length, static_cast<int>(r.metrics.collisions), out.c_str());
  });
}

void AddVizVideo(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  auto id = std::make_shared<int>(0);
  auto out = std::make_shared<std::string>();
  auto video = std::make_shared<EpisodeVideoOptions>();
  CLI::App* viz = GetOrAddSubcommand(app, "viz", "Pictures of scenes, episodes and heatmaps");
  CLI::App* c = viz->add_subcommand(
      "video",
      "Animated PNG of one episode: the agent's RGB view beside the top-down map with the "
      "trajectory growing, collisions and re-selections marked");
  AddEvalFlags(c, *a);
  c->add_option("--episode-id", *id, "Episode id")->required()->check(IntRange(0));
  c->add_option("--out", *out,
                "Output directory; the animated PNG is <split>_<id>_<agent>.png in it (default "
                "out/viz/video/, where a taken name becomes ...-2.png, -3, ...)");
  c->add_option("--view-width", video->view_px, "first-person view width in px (height 3/4)")
      ->capture_default_str();
  c->add_option("--frame-ms", video->frame_delay_ms, "display time of one frame in ms")
      ->capture_default_str();
  c->add_option("--max-frames", video->max_frames,
                "longer episodes show every k-th action so that at most this many frames remain")
      ->capture_default_str();
  c->callback([a, c, id, out, video] {
    ApplyPreset(c, &a->etpnav);
    video->Validate();
    const std::string path = FigurePath(*out, "out/viz/video", EpisodeFigureStem(*a, *id), "png");
    CheckOutputWritable(path, OutputKind::kFile, "--out");
    const AgentFactory factory = AgentByName(*a);
    const LoadedEpisodes eps = LoadEvalEpisodes(*a);
    FindEpisode(eps.file, *id);
    const size_t slash = path.find_last_of('/');
    if (slash != std::string::npos && slash > 0) MakeDirs(path.substr(0, slash));
    EpisodeVideoOptions o = VideoOptionsFor(*a);
    o.view_px = video->view_px;
    o.frame_delay_ms = video->frame_delay_ms;
    o.max_frames = video->max_frames;
    int frames = 0;
    const EpisodeResult r = WriteEpisodeVideo(eps.file, *id, eps.gt ? &*eps.gt : nullptr,
                                              eps.scenes, factory, a->run, o, path, &frames);
    std::printf("episode %d (%s): success %.0f, NE %.2f m, %d collisions; wrote %s (%d frames)\n",
                r.episode_id, o.run_label.c_str(), r.metrics.success, r.metrics.distance_to_goal,
                static_cast<int>(r.metrics.collisions), path.c_str(), frames);
  });
}

const CommandRegistrar kEval(30, AddEval);
const CommandRegistrar kVizVideo(72, AddVizVideo);
const CommandRegistrar kViz(70, AddVizEpisode);

}  // namespace
}  // namespace safevln::cli
