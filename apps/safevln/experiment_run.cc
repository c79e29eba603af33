#include "experiment_run.h"

#include <map>

#include "agent_choice.h"
#include "flag_checks.h"
#include "preset.h"
#include "run_manifest.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/sha256.h"

namespace safevln::cli {

void CheckLearnedAgentModels(const std::vector<std::string>& agents, const char* flag) {
  for (const std::string& agent : agents) {
    if (!IsWaypointAgent(agent)) {
      ThrowInput("", flag, "unknown agent '" + agent + "' (expected etpnav, cwp or gridmm)");
    }
    const AgentModelLayout layout = ModelLayoutOf(agent);
    const std::string missing = MissingAgentModelFile(layout.default_dir, layout);
    if (!missing.empty()) {
      ThrowInput(layout.default_dir + "/" + missing, flag,
                 agent + " has no learned model; train it with `" + layout.train_command +
                     "` (the experiments compare learned agents only)");
    }
  }
}

void AddExperimentRunFlags(CLI::App* c, EvalArgs& eval, const std::string& seed_help) {
  c->add_option("--data-dir", eval.data_dir, "Benchmark root")->capture_default_str();
  c->add_option("--max-episodes", eval.run.max_episodes, "First N episodes (by id); -1 = all")
      ->check(IntAtLeastOrAll(1, -1));
  c->add_option("--threads", eval.run.num_threads, "Worker threads")
      ->capture_default_str()
      ->check(IntRange(1, kMaxThreads));
  c->add_option("--seed", eval.run.seed, seed_help)->capture_default_str()->check(IntRange(0));
}

namespace {

// A file's sha256, hashed once per process: the experiments record the same episode and model
// files in every run.
std::string CachedFileSha256(const std::string& path) {
  static std::map<std::string, std::string> hashes;
  auto it = hashes.find(path);
  if (it == hashes.end()) it = hashes.emplace(path, FileSha256(path)).first;
  return it->second;
}

nlohmann::json CachedModelRecord(const EtpNavArgs& e, const std::string& agent) {
  static std::map<std::string, nlohmann::json> records;
  const std::string key = agent + "\n" + e.agent_model + "\n" + e.waypoint_model;
  auto it = records.find(key);
  if (it == records.end())
    it = records.emplace(key, EtpNavModelRecord(e, ModelLayoutOf(agent))).first;
  return it->second;
}

}  // namespace

ExperimentRun EvalExperimentRun(const std::string& name, EvalArgs a, const LoadedEpisodes& eps) {
  a.run.build_navmesh = a.etpnav.dynamic > 0;  // physical obstacles are carved into a navmesh
  ExperimentRun r;
  // Runs on another split than the default carry its name (sota pairs the splits' runs).
  r.name = a.split == EvalArgs().split ? name : name + "_" + a.split;
  r.factory = AgentByName(a);
  SAFEVLN_CHECK(a.resolved.planner == "learned");  // CheckLearnedAgentModels ran before
  CheckVocabFitsPlanner(a.resolved, eps.file.vocab, eps.source);
  r.run = a.run;
  // Everything that changes the run's results.
  // The build's hash rather than the commit: an edit to the docs must not invalidate the cache.
  r.record = {{"build_sha256", BuildSha256()},
              {"split", a.split},
              {"episodes_sha256", CachedFileSha256(eps.source)},
              {"max_episodes", a.run.max_episodes},
              {"sliding", a.run.sim.allow_sliding},
              {"success_distance_m", a.run.metrics.success_distance_m},
              {"agent", a.agent},
              {"safe_vln", a.etpnav.safe_vln},
              {"dynamic", a.etpnav.dynamic > 0 ? a.etpnav.dynamic : 0.0},
              {"dynamic_mode", a.etpnav.dynamic_mode},
              {"seed", a.run.seed},
              {"mask", a.etpnav.mask},
              {"delta", a.etpnav.delta},
              {"controller", a.etpnav.controller},
              {"reselections_per_step", a.etpnav.reselections_per_step},
              {"tryout", a.etpnav.tryout},
              {"reselect_after", EffectiveReselectAfter(a.agent, a.etpnav)}};
  if (eps.gt) r.record["gt_sha256"] = CachedFileSha256(eps.gt_source);
  r.record.update(CachedModelRecord(a.etpnav, a.agent));
  r.record.update(a.resolved.ToJson());
  r.meta = {{"git_commit", GitCommit()}, {"preset", a.etpnav.preset_record}};
  return r;
}

}  // namespace safevln::cli
