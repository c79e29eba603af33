// Data-parallel training under `mpirun -np 2`: the cluster's sums and gathers, and training
// steps of the waypoint predictor and the planner on two ranks that each take half of every
// batch equal the steps of one process on the whole batch (float rounding aside). Rank 0 runs
// the one-process reference and compares; run as one process, the tests skip.
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "safevln/cluster/cluster.h"
#include "safevln/core/math.h"
#include "safevln/core/rng.h"
#include "safevln/nn/planner_model.h"
#include "safevln/nn/planner_train.h"
#include "safevln/nn/waypoint_data.h"
#include "safevln/nn/waypoint_model.h"
#include "safevln/nn/waypoint_train.h"

namespace safevln {
namespace {

const Cluster& Ranks() { return Cluster::Get(); }

class DataParallel : public testing::Test {
 protected:
  void SetUp() override {
    if (Ranks().size() != 2) GTEST_SKIP() << "run under mpirun -np 2";
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    SetTorchThreads(1);
  }
};

TEST_F(DataParallel, ClusterSumsAndGathersOverRanks) {
  const int r = Ranks().rank();
  std::vector<float> f = {1.0f + r, 0.25f};
  Ranks().SumInPlace(&f);
  EXPECT_EQ(f, (std::vector<float>{3.0f, 0.5f}));
  std::vector<double> d = {1e-3 * (r + 1)};
  Ranks().SumInPlace(&d);
  EXPECT_DOUBLE_EQ(d[0], 3e-3);
  const auto all = Ranks().AllGather(std::string(static_cast<size_t>(r) + 1, 'a' + r));
  EXPECT_EQ(all, (std::vector<std::string>{"a", "bb"}));
}

// Views whose nearest wall gives the target's heading; some samples without a target (the
// cross-entropy's masked mean) and free ranges below the maximum (the hinge's cells).
WaypointDataset Synthetic(int n, uint64_t seed) {
  WaypointDataset d;
  d.resolution = 16;
  d.house_names = {"synthetic"};
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    WaypointSample s;
    const int view = static_cast<int>(rng.UniformInt(uint64_t{12}));
    if (i % 4 != 3) s.targets = {{static_cast<float>(view * kPi / 6), 1.5f}};
    for (float& range : s.obstacle_range) range = static_cast<float>(rng.Uniform(1.0, 3.25));
    s.depth.assign(12 * 16 * 16, 200);
    for (int p = 0; p < 256; ++p) s.depth[view * 256 + p] = 20;
    d.samples.push_back(s);
  }
  return d;
}

WaypointTrainConfig WaypointConfig(const std::string& dir, int batch, int pretrain, int epochs) {
  WaypointTrainConfig c;
  c.model.input_resolution = 16;
  c.model.encoder_channels = {4, 8};
  c.model.embedding_dim = 16;
  c.model.d_model = 16;
  c.model.num_heads = 2;
  c.model.ff_dim = 32;
  c.loss = WaypointLoss::kSoftCrossEntropy;
  c.beyond_weight = 0.1f;
  c.pretrain_epochs = pretrain;
  c.epochs = epochs;
  c.batch_size = batch;
  c.lr = 3e-3f;
  c.threads = 1;
  c.progress = false;
  c.out_dir = dir;
  return c;
}

double MaxLogitDifference(const WaypointPredictor& a, const WaypointPredictor& b,
                          const WaypointDataset& data) {
  double worst = 0;
  for (const WaypointSample& s : data.samples) {
    const auto views = SampleDepthViews(data, s);
    const PolarGrid x = a.PredictLogits(views), y = b.PredictLogits(views);
    for (size_t i = 0; i < x.data.size(); ++i) {
      worst = std::max(worst, static_cast<double>(std::abs(x.data[i] - y.data[i])));
    }
  }
  return worst;
}

// Trains on both ranks, then (rank 0) alone; returns (two ranks vs one, two ranks vs the
// initial weights) as max logit differences on rank 0, (0, 0) elsewhere.
std::pair<double, double> WaypointTwoRanksVsOne(const std::string& name, int batch, int pretrain,
                                                int epochs) {
  const WaypointDataset train = Synthetic(13, 1), val = Synthetic(5, 2);
  const std::string dir = testing::TempDir() + "/dp_" + name;
  WaypointTrainConfig two = WaypointConfig(dir + "_two", batch, pretrain, epochs);
  two.ranks = &Ranks();
  const auto r2 = TrainWaypointPredictor(train, val, two);
  if (!Ranks().is_root()) return {0, 0};
  const auto r1 =
      TrainWaypointPredictor(train, val, WaypointConfig(dir + "_one", batch, pretrain, epochs));
  const WaypointPredictor a = WaypointPredictor::Load(r2.last_path);
  const WaypointPredictor b = WaypointPredictor::Load(r1.last_path);
  const WaypointPredictor init = WaypointPredictor::Create(two.model, two.seed);
  return {MaxLogitDifference(a, b, train), MaxLogitDifference(a, init, train)};
}

TEST_F(DataParallel, WaypointStepOnHalfBatchesEqualsOneProcessOnTheWholeBatch) {
  // One step: 13 samples in one batch, 7 on rank 0 and 6 on rank 1.
  const auto [diff, moved] = WaypointTwoRanksVsOne("step", 13, 0, 1);
  if (!Ranks().is_root()) return;
  EXPECT_LT(diff, 1e-5);
  EXPECT_GT(moved, 1e-2);  // the step changed the model, so the comparison means something
}

TEST_F(DataParallel, WaypointEpochsWithAnEmptyShareEqualOneProcess) {
  // Batches of 4: the last holds one sample and rank 1's share of it is empty. Pretraining
  // and predictor phases, 4 epochs, 16 steps.
  const auto [diff, moved] = WaypointTwoRanksVsOne("epochs", 4, 1, 3);
  if (!Ranks().is_root()) return;
  EXPECT_LT(diff, 1e-4);
  EXPECT_GT(moved, 1e-2);
}

constexpr int kEmb = 12;

PlannerSample LabelledSample(uint64_t seed) {
  Rng rng(seed);
  PlannerSample s;
  const int visited = 1 + static_cast<int>(rng.UniformInt(uint64_t{3}));
  const int ghosts = 2 + static_cast<int>(rng.UniformInt(uint64_t{4}));
  const int n = 1 + visited + ghosts;
  s.node_embeddings.resize(n);
  s.position_features.resize(n);
  for (int i = 1; i < n; ++i) {
    for (int k = 0; k < kEmb; ++k) s.node_embeddings[i].push_back(rng.Uniform());
    for (auto& f : s.position_features[i]) f = static_cast<float>(rng.Uniform(-1, 1));
  }
  for (int i = 0; i < n; ++i) {
    s.step_ids.push_back(i >= 1 && i <= visited ? i : 0);
    s.selectable.push_back(i == 0 || i > visited);
  }
  s.pair_distances.assign(static_cast<size_t>(n) * n, 0.0f);
  for (int i = 1; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      s.pair_distances[i * n + j] = s.pair_distances[j * n + i] =
          static_cast<float>(rng.Uniform(0.5, 10));
    }
  }
  for (int k = 0; k < 6; ++k) s.tokens.push_back(2 + static_cast<int>(rng.UniformInt(18)));
  s.best = 1 + visited + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(ghosts)));
  s.second = s.best == n - 1 ? n - 2 : n - 1;
  return s;
}

