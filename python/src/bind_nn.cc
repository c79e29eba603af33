// safevln.WaypointPredictor: the waypoint predictor as `safevln eval --waypoint-model` loads it
// (a safevln checkpoint or a TorchScript module saved with torch.jit.save).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "numpy_views.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln::python {

void BindNn(py::module_& m) {
  py::class_<WaypointPredictor>(
      m, "WaypointPredictor",
      "The waypoint heatmap predictor of the CWP / ETPNav agents. load() reads a safevln "
      "checkpoint or a TorchScript module whose forward maps depth [B, 12, 1, R, R] (views in "
      "panorama order) to logits [B, 120, 12]; an int attribute input_resolution sets R (64 "
      "when absent).")
      .def_static("load", &WaypointPredictor::Load, py::arg("path"))
      .def_property_readonly("input_resolution", &WaypointPredictor::input_resolution)
      .def_property_readonly("is_torchscript", &WaypointPredictor::is_torchscript)
      .def(
          "predict",
          [](const WaypointPredictor& p, const py::handle& views) {
            return GridToArray(p.Predict(DepthViewsFromArrays(views, "depth views")));
          },
          py::arg("views"),
          "The heatmap (softmax over the 1440 cells) from the 12 depth views, (120, 12).")
      .def(
          "predict_logits",
          [](const WaypointPredictor& p, const py::handle& views) {
            return GridToArray(p.PredictLogits(DepthViewsFromArrays(views, "depth views")));
          },
          py::arg("views"), "The logits (scaled by the logit scale), (120, 12).");
}

}  // namespace safevln::python
