// The learned agent's per-decision costs on one thread: view features of a 12-view 64 px
// panorama (depth CNN + RGB CNN), the planner's graph transformer on graphs of growing size,
// and the instruction encoding done once per episode. Uses models/agent when present (run from
// the repo root), else freshly initialised models of the default sizes.
#include <benchmark/benchmark.h>

#include "safevln/agent/learned_planner.h"
#include "safevln/core/rng.h"

namespace safevln {
namespace {

LearnedAgentModels Models() {
  SetTorchThreads(1);
  if (LearnedAgentModelsExist("models/agent")) return LoadLearnedAgentModels("models/agent");
  LearnedAgentModels m;
  m.depth = std::make_shared<const WaypointPredictor>(WaypointPredictor::Create({}, 1));
  RgbEncoderConfig rc;
  rc.object_classes.assign(30, "object");
  rc.room_types.assign(8, "room");
  m.rgb = std::make_shared<const RgbEncoder>(RgbEncoder::Create(rc, 1));
  PlannerModelConfig pc;
  pc.embedding_dim = m.view_feature_dim();
  m.planner = std::make_shared<const PlannerModel>(PlannerModel::Create(pc, 1));
  return m;
}

const LearnedAgentModels& M() {
  static const LearnedAgentModels m = Models();
  return m;
}

Panorama RandomPanorama(int res) {
  Rng rng(2);
  Panorama p;
  for (int v = 0; v < 12; ++v) {
    ImageF d(res, res);
    for (float& x : d.data) x = static_cast<float>(rng.Uniform());
    ImageU8 c(res, res, 3);
    for (auto& x : c.data) x = static_cast<uint8_t>(rng.UniformInt(uint64_t{256}));
    p.depth.push_back(d);
    p.rgb.push_back(c);
  }
  return p;
}

void BM_ViewFeatures(benchmark::State& state) {
  const Panorama p = RandomPanorama(64);
  for (auto _ : state) benchmark::DoNotOptimize(ComputeViewFeatures(M(), p));
}
BENCHMARK(BM_ViewFeatures)->Unit(benchmark::kMillisecond);

PlannerSample Graph(int nodes) {
  Rng rng(3);
  PlannerSample s;
  const int dim = M().view_feature_dim();
  s.node_embeddings.resize(nodes);
  s.position_features.resize(nodes);
  for (int i = 0; i < nodes; ++i) {
    if (i > 0) {
      for (int k = 0; k < dim; ++k) s.node_embeddings[i].push_back(rng.Uniform());
    }
    s.step_ids.push_back(i > 0 && i <= nodes / 3 ? i : 0);
    s.selectable.push_back(i == 0 || i > nodes / 3);
  }
  s.pair_distances.assign(static_cast<size_t>(nodes) * nodes, 2.0f);
  return s;
}

std::vector<int> Tokens() {
  std::vector<int> t;
  for (int i = 0; i < 40; ++i) t.push_back(2 + i % 90);
  return t;
}

void BM_PlannerScore(benchmark::State& state) {
  const PlannerSample s = Graph(static_cast<int>(state.range(0)));
  const auto text = M().planner->EncodeInstruction(Tokens());
  for (auto _ : state) benchmark::DoNotOptimize(M().planner->Score(s, text));
}
BENCHMARK(BM_PlannerScore)->Arg(8)->Arg(24)->Arg(48)->Unit(benchmark::kMillisecond);

void BM_EncodeInstruction(benchmark::State& state) {
  const std::vector<int> t = Tokens();
  for (auto _ : state) benchmark::DoNotOptimize(M().planner->EncodeInstruction(t));
}
BENCHMARK(BM_EncodeInstruction)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace safevln
