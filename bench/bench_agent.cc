// The non-learned ETPNav / Safe-VLN agent parts per decision step: graph update + planner input,
// the teacher, the geometric waypoint predictor, the LiDAR-height occupancy sensor, and one
// whole decision of EtpNavAgent (panorama render included) in a generated house.
#include <benchmark/benchmark.h>

#include <memory>

#include "safevln/agent/etpnav_agent.h"
#include "safevln/scene/house_generator.h"
#include "safevln/sim/point_episode.h"

namespace safevln {
namespace {

struct House {
  Mesh mesh;
  std::unique_ptr<Simulator> sim;
  Episode episode;
  House() {
    Rng rng(11);
    mesh = GenerateHouse(HouseConfig(), rng);
    sim = std::make_unique<Simulator>(mesh, NavMesh::Build(mesh));
    const auto p = SamplePointEpisode(sim->navmesh(), rng, 4, 10);
    episode.start_position = p->start;
    episode.start_rotation = QuatFromYaw(p->start_yaw_rad);
    episode.goals = {{p->goal, 3.0f}};
    sim->Reset(episode.start_position, episode.start_rotation);
  }
};

House& H() {
  static House h;
  return h;
}

// A walk of `n` visited nodes with 5 candidates each (embeddings of 768 floats).
TopoGraph Walk(int n) {
  TopoGraph g;
  Rng rng(1);
  const std::vector<float> emb(768, 0.5f);
  for (int i = 0; i < n; ++i) {
    const Vec3f p(static_cast<float>(i), 0, static_cast<float>(rng.Uniform(-0.2, 0.2)));
    g.UpdateCurrent(p, emb, i);
    std::vector<CandidateObservation> c;
    for (int k = 0; k < 5; ++k) {
      c.push_back({p + Vec3f(static_cast<float>(rng.Uniform(-3, 3)), 0,
                             static_cast<float>(rng.Uniform(-3, 3))), emb});
    }
    g.AddCandidates(c, i);
  }
  return g;
}

void BM_GraphStepAndPlannerInput(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TopoGraph base = Walk(n);
  const std::vector<float> emb(768, 0.5f);
  for (auto _ : state) {
    TopoGraph g = base;
    g.UpdateCurrent(Vec3f(static_cast<float>(n), 0, 0), emb, n);
    g.AddCandidates({{Vec3f(n + 2.0f, 0, 1), emb}, {Vec3f(n + 1.0f, 0, -2), emb}}, n);
    benchmark::DoNotOptimize(BuildPlannerInput(g, Vec3f(static_cast<float>(n), 0, 0), 0, n,
                                               nullptr));
  }
  state.SetLabel(std::to_string(base.GhostIds().size()) + " ghosts");
}
BENCHMARK(BM_GraphStepAndPlannerInput)->Arg(5)->Arg(15)->Arg(40)->Unit(benchmark::kMicrosecond);

void BM_TeacherScore(benchmark::State& state) {
  House& h = H();
  TopoGraph g;
  const Vec3f s = h.episode.start_position;
  g.UpdateCurrent(s, {}, 0);
  Rng rng(2);
  std::vector<CandidateObservation> c;
  for (int k = 0; k < 20; ++k) c.push_back({h.sim->navmesh().RandomNavigablePoint(rng), {}});
  g.AddCandidates(c, 0);
  const PlannerInput in = BuildPlannerInput(g, s, 0, 0, nullptr);
  TeacherPlanner t;
  t.Reset(*h.sim, h.episode);
  for (auto _ : state) benchmark::DoNotOptimize(t.Score(in));
  state.SetLabel(std::to_string(g.GhostIds().size()) + " ghosts");
}
BENCHMARK(BM_TeacherScore)->Unit(benchmark::kMicrosecond);

void BM_GeometricPredictor(benchmark::State& state) {
  House& h = H();
  const Panorama pano = h.sim->Observe();
  GeometricHeatmapPredictor p;
  for (auto _ : state) benchmark::DoNotOptimize(p.Predict(pano, h.sim->config().panorama));
}
BENCHMARK(BM_GeometricPredictor)->Unit(benchmark::kMillisecond);

void BM_OccupancySensor(benchmark::State& state) {
  House& h = H();
  OccupancySensorConfig c;
  c.use_3d = state.range(0) != 0;
  OccupancySensor sensor(h.sim->config().panorama, c);
  const AgentState s = h.sim->state();
  for (auto _ : state) benchmark::DoNotOptimize(sensor.Sense(h.sim->ray_scene(), s.position,
                                                             s.Yaw()));
  state.SetLabel(c.use_3d ? "2-D + 3-D, 12 x 128^2 render" : "2-D, 12 x 128^2 render");
}
BENCHMARK(BM_OccupancySensor)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Reset + the first Act: one full decision including the 12 x 256^2 panorama render.
void BM_EtpNavFirstDecision(benchmark::State& state) {
  House& h = H();
  EtpNavConfig c;
  c.safe_vln = static_cast<SafeVlnMode>(state.range(0));
  auto agent = MakeEtpNavAgent(c);
  double decision_ms = 0;
  for (auto _ : state) {
    h.sim->Reset(h.episode.start_position, h.episode.start_rotation);
    agent->Reset(*h.sim, {&h.episode, 1});
    benchmark::DoNotOptimize(agent->Act(*h.sim));
    decision_ms += agent->decisions().front().decision_ms;
  }
  state.counters["decision_ms"] = decision_ms / state.iterations();
  state.SetLabel(SafeVlnModeName(c.safe_vln));
}
BENCHMARK(BM_EtpNavFirstDecision)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace safevln
