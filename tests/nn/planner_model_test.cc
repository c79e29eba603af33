// The learned planner: shapes, masking, variable node counts, the Safe-VLN loss, overfitting a
// handful of samples, checkpoint round trip and deterministic training.
#include "safevln/nn/planner_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/nn/planner_train.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln {
namespace {

constexpr int kEmb = 12;

PlannerModelConfig Small() {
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

// STOP, `visited` visited nodes, then `ghosts` ghosts (ghost k blocked when blocked[k]).
PlannerSample RandomSample(int visited, int ghosts, uint64_t seed,
                           const std::vector<bool>& blocked = {}) {
  Rng rng(seed);
  PlannerSample s;
  const int n = 1 + visited + ghosts;
  s.node_embeddings.resize(n);
  s.position_features.resize(n);
  for (int i = 1; i < n; ++i) {
    for (int k = 0; k < kEmb; ++k) s.node_embeddings[i].push_back(rng.Uniform());
    for (auto& f : s.position_features[i]) f = static_cast<float>(rng.Uniform(-1, 1));
  }
  for (int i = 0; i < n; ++i) {
    s.step_ids.push_back(i >= 1 && i <= visited ? i : 0);
    const int g = i - 1 - visited;
    const bool is_blocked = g >= 0 && g < static_cast<int>(blocked.size()) && blocked[g];
    s.selectable.push_back(i == 0 || (g >= 0 && !is_blocked));
  }
  s.pair_distances.assign(static_cast<size_t>(n) * n, 0.0f);
  for (int i = 1; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      s.pair_distances[i * n + j] = s.pair_distances[j * n + i] =
          static_cast<float>(rng.Uniform(0.5, 10));
    }
  }
  for (int k = 0; k < 8; ++k) s.tokens.push_back(2 + static_cast<int>(rng.UniformInt(18)));
  s.tokens.resize(12, 0);  // right padding
  return s;
}

int Argmax(const std::vector<float>& v) {
  return static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
}

TEST(PlannerModel, OneLogitPerNodeAndMaskedNodesNeverWin) {
  SetTorchThreads(1);
  const auto m = PlannerModel::Create(Small(), 1);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const PlannerSample s = RandomSample(3, 4, seed, {true, false, true, false});
    const auto logits = m.Score(s);
    ASSERT_EQ(logits.size(), 8u);
    for (int i = 0; i < 8; ++i) {
      if (!s.selectable[i]) {
        EXPECT_EQ(logits[i], kMaskedLogit) << i;
      } else {
        EXPECT_GT(logits[i], -1e6) << i;
      }
    }
    EXPECT_TRUE(s.selectable[Argmax(logits)]);
  }
}

TEST(PlannerModel, VariableNodeCountsBatchLikeSingles) {
  SetTorchThreads(1);
  const auto m = PlannerModel::Create(Small(), 2);
  std::vector<PlannerSample> samples;
  samples.push_back(RandomSample(1, 0, 1));  // STOP + the current node only
  samples.push_back(RandomSample(2, 3, 2));
  samples.push_back(RandomSample(6, 9, 3));
  std::vector<const PlannerSample*> ptrs;
  for (const auto& s : samples) ptrs.push_back(&s);
  const auto batch = m.ScoreBatch(ptrs);
  ASSERT_EQ(batch.size(), 3u);
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto single = m.Score(samples[i]);
    ASSERT_EQ(batch[i].size(), single.size());
    for (size_t k = 0; k < single.size(); ++k) {
      if (!samples[i].selectable[k]) continue;
      // Padding (extra nodes and tokens) is masked out of every attention.
      EXPECT_NEAR(batch[i][k], single[k], 1e-4) << i << " " << k;
    }
  }
  // The cached instruction gives the same scores.
  const auto text = m.EncodeInstruction(samples[2].tokens);
  const auto cached = m.Score(samples[2], text);
  const auto direct = m.Score(samples[2]);
  for (size_t k = 0; k < cached.size(); ++k) EXPECT_NEAR(cached[k], direct[k], 1e-5);
}