PlannerModelConfig SmallPlanner() {
  PlannerModelConfig c;
  c.vocab_size = 20;
  c.max_tokens = 16;
  c.embedding_dim = kEmb;
  c.d_model = 32;
  c.num_heads = 4;
  c.text_layers = 1;
  c.graph_layers = 2;
  c.ff_dim = 64;
  return c;
}

double MaxScoreDifference(const PlannerModel& a, const PlannerModel& b,
                          const std::vector<PlannerSample>& samples) {
  double worst = 0;
  for (const PlannerSample& s : samples) {
    const auto x = a.Score(s), y = b.Score(s);
    for (size_t i = 0; i < x.size(); ++i) {
      if (s.selectable[i]) worst = std::max(worst, static_cast<double>(std::abs(x[i] - y[i])));
    }
  }
  return worst;
}

// The planner trained for `epochs` epochs on `samples` in batches of `batch`: on both ranks
// with `ranks`, else on this process with `threads` torch threads.
std::unique_ptr<PlannerModel> TrainPlanner(const std::vector<PlannerSample>& samples, int batch,
                                           int epochs, const RankGroup* ranks, int threads,
                                           PlannerEpochStats* last) {
  SetTorchThreads(threads);
  PlannerOptimConfig optim;
  optim.batch_size = batch;
  optim.ranks = ranks;
  auto model = std::make_unique<PlannerModel>(PlannerModel::Create(SmallPlanner(), 1));
  PlannerTrainer trainer(model.get(), optim);
  for (int e = 0; e < epochs; ++e) *last = trainer.TrainEpoch(samples, 10 + e);
  SetTorchThreads(1);
  return model;
}

