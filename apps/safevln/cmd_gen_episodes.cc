// `safevln gen episodes SCENE`: R2R-CE-format point-goal episodes for a user's own scene.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "command_registry.h"
#include "flag_checks.h"
#include "safevln/core/file_io.h"
#include "safevln/core/output_path.h"
#include "safevln/data/point_goal_episodes.h"

namespace safevln::cli {
namespace {

void AddGenEpisodes(CLI::App& app) {
  struct Opts {
    std::string scene, scenes_dir;
    std::string out;  // default out/episodes/<scene stem>[-N]/episodes.json.gz
    PointGoalConfig cfg;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* gen = GetOrAddSubcommand(app, "gen", "Generate procedural scenes and the benchmark");
  CLI::App* c = gen->add_subcommand(
      "episodes",
      "Point-goal episodes (R2R-CE format + _gt file) for any .glb/.obj/.ply/.ifc "
      "scene; evaluate them with `safevln eval --episodes OUT --scenes-dir DIR`");
  c->add_option("SCENE", o->scene, "Scene file")->required()->check(CLI::ExistingFile);
  c->add_option("--scenes-dir", o->scenes_dir,
                "Directory the stored scene_id is relative to (default: the scene's directory)");
  c->add_option("--out", o->out,
                "Output directory: <out>/episodes.json.gz and <out>/episodes_gt.json.gz "
                "(default out/episodes/<scene stem>, or <scene stem>-2, ... when taken)");
  c->add_option("--count", o->cfg.count, "Episodes")
      ->capture_default_str()
      ->check(IntRange(1, 1000000));
  c->add_option("--seed", o->cfg.seed, "Seed")->capture_default_str()->check(IntRange(0));
  c->add_option("--min-geodesic", o->cfg.min_geodesic_m, "Metres (<= --max-geodesic)")
      ->capture_default_str()
      ->check(RealRange(0.0, INFINITY, Ends::kOpenMin));
  c->add_option("--max-geodesic", o->cfg.max_geodesic_m, "Metres")
      ->capture_default_str()
      ->check(RealRange(0.0, INFINITY, Ends::kOpenMin));
  c->callback([o] {
    const std::string out_dir =
        !o->out.empty()
            ? o->out
            : FreeOutputPath("out/episodes/" + std::filesystem::path(o->scene).stem().string(),
                             OutputKind::kDirectory);
    CheckOutputWritable(out_dir, OutputKind::kDirectory, "--out");
    const std::string out = out_dir + "/episodes.json.gz";
    const std::string stem = out_dir + "/episodes";
    CheckOutputWritable(out, OutputKind::kFile, "--out");
    CheckOutputWritable(stem + "_gt.json.gz", OutputKind::kFile, "--out");
    std::string dir = o->scenes_dir;
    if (dir.empty()) {
      const size_t slash = o->scene.find_last_of('/');
      dir = slash == std::string::npos ? "." : o->scene.substr(0, slash);
    }
    std::string scene_id = o->scene;
    if (scene_id.rfind(dir + "/", 0) == 0) scene_id = scene_id.substr(dir.size() + 1);
    const PointGoalSet set = GeneratePointGoalEpisodes(o->scene, scene_id, o->cfg);
    MakeDirs(out_dir);
    WriteEpisodes(out, set.episodes);
    WriteGroundTruth(stem + "_gt.json.gz", set.gt);
    std::printf("wrote %zu episodes to %s (+ %s_gt.json.gz); scene_id '%s' relative to %s\n",
                set.episodes.episodes.size(), out.c_str(), stem.c_str(), scene_id.c_str(),
                dir.c_str());
  });
}

const CommandRegistrar kRegistrar(57, AddGenEpisodes);

}  // namespace
}  // namespace safevln::cli
