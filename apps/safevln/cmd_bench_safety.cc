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
#include "safevln/core/rng.h"
#include "safevln/eval/safety_bench.h"
#include "safevln/scene/house_generator.h"

namespace safevln::cli {
namespace {

nlohmann::json ToJson(const SafetyBenchResult& r) {
  nlohmann::json maps = nlohmann::json::array();
  for (const MovingAiBenchRow& m : r.maps) {
    maps.push_back({{"name", m.name},
                    {"queries", m.queries},
                    {"astar_us", m.astar_us},
                    {"jps_us", m.jps_us},
                    {"speedup", m.speedup},
                    {"mismatches", m.mismatches}});
  }
  return {{"poses", r.poses},
          {"triangles", r.triangles},
          {"render_lidar_panorama_ms", r.render_lidar_ms},
          {"lidar2d_ms", r.lidar2d_ms},
          {"lidar3d_ms", r.lidar3d_ms},
          {"mask_ms", r.mask_ms},
          {"fusion_nms_ms", r.fusion_nms_ms},
          {"render_grid_panorama_ms", r.render_grid_ms},
          {"ego_grid_ms", r.ego_grid_ms},
          {"ego_blocked_fraction", r.ego_blocked_fraction},
          {"ego_plans", r.ego_plans},
          {"jps_us_per_plan", r.jps_us_per_plan},
          {"astar_us_per_plan", r.astar_us_per_plan},
          {"ego_speedup", r.ego_speedup},
          {"ego_length_mismatches", r.ego_length_mismatches},
          {"movingai", maps},
          {"movingai_min_speedup", r.min_map_speedup}};
}

void PrintTable(const SafetyBenchResult& r) {
  std::printf("| metric | value |\n|---|---|\n");
  std::printf("| poses (house triangles) | %d (%zu) |\n", r.poses, r.triangles);
  std::printf("| render depth panorama at 1.0 m (ms) | %.2f |\n", r.render_lidar_ms);
  std::printf("| 2-D LiDAR from depth (ms) | %.3f |\n", r.lidar2d_ms);
  std::printf("| 3-D LiDAR from depth (ms) | %.3f |\n", r.lidar3d_ms);
  std::printf("| occupancy masks 2-D + 3-D + fusion (ms) | %.4f |\n", r.mask_ms);
  std::printf("| heatmap fusion + NMS (ms) | %.4f |\n", r.fusion_nms_ms);
  std::printf("| render depth panorama at 1.25 m (ms) | %.2f |\n", r.render_grid_ms);
  std::printf("| egocentric 50x50 grid from depth (ms) | %.3f |\n", r.ego_grid_ms);
  std::printf("| egocentric blocked cells (%%) | %.1f |\n", 100.0 * r.ego_blocked_fraction);
  std::printf("| JPS per plan on 50x50 (us, %zu plans) | %.2f |\n", r.ego_plans, r.jps_us_per_plan);
  std::printf("| A* per plan on 50x50 (us) | %.2f |\n", r.astar_us_per_plan);
  std::printf("| JPS speedup on 50x50 | %.2fx |\n", r.ego_speedup);
  std::printf("| JPS vs A* length mismatches | %zu |\n", r.ego_length_mismatches);
  for (const MovingAiBenchRow& m : r.maps) {
    std::printf("| MovingAI %s: A* / JPS us (%zu queries) | %.2f / %.2f = %.2fx |\n",
                m.name.c_str(), m.queries, m.astar_us, m.jps_us, m.speedup);
  }
  if (!r.maps.empty()) std::printf("| MovingAI min speedup | %.2fx |\n", r.min_map_speedup);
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