TEST_F(DataParallel, PlannerStepOnHalfBatchesEqualsOneProcessOnTheWholeBatch) {
  std::vector<PlannerSample> samples;
  for (uint64_t k = 1; k <= 11; ++k) samples.push_back(LabelledSample(k));
  PlannerEpochStats s2, s1;
  const auto two = TrainPlanner(samples, 11, 1, &Ranks(), 1, &s2);  // one step, shares 6 + 5
  if (!Ranks().is_root()) return;
  const auto one = TrainPlanner(samples, 11, 1, nullptr, 1, &s1);
  const PlannerModel init = PlannerModel::Create(SmallPlanner(), 1);
  EXPECT_LT(MaxScoreDifference(*two, *one, samples), 1e-4);
  EXPECT_GT(MaxScoreDifference(*two, init, samples), 1e-2);
  EXPECT_EQ(s2.samples, 11);
  EXPECT_NEAR(s2.loss, s1.loss, 1e-6);  // the loss before the step
  EXPECT_DOUBLE_EQ(s2.accuracy, s1.accuracy);
}

TEST_F(DataParallel, PlannerEpochsOnTwoRanksStayWithinOneProcesssRoundingNoise) {
  // 3 epochs of batches 4, 4, 3 (shares 2 + 2 and 2 + 1). After several AdamW steps the
  // padding of half batches (other float rounding) shows in the scores; one process differs
  // from itself as much when it runs on 2 torch threads instead of 1.
  std::vector<PlannerSample> samples;
  for (uint64_t k = 1; k <= 11; ++k) samples.push_back(LabelledSample(k));
  PlannerEpochStats s2, s1, s1b;
  const auto two = TrainPlanner(samples, 4, 3, &Ranks(), 1, &s2);
  if (!Ranks().is_root()) return;
  const auto one = TrainPlanner(samples, 4, 3, nullptr, 1, &s1);
  const auto one_2threads = TrainPlanner(samples, 4, 3, nullptr, 2, &s1b);
  const double noise = MaxScoreDifference(*one, *one_2threads, samples);
  const double diff = MaxScoreDifference(*two, *one, samples);
  const PlannerModel init = PlannerModel::Create(SmallPlanner(), 1);
  EXPECT_LT(diff, 5 * noise + 1e-5) << "rounding noise " << noise;
  EXPECT_LT(diff, 0.02 * MaxScoreDifference(*one, init, samples));
  EXPECT_EQ(s2.samples, s1.samples);
  EXPECT_NEAR(s2.loss, s1.loss, 1e-3);
}

}  // namespace
}  // namespace safevln
