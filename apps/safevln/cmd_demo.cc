// `safevln demo`: the main job. Without and with Safe-VLN, with and without 10 % dynamic
// obstacles, and Safe-VLN with the configuration-space mask (full-cspace), on the val_unseen
// episodes (all by default) of the default benchmark (generated on first use); `--quick` runs
// the small simulator demo (panorama + oracle point-goal episodes).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.h"
#include "eval_args.h"
#include "flag_checks.h"
#include "preset.h"
#include "rank_output_path.h"
#include "run_manifest.h"
#include "safevln/agent/learned_planner.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/output_path.h"
#include "safevln/core/sha256.h"
#include "safevln/data/benchmark.h"
#include "safevln/eval/demo.h"
#include "safevln/eval/safe_vln_demo.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln::cli {
namespace {

struct DemoArgs {
  EvalArgs eval;
  SafeVlnDemoConfig demo;
  double dynamic = 0.1;
  int dynamic_seeds = 2;  // seeds seed .. seed + n - 1 of the dynamic runs
  // The extra "full-cspace" run: Safe-VLN with the configuration-space mask of --preset cspace
  // ("none" = skip it).
  std::string cspace_mask = PresetFlagValue("cspace", "--mask");
  float cspace_delta = std::stof(PresetFlagValue("cspace", "--delta"));
  bool quick = false;
  DemoConfig quick_cfg;
};

// Under mpirun rank 0 generates it alone; the others wait for it.
void EnsureBenchmark(const std::string& data_dir) {
  const Cluster& cluster = Cluster::Get();
  if (cluster.is_root() && !FileExists(data_dir + "/val_unseen/val_unseen.json.gz")) {
    std::fprintf(stderr, "[demo] no benchmark in %s: generating the default set (seed 1)\n",
                 data_dir.c_str());
    BenchmarkConfig cfg;
    cfg.out_dir = data_dir;
    GenerateBenchmark(cfg);
  }
  cluster.Broadcast("");
}

// The name of a dynamic run: the first seed keeps the plain name.
std::string DynamicRunName(const std::string& safe_vln, int seed_index, uint64_t seed) {
  return safe_vln + "+dynamic" + (seed_index == 0 ? "" : "-seed" + std::to_string(seed));
}

// `cspace_mask` non-empty: the full-cspace run (that mask, --cspace-delta).
DemoRun MakeRun(const DemoArgs& d, const std::string& safe_vln, double dynamic,
                const std::string& cspace_mask = "", int seed_index = 0) {
  EvalArgs a = d.eval;
  a.run.seed += static_cast<uint64_t>(seed_index);
  a.agent = "etpnav";
  a.etpnav.safe_vln = safe_vln;
  a.etpnav.dynamic = dynamic;
  if (!cspace_mask.empty()) {
    a.etpnav.mask = cspace_mask;
    a.etpnav.delta = d.cspace_delta;
  }
  a.run.build_navmesh = dynamic > 0;  // physical obstacles are carved into a built navmesh
  a.run.progress = true;
  DemoRun r;
  r.name = dynamic > 0 ? DynamicRunName(safe_vln, seed_index, a.run.seed)
                       : safe_vln + (cspace_mask.empty() ? "" : "-cspace");
  r.factory = AgentByName(a);
  r.run = a.run;
  r.label = "etpnav, safe-vln " + safe_vln + " (run " + r.name + ")";
  r.meta = {{"agent", "etpnav"},
            {"safe_vln", safe_vln},
            {"dynamic", dynamic},
            {"split", a.split},
            {"max_episodes", a.run.max_episodes},
            {"seed", a.run.seed},
            {"threads", a.run.num_threads},
            {"delta", a.etpnav.delta},
            {"mask", a.etpnav.mask},
            {"tryout", a.etpnav.tryout},
            {"reselect_after", a.etpnav.reselect_after},
            {"reselections_per_step", a.etpnav.reselections_per_step},
            {"preset", a.etpnav.preset_record}};
  r.meta.update(EtpNavModelRecord(a.etpnav, EtpNavModelLayout()));
  return r;
}

// What every run of one demo shares in its recorded configuration: the demo's flags, the
// source commit and the episode and ground-truth files read.
nlohmann::json SharedRecord(const LoadedEpisodes& eps, const CLI::App* c) {
  nlohmann::json m = {{"flags", FlagValues(c)},
                      {"git_commit", GitCommit()},
                      {"episodes_file", RecordedPath(eps.source)},
                      {"episodes_sha256", FileSha256(eps.source)}};
  if (eps.gt) m["gt_sha256"] = FileSha256(eps.gt_source);
  return m;
}

void RunMain(const DemoArgs& d, const CLI::App* c) {
  // The runs first: a bad flag fails before the benchmark is generated.
  if (d.cspace_mask != "none") ParseAgentMask(d.cspace_mask, "--cspace-mask");
  std::vector<DemoRun> runs = {MakeRun(d, "off", 0), MakeRun(d, "full", 0)};
  SafeVlnDemoConfig demo = d.demo;
  demo.baseline_dynamic.clear();
  demo.safe_dynamic.clear();
  for (int k = 0; d.dynamic > 0 && k < d.dynamic_seeds; ++k) {
    runs.push_back(MakeRun(d, "off", d.dynamic, "", k));
    demo.baseline_dynamic.push_back(runs.back().name);
    runs.push_back(MakeRun(d, "full", d.dynamic, "", k));
    demo.safe_dynamic.push_back(runs.back().name);
  }
  if (d.cspace_mask != "none") runs.push_back(MakeRun(d, "full", 0, d.cspace_mask));
  EnsureBenchmark(d.eval.data_dir);
  const LoadedEpisodes eps = LoadEvalEpisodes(d.eval);
  const nlohmann::json shared = SharedRecord(eps, c);
  for (DemoRun& r : runs) r.meta.update(shared);
  std::string report;
  RunSafeVlnDemo(eps.file, eps.gt ? &*eps.gt : nullptr, eps.scenes, runs, demo, &report);
  if (!Cluster::Get().is_root()) return;
  std::printf("%s\nwrote %s/{table.md,summary.json,<run>/,episode_*.png}\n", report.c_str(),
              d.demo.out_dir.c_str());
}

void RunQuick(const DemoArgs& d, const CLI::App* c) {
  const nlohmann::json report = RunDemo(d.quick_cfg, true);
  const std::string config_path = d.quick_cfg.out_dir + "/config.json";
  nlohmann::json config = ReadJsonFile(config_path);
  config["flags"] = FlagValues(c);
  config["git_commit"] = GitCommit();
  WriteJsonFile(config_path, config);
  std::printf("%s\n", DemoTable(report).c_str());
  std::printf(
      "wrote %s/{metrics.json,metrics.csv,episodes.json,trajectories.jsonl,config.json,"
      "house_topdown.png,panorama_*.png}\n",
      d.quick_cfg.out_dir.c_str());
}

void AddDemo(CLI::App& app) {
  auto d = std::make_shared<DemoArgs>();
  d->eval.run.max_episodes = -1;  // all 360 val_unseen episodes: about 2 minutes on 2 cores
  d->eval.run.seed = 1;
  CLI::App* c = app.add_subcommand(
      "demo",
      "The paper's comparison on the default benchmark: the ETPNav-style agent without "
      "and with Safe-VLN (mask + re-selection), with and without dynamic obstacles, and "
      "Safe-VLN with the configuration-space mask; prints the safety table and paired "
      "comparisons and writes trajectory PNGs");
  c->add_option("--split", d->eval.split, "Benchmark split")->capture_default_str();
  c->add_option("--data-dir", d->eval.data_dir, "Benchmark root (generated when missing)")
      ->capture_default_str();
  c->add_option("--max-episodes", d->eval.run.max_episodes, "First N episodes (by id); -1 = all")
      ->check(IntAtLeastOrAll(1, -1));
  c->add_option("--threads", d->eval.run.num_threads, "Worker threads")
      ->capture_default_str()
      ->check(IntRange(1, kMaxThreads));
  c->add_option("--seed", d->eval.run.seed, "Seed (dynamic obstacles, tryout)")
      ->capture_default_str()
      ->check(IntRange(0));
  c->add_option("--dynamic", d->dynamic,
                "Dynamic-obstacle probability of the dynamic runs (0 = skip)")
      ->capture_default_str()
      ->check(RealRange(0.0, 1.0));
  c->add_option("--dynamic-seeds", d->dynamic_seeds,
                "Number of seeds of the dynamic runs (--seed, --seed + 1, ...; runs after the "
                "first are named <mode>+dynamic-seed<S>): the SR drop is averaged over them")
      ->capture_default_str()
      ->check(IntRange(1, 100));
  c->add_option("--cspace-mask", d->cspace_mask,
                "Mask SPEC of the extra full-cspace run (as eval --mask; a ,c=<m> clearance "
                "makes it a configuration-space mask; none = skip the run); default: the mask "
                "of --preset cspace")
      ->capture_default_str();
  c->add_option("--cspace-delta", d->cspace_delta, "Mask weight delta of the full-cspace run")
      ->capture_default_str()
      ->check(RealRange(0.0, INFINITY));
  c->add_option("--waypoint-model", d->eval.etpnav.waypoint_model,
                "Waypoint predictor checkpoint (default models/waypoint; the predictor without "
                "the hinge is models/waypoint_ce/waypoint.ckpt)");
  c->add_option("--agent-model", d->eval.etpnav.agent_model,
                "Learned planner model directory (default models/agent)");
  c->add_option("--out", d->demo.out_dir,
                "Output directory (default out/demo, or out/demo-2, ... when taken)");
  c->add_option("--pictures", d->demo.pictures,
                "Episodes drawn as PNG for the off and full runs: the largest N-C reduction, a "
                "success gained, a success lost, then further N-C reductions")
      ->capture_default_str()
      ->check(IntRange(0, 1000));
  AddPresetFlag(c, &d->eval.etpnav);
  c->add_flag("--quick", d->quick, "Only the simulator demo: panorama PNG + oracle episodes");
  c->callback([d, c] {
    ApplyPreset(c, &d->eval.etpnav);
    if (c->count("--out") == 0) {
      d->demo.out_dir = FreeOutputPathOnRanks("out/" + PresetDirName("demo", d->eval.etpnav),
                                              OutputKind::kDirectory);
    }
    CheckOutputWritable(d->demo.out_dir, OutputKind::kDirectory, "--out");
    d->quick_cfg.out_dir = d->demo.out_dir;
    if (d->quick) {
      if (c->count("--preset") > 0) {
        ThrowInput("", "--preset", "not with --quick (it runs the oracle, not the agent)");
      }
      if (Cluster::Get().distributed()) {
        ThrowInput("", "--quick", "runs as one process; start it without mpirun");
      }
      RunQuick(*d, c);
    } else {
      RunMain(*d, c);
    }
  });
}

const CommandRegistrar kRegistrar(10, AddDemo);

}  // namespace
}  // namespace safevln::cli
