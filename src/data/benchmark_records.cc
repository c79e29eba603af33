// A generated trajectory as JSON and back (benchmark_internal.h: TrajectoryRecord).
#include "benchmark_internal.h"

namespace safevln::benchmark_internal {
namespace {

using ordered_json = nlohmann::ordered_json;

ordered_json Points(const std::vector<Vec3f>& points) {
  ordered_json out = ordered_json::array();
  for (const Vec3f& p : points) out.push_back({p.x(), p.y(), p.z()});
  return out;
}

std::vector<Vec3f> PointsFrom(const ordered_json& j) {
  std::vector<Vec3f> out;
  for (const ordered_json& p : j) {
    out.emplace_back(p.at(0).get<float>(), p.at(1).get<float>(), p.at(2).get<float>());
  }
  return out;
}

}  // namespace

ordered_json TrajectoryRecord(const Trajectory& t) {
  ordered_json texts = ordered_json::array();
  for (const GeneratedInstruction& g : t.instructions) texts.push_back(g.text);
  return {{"scene", t.scene},
          {"texts", texts},
          {"reference", Points(t.reference)},
          {"start_yaw", t.path.start_yaw},
          {"geodesic_m", t.path.geodesic_m},
          {"gt_locations", Points(t.gt.locations)},
          {"gt_actions", t.gt.actions},
          {"gt_forward_steps", t.gt.forward_steps},
          {"meta", t.meta},
          {"oracle_success", t.oracle_success}};
}

Trajectory TrajectoryFromRecord(const ordered_json& j) {
  Trajectory t;
  t.scene = j.at("scene").get<std::string>();
  for (const ordered_json& text : j.at("texts")) {
    GeneratedInstruction g;
    g.text = text.get<std::string>();
    t.instructions.push_back(std::move(g));
  }
  t.reference = PointsFrom(j.at("reference"));
  t.path.start_yaw = j.at("start_yaw").get<float>();
  t.path.geodesic_m = j.at("geodesic_m").get<float>();
  t.gt.locations = PointsFrom(j.at("gt_locations"));
  t.gt.actions = j.at("gt_actions").get<std::vector<int>>();
  t.gt.forward_steps = j.at("gt_forward_steps").get<int>();
  for (const ordered_json& m : j.at("meta")) t.meta.push_back(m);
  t.oracle_success = j.at("oracle_success").get<bool>();
  return t;
}

}  // namespace safevln::benchmark_internal
