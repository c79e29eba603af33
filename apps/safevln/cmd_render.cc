// `safevln render panorama SCENE`: render the 12-view panorama of an agent standing in a scene
// and write the depth / RGB / semantic strips as PNG.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.h"
#include "safevln/core/error.h"
#include "safevln/core/math.h"
#include "safevln/core/progress.h"
#include "safevln/render/panorama.h"
#include "safevln/render/panorama_io.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/loader.h"

namespace safevln::cli {
namespace {

struct RenderArgs {
  std::string scene;
  std::string out = "panorama";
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
      throw ConfigError("--modalities", "unknown modality '" + item +
                                            "' (expected depth, rgb, semantic)");
    }
  }
  return m;
}

void RunPanorama(RenderArgs a) {
  a.pano.modalities = ParseModalities(a.modalities);
  a.pano.Validate();
  const Mesh mesh = LoadMesh(a.scene);
  Vec3f pos;
  if (a.position.empty()) {
    const Aabb b = mesh.Bounds();
    pos = Vec3f(0.5f * (b.min.x() + b.max.x()), b.min.y(), 0.5f * (b.min.z() + b.max.z()));
  } else {
    pos = Vec3f(a.position[0], a.position[1], a.position[2]);
  }
  Stopwatch build;
  const RayScene scene(mesh);
  const double build_s = build.Seconds();
  const float yaw = static_cast<float>(DegToRad(a.yaw_deg));
  Panorama pano;
  RenderPanorama(scene, pos, yaw, a.pano, &pano);  // warm-up: first touch of the images
  Stopwatch render;
  RenderPanorama(scene, pos, yaw, a.pano, &pano);
  const double render_s = render.Seconds();
  std::printf("scene %s: %zu triangles, BVH build %.1f ms\n", a.scene.c_str(),
              mesh.NumTriangles(), build_s * 1e3);
  std::printf("agent at (%.3f, %.3f, %.3f), yaw %.1f deg; %d views rendered in %.2f ms on %d "
              "threads\n",
              pos.x(), pos.y(), pos.z(), a.yaw_deg, a.pano.num_views, render_s * 1e3,
              a.pano.render.num_threads);
  for (const auto& f : WritePanoramaPngs(a.out, pano, a.pano.render)) {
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
  pano->add_option("--out", args->out, "Output prefix: <out>_depth.png, _rgb.png, _semantic.png");
  pano->add_option("--position", args->position, "Agent feet position x y z (Habitat frame)")
      ->expected(3);
  pano->add_option("--yaw-deg", args->yaw_deg, "Agent heading, CCW about +y (0 = -z)");
  pano->add_option("--modalities", args->modalities, "Comma list of depth, rgb, semantic");
  pano->add_option("--views", args->pano.num_views, "Number of views");
  pano->add_option("--depth-res", args->pano.depth_resolution, "Depth view size (pixels)");
  pano->add_option("--rgb-res", args->pano.rgb_resolution, "RGB/semantic view size (pixels)");
  pano->add_option("--threads", args->pano.render.num_threads, "Render threads");
  pano->callback([args] { RunPanorama(*args); });
}

CommandRegistrar reg(45, AddRenderCommands);

}  // namespace
}  // namespace safevln::cli
