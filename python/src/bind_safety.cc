// safevln.safety: the occupancy mask, fusion, NMS, p_o and the re-selection layer, in ETPNav's
// conventions (a heatmap is a (120, 12) array: row a = heading a * 3 deg clockwise, column d =
// range (d + 1) * 0.25 m).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "bindings.h"
#include "numpy_views.h"
#include "safevln/core/error.h"
#include "safevln/safety/depth_mask.h"
#include "safevln/safety/heatmap.h"
#include "safevln/safety/occupancy_mask.h"
#include "safevln/safety/safe_waypoints.h"
#include "safevln/safety/safety_layer.h"

namespace safevln::python {
namespace {

LaserScan ScanFromPython(const py::handle& ranges, float angle_min, float angle_increment,
                         float range_min, float range_max) {
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(ranges);
  if (!a || a.ndim() != 1 || a.size() == 0) {
    ThrowInput("scan", "ranges", "expected a non-empty 1-D array of ranges in metres");
  }
  if (!std::isfinite(angle_min) || !std::isfinite(angle_increment) || angle_increment <= 0) {
    ThrowInput("scan", "angle_increment", "expected a finite angle_min and angle_increment > 0");
  }
  LaserScan s;
  s.angle_min = angle_min;
  s.angle_increment = angle_increment;
  s.ranges.assign(a.data(), a.data() + a.size());
  s.range_min = range_min;
  s.range_max = range_max;
  return s;
}

LaserScan ScanFromDict(const py::dict& d) {
  for (const char* k : {"ranges", "angle_min", "angle_increment"}) {
    if (!d.contains(k)) ThrowInput("scan", k, "missing from the scan dict");
  }
  const auto number = [&d](const char* k, float fallback) {
    return d.contains(k) ? d[k].cast<float>() : fallback;
  };
  return ScanFromPython(d["ranges"], number("angle_min", 0), number("angle_increment", 0),
                        number("range_min", 0), number("range_max", INFINITY));
}

PolarGrid MaskFromViews(const py::handle& views, const DepthMaskConfig& config, float hfov_deg) {
  const std::vector<ImageF> depth = DepthViewsFromArrays(views, "depth views");
  PanoramaGeometry geometry = PanoramaGeometry::Standard12();
  if (depth.size() != geometry.view_yaw_rad.size()) {
    ThrowInput("depth views", "views", "expected the 12 views of the standard panorama");
  }
  geometry.hfov_rad = static_cast<float>(hfov_deg * M_PI / 180.0);
  geometry.Validate();
  return DepthMask(geometry, depth[0].width, depth[0].height, config).Mask(depth);
}

py::list WaypointList(const std::vector<SafeWaypoint>& waypoints) {
  py::list out;
  for (const SafeWaypoint& w : waypoints) out.append(py::cast(w));
  return out;
}

void BindConfigs(py::module_& m) {
  py::class_<MaskConfig>(m, "MaskConfig", "How a scan is binned into the occupancy mask.")
      .def(py::init<>())
      .def_readwrite("sensor_yaw_offset_rad", &MaskConfig::sensor_yaw_offset_rad,
                     "Yaw of the sensor heading relative to the agent heading, CCW positive.")
      .def_readwrite("clearance_m", &MaskConfig::clearance_m,
                     "Cells closer than this to a hit are occupied too (0 = the paper's mask).");
  py::class_<DepthMaskConfig>(m, "DepthMaskConfig",
                              "The mask from depth views: simulated 2-D and/or 3-D LiDAR.")
      .def(py::init<>())
      .def_readwrite("use_2d", &DepthMaskConfig::use_2d, "2-D LiDAR in the cameras' plane.")
      .def_readwrite("use_3d", &DepthMaskConfig::use_3d, "3-D LiDAR (vertical fan of 22.5 deg).")
      .def_property(
          "max_range_m", [](const DepthMaskConfig& c) { return c.lidar2d.max_range_m; },
          [](DepthMaskConfig& c, float r) { c.lidar2d.max_range_m = c.lidar3d.max_range_m = r; },
          "Range of both LiDARs in metres (3.0).")
      .def_property(
          "clearance_m", [](const DepthMaskConfig& c) { return c.mask.clearance_m; },
          [](DepthMaskConfig& c, float r) { c.mask.clearance_m = r; },
          "Configuration-space clearance (0 = the paper's mask).");
}

void BindWaypoints(py::module_& m) {
  py::class_<SafeWaypoint>(m, "Waypoint", "A waypoint in the agent frame (x forward, y left).")
      .def_readonly("heading_bin", &SafeWaypoint::heading_bin)
      .def_readonly("range_bin", &SafeWaypoint::range_bin)
      .def_readonly("heading_rad", &SafeWaypoint::rel_heading_rad,
                    "CCW from the agent heading, in (0, 2 pi] (ETPNav's convention).")
      .def_readonly("distance_m", &SafeWaypoint::distance_m)
      .def_readonly("forward_m", &SafeWaypoint::forward_m)
      .def_readonly("left_m", &SafeWaypoint::left_m)
      .def_readonly("score", &SafeWaypoint::score, "The fused heatmap at the pick.")
      .def_readonly("in_mask", &SafeWaypoint::in_mask, "The cell is occupied in the mask.")
      .def("__repr__", [](const SafeWaypoint& w) {
        return "Waypoint(heading_rad=" + std::to_string(w.rel_heading_rad) +
               ", distance_m=" + std::to_string(w.distance_m) +
               ", score=" + std::to_string(w.score) + ")";
      });
}

void BindFunctions(py::module_& m) {
  m.def(
      "occupancy_mask",
      [](const py::handle& scan_or_views, const py::object& config, float hfov_deg) {
        if (py::isinstance<py::dict>(scan_or_views)) {
          return GridToArray(
              OccupancyMask(ScanFromDict(py::reinterpret_borrow<py::dict>(scan_or_views)),
                            config.is_none() ? MaskConfig() : config.cast<MaskConfig>()));
        }
        return GridToArray(MaskFromViews(
            scan_or_views, config.is_none() ? DepthMaskConfig() : config.cast<DepthMaskConfig>(),
            hfov_deg));
      },
      py::arg("scan_or_views"), py::arg("config") = py::none(), py::arg("hfov_deg") = 90.0f,
      "The occupancy mask M, a (120, 12) float32 array of 0 (free) and -1 (occupied).\n\n"
      "From a scan: a dict {ranges, angle_min, angle_increment[, range_min, range_max]} shaped "
      "like ROS LaserScan (beam i at angle_min + i * angle_increment rad, CCW from the sensor "
      "heading; NaN, inf or > range_max = no return, < range_min = invalid) with a MaskConfig.\n"
      "From depth: the 12 (H, W) views of a panorama (view i looks i * 30 deg clockwise of the "
      "heading, HFOV hfov_deg, depth min(z, 10) / 10 with 0 = no hit, as Simulator.observe() "
      "returns them) with a DepthMaskConfig: a simulated LiDAR in the cameras' plane.");
  m.def(
      "fuse",
      [](const py::handle& heatmap, const py::handle& mask, float delta) {
        return GridToArray(
            FuseHeatmap(GridFromArray(heatmap, "heatmap"), GridFromArray(mask, "mask"), delta));
      },
      py::arg("heatmap"), py::arg("mask"), py::arg("delta") = 1e-4f,
      "Safe-VLN's fusion H* = norm(H + delta * M) (negatives clamped to 0, then divided by the "
      "sum; H unchanged when every cell is masked).");
  m.def(
      "nms",
      [](const py::handle& heatmap, int max_predictions) {
        NmsConfig c;
        c.max_predictions = max_predictions;
        c.Validate();
        py::list out;
        for (const HeatmapPeak& p : HeatmapNms(GridFromArray(heatmap, "heatmap"), c)) {
          out.append(py::make_tuple(HeadingBinToRelativeYaw(p.heading_bin),
                                    RangeBinToDistance(p.range_bin), p.score));
        }
        return out;
      },
      py::arg("heatmap"), py::arg("max_predictions") = 5,
      "ETPNav's NMS: a list of (heading_rad, distance_m, score), heading CCW from the agent "
      "heading in (0, 2 pi], distance (d + 1) * 0.25 m, in the reference's output order.");
  m.def(
      "safe_waypoints",
      [](const py::handle& heatmap, const py::object& mask, float delta, float min_score) {
        SafeWaypointConfig c;
        c.delta = delta;
        c.min_score = min_score;
        c.Validate();
        std::optional<PolarGrid> grid;
        if (!mask.is_none()) grid = GridFromArray(mask, "mask");
        return WaypointList(
            ProposeSafeWaypoints(GridFromArray(heatmap, "heatmap"), grid ? &*grid : nullptr, c)
                .waypoints);
      },
      py::arg("heatmap"), py::arg("mask") = py::none(), py::arg("delta") = 1e-4f,
      py::arg("min_score") = 0.0f,
      "Fusion (when a mask is given) then NMS: a list of Waypoint in the agent frame.");
  m.def(
      "occupied_proportion",
      [](const py::handle& mask) { return OccupiedProportion(GridFromArray(mask, "mask")); },
      py::arg("mask"), "p_o of one mask: -sum(M) / 1440.");
}

void BindLayer(py::module_& m) {
  py::enum_<LegAction>(m, "LegAction", "What the agent does after a forward step.")
      .value("KEEP_GOING", LegAction::kKeepGoing, "continue toward the current waypoint")
      .value("NEW_WAYPOINT", LegAction::kNewWaypoint, "re-selected: walk to current_waypoint")
      .value("REPLAN", LegAction::kReplan, "no waypoint left: plan again");
  py::class_<SafetyLayer>(
      m, "SafetyLayer",
      "Safe-VLN between an agent and its robot: propose() safe waypoints from a heatmap and a "
      "mask, start_leg() toward one, report_forward_step() after every forward step; a stall "
      "makes it re-select the next best waypoint of the same step, never a failed one.")
      .def(py::init([](bool use_mask, bool reselect, float delta, float min_score,
                       int max_reselections_per_step) {
             SafetyLayerConfig c;
             c.use_mask = use_mask;
             c.reselect = reselect;
             c.waypoints.delta = delta;
             c.waypoints.min_score = min_score;
             c.max_reselections_per_step = max_reselections_per_step;
             c.Validate();
             return SafetyLayer(c);
           }),
           py::arg("use_mask") = true, py::arg("reselect") = true, py::arg("delta") = 1e-4f,
           py::arg("min_score") = 0.0f, py::arg("max_reselections_per_step") = 3)
      .def("reset", &SafetyLayer::Reset, "Forget the episode's statistics.")
      .def(
          "propose",
          [](SafetyLayer& layer, const py::handle& heatmap, const py::object& mask) {
            std::optional<PolarGrid> grid;
            if (!mask.is_none()) grid = GridFromArray(mask, "mask");
            return WaypointList(
                layer.Propose(GridFromArray(heatmap, "heatmap"), grid ? &*grid : nullptr)
                    .waypoints);
          },
          py::arg("heatmap"), py::arg("mask") = py::none(),
          "Safe waypoints of this planning step (and p_o of the mask).")
      .def(
          "start_leg",
          [](SafetyLayer& layer, int waypoint, std::vector<float> scores) {
            const int n = static_cast<int>(layer.last_proposal().waypoints.size());
            if (waypoint < 0 || waypoint >= n) {
              ThrowInput("start_leg", "waypoint", "expected an index of the last proposal");
            }
            if (static_cast<int>(scores.size()) != n) {
              ThrowInput("start_leg", "scores", "expected one score per proposed waypoint");
            }
            layer.StartLeg(waypoint, std::move(scores));
          },
          py::arg("waypoint"), py::arg("scores"),
          "Head for waypoint `waypoint`; `scores` ranks the proposal for re-selection.")
      .def("report_forward_step", &SafetyLayer::ReportForwardStep, py::arg("collided"),
           py::arg("distance_before_m"), py::arg("distance_after_m"),
           "Feedback of one forward step (odometry distances to the waypoint).")
      .def("report_failure", &SafetyLayer::ReportFailure,
           "The current waypoint cannot be reached: re-select at once.")
      .def_property_readonly("current_waypoint", &SafetyLayer::current_waypoint)
      .def_property_readonly("occupied_proportion", &SafetyLayer::occupied_proportion)
      .def_property_readonly("stalls", &SafetyLayer::stalls)
      .def_property_readonly("reselections", &SafetyLayer::reselections);
}

}  // namespace

void BindSafety(py::module_& m) {
  BindConfigs(m);
  BindWaypoints(m);
  BindFunctions(m);
  BindLayer(m);
}

}  // namespace safevln::python
