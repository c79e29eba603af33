// The parts of the _safevln extension, one per Python namespace, and what they share.
#pragma once

#include <pybind11/pybind11.h>

#include "safevln/data/episode.h"
#include "safevln/render/panorama.h"
#include "safevln/sim/simulator.h"

namespace safevln::python {

namespace py = pybind11;

void BindSafety(py::module_& m);  // safevln.safety
void BindSim(py::module_& m);     // safevln.Simulator, safevln.Action
void BindEnv(py::module_& m);     // safevln.Env
void BindData(py::module_& m);    // safevln.data
void BindNn(py::module_& m);      // safevln.WaypointPredictor

// Moves the panorama into a Python-owned object and returns its views (numpy_views.h).
py::dict PanoramaToPython(Panorama&& pano);
// An Action or an int 0..3; throws InputError otherwise.
Action ActionFromPython(const py::handle& action);
// An episode as a dict of its file's fields (bind_data.cc).
py::dict EpisodeToPython(const Episode& episode);
// Throws ConfigError for a bad value.
SimConfig SimConfigFromArgs(bool rgb, bool depth, bool semantic, int rgb_resolution,
                            int depth_resolution, bool allow_sliding, int max_actions);

}  // namespace safevln::python
