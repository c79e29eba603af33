// `safevln bench sim`: simulator throughput on the standard scene (the seed-1 demo house).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command_registry.h"
#include "flag_checks.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/core/peak_memory.h"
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
    auto num = [](double v) { return FiniteOrNull(v); };
    const nlohmann::json j = {{"triangles", r.triangles},
                              {"threads", r.num_threads},
                              {"navmesh_build_ms", num(r.navmesh_build_ms)},
                              {"rays_per_second", num(r.rays_per_second)},
                              {"ms_per_panorama", num(r.ms_per_depth_panorama)},
                              {"ms_per_rgb_panorama", num(r.ms_per_rgb_panorama)},
                              {"us_per_geodesic", num(r.us_per_geodesic)},
                              {"us_per_try_step", num(r.us_per_try_step)},
                              {"peak_memory_mib", PeakMemoryMiB()}};
    if (o->json) {
      std::printf("%s\n", j.dump().c_str());
      return;
    }
    auto row = [](const char* name, const std::string& value) {
      std::printf("| %s | %s |\n", name, value.c_str());
    };
    std::printf("| metric | value |\n|---|---|\n");
    row("scene triangles", std::to_string(r.triangles));
    row("render threads", std::to_string(r.num_threads));
    row("navmesh build (ms)", TableCell(r.navmesh_build_ms, 1));
    row("depth panorama 12x256^2 (ms)", TableCell(r.ms_per_depth_panorama, 2));
    row("RGB panorama 12x224^2 (ms)", TableCell(r.ms_per_rgb_panorama, 2));
    row("primary rays/s (M)", TableCell(r.rays_per_second / 1e6, 1));
    row("geodesic query (us)", TableCell(r.us_per_geodesic, 2));
    row("try_step (us)", TableCell(r.us_per_try_step, 2));
    row("peak memory (MiB)", TableCell(PeakMemoryMiB(), 0));
  });
}

void AddBench(CLI::App& app) {
  AddBenchSim(*GetOrAddSubcommand(app, "bench", "Measure the speed of the hot paths"));
}

const CommandRegistrar kRegistrar(90, AddBench);

}  // namespace
}  // namespace safevln::cli