TEST(PlannerModel, GraphAndTextChangeTheScores) {
  SetTorchThreads(1);
  const auto m = PlannerModel::Create(Small(), 3);
  PlannerSample s = RandomSample(2, 3, 4);
  const auto a = m.Score(s);
  PlannerSample t = s;
  std::reverse(t.tokens.begin(), t.tokens.begin() + 8);
  const auto b = m.Score(t);
  PlannerSample u = s;
  for (float& d : u.pair_distances) d *= 3.0f;
  const auto c = m.Score(u);
  double db = 0, dc = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    if (!s.selectable[k]) continue;
    db += std::abs(a[k] - b[k]);
    dc += std::abs(a[k] - c[k]);
  }
  EXPECT_GT(db, 1e-4);  // token order matters (position embeddings)
  EXPECT_GT(dc, 1e-5);  // the distance bias is used
}

TEST(PlannerLoss, EqualsTheFormulaOnAHandMadeExample) {
  PlannerSample s = RandomSample(1, 3, 5);  // nodes: STOP, visited, g1, g2, g3
  s.best = 3;
  s.second = 4;
  const std::vector<float> logits = {0.5f, kMaskedLogit, 1.0f, 2.0f, -1.0f};
  const double z = std::exp(0.5) + std::exp(1.0) + std::exp(2.0) + std::exp(-1.0);
  const double expected = -(0.8 * std::log(std::exp(2.0) / z) + 0.2 * std::log(std::exp(-1.0) / z));
  EXPECT_NEAR(PlannerLoss(logits, s, {}), expected, 1e-6);
  PlannerLossConfig no_second;
  no_second.lambda2 = 0.0f;
  EXPECT_NEAR(PlannerLoss(logits, s, no_second), -0.8 * std::log(std::exp(2.0) / z), 1e-6);
  s.second = -1;
  EXPECT_NEAR(PlannerLoss(logits, s, {}), -0.8 * std::log(std::exp(2.0) / z), 1e-6);
}

TEST(PlannerLoss, TrainerLossMatchesTheFormula) {
  SetTorchThreads(1);
  auto m = PlannerModel::Create(Small(), 6);
  std::vector<PlannerSample> samples;
  for (uint64_t k = 0; k < 5; ++k) {
    samples.push_back(RandomSample(2, 4, 10 + k));
    samples.back().best = 3 + static_cast<int>(k % 3);
    samples.back().second = k % 2 ? 0 : 4;
  }
  double expected = 0;
  for (const auto& s : samples) expected += PlannerLoss(m.Score(s), s, {});
  PlannerTrainer trainer(&m, {});
  EXPECT_NEAR(trainer.Evaluate(samples).loss, expected / samples.size(), 1e-4);
}

std::vector<PlannerSample> LabelledSet(int n, uint64_t seed) {
  std::vector<PlannerSample> out;
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    PlannerSample s = RandomSample(1 + i % 3, 2 + i % 4, seed * 100 + i);
    s.best = static_cast<int>(rng.UniformInt(2)) ? 0 : s.num_nodes() - 1;  // STOP or last ghost
    s.second = -1;
    out.push_back(s);
  }
  return out;
}

TEST(PlannerTrainer, OverfitsAHandfulOfSamples) {
  SetTorchThreads(1);
  auto m = PlannerModel::Create(Small(), 7);
  const auto samples = LabelledSet(8, 3);
  PlannerOptimConfig oc;
  oc.batch_size = 8;
  oc.lr = 3e-3f;
  PlannerTrainer trainer(&m, oc);
  const double before = trainer.Evaluate(samples).loss;
  for (int e = 0; e < 150; ++e) trainer.TrainEpoch(samples, e);
  const PlannerEpochStats after = trainer.Evaluate(samples);
  EXPECT_LT(after.loss, 0.1 * before);
  EXPECT_EQ(after.accuracy, 1.0);
  for (const auto& s : samples) EXPECT_EQ(Argmax(m.Score(s)), s.best);
}

