// `safevln bench safety`: per-step cost of the collision-avoidance geometry (LiDAR, masks,
// fusion + NMS) and of the JPS baseline (egocentric grid, JPS vs A*) on the standard house,
// plus JPS vs A* on the MovingAI maps.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command_registry.h"
#include "flag_checks.h"
#include "run_manifest.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/core/peak_memory.h"
#include "safevln/core/rng.h"
#include "safevln/eval/safety_bench.h"
#include "safevln/scene/house_generator.h"

namespace safevln::cli {
namespace {

nlohmann::json ToJson(const SafetyBenchResult& r) {
  auto num = [](double v) { return FiniteOrNull(v); };
  nlohmann::json maps = nlohmann::json::array();
  for (const MovingAiBenchRow& m : r.maps) {
    maps.push_back({{"name", m.name},
                    {"queries", m.queries},
                    {"astar_us", num(m.astar_us)},
                    {"jps_us", num(m.jps_us)},
                    {"speedup", num(m.speedup)},
                    {"mismatches", m.mismatches}});
  }
  return {{"poses", r.poses},
          {"triangles", r.triangles},
          {"render_lidar_panorama_ms", num(r.render_lidar_ms)},
          {"lidar2d_ms", num(r.lidar2d_ms)},
          {"lidar3d_ms", num(r.lidar3d_ms)},
          {"mask_ms", num(r.mask_ms)},
          {"fusion_nms_ms", num(r.fusion_nms_ms)},
          {"render_grid_panorama_ms", num(r.render_grid_ms)},
          {"ego_grid_ms", num(r.ego_grid_ms)},
          {"ego_blocked_fraction", num(r.ego_blocked_fraction)},
          {"ego_plans", r.ego_plans},
          {"jps_us_per_plan", num(r.jps_us_per_plan)},
          {"astar_us_per_plan", num(r.astar_us_per_plan)},
          {"ego_speedup", num(r.ego_speedup)},
          {"ego_length_mismatches", r.ego_length_mismatches},
          {"movingai", maps},
          {"movingai_min_speedup", num(r.min_map_speedup)},
          {"peak_memory_mib", PeakMemoryMiB()}};
}

void PrintTable(const SafetyBenchResult& r) {
  auto row = [](const std::string& name, const std::string& value) {
    std::printf("| %s | %s |\n", name.c_str(), value.c_str());
  };
  std::printf("| metric | value |\n|---|---|\n");
  row("poses (house triangles)",
      std::to_string(r.poses) + " (" + std::to_string(r.triangles) + ")");
  row("render depth panorama at 1.0 m (ms)", TableCell(r.render_lidar_ms, 2));
  row("2-D LiDAR from depth (ms)", TableCell(r.lidar2d_ms, 3));
  row("3-D LiDAR from depth (ms)", TableCell(r.lidar3d_ms, 3));
  row("occupancy masks 2-D + 3-D + fusion (ms)", TableCell(r.mask_ms, 4));
  row("heatmap fusion + NMS (ms)", TableCell(r.fusion_nms_ms, 4));
  row("render depth panorama at 1.25 m (ms)", TableCell(r.render_grid_ms, 2));
  row("egocentric 50x50 grid from depth (ms)", TableCell(r.ego_grid_ms, 3));
  row("egocentric blocked cells (%)", PercentTableCell(r.ego_blocked_fraction, 1));
  row("JPS per plan on 50x50 (us, " + std::to_string(r.ego_plans) + " plans)",
      TableCell(r.jps_us_per_plan, 2));
  row("A* per plan on 50x50 (us)", TableCell(r.astar_us_per_plan, 2));
  row("JPS speedup on 50x50 (x)", TableCell(r.ego_speedup, 2));
  row("JPS vs A* length mismatches", std::to_string(r.ego_length_mismatches));
  for (const MovingAiBenchRow& m : r.maps) {
    row("MovingAI " + m.name + ": A* / JPS us (" + std::to_string(m.queries) + " queries)",
        TableCell(m.astar_us, 2) + " / " + TableCell(m.jps_us, 2) + " = " +
            TableCell(m.speedup, 2) + "x");
  }
  if (!r.maps.empty()) row("MovingAI min speedup (x)", TableCell(r.min_map_speedup, 2));
  row("peak memory (MiB)", TableCell(PeakMemoryMiB(), 0));
}

void AddBenchSafety(CLI::App& bench) {
  struct Opts {
    SafetyBenchConfig cfg;
    // The benchmark maps of the shared data beside the source checkout (tests use the same).
    std::string movingai_dir = SourceDir() + "/../shared/data/movingai";
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = bench.add_subcommand(
      "safety", "LiDAR, masks, fusion + NMS, egocentric grid and JPS vs A* timings");
  c->add_option("--poses", o->cfg.poses, "Random navigable poses")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  c->add_option("--repeats", o->cfg.repeats, "Timed repetitions per pose")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  c->add_option("--plans", o->cfg.plans_per_pose, "Egocentric plans per pose")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  c->add_option("--threads", o->cfg.render_threads, "Render threads")
      ->capture_default_str()
      ->check(IntRange(1, kMaxThreads));
  c->add_option("--seed", o->cfg.seed, "House and pose seed (as `safevln bench sim`)")
      ->capture_default_str()
      ->check(IntRange(0));
  CLI::Option* movingai =
      c->add_option("--movingai-dir", o->movingai_dir,
                    "Directory with the MovingAI maps (default: ../shared/data/movingai beside the "
                    "source checkout; empty: skip them)")
          ->default_str("");
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o, movingai] {
    Rng rng(DeriveSeed(o->cfg.seed, 0));
    const Mesh house = GenerateHouse(HouseConfig(), rng);
    SafetyBenchConfig cfg = o->cfg;
    if (!o->movingai_dir.empty() && !FileExists(o->movingai_dir)) {
      if (movingai->count() > 0) ThrowInput(o->movingai_dir, "--movingai-dir", "not found");
      std::fprintf(stderr, "note: %s not found: the MovingAI rows are skipped\n",
                   o->movingai_dir.c_str());
      o->movingai_dir.clear();
    }
    if (!o->movingai_dir.empty()) cfg.maps = StandardMovingAiMaps(o->movingai_dir);
    const SafetyBenchResult r = RunSafetyBench(house, cfg);
    if (o->json) {
      std::printf("%s\n", ToJson(r).dump().c_str());
    } else {
      PrintTable(r);
    }
  });
}

const CommandRegistrar kRegistrar(91, [](CLI::App& app) {
  AddBenchSafety(*GetOrAddSubcommand(app, "bench", "Measure the speed of the hot paths"));
});

}  // namespace
}  // namespace safevln::cli
