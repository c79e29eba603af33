// `safevln render panorama SCENE`: render the 12-view panorama of an agent standing in a scene
// and write the depth / RGB / semantic strips as PNG.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.h"
#include "flag_checks.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/math.h"
#include "safevln/core/output_path.h"
#include "safevln/core/progress.h"
#include "safevln/render/panorama.h"
#include "safevln/render/panorama_io.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/loader.h"

namespace safevln::cli {
namespace {

struct RenderArgs {
  std::string scene;
  std::string out;  // prefix; default out/render/<scene stem>/panorama (never overwrites)
  std::vector<float> position;  // agent feet; empty = centre of the scene bounds, lowest y
  double yaw_deg = 0.0;
  std::string modalities = "depth,rgb,semantic";
  PanoramaConfig pano;
};

unsigned ParseModalities(const std::string& list) {
  unsigned m = 0;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "depth") {
      m |= kModalityDepth;
    } else if (item == "rgb") {
      m |= kModalityRgb;
    } else if (item == "semantic") {
      m |= kModalitySemantic;
    } else {
      throw ConfigError("--modalities",
                        "unknown modality '" + item + "' (expected depth, rgb, semantic)");
    }
  }
  return m;
}

// The files WritePanoramaPngs writes for `prefix` and the configured modalities.
std::vector<std::string> PanoramaFiles(const std::string& prefix, unsigned modalities) {
  std::vector<std::string> files;
  if (modalities & kModalityDepth) files.push_back(prefix + "_depth.png");
  if (modalities & kModalityRgb) files.push_back(prefix + "_rgb.png");
  if (modalities & kModalitySemantic) files.push_back(prefix + "_semantic.png");
  return files;
}

// The output directory's file prefix <dir>/panorama: --out as given (it may replace earlier
// files), or a fresh directory out/render/<scene stem>[-N]/ that no earlier run wrote. The
// directory and every file are checked writable.
std::string OutputPrefix(const RenderArgs& a) {
  std::string dir = a.out;
  if (dir.empty()) {
    const std::string stem = std::filesystem::path(a.scene).stem().string();
    dir = FreeOutputPath("out/render/" + stem, OutputKind::kDirectory);
  }
  CheckOutputWritable(dir, OutputKind::kDirectory, "--out");
  const std::string prefix = dir + "/panorama";
  for (const std::string& f : PanoramaFiles(prefix, a.pano.modalities)) {
    CheckOutputWritable(f, OutputKind::kFile, "--out");
  }
  return prefix;
}

std::string FormatPoint(const Vec3f& p) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return buf;
}

// Refuses a pose whose panorama would be black or meaningless: feet outside the scene's
// bounding box, or no up-facing surface straight below the camera (a scene without a floor,
// or a pose under it).
void CheckPoseInScene(const std::string& file, const std::string& field, const Mesh& mesh,
                      const RayScene& scene, const Vec3f& feet, const PanoramaConfig& cfg) {
  const Aabb b = mesh.Bounds();
  const float eps = 1e-3f;
  const bool inside =
      (feet.array() >= b.min.array() - eps).all() && (feet.array() <= b.max.array() + eps).all();
  if (!inside) {
    ThrowInput(file, field,
               "agent at " + FormatPoint(feet) + " lies outside the scene's bounds " +
                   FormatPoint(b.min) + " .. " + FormatPoint(b.max) +
                   "; the agent must stand inside the scene (pass --position x y z)");
  }
  const Vec3f camera = feet + Vec3f(0.0f, cfg.camera_height_m, 0.0f);
  if (!scene.Cast(camera, Vec3f(0.0f, -1.0f, 0.0f))) {
    ThrowInput(file, field,
               "no floor under the camera at " + FormatPoint(camera) +
                   " (no up-facing surface below it); the agent must stand on a floor (pass "
                   "--position x y z)");
  }
}

void RunPanorama(RenderArgs a) {
  a.pano.modalities = ParseModalities(a.modalities);
  a.pano.Validate();
  const std::string prefix = OutputPrefix(a);
  const Mesh mesh = LoadMesh(a.scene);
  const bool given = !a.position.empty();
  Vec3f pos;
  if (!given) {
    const Aabb b = mesh.Bounds();
    pos = Vec3f(0.5f * (b.min.x() + b.max.x()), b.min.y(), 0.5f * (b.min.z() + b.max.z()));
  } else {
    pos = Vec3f(a.position[0], a.position[1], a.position[2]);
  }
  Stopwatch build;
  const RayScene scene(mesh);
  const double build_s = build.Seconds();
  CheckPoseInScene(a.scene, given ? "--position" : "default position (centre of the bounds)", mesh,
                   scene, pos, a.pano);
  const float yaw = static_cast<float>(DegToRad(a.yaw_deg));
  Panorama pano;
  RenderPanorama(scene, pos, yaw, a.pano, &pano);  // warm-up: first touch of the images
  Stopwatch render;
  RenderPanorama(scene, pos, yaw, a.pano, &pano);
  const double render_s = render.Seconds();
  std::printf("scene %s: %zu triangles, BVH build %.1f ms\n", a.scene.c_str(), mesh.NumTriangles(),
              build_s * 1e3);
  std::printf(
      "agent at (%.3f, %.3f, %.3f), yaw %.1f deg; %d views rendered in %.2f ms on %d "
      "threads\n",
      pos.x(), pos.y(), pos.z(), a.yaw_deg, a.pano.num_views, render_s * 1e3,
      a.pano.render.num_threads);
  const size_t slash = prefix.find_last_of('/');
  if (slash != std::string::npos && slash > 0) MakeDirs(prefix.substr(0, slash));
  for (const auto& f : WritePanoramaPngs(prefix, pano, a.pano)) {
    std::printf("wrote %s\n", f.c_str());
  }
}

void AddRenderCommands(CLI::App& app) {
  auto* render = app.add_subcommand("render", "Render camera images of a scene");
  render->require_subcommand(1);
  auto args = std::make_shared<RenderArgs>();
  auto* pano = render->add_subcommand(
      "panorama", "Render the panoramic rig (view 0 = heading, then clockwise) to PNG strips");
  pano->add_option("scene", args->scene, "Scene file (.glb/.gltf/.obj/.ply/.ifc)")->required();
  pano->add_option("--out", args->out,
                   "Output directory: <out>/panorama_depth.png, _rgb.png, _semantic.png "
                   "(default: out/render/<scene stem>, or <scene stem>-2, ... when taken)");
  pano->add_option("--position", args->position,
                   "Agent feet position x y z (Habitat frame), inside the scene's bounds and "
                   "above a floor")
      ->expected(3)
      ->check(Finite());
  pano->add_option("--yaw-deg", args->yaw_deg, "Agent heading, CCW about +y (0 = -z)")
      ->check(Finite());
  pano->add_option("--modalities", args->modalities, "Comma list of depth, rgb, semantic");
  pano->add_option("--views", args->pano.num_views, "Number of views")->check(IntRange(1, 360));
  pano->add_option("--depth-res", args->pano.depth_resolution, "Depth view size (pixels)")
      ->check(IntRange(1, kMaxViewPixels));
  pano->add_option("--rgb-res", args->pano.rgb_resolution, "RGB/semantic view size (pixels)")
      ->check(IntRange(1, kMaxViewPixels));
  pano->add_option("--threads", args->pano.render.num_threads, "Render threads")
      ->check(IntRange(1, kMaxThreads));
  pano->callback([args] { RunPanorama(*args); });
}

CommandRegistrar reg(45, AddRenderCommands);

}  // namespace
}  // namespace safevln::cli
