// `safevln scene info FILE` and `safevln scene convert IN OUT`: load a scene file and print its
// statistics, or export it as OBJ/PLY in the Habitat frame.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/output_path.h"
#include "safevln/core/progress.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/loader.h"
#include "safevln/scene/scene_stats.h"

namespace safevln::cli {
namespace {

struct SceneArgs {
  std::string file;
  std::string out;
  std::string up = "auto";
  bool json = false;
};

LoadOptions OptionsFrom(const SceneArgs& a) {
  LoadOptions o;
  o.up = a.up == "y" ? UpAxis::kYUp : a.up == "z" ? UpAxis::kZUp : UpAxis::kAuto;
  return o;
}

const char* AxisName(UpAxis up) { return up == UpAxis::kZUp ? "z" : "y"; }

void PrintVec(const char* label, const Vec3f& v) {
  std::printf("%-18s %10.3f %10.3f %10.3f\n", label, v.x(), v.y(), v.z());
}

void RunInfo(const SceneArgs& a) {
  const LoadOptions options = OptionsFrom(a);
  const UpAxisChoice up = ResolveUpAxis(a.file, options);
  Stopwatch watch;
  const Mesh mesh = LoadMesh(a.file, options);
  const double load_s = watch.Seconds();
  const SceneStats s = ComputeStats(mesh);
  // A .navmesh beside the scene (Habitat's convention) wins over building one.
  const std::string stem = a.file.substr(0, a.file.find_last_of('.'));
  const bool from_file = FileExists(stem + ".navmesh");
  auto build = [&] {
    try {
      return NavMesh::Build(mesh);
    } catch (const InputError& e) {  // Build does not know the file name
      throw InputError(a.file, e.field(), e.problem());
    }
  };
  const NavMesh nav = from_file ? NavMesh::Load(stem + ".navmesh") : build();
  const double largest = nav.NumIslands() > 0 ? nav.IslandArea(0) : 0.0;
  if (a.json) {
    nlohmann::json j = StatsToJson(s);
    j["navigable_area_m2"] = nav.NavigableArea();
    j["islands"] = nav.NumIslands();
    j["largest_island_m2"] = largest;
    j["navmesh"] = from_file ? stem + ".navmesh" : "built (Habitat defaults)";
    j["file"] = a.file;
    j["up"] = AxisName(up.up);
    j["up_reason"] = up.reason;
    j["class_names"] = mesh.class_names;
    std::printf("%s\n", j.dump().c_str());  // no load time: keep the JSON deterministic
    return;
  }
  std::printf("%-18s %s\n", "file", a.file.c_str());
  std::printf("%-18s %s (%s)\n", "up axis in file", AxisName(up.up), up.reason.c_str());
  std::printf("%-18s %.1f ms\n", "load time", load_s * 1e3);
  std::printf("%-18s %zu\n", "vertices", s.num_vertices);
  std::printf("%-18s %zu\n", "triangles", s.num_triangles);
  PrintVec("bounds min (m)", s.bounds.min);
  PrintVec("bounds max (m)", s.bounds.max);
  PrintVec("size (m)", s.bounds.Size());
  std::printf("%-18s %.2f m2\n", "surface area", s.surface_area_m2);
  std::printf("%-18s %.2f m2\n", "up-facing area", s.up_facing_area_m2);
  std::printf("%-18s %zu\n", "objects", s.num_objects);
  std::printf("%-18s %zu\n", "classes", s.num_classes);
  std::printf("%-18s %zu\n", "materials", s.num_materials);
  std::printf("%-18s %.2f m2 (%s)\n", "navigable area", nav.NavigableArea(),
              from_file ? (stem + ".navmesh").c_str() : "navmesh built, Habitat defaults");
  std::printf("%-18s %d (largest %.2f m2)\n", "islands", nav.NumIslands(), largest);
}

void RunConvert(const SceneArgs& a) {
  const std::string& out = a.out;
  auto ends_with = [&](const char* suffix) {
    const std::string s(suffix);
    return out.size() >= s.size() && out.compare(out.size() - s.size(), s.size(), s) == 0;
  };
  if (!ends_with(".obj") && !ends_with(".ply")) {
    ThrowInput(out, "extension", "output must end in .obj or .ply");
  }
  CheckOutputWritable(out, OutputKind::kFile, "OUT");
  const Mesh mesh = LoadMesh(a.file, OptionsFrom(a));
  if (ends_with(".obj")) {
    SaveObj(mesh, out);
  } else {
    SavePly(mesh, out);
  }
  std::printf("wrote %s (%zu triangles)\n", out.c_str(), mesh.NumTriangles());
}

void AddUpOption(CLI::App* c, SceneArgs* args) {
  c->add_option("--up", args->up, "up axis of the file: auto, y or z (z: habitat = (x, z, -y))")
      ->check(CLI::IsMember({"auto", "y", "z"}))
      ->capture_default_str();
}

const CommandRegistrar kRegistrar(20, [](CLI::App& app) {
  auto* scene = app.add_subcommand("scene", "Scene files (glb, gltf, obj, ply, ifc)");
  scene->require_subcommand(1);

  auto info_args = std::make_shared<SceneArgs>();
  auto* info = scene->add_subcommand("info", "Load a scene and print its statistics");
  info->add_option("FILE", info_args->file, "scene file")->required();
  info->add_flag("--json", info_args->json, "print one JSON object");
  AddUpOption(info, info_args.get());
  info->callback([info_args] { RunInfo(*info_args); });

  auto conv_args = std::make_shared<SceneArgs>();
  auto* conv = scene->add_subcommand("convert", "Load a scene and write it as .obj or .ply (y up)");
  conv->add_option("IN", conv_args->file, "scene file")->required();
  conv->add_option("OUT", conv_args->out, "output .obj or .ply")->required();
  AddUpOption(conv, conv_args.get());
  conv->callback([conv_args] { RunConvert(*conv_args); });
});

}  // namespace
}  // namespace safevln::cli
