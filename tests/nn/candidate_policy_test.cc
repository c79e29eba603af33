#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/nn/candidate_policy_model.h"

namespace safevln {
namespace {

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

CandidatePolicyConfig Small() {
  CandidatePolicyConfig c;
  c.vocab_size = 20;
  c.feature_dim = 6;
  c.d_model = 32;
  c.num_heads = 2;
  c.ff_dim = 64;
  c.text_layers = 1;
  c.cross_layers = 1;
  return c;
}

// Episodes whose label is a rule of the inputs: the candidate with the largest feature[0],
// or STOP (0) when every feature[0] is negative.
std::vector<CandidateEpisodeSample> RuleEpisodes(int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<CandidateEpisodeSample> out;
  for (int e = 0; e < n; ++e) {
    CandidateEpisodeSample ep;
    ep.tokens.resize(5, 0);  // right-padded: "w 3 4 <pad> <pad>"
    ep.tokens[0] = 2 + static_cast<int>(rng.UniformInt(10));
    ep.tokens[1] = 3;
    ep.tokens[2] = 4;
    const int steps = 1 + static_cast<int>(rng.UniformInt(4));
    for (int t = 0; t < steps; ++t) {
      CandidateStepSample s;
      const int k = 1 + static_cast<int>(rng.UniformInt(5));
      float best = 0.0f;
      s.label = 0;
      for (int j = 0; j < k; ++j) {
        std::vector<float> f(6);
        for (float& v : f) v = static_cast<float>(rng.Uniform() * 2.0 - 1.0);
        if (f[0] > best) {
          best = f[0];
          s.label = j + 1;
        }
        s.candidate_features.push_back(f);
        s.candidate_geometry.push_back(
            CandidateGeometry(static_cast<float>(rng.Uniform() * 6.0), 1.0f));
      }
      s.heading = {std::sin(0.1f * t), std::cos(0.1f * t)};
      ep.steps.push_back(std::move(s));
    }
    out.push_back(std::move(ep));
  }
  return out;
}

TEST(CandidatePolicySamples, FileRoundTripAndDamage) {
  const auto eps = RuleEpisodes(5, 1);
  const std::string path = TempPath("cwp_eps.bin");
  SaveCandidateEpisodes(path, eps);
  const auto back = LoadCandidateEpisodes(path);
  ASSERT_EQ(back.size(), eps.size());
  for (size_t e = 0; e < eps.size(); ++e) {
    EXPECT_EQ(back[e].tokens, eps[e].tokens);
    ASSERT_EQ(back[e].steps.size(), eps[e].steps.size());
    for (size_t t = 0; t < eps[e].steps.size(); ++t) {
      EXPECT_EQ(back[e].steps[t].candidate_features, eps[e].steps[t].candidate_features);
      EXPECT_EQ(back[e].steps[t].candidate_geometry, eps[e].steps[t].candidate_geometry);
      EXPECT_EQ(back[e].steps[t].heading, eps[e].steps[t].heading);
      EXPECT_EQ(back[e].steps[t].label, eps[e].steps[t].label);
    }
  }
  std::string bytes = ReadFileBytes(path);
  WriteFileAtomic(path, bytes.substr(0, bytes.size() - 3));
  EXPECT_THROW(LoadCandidateEpisodes(path), InputError);
  WriteFileAtomic(path, "SVPLSMP1" + bytes.substr(8));
  EXPECT_THROW(LoadCandidateEpisodes(path), InputError);
}

TEST(CandidatePolicyModel, StepwiseEqualsTheSequenceAndSurvivesSaveLoad) {
  const CandidatePolicyModel m = CandidatePolicyModel::Create(Small(), 3);
  const auto eps = RuleEpisodes(2, 2);
  const auto& ep = eps[0];
  CandidatePolicyState state = m.Begin(ep.tokens);
  const auto seq = m.ScoreEpisode(ep);
  ASSERT_EQ(seq.size(), ep.steps.size());
  for (size_t t = 0; t < ep.steps.size(); ++t) {
    const auto logits = m.Step(ep.steps[t], &state);
    ASSERT_EQ(logits.size(), static_cast<size_t>(1 + ep.steps[t].num_candidates()));
    for (size_t j = 0; j < logits.size(); ++j) {
      EXPECT_TRUE(std::isfinite(logits[j]));
      EXPECT_NEAR(logits[j], seq[t][j], 1e-5f);
    }
  }
  // The state carries history: the same step after another one scores differently.
  CandidatePolicyState fresh = m.Begin(ep.tokens);
  const auto first = m.Step(ep.steps[0], &fresh);
  const auto again = m.Step(ep.steps[0], &fresh);
  float diff = 0.0f;
  for (size_t j = 0; j < first.size(); ++j) diff += std::fabs(first[j] - again[j]);
  EXPECT_GT(diff, 1e-6f);

  const std::string path = TempPath("cwp.ckpt");
  m.Save(path, {{"note", "test"}});
  const CandidatePolicyModel loaded = CandidatePolicyModel::Load(path);
  EXPECT_EQ(loaded.config().ToJson(), m.config().ToJson());
  EXPECT_EQ(loaded.meta().value("note", ""), "test");
  EXPECT_EQ(loaded.ScoreEpisode(ep), seq);
  WriteFileAtomic(path, "not a checkpoint");
  EXPECT_THROW(CandidatePolicyModel::Load(path), InputError);
}

TEST(CandidatePolicyTrainer, LearnsARuleOfTheCandidatesAndResumesItsOptimiser) {
  CandidatePolicyModel m = CandidatePolicyModel::Create(Small(), 5);
  CandidatePolicyOptimConfig oc;
  oc.lr = 3e-3f;
  oc.batch_episodes = 16;
  CandidatePolicyTrainer trainer(&m, oc);
  const auto train = RuleEpisodes(300, 11);
  const auto val = RuleEpisodes(100, 12);
  const double before = trainer.Evaluate(val).accuracy;
  for (int e = 0; e < 25; ++e) trainer.TrainEpoch(train, static_cast<uint64_t>(e));
  const CandidatePolicyEpochStats after = trainer.Evaluate(val);
  std::printf("rule accuracy %.3f -> %.3f (loss %.3f)\n", before, after.accuracy, after.loss);
  EXPECT_LT(before, 0.5);
  EXPECT_GT(after.accuracy, 0.85);
  const std::string path = TempPath("cwp_optim.pt");
  trainer.SaveState(path);
  CandidatePolicyTrainer other(&m, oc);
  other.LoadState(path);
  WriteFileAtomic(path, "garbage");
  EXPECT_THROW(other.LoadState(path), InputError);
}

CandidatePolicyConfig SmallGrid() {
  CandidatePolicyConfig c = Small();
  c.architecture = "gridmm";
  c.patch_dim = 4;
  c.grid_size = 6;
  c.max_patches = 40;
  return c;
}

// RuleEpisodes with grid-memory inputs: patches around a walking pose, the view mean.
std::vector<CandidateEpisodeSample> WithMemory(std::vector<CandidateEpisodeSample> eps,
                                               uint64_t seed) {
  Rng rng(seed);
  for (auto& e : eps) {
    for (size_t t = 0; t < e.steps.size(); ++t) {
      CandidateStepSample& s = e.steps[t];
      s.pose = {0.5f * t, -1.0f * t, 0.3f * t};
      for (int p = 0; p < 8; ++p) {
        s.patch_features.push_back({static_cast<float>(rng.Uniform()), 0.5f, -0.5f, 1.0f});
        s.patch_xz.push_back({s.pose[0] + static_cast<float>(rng.Uniform() * 6 - 3),
                              s.pose[1] + static_cast<float>(rng.Uniform() * 6 - 3)});
      }
      s.view_mean.assign(6, 0.1f * t);
    }
  }
  return eps;
}

TEST(CandidatePolicyModel, GridmmStepwiseEqualsTheSequenceAndLearnsTheRule) {
  CandidatePolicyModel m = CandidatePolicyModel::Create(SmallGrid(), 4);
  const auto eps = WithMemory(RuleEpisodes(3, 5), 6);
  for (const auto& ep : eps) {
    CandidatePolicyState state = m.Begin(ep.tokens);
    const auto seq = m.ScoreEpisode(ep);
    for (size_t t = 0; t < ep.steps.size(); ++t) {
      const auto logits = m.Step(ep.steps[t], &state);
      ASSERT_EQ(logits.size(), seq[t].size());
      for (size_t j = 0; j < logits.size(); ++j) EXPECT_NEAR(logits[j], seq[t][j], 1e-4f);
    }
  }
  const std::string path = TempPath("gridmm.ckpt");
  m.Save(path);
  EXPECT_EQ(CandidatePolicyModel::Load(path).ScoreEpisode(eps[0]), m.ScoreEpisode(eps[0]));
  CandidatePolicyOptimConfig oc;
  oc.lr = 3e-3f;
  CandidatePolicyTrainer trainer(&m, oc);
  const auto train = WithMemory(RuleEpisodes(300, 21), 22);
  const auto val = WithMemory(RuleEpisodes(100, 23), 24);
  for (int e = 0; e < 20; ++e) trainer.TrainEpoch(train, static_cast<uint64_t>(e));
  const double acc = trainer.Evaluate(val).accuracy;
  std::printf("gridmm rule accuracy %.3f\n", acc);
  EXPECT_GT(acc, 0.8);
}

TEST(CandidatePolicySamples, MemoryInputsSurviveTheFile) {
  const auto eps = WithMemory(RuleEpisodes(4, 8), 9);
  const std::string path = TempPath("gridmm_eps.bin");
  SaveCandidateEpisodes(path, eps);
  const auto back = LoadCandidateEpisodes(path);
  for (size_t e = 0; e < eps.size(); ++e) {
    for (size_t t = 0; t < eps[e].steps.size(); ++t) {
      EXPECT_EQ(back[e].steps[t].patch_features, eps[e].steps[t].patch_features);
      EXPECT_EQ(back[e].steps[t].patch_xz, eps[e].steps[t].patch_xz);
      EXPECT_EQ(back[e].steps[t].pose, eps[e].steps[t].pose);
      EXPECT_EQ(back[e].steps[t].view_mean, eps[e].steps[t].view_mean);
    }
  }
}

TEST(CandidatePolicyConfig, FromJsonChecksTheArchitectureAndFields) {
  nlohmann::json j = Small().ToJson();
  EXPECT_EQ(CandidatePolicyConfig::FromJson(j, "f").ToJson(), j);
  nlohmann::json other = j;
  other["architecture"] = "rnn";
  EXPECT_THROW(CandidatePolicyConfig::FromJson(other, "f"), InputError);
  other["architecture"] = "gridmm";  // without its grid fields
  EXPECT_THROW(CandidatePolicyConfig::FromJson(other, "f"), InputError);
  CandidatePolicyConfig grid = Small();
  grid.architecture = "gridmm";
  EXPECT_EQ(CandidatePolicyConfig::FromJson(grid.ToJson(), "f").ToJson(), grid.ToJson());
  other = j;
  other.erase("d_model");
  EXPECT_THROW(CandidatePolicyConfig::FromJson(other, "f"), InputError);
  CandidatePolicyConfig bad = Small();
  bad.num_heads = 5;
  EXPECT_THROW(bad.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln
