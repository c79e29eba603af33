#include "safevln/safety/safe_waypoints.h"

#include <cmath>

#include "safevln/core/error.h"

namespace safevln {

void SafeWaypointConfig::Validate() const {
  nms.Validate();
  if (!(delta >= 0.0f) || !std::isfinite(delta)) {
    throw ConfigError("waypoints.delta", "must be a finite number >= 0");
  }
  if (!(min_score >= 0.0f && min_score < 1.0f)) {
    throw ConfigError("waypoints.min_score", "must be in [0, 1)");
  }
}

SafeWaypointSet ProposeSafeWaypoints(const Heatmap& h, const PolarGrid* mask,
                                     const SafeWaypointConfig& config) {
  SafeWaypointSet out;
  out.heatmap = h;
  out.fused = mask ? FuseHeatmap(h, *mask, config.delta) : h;
  for (const HeatmapPeak& peak : HeatmapNms(out.fused, config.nms)) {
    if (peak.score < config.min_score) {
      ++out.dropped_below_min_score;
      continue;
    }
    SafeWaypoint w;
    w.heading_bin = peak.heading_bin;
    w.range_bin = peak.range_bin;
    w.rel_heading_rad = HeadingBinToRelativeYaw(peak.heading_bin);
    w.distance_m = RangeBinToDistance(peak.range_bin);
    w.forward_m = w.distance_m * std::cos(w.rel_heading_rad);
    w.left_m = w.distance_m * std::sin(w.rel_heading_rad);
    w.score = peak.score;
    w.in_mask = mask && mask->at(peak.heading_bin, peak.range_bin) < 0.0f;
    out.waypoints.push_back(w);
  }
  return out;
}

WaypointCandidate PlaceInWorld(const SafeWaypoint& w, const Vec3f& agent_pos, float agent_yaw_rad) {
  WaypointCandidate c;
  c.heading_bin = w.heading_bin;
  c.range_bin = w.range_bin;
  c.rel_heading_rad = w.rel_heading_rad;
  c.distance_m = w.distance_m;
  c.position = CandidatePosition(agent_pos, agent_yaw_rad, w.rel_heading_rad, w.distance_m);
  c.score = w.score;
  return c;
}

std::vector<WaypointCandidate> ExtractCandidates(const Heatmap& h, const Vec3f& agent_pos,
                                                 float agent_yaw_rad, const NmsConfig& config) {
  SafeWaypointConfig c;
  c.nms = config;
  std::vector<WaypointCandidate> out;
  for (const SafeWaypoint& w : ProposeSafeWaypoints(h, nullptr, c).waypoints) {
    out.push_back(PlaceInWorld(w, agent_pos, agent_yaw_rad));
  }
  return out;
}

}  // namespace safevln