TEST(PlannerModel, CheckpointRoundTripGivesIdenticalLogits) {
  SetTorchThreads(1);
  auto m = PlannerModel::Create(Small(), 8);
  PlannerTrainer trainer(&m, {});
  trainer.TrainEpoch(LabelledSet(6, 4), 1);  // away from the initialisation
  const std::string path = ::testing::TempDir() + "/planner_roundtrip.ckpt";
  m.Save(path, {{"note", "test"}});
  const auto loaded = PlannerModel::Load(path);
  EXPECT_EQ(loaded.meta().value("note", ""), "test");
  EXPECT_EQ(loaded.config().ToJson(), m.config().ToJson());
  EXPECT_EQ(loaded.NumParameters(), m.NumParameters());
  for (uint64_t k = 0; k < 4; ++k) {
    const PlannerSample s = RandomSample(3, 3, 40 + k);
    EXPECT_EQ(m.Score(s), loaded.Score(s));
  }
}

TEST(PlannerModel, BadCheckpointIsAnInputError) {
  const std::string path = ::testing::TempDir() + "/planner_bad.ckpt";
  WriteFileAtomic(path, "not a checkpoint at all");
  EXPECT_THROW(PlannerModel::Load(path), InputError);
  PlannerModelConfig c = Small();
  c.num_heads = 5;
  EXPECT_THROW(c.Validate(), ConfigError);
}

TEST(PlannerTrainer, SameSeedSameTraining) {
  SetTorchThreads(1);
  const auto samples = LabelledSet(20, 5);
  auto run = [&] {
    auto m = PlannerModel::Create(Small(), 9);
    PlannerOptimConfig oc;
    oc.batch_size = 4;
    PlannerTrainer trainer(&m, oc);
    for (int e = 0; e < 2; ++e) trainer.TrainEpoch(samples, 100 + e);
    return m.Score(samples[3]);
  };
  EXPECT_EQ(run(), run());
}

TEST(PlannerSamples, FileRoundTrip) {
  auto samples = LabelledSet(5, 6);
  samples[2].node_embeddings[0].clear();
  const std::string path = ::testing::TempDir() + "/planner_samples.bin";
  SavePlannerSamples(path, samples);
  const auto back = LoadPlannerSamples(path);
  ASSERT_EQ(back.size(), samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(back[i].node_embeddings, samples[i].node_embeddings);
    EXPECT_EQ(back[i].position_features, samples[i].position_features);
    EXPECT_EQ(back[i].step_ids, samples[i].step_ids);
    EXPECT_EQ(back[i].selectable, samples[i].selectable);
    EXPECT_EQ(back[i].pair_distances, samples[i].pair_distances);
    EXPECT_EQ(back[i].tokens, samples[i].tokens);
    EXPECT_EQ(back[i].best, samples[i].best);
    EXPECT_EQ(back[i].second, samples[i].second);
  }
  const std::string bytes = ReadFileBytes(path);
  WriteFileAtomic(path, bytes.substr(0, bytes.size() - 7));
  EXPECT_THROW(LoadPlannerSamples(path), InputError);
  EXPECT_EQ(TrimTokens({5, 6, 0, 0}, 10), (std::vector<int>{5, 6}));
  EXPECT_EQ(TrimTokens({5, 6, 7}, 2), (std::vector<int>{5, 6}));
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

TEST(PlannerModel, ReadsOnlyTheConfiguredFeatureSlice) {
  SetTorchThreads(1);
  PlannerModelConfig c = Small();
  c.feature_offset = 4;
  c.feature_count = 5;
  const auto m = PlannerModel::Create(c, 10);
  PlannerSample s = RandomSample(2, 3, 11);
  const auto a = m.Score(s);
  for (auto& e : s.node_embeddings) {
    for (size_t k = 0; k < e.size(); ++k) {
      if (k < 4 || k >= 9) e[k] = 100.0f;  // outside the slice
    }
  }
  EXPECT_EQ(m.Score(s), a);
  s.node_embeddings[2][5] += 1.0f;  // inside
  EXPECT_NE(m.Score(s), a);
  c.feature_count = 9;  // 4 + 9 > 12
  EXPECT_THROW(c.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln
