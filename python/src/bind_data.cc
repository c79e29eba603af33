// safevln.data: R2R-CE episode and ground-truth files as Python objects.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "numpy_views.h"
#include "safevln/data/episode.h"
#include "safevln/data/ground_truth.h"

namespace safevln::python {
namespace {

py::array_t<float> Points(const std::vector<Vec3f>& points) {
  py::array_t<float> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  for (size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) out.mutable_at(i, k) = points[i][k];
  }
  return out;
}

}  // namespace

py::dict EpisodeToPython(const Episode& e) {
  py::dict d;
  d["episode_id"] = e.episode_id;
  d["trajectory_id"] = e.trajectory_id;
  d["scene_id"] = e.scene_id;
  d["start_position"] = Vec3ToArray(e.start_position);
  const Quatf& q = e.start_rotation;
  d["start_rotation"] = py::make_tuple(q.x(), q.y(), q.z(), q.w());  // the file's [x, y, z, w]
  d["start_heading_rad"] = YawFromQuat(q);
  py::list goals;
  for (const Goal& g : e.goals) {
    py::dict gd;
    gd["position"] = Vec3ToArray(g.position);
    gd["radius"] = g.radius;
    goals.append(gd);
  }
  d["goals"] = goals;
  d["instruction_text"] = e.instruction.instruction_text;
  d["instruction_tokens"] = py::array_t<int>(e.instruction.instruction_tokens.size(),
                                             e.instruction.instruction_tokens.data());
  d["reference_path"] = Points(e.reference_path);
  d["geodesic_distance"] = e.geodesic_distance;
  return d;
}

void BindData(py::module_& m) {
  m.def(
      "load_episodes",
      [](const std::string& path) {
        const EpisodeFile file = ReadEpisodes(path);
        py::list out;
        for (const Episode& e : file.episodes) out.append(EpisodeToPython(e));
        return out;
      },
      py::arg("path"),
      "The episodes of an R2R-CE file (.json or .json.gz), each a dict with the file's fields "
      "(positions in the Habitat frame, y up; start_rotation as [x, y, z, w]). Raises "
      "InputError naming the file, the episode and the field of the first problem.");
  m.def(
      "load_ground_truth",
      [](const std::string& path) {
        py::dict out;
        for (const auto& [id, g] : ReadGroundTruth(path)) {
          py::dict d;
          d["locations"] = Points(g.locations);
          d["actions"] = g.actions;
          d["forward_steps"] = g.forward_steps;
          out[py::int_(id)] = d;
        }
        return out;
      },
      py::arg("path"),
      "An R2R-CE ground-truth file ({split}_gt.json.gz) as {episode_id: {locations, actions, "
      "forward_steps}}.");
}

}  // namespace safevln::python
