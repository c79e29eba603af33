// safevln.Simulator: a scene with Habitat's actions and collision rule, the 12-view panorama as
// NumPy views (no per-pixel copy) and geodesic distances on the navmesh.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>

#include "bindings.h"
#include "numpy_views.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/scene/loader.h"
#include "safevln/sim/simulator.h"

namespace safevln::python {
namespace {

// The simulator with the mesh it was built from (its ray scene and navmesh refer to it).
struct PySimulator {
  std::shared_ptr<const Mesh> mesh;
  std::unique_ptr<Simulator> sim;
};

PySimulator LoadSimulator(const std::string& scene, const std::string& navmesh,
                          const SimConfig& config) {
  config.Validate();
  if (!FileExists(scene)) ThrowInput(scene, "scene", "file not found");
  PySimulator out;
  out.mesh = std::make_shared<const Mesh>(LoadMesh(scene));
  std::string nav = navmesh;
  if (nav.empty()) {
    const std::string beside = scene.substr(0, scene.rfind('.')) + ".navmesh";
    if (FileExists(beside)) nav = beside;
  }
  out.sim = std::make_unique<Simulator>(
      *out.mesh, nav.empty() ? NavMesh::Build(*out.mesh) : NavMesh::Load(nav), config);
  return out;
}

py::dict StepDict(const StepResult& s) {
  py::dict d;
  d["position"] = Vec3ToArray(s.state.position);
  d["heading_rad"] = s.state.Yaw();
  d["collided"] = s.collided;
  d["episode_over"] = s.episode_over;
  return d;
}

}  // namespace

SimConfig SimConfigFromArgs(bool rgb, bool depth, bool semantic, int rgb_resolution,
                            int depth_resolution, bool allow_sliding, int max_actions) {
  SimConfig c;
  c.allow_sliding = allow_sliding;
  c.max_actions = max_actions;
  c.panorama.modalities = (rgb ? kModalityRgb : 0u) | (depth ? kModalityDepth : 0u) |
                          (semantic ? kModalitySemantic : 0u);
  c.panorama.rgb_resolution = rgb_resolution;
  c.panorama.depth_resolution = depth_resolution;
  c.Validate();
  return c;
}

py::dict PanoramaToPython(Panorama&& pano) {
  auto* owned = new Panorama(std::move(pano));
  const py::capsule owner(owned, [](void* p) { delete static_cast<Panorama*>(p); });
  py::dict d;
  if (!owned->depth.empty()) d["depth"] = ImageViews(owned->depth, owner);
  if (!owned->rgb.empty()) d["rgb"] = ImageViews(owned->rgb, owner);
  if (!owned->class_id.empty()) {
    d["semantic"] = ImageViews(owned->class_id, owner);
    d["instance"] = ImageViews(owned->instance_id, owner);
  }
  return d;
}

Action ActionFromPython(const py::handle& a) {
  if (py::isinstance<Action>(a)) return a.cast<Action>();
  const int id = a.cast<int>();
  if (id < 0 || id > 3) {
    ThrowInput("step", "action", "expected 0 STOP, 1 MOVE_FORWARD, 2 TURN_LEFT or 3 TURN_RIGHT");
  }
  return static_cast<Action>(id);
}

void BindSim(py::module_& m) {
  py::enum_<Action>(m, "Action", "Habitat / VLN-CE action ids.")
      .value("STOP", Action::kStop)
      .value("MOVE_FORWARD", Action::kMoveForward, "0.25 m forward (slides along walls)")
      .value("TURN_LEFT", Action::kTurnLeft, "15 deg counter-clockwise")
      .value("TURN_RIGHT", Action::kTurnRight, "15 deg clockwise");
  py::class_<PySimulator>(
      m, "Simulator",
      "A scene (glb, gltf, obj, ply, ifc) with its navmesh (the .navmesh beside it, or built "
      "with Recast), one agent with Habitat's actions and collision rule, and a 12-view "
      "panorama (view i looks i * 30 deg clockwise of the heading, HFOV 90, camera 1.25 m).")
      .def(py::init([](const std::string& scene, const std::string& navmesh, bool rgb, bool depth,
                       bool semantic, int rgb_resolution, int depth_resolution, bool allow_sliding,
                       int max_actions) {
             return LoadSimulator(scene, navmesh,
                                  SimConfigFromArgs(rgb, depth, semantic, rgb_resolution,
                                                    depth_resolution, allow_sliding, max_actions));
           }),
           py::arg("scene"), py::arg("navmesh") = "", py::arg("rgb") = true,
           py::arg("depth") = true, py::arg("semantic") = false, py::arg("rgb_resolution") = 224,
           py::arg("depth_resolution") = 256, py::arg("allow_sliding") = true,
           py::arg("max_actions") = 500)
      .def(
          "reset",
          [](PySimulator& s, const py::handle& position, float heading_rad) {
            s.sim->Reset(Vec3FromPython(position, "position"), QuatFromYaw(heading_rad));
          },
          py::arg("position"), py::arg("heading_rad") = 0.0f,
          "Place the agent at `position` (feet, y up) with yaw `heading_rad` about +y.")
      .def(
          "step",
          [](PySimulator& s, const py::handle& action) {
            return StepDict(s.sim->Step(ActionFromPython(action)));
          },
          py::arg("action"),
          "Apply one action; returns {position, heading_rad, collided, episode_over}.")
      .def(
          "observe",
          [](PySimulator& s) {
            Panorama pano;
            {
              py::gil_scoped_release release;
              pano = s.sim->Observe();
            }
            return PanoramaToPython(std::move(pano));
          },
          "The panorama at the current pose: {'depth': 12 (H, W) float32 (min(z, 10) / 10, 0 = "
          "no hit), 'rgb': 12 (H, W, 3) uint8, 'semantic'/'instance': 12 (H, W) int32}, each a "
          "view of the rendered buffer (no copy).")
      .def(
          "geodesic_distance",
          [](const PySimulator& s, const py::handle& a, const py::handle& b) {
            return s.sim->navmesh().GeodesicDistance(Vec3FromPython(a, "a"),
                                                     Vec3FromPython(b, "b"));
          },
          py::arg("a"), py::arg("b"),
          "Habitat's geodesic distance in metres (inf when unreachable).")
      .def(
          "is_navigable",
          [](const PySimulator& s, const py::handle& p) {
            return s.sim->navmesh().IsNavigable(Vec3FromPython(p, "point"));
          },
          py::arg("point"))
      .def_property_readonly(
          "position", [](const PySimulator& s) { return Vec3ToArray(s.sim->state().position); })
      .def_property_readonly("heading_rad",
                             [](const PySimulator& s) { return s.sim->state().Yaw(); })
      .def_property_readonly("num_actions",
                             [](const PySimulator& s) { return s.sim->num_actions(); })
      .def_property_readonly("episode_over",
                             [](const PySimulator& s) { return s.sim->episode_over(); });
}

}  // namespace safevln::python
