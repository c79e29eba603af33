#include "safevln/eval/demo.h"

#include <cstdio>
#include <limits>
#include <sstream>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/core/peak_memory.h"
#include "safevln/core/progress.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/metrics.h"
#include "safevln/eval/topdown.h"
#include "safevln/render/panorama_io.h"
#include "safevln/scene/house_generator.h"
#include "safevln/sim/greedy_follower.h"
#include "safevln/sim/point_episode.h"
#include "safevln/sim/simulator.h"

namespace safevln {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json ToJson(const Vec3f& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::json MetricsJson(const EpisodeMetrics& m) {
  nlohmann::json j;
  for (const std::string& name : MetricNames()) j[name] = FiniteOrNull(MetricValue(m, name));
  return j;
}

std::string MetricsCsv(const nlohmann::json& episodes) {
  std::ostringstream csv;
  csv << "episode_id";
  for (const std::string& name : MetricNames()) csv << "," << name;
  csv << "\n";
  for (const auto& e : episodes) {
    csv << e["episode_id"].get<int>();
    for (const std::string& name : MetricNames()) {
      const nlohmann::json& v = e["metrics"][name];
      csv << "," << (v.is_number() ? ExactNumber(v.get<double>()) : kUndefinedCell);
    }
    csv << "\n";
  }
  return csv.str();
}

void DrawEpisode(TopDownMap& map, const PointEpisode& ep, const EpisodeTrace& trace) {
  static const uint8_t kRef[3] = {60, 90, 230}, kPath[3] = {250, 150, 20};
  static const uint8_t kStart[3] = {20, 160, 40}, kGoal[3] = {40, 40, 220}, kHit[3] = {220, 0, 0};
  DrawPolyline(map, ep.shortest_path, kRef, 1);
  DrawPolyline(map, trace.positions, kPath, 2);
  for (size_t i = 0; i < trace.collided.size(); ++i) {
    if (trace.collided[i]) DrawDisc(map, trace.positions[i + 1], 3.0f, kHit);
  }
  DrawDisc(map, ep.start, 5.0f, kStart);
  DrawDisc(map, ep.goal, 5.0f, kGoal);
}

}  // namespace

void DemoConfig::Validate() const {
  if (episodes < 1) throw ConfigError("demo.episodes", "must be >= 1");
  if (!(min_geodesic_m > 0 && max_geodesic_m >= min_geodesic_m)) {
    throw ConfigError("demo.geodesic", "need 0 < min <= max");
  }
  if (num_threads < 1) throw ConfigError("demo.num_threads", "must be >= 1");
}

nlohmann::json RunDemo(const DemoConfig& config, bool progress) {
  config.Validate();
  MakeDirs(config.out_dir);
  Rng house_rng(DeriveSeed(config.seed, 0));
  const Mesh house = GenerateHouse(HouseConfig(), house_rng);
  Stopwatch build_watch;
  NavMesh navmesh = NavMesh::Build(house);
  const double navmesh_seconds = build_watch.Seconds();
  SimConfig sim_config;
  sim_config.panorama.modalities = kModalityAll;
  sim_config.panorama.render.num_threads = config.num_threads;
  Simulator sim(house, std::move(navmesh), sim_config);

  nlohmann::json episodes = nlohmann::json::array();
  std::vector<EpisodeMetrics> all;
  TopDownMap map = RenderTopDown(sim.ray_scene(), sim.navmesh(), house.Bounds());
  std::string trajectories;  // trajectories.jsonl
  ProgressBar bar("oracle episodes", config.episodes, progress);
  const Stopwatch episodes_watch;
  for (int i = 0; i < config.episodes; ++i) {
    Rng rng(DeriveSeed(config.seed, 1000 + i));
    const auto ep =
        SamplePointEpisode(sim.navmesh(), rng, config.min_geodesic_m, config.max_geodesic_m);
    if (!ep) ThrowInput("demo house", "episodes", "no start/goal pair within the geodesic range");
    sim.Reset(ep->start, QuatFromYaw(ep->start_yaw_rad));
    if (i == 0) WritePanoramaPngs(config.out_dir + "/panorama", sim.Observe(), sim_config.panorama);
    EpisodeResult walked;  // the trajectory file's record of this episode
    walked.episode_id = i;
    walked.scene_id = "demo house";
    EpisodeTrace& trace = walked.trace;
    trace.positions.push_back(sim.state().position);
    walked.steps.headings_rad.push_back(sim.state().Yaw());
    GreedyGeodesicFollower follower(sim, ep->goal);
    while (!sim.episode_over()) {
      const Action a = follower.NextAction(sim.state());
      const StepResult r = sim.Step(a);
      trace.called_stop = a == Action::kStop;
      trace.positions.push_back(r.state.position);
      trace.collided.push_back(r.collided);
      walked.steps.headings_rad.push_back(r.state.Yaw());
      walked.steps.actions.push_back(a);
      walked.steps.events.push_back("");
    }
    trajectories += TrajectoryJson(walked).dump() + "\n";
    const EpisodeMetrics m =
        ComputeEpisodeMetrics(trace, sim.navmesh(), ep->goal, Densify(ep->shortest_path, 0.25f));
    all.push_back(m);
    DrawEpisode(map, *ep, trace);
    episodes.push_back({{"episode_id", i},
                        {"start_position", ToJson(ep->start)},
                        {"start_yaw_rad", ep->start_yaw_rad},
                        {"goal", ToJson(ep->goal)},
                        {"geodesic_distance", ep->geodesic_m},
                        {"metrics", MetricsJson(m)}});
    bar.Advance(1);
  }
  bar.Finish();
  const double episodes_seconds = episodes_watch.Seconds();
  WritePng(config.out_dir + "/house_topdown.png", map.image);

  const SimTimings& t = sim.timings();
  nlohmann::json report = {
      {"agent", "oracle (greedy geodesic follower, goal radius 0.5 m)"},
      {"seed", config.seed},
      {"episodes", config.episodes},
      {"house",
       {{"rooms", house.rooms.size()},
        {"triangles", house.NumTriangles()},
        {"navigable_area_m2", sim.navmesh().NavigableArea()},
        {"islands", sim.navmesh().NumIslands()},
        {"navmesh_build_s", navmesh_seconds}}},
      {"aggregate", MetricsJson(MeanMetrics(all))},
      {"timing",
       {{"us_per_step", FiniteOrNull(t.steps ? 1e6 * t.step_seconds / t.steps : kNaN)},
        {"ms_per_panorama", FiniteOrNull(t.renders ? 1e3 * t.render_seconds / t.renders : kNaN)},
        {"episodes_seconds", episodes_seconds},
        {"episodes_per_second", FiniteOrNull(config.episodes / episodes_seconds)}}},
      {"peak_memory_mib", PeakMemoryMiB()},
      {"dtw", "exact"}};
  const nlohmann::json cfg = {{"seed", config.seed},
                              {"episodes", config.episodes},
                              {"min_geodesic_m", config.min_geodesic_m},
                              {"max_geodesic_m", config.max_geodesic_m},
                              {"num_threads", config.num_threads}};
  WriteJsonFile(config.out_dir + "/config.json", cfg);
  WriteJsonFile(config.out_dir + "/episodes.json", episodes);
  WriteFileAtomic(config.out_dir + "/metrics.csv", MetricsCsv(episodes));
  WriteFileAtomic(config.out_dir + "/trajectories.jsonl", trajectories);
  WriteJsonFile(config.out_dir + "/metrics.json", report);
  return report;
}

std::string DemoTable(const nlohmann::json& report) {
  const auto& a = report["aggregate"];
  auto value = [&a](const char* key) {
    return a[key].is_number() ? a[key].get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  std::string t =
      "| agent | episodes | TL (m) | NE (m) | OSR (%) | SR (%) | SPL (%) | nDTW (%) | N-C (%) | "
      "steps |\n|---|---|---|---|---|---|---|---|---|---|\n";
  t += "| oracle | " + std::to_string(report["episodes"].get<int>()) + " | " +
       TableCell(value("path_length"), 2) + " | " + TableCell(value("distance_to_goal"), 2) +
       " | " + PercentTableCell(value("oracle_success"), 1) + " | " +
       PercentTableCell(value("success"), 1) + " | " + PercentTableCell(value("spl"), 1) + " | " +
       PercentTableCell(value("ndtw"), 1) + " | " + PercentTableCell(value("collision_rate"), 1) +
       " | " + TableCell(value("steps_taken"), 1) + " |\n";
  const auto& timing = report["timing"];
  t += "\nOSR, SR, SPL, nDTW and N-C in %. " +
       TableCell(timing["episodes_per_second"].is_number()
                     ? timing["episodes_per_second"].get<double>()
                     : std::numeric_limits<double>::quiet_NaN(),
                 1) +
       " episodes/s, peak memory " + TableCell(report["peak_memory_mib"].get<double>(), 0) +
       " MiB.\n";
  return t;
}

}  // namespace safevln
