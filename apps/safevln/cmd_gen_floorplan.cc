// `safevln gen floorplan IMAGE --resolution M`: extrude a 2-D occupancy map (ROS map_server
// .pgm, Stage .png) into a 3-D scene, optionally with reconstruction noise, and report its size
// and navigability.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "command_registry.h"
#include "flag_checks.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/output_path.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/eval/topdown.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/floorplan.h"
#include "safevln/scene/loader.h"
#include "safevln/scene/recon_noise.h"

namespace safevln::cli {
namespace {

struct FloorPlanArgs {
  std::string image;
  float resolution = 0.0f;
  float wall_height = 2.5f;
  std::string unknown = "void";
  std::string outside = "auto";
  bool ceiling = false;
  std::string noise = "none";
  uint64_t seed = 1;
  std::string out;  // directory: scene.ply and topdown.png
  bool png = true;
};

// The files gen floorplan writes inside --out.
constexpr const char* kSceneFile = "/scene.ply";
constexpr const char* kTopDownFile = "/topdown.png";

void Run(const FloorPlanArgs& a) {
  FloorPlanConfig config;
  config.resolution_m_per_px = a.resolution;
  config.wall_height_m = a.wall_height;
  config.treat_unknown_as = ParseUnknownAs(a.unknown);
  config.ceiling = a.ceiling;
  config.outside = ParseOutsideAs(a.outside);
  config.Validate();  // bad flags fail before the image is read
  if (!a.out.empty()) {
    CheckOutputWritable(a.out, OutputKind::kDirectory, "--out");
    CheckOutputWritable(a.out + kSceneFile, OutputKind::kFile, "--out");
    if (a.png) CheckOutputWritable(a.out + kTopDownFile, OutputKind::kFile, "--out");
  }
  const ReconNoiseConfig noise = ReconNoiseConfig::ForLevel(ParseReconNoiseLevel(a.noise));

  const ImageU8 image = LoadOccupancyImage(a.image);
  Stopwatch watch;
  FloorPlanStats stats;
  Mesh mesh = ExtrudeFloorPlan(image, config, &stats);
  const double extrude_s = watch.Seconds();
  if (mesh.NumTriangles() == 0) ThrowInput(a.image, "pixels", "no free or occupied pixels");
  watch.Reset();
  Rng rng(a.seed);
  ReconNoiseStats noise_stats;
  mesh = ApplyReconstructionNoise(mesh, noise, rng, &noise_stats);
  const double noise_s = watch.Seconds();
  watch.Reset();
  NavMesh nav = [&] {
    try {
      return NavMesh::Build(mesh);
    } catch (const InputError& e) {  // Build does not know the file name
      throw InputError(a.image, e.field(), e.problem());
    }
  }();
  const double nav_s = watch.Seconds();

  const Aabb b = mesh.Bounds();
  const double px_area = static_cast<double>(a.resolution) * a.resolution;
  std::printf("%-18s %s (%d x %d px, %.3f m/px)\n", "image", a.image.c_str(), image.width,
              image.height, a.resolution);
  std::printf("%-18s free %zu, occupied %zu, void %zu (unknown as %s)\n", "pixels", stats.free_px,
              stats.occupied_px, stats.void_px, a.unknown.c_str());
  std::printf(
      "%-18s %zu free px connected to the border made void (--outside %s; %.1f %% of "
      "the border is free)\n",
      "outside", stats.outside_px, a.outside.c_str(), 100.0 * stats.border_free_fraction);
  std::printf("%-18s %zu wall boxes, %zu floor quads (%.1f ms)\n", "merged", stats.wall_boxes,
              stats.floor_rects, extrude_s * 1e3);
  if (!noise.IsIdentity()) {
    std::printf("%-18s %s: %zu thin parts, %zu hole patches, %zu fragments (%.1f ms)\n", "noise",
                a.noise.c_str(), noise_stats.thin_parts_removed, noise_stats.hole_patches,
                noise_stats.fragments, noise_s * 1e3);
  }
  std::printf("%-18s %zu\n", "triangles", mesh.NumTriangles());
  std::printf("%-18s %.2f %.2f %.2f .. %.2f %.2f %.2f\n", "bounds (m)", b.min.x(), b.min.y(),
              b.min.z(), b.max.x(), b.max.y(), b.max.z());
  std::printf("%-18s %.2f m2\n", "free area", stats.free_px * px_area);
  std::printf("%-18s %.2f m2 (navmesh %.1f ms)\n", "navigable area", nav.NavigableArea(),
              nav_s * 1e3);
  std::printf("%-18s %d (largest %.2f m2)\n", "islands", nav.NumIslands(),
              nav.NumIslands() > 0 ? nav.IslandArea(0) : 0.0);
  if (a.out.empty()) return;
  MakeDirs(a.out);
  SavePly(mesh, a.out + kSceneFile);
  std::printf("%-18s %s%s\n", "wrote", a.out.c_str(), kSceneFile);
  if (a.png) {
    const RayScene scene(mesh);
    const float mpp = std::max(0.02f, a.resolution);
    const TopDownMap map = RenderTopDown(scene, nav, b, mpp, 0.9f * a.wall_height);
    const Canvas figure =
        MapFigure(map, "Floor plan " + std::filesystem::path(a.image).filename().string(),
                  {"x (m)", 1.0f}, {"z (m)", 1.0f},
                  {"navigable floor tinted green; walls and objects brighter the higher they are"});
    const std::string png = a.out + kTopDownFile;
    WriteFigure(png, figure, FigureFormat::kPng);
    std::printf("%-18s %s (%d x %d; map %d x %d px at %.3f m/px)\n", "wrote", png.c_str(),
                figure.width(), figure.height(), map.image.width, map.image.height, mpp);
  }
}

// After cmd_gen.cc (order 55) so that `gen --help` lists benchmark and houses first.
const CommandRegistrar kRegistrar(56, [](CLI::App& app) {
  CLI::App* gen = GetOrAddSubcommand(app, "gen", "Generate scenes and benchmarks");
  auto a = std::make_shared<FloorPlanArgs>();
  CLI::App* c = gen->add_subcommand(
      "floorplan", "Extrude an occupancy image (ROS .pgm / Stage .png) into a 3-D scene");
  c->add_option("IMAGE", a->image, "occupancy image: dark = occupied (ROS map_server rule)")
      ->required();
  c->add_option("--resolution", a->resolution, "metres per pixel (willow-full.pgm: 0.1)")
      ->required();
  c->add_option("--wall-height", a->wall_height, "wall height (m)")->capture_default_str();
  c->add_option("--unknown", a->unknown, "unknown pixels become: wall, free or void")
      ->check(CLI::IsMember({"wall", "free", "void"}))
      ->capture_default_str();
  c->add_option("--outside", a->outside,
                "free pixels connected to the image border (the outside of a building drawn "
                "white) become: void (no floor, no episodes there), free (kept as floor), or "
                "auto (void when at least half of the image border is free)")
      ->check(CLI::IsMember({"auto", "void", "free"}))
      ->capture_default_str();
  c->add_flag("--ceiling", a->ceiling, "add a ceiling over the free pixels");
  c->add_option("--noise", a->noise, "reconstruction noise: none, low, medium, high")
      ->check(CLI::IsMember({"none", "low", "medium", "high"}))
      ->capture_default_str();
  c->add_option("--seed", a->seed, "seed of the noise")->capture_default_str()->check(IntRange(0));
  c->add_option("--out", a->out,
                "Output directory: <out>/scene.ply (binary PLY) and <out>/topdown.png (navigable "
                "floor tinted green); default: nothing written");
  c->add_flag("!--no-png", a->png, "With --out: skip topdown.png");
  c->callback([a] { Run(*a); });
});

}  // namespace
}  // namespace safevln::cli
