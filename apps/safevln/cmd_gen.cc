// `safevln gen benchmark`: the procedural R2R-CE-style benchmark (safevln/data/benchmark.h);
// `safevln gen houses`: seeded houses as PLY + navmesh (+ top-down PNG) for inspection.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "command_registry.h"
#include "flag_checks.h"
#include "safevln/cluster/cluster.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/image.h"
#include "safevln/core/output_path.h"
#include "safevln/core/progress.h"
#include "safevln/data/benchmark.h"
#include "safevln/eval/topdown.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/loader.h"

namespace safevln::cli {
namespace {

struct GenArgs {
  BenchmarkConfig config;
  bool no_progress = false;  // gen benchmark
  bool quiet = false;        // gen houses
  bool tiny_only = false;
  bool no_tiny = false;
  // gen houses
  int count = 4;
  std::string houses_out;  // default out/houses, or out/houses-2, ... when taken
  bool png = true;
};

void RunBenchmark(GenArgs& a) {
  BenchmarkConfig c = a.config;
  c.progress = !a.no_progress;
  if (a.no_tiny) c.tiny = false;
  if (a.tiny_only) {
    c.houses_train = c.houses_val_unseen = c.houses_test = c.houses_train_aug =
        c.houses_val_select = 0;
    c.tiny = true;
  }
  CheckOutputWritable(c.out_dir, OutputKind::kDirectory, "--out");
  // Under mpirun the ranks build a share of the houses each; rank 0 writes the splits.
  const Cluster& cluster = Cluster::Get();
  c.shard = cluster.rank();
  c.num_shards = cluster.size();
  c.gather_to_root = [&cluster](const std::string& payload) {
    return cluster.GatherToRoot(payload);
  };
  const BenchmarkSummary s = GenerateBenchmark(c);
  if (!cluster.is_root()) return;
  std::printf("%-11s %7s %13s %9s %10s %8s %7s\n", "split", "scenes", "trajectories", "episodes",
              "oracle SR", "geo (m)", "words");
  for (const SplitSummary& sp : s.splits) {
    std::printf("%-11s %7zu %13d %9d %9.1f%% %8.2f %7.1f\n", sp.name.c_str(), sp.scenes.size(),
                sp.trajectories, sp.episodes,
                sp.trajectories ? 100.0 * sp.oracle_successes / sp.trajectories : 0.0,
                sp.mean_geodesic_m, sp.mean_words);
  }
  std::printf("%d scenes, vocab %d words, %.1f s -> %s\n", s.num_scenes, s.vocab_size, s.seconds,
              c.out_dir.c_str());
}

void WriteTopDown(const HouseFiles& f, const std::string& png) {
  const Mesh mesh = LoadMesh(f.ply);
  const NavMesh nav = NavMesh::Load(f.navmesh);
  const RayScene scene(mesh);
  TopDownMap map = RenderTopDown(scene, nav, mesh.Bounds(), 0.04f);
  const NavGraph g = ReadNavGraph(f.connectivity);
  const uint8_t edge[3] = {40, 90, 220}, node[3] = {220, 40, 40};
  for (int i = 0; i < g.size(); ++i) {
    const Viewpoint& v = g.viewpoints[static_cast<size_t>(i)];
    for (int k : v.unobstructed) {
      if (k > i)
        DrawPolyline(map, {v.position, g.viewpoints[static_cast<size_t>(k)].position}, edge);
    }
  }
  for (const Viewpoint& v : g.viewpoints) DrawDisc(map, v.position, 3.0f, node);
  const std::string name = std::filesystem::path(f.ply).stem().string();
  WriteFigure(png,
              MapFigure(map, "House " + name, {"x (m)", 1.0f}, {"z (m)", 1.0f},
                        {"navigation graph: viewpoints red, unobstructed edges blue; navigable "
                         "floor tinted green"}),
              FigureFormat::kPng);
}

void RunHouses(const GenArgs& a) {
  const std::string out =
      a.houses_out.empty() ? FreeOutputPath("out/houses", OutputKind::kDirectory) : a.houses_out;
  CheckOutputWritable(out, OutputKind::kDirectory, "--out");
  MakeDirs(out);
  ProgressBar bar("houses", static_cast<size_t>(a.count), !a.quiet);
  for (int i = 0; i < a.count; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "house_%03d", i);
    const HouseFiles f = WriteHouse(out, name, DeriveSeed(a.config.seed, i), a.config);
    if (a.png) WriteTopDown(f, out + "/" + name + "/" + name + "_topdown.png");
    bar.Advance(1, name);
    if (a.quiet) continue;
    std::fprintf(stderr, "\n%s: %d rooms, %.1f m2 navigable (largest island), %d viewpoints\n",
                 name, f.num_rooms, f.island_area_m2, f.num_viewpoints);
  }
  bar.Finish();
  std::printf("wrote %d houses to %s/\n", a.count, out.c_str());
}

CommandRegistrar reg(55, [](CLI::App& app) {
  auto* gen = GetOrAddSubcommand(app, "gen", "Generate procedural scenes and the benchmark");
  gen->require_subcommand(1);
  auto a = std::make_shared<GenArgs>();
  BenchmarkConfig& c = a->config;

  auto* bench = gen->add_subcommand(
      "benchmark", "R2R-CE-style benchmark: houses, nav-graphs, paths, instructions, gt");
  bench->add_option("--out", c.out_dir, "output directory")->capture_default_str();
  bench->add_option("--seed", c.seed, "base seed")->capture_default_str()->check(IntRange(0));
  bench
      ->add_option_function<std::string>(
          "--language",
          [&c](const std::string& v) {
            c.instructions.language = *ParseInstructionLanguage(v);
            c.house.landmarks = c.instructions.language == InstructionLanguage::kR2r
                                    ? HouseConfig::Landmarks::kRich
                                    : HouseConfig::Landmarks::kFurniture;
          },
          "instruction language: r2r (R2R-like sentence plans, houses with paintings, mirrors, "
          "stairs, ...) | templated (the earlier fixed clauses and furniture-only houses, to "
          "reproduce earlier results)")
      ->default_str("templated")
      ->check(CLI::IsMember({"r2r", "templated"}));
  bench->add_option("--houses-train", c.houses_train, "train houses")
      ->capture_default_str()
      ->check(IntRange(0, 100000));
  bench->add_option("--houses-val-unseen", c.houses_val_unseen, "val_unseen houses")
      ->capture_default_str()
      ->check(IntRange(0, 100000));
  bench->add_option("--houses-test", c.houses_test, "test houses")
      ->capture_default_str()
      ->check(IntRange(0, 100000));
  bench->add_option("--paths-train", c.paths_per_house_train, "train paths per house")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  bench
      ->add_option("--paths-val-seen", c.paths_per_house_val_seen, "val_seen paths per train house")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  bench->add_option("--paths-unseen", c.paths_per_house_unseen, "paths per val_unseen / test house")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  bench->add_option("--paths-tiny", c.paths_tiny, "paths of the tiny split")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  bench
      ->add_option("--houses-train-aug", c.houses_train_aug,
                   "extra training houses (split train_aug; other splits unchanged)")
      ->capture_default_str()
      ->check(IntRange(0, 100000));
  bench->add_option("--paths-train-aug", c.paths_per_house_train_aug, "paths per train_aug house")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  bench
      ->add_option("--houses-select", c.houses_val_select,
                   "held-out model-selection houses (split val_select, never in train_aug; other "
                   "splits unchanged)")
      ->capture_default_str()
      ->check(IntRange(0, 100000));
  bench->add_option("--paths-select", c.paths_per_house_val_select, "paths per val_select house")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  bench->add_option("--threads", c.threads, "houses generated in parallel (output unchanged)")
      ->capture_default_str()
      ->check(IntRange(1, kMaxThreads));
  bench->add_flag("--tiny-only", a->tiny_only, "write only the tiny split");
  bench->add_flag("--no-tiny", a->no_tiny, "skip the tiny split");
  bench->add_flag("--no-progress", a->no_progress, "No progress bar");
  bench->callback([a] { RunBenchmark(*a); });

  auto* houses = gen->add_subcommand("houses", "Seeded houses: PLY + navmesh + connectivity + PNG");
  houses->add_option("--count", a->count, "number of houses")
      ->capture_default_str()
      ->check(IntRange(1, 100000));
  houses->add_option("--seed", c.seed, "base seed")->capture_default_str()->check(IntRange(0));
  houses->add_option("--out", a->houses_out,
                     "output directory (default out/houses, or out/houses-2, ... when taken)");
  houses->add_flag("!--no-png", a->png, "skip the top-down PNG");
  houses->add_flag("--quiet", a->quiet,
                   "No progress bar and no per-house lines (only the final summary line)");
  houses->callback([a] { RunHouses(*a); });
});

}  // namespace
}  // namespace safevln::cli
