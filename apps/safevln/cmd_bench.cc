// `safevln bench sim`: simulator throughput on the standard scene (the seed-1 demo house).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command_registry.h"
#include "flag_checks.h"
#include "safevln/core/rng.h"
#include "safevln/scene/house_generator.h"
#include "safevln/sim/sim_bench.h"

namespace safevln::cli {
namespace {

void AddBenchSim(CLI::App& bench) {
  struct Opts {
    int threads = 2;
    int panoramas = 50;
    int queries = 2000;
    uint64_t seed = 1;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = bench.add_subcommand(
      "sim", "Rays/s, ms per panorama and us per geodesic / try_step on the standard house");
  c->add_option("--threads", o->threads, "Render threads")
      ->capture_default_str()
      ->check(IntRange(1, kMaxThreads));
  c->add_option("--panoramas", o->panoramas, "Panoramas to render")
      ->capture_default_str()
      ->check(IntRange(1, 1000000));
  c->add_option("--queries", o->queries, "Navmesh queries")
      ->capture_default_str()
      ->check(IntRange(1, 100000000));
  c->add_option("--seed", o->seed, "House seed (as `safevln demo --seed`)")
      ->capture_default_str()
      ->check(IntRange(0));
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] {
    Rng rng(DeriveSeed(o->seed, 0));
    const Mesh house = GenerateHouse(HouseConfig(), rng);
    const SimBenchResult r = RunSimBench(house, o->threads, o->panoramas, o->queries, o->seed);
    const nlohmann::json j = {{"triangles", r.triangles},
                              {"threads", r.num_threads},
                              {"navmesh_build_ms", r.navmesh_build_ms},
                              {"rays_per_second", r.rays_per_second},
                              {"ms_per_panorama", r.ms_per_depth_panorama},
                              {"ms_per_rgb_panorama", r.ms_per_rgb_panorama},
                              {"us_per_geodesic", r.us_per_geodesic},
                              {"us_per_try_step", r.us_per_try_step}};
    if (o->json) {
      std::printf("%s\n", j.dump().c_str());
      return;
    }
    std::printf("| metric | value |\n|---|---|\n");
    std::printf("| scene triangles | %zu |\n| render threads | %d |\n", r.triangles, r.num_threads);
    std::printf("| navmesh build (ms) | %.1f |\n", r.navmesh_build_ms);
    std::printf("| depth panorama 12x256^2 (ms) | %.2f |\n", r.ms_per_depth_panorama);
    std::printf("| RGB panorama 12x224^2 (ms) | %.2f |\n", r.ms_per_rgb_panorama);
    std::printf("| primary rays/s (M) | %.1f |\n", r.rays_per_second / 1e6);
    std::printf("| geodesic query (us) | %.2f |\n", r.us_per_geodesic);
    std::printf("| try_step (us) | %.2f |\n", r.us_per_try_step);
  });
}

void AddBench(CLI::App& app) {
  AddBenchSim(*GetOrAddSubcommand(app, "bench", "Measure the speed of the hot paths"));
}

const CommandRegistrar kRegistrar(90, AddBench);

}  // namespace
}  // namespace safevln::cli
