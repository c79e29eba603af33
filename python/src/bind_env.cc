// safevln.Env: a gym-style environment over a benchmark split or an R2R-CE file, scored by the
// project's evaluator (eval/interactive_env.h).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>

#include "bindings.h"
#include "numpy_views.h"
#include "safevln/core/error.h"
#include "safevln/eval/interactive_env.h"
#include "safevln/eval/metrics.h"

namespace safevln::python {
namespace {

// The environment and whether reset()/step() return observations.
struct PyEnv {
  std::unique_ptr<InteractiveEnv> env;
  bool observe = true;
  float last_distance = 0;
};

py::dict MetricsDict(const EpisodeMetrics& m) {
  py::dict d;
  for (const std::string& name : MetricNames()) d[py::str(name)] = MetricValue(m, name);
  return d;
}

py::dict Observation(PyEnv& e) {
  py::dict obs;
  const Episode& ep = e.env->episode();
  obs["episode_id"] = ep.episode_id;
  obs["instruction"] = ep.instruction.instruction_text;
  obs["instruction_tokens"] = py::array_t<int>(ep.instruction.instruction_tokens.size(),
                                               ep.instruction.instruction_tokens.data());
  const AgentState& s = e.env->simulator().state();
  obs["position"] = Vec3ToArray(s.position);
  obs["heading_rad"] = s.Yaw();
  if (e.observe) {
    Panorama pano;
    {
      py::gil_scoped_release release;
      pano = e.env->Observe();
    }
    for (auto item : PanoramaToPython(std::move(pano))) obs[item.first] = item.second;
  }
  return obs;
}

py::object Reset(PyEnv& e, const py::object& episode_id) {
  if (episode_id.is_none()) {
    e.env->Reset();
  } else {
    e.env->ResetTo(episode_id.cast<int>());
  }
  e.last_distance = e.env->DistanceToGoal();
  return Observation(e);
}

py::tuple Step(PyEnv& e, const py::handle& action) {
  py::dict info;
  if (py::isinstance<py::tuple>(action) || py::isinstance<py::list>(action)) {
    const py::sequence w = py::reinterpret_borrow<py::sequence>(action);
    if (w.size() != 2) ThrowInput("step", "action", "a waypoint is (heading_rad, distance_m)");
    WaypointStepResult r;
    {
      const float heading = w[0].cast<float>(), distance = w[1].cast<float>();
      py::gil_scoped_release release;
      r = e.env->StepWaypoint(heading, distance);
    }
    std::vector<int> ids;
    for (Action a : r.actions) ids.push_back(static_cast<int>(a));
    info["actions"] = py::cast(ids);
    info["collisions"] = r.collisions;
    info["collided"] = r.collisions > 0;
  } else {
    const Action a = ActionFromPython(action);
    StepResult r;
    {
      py::gil_scoped_release release;
      r = e.env->Step(a);
    }
    info["actions"] = py::cast(std::vector<int>{static_cast<int>(a)});
    info["collided"] = r.collided;
    info["collisions"] = static_cast<int>(r.collided);
  }
  const float d = e.env->DistanceToGoal();
  const float reward = std::isfinite(d) && std::isfinite(e.last_distance) ? e.last_distance - d : 0;
  e.last_distance = d;
  const bool done = e.env->episode_over();
  if (done) info["metrics"] = MetricsDict(e.env->CurrentResult().metrics);
  return py::make_tuple(Observation(e), reward, done, info);
}

}  // namespace

void BindEnv(py::module_& m) {
  py::class_<PyEnv>(
      m, "Env",
      "A gym-style environment over a benchmark split (data_dir, split) or an R2R-CE file "
      "(episodes, scenes_dir); the ground truth beside the episodes is used when present, as "
      "`safevln eval` does.\n\n"
      "reset() starts the next episode (by id) and returns its observation: episode_id, "
      "instruction, instruction_tokens, position, heading_rad and the panorama views. "
      "step(action) takes an Action / int (0 STOP, 1 MOVE_FORWARD, 2 TURN_LEFT, 3 TURN_RIGHT) "
      "or a waypoint (heading_rad CCW from the heading, distance_m), walked like the candidate "
      "agents (turn, then floor(d / 0.25) forward steps), and returns (observation, reward, "
      "done, info): reward = decrease of the geodesic distance to the goal (m), info = "
      "{collided, collisions, actions[, metrics when done]}. Finished episodes are scored by "
      "the evaluator of `safevln eval`; write_results() writes its files.")
      .def(py::init([](const std::string& data_dir, const std::string& split,
                       const std::string& episodes, const std::string& scenes_dir,
                       const std::string& gt, int max_episodes, bool observe, bool rgb, bool depth,
                       int rgb_resolution, int depth_resolution, bool allow_sliding,
                       int max_actions) {
             InteractiveEnvConfig c;
             c.source = {data_dir, split, episodes, scenes_dir, gt};
             c.max_episodes = max_episodes;
             c.sim = SimConfigFromArgs(rgb, depth, false, rgb_resolution, depth_resolution,
                                       allow_sliding, max_actions);
             c.controller.tryout = TryoutMode::kOff;
             PyEnv e;
             e.env = std::make_unique<InteractiveEnv>(c);
             e.observe = observe && (rgb || depth);
             return e;
           }),
           py::arg("data_dir") = "data/benchmark", py::arg("split") = "val_unseen",
           py::arg("episodes") = "", py::arg("scenes_dir") = "", py::arg("gt") = "",
           py::arg("max_episodes") = -1, py::arg("observe") = true, py::arg("rgb") = true,
           py::arg("depth") = true, py::arg("rgb_resolution") = 224,
           py::arg("depth_resolution") = 256, py::arg("allow_sliding") = true,
           py::arg("max_actions") = 500)
      .def("reset", &Reset, py::arg("episode_id") = py::none(),
           "Start the next episode (or the one with `episode_id`); returns the observation.")
      .def("step", &Step, py::arg("action"), "One action or one waypoint; see the class doc.")
      .def(
          "oracle_action", [](PyEnv& e) { return e.env->OracleAction(); },
          "The R2R-CE teacher's next action (Habitat's greedy geodesic follower to the goal).")
      .def(
          "observe", [](PyEnv& e) { return PanoramaToPython(e.env->Observe()); },
          "The panorama at the agent's pose.")
      .def(
          "metrics", [](PyEnv& e) { return MetricsDict(e.env->CurrentResult().metrics); },
          "The current episode's metrics as if it ended now (ETPNav's field names).")
      .def(
          "write_results",
          [](PyEnv& e, const std::string& out_dir, const std::string& name) {
            e.env->WriteResults(out_dir, name, {{"agent", name}, {"source", "python Env"}});
          },
          py::arg("out_dir"), py::arg("name") = "python",
          "The evaluator's files for the finished episodes: results.json (read by `safevln "
          "compare`), trajectories.jsonl, metrics.json, metrics.csv, table.md.")
      .def_property_readonly(
          "episode", [](PyEnv& e) { return EpisodeToPython(e.env->episode()); },
          "The current episode as safevln.data.load_episodes gives it.")
      .def_property_readonly(
          "episode_ids",
          [](const PyEnv& e) {
            std::vector<int> ids;
            for (const Episode* ep : e.env->episodes()) ids.push_back(ep->episode_id);
            return ids;
          },
          "The episodes in run order.")
      .def_property_readonly("done", [](const PyEnv& e) { return e.env->episode_over(); })
      .def_property_readonly(
          "finished", [](const PyEnv& e) { return e.env->finished().size(); },
          "Number of episodes finished (STOP or the action limit).")
      .def("__len__", [](const PyEnv& e) { return e.env->episodes().size(); })
      .def(
          "_native_step_seconds",
          [](PyEnv& e, int steps) {
            // The same step + observation loop in C++ alone (the Python benchmark's reference).
            py::gil_scoped_release release;
            const auto t0 = std::chrono::steady_clock::now();
            for (int i = 0; i < steps && !e.env->episode_over(); ++i) {
              e.env->Step(i % 4 == 3 ? Action::kTurnLeft : Action::kMoveForward);
              e.env->DistanceToGoal();
              if (e.observe) e.env->Observe();
            }
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          },
          py::arg("steps"));
}

}  // namespace safevln::python
