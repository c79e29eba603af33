// Training: the loss goes down, the same seed gives the same run, --resume continues exactly;
// the logit-scale calibration is the least-squares optimum of the reference loss.
#include "safevln/nn/waypoint_train.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/nn/waypoint_calibration.h"

namespace safevln {
namespace {

// Depth views whose nearest wall direction is where the single target lies, so that the
// heatmap is learnable from depth.
WaypointDataset Synthetic(int n, uint64_t seed) {
  WaypointDataset d;
  d.resolution = 16;
  d.house_names = {"synthetic"};
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    WaypointSample s;
    const int view = static_cast<int>(rng.UniformInt(uint64_t{12}));
    s.targets = {{static_cast<float>(view * kPi / 6), 1.5f}};
    s.obstacle_range.fill(3.25f);
    s.depth.assign(12 * 16 * 16, 200);
    for (int p = 0; p < 256; ++p) s.depth[view * 256 + p] = 20;
    d.samples.push_back(s);
  }
  return d;
}

WaypointTrainConfig Config(const std::string& dir) {
  WaypointTrainConfig c;
  c.model.input_resolution = 16;
  c.model.encoder_channels = {4, 8};
  c.model.embedding_dim = 16;
  c.model.d_model = 16;
  c.model.num_heads = 2;
  c.model.ff_dim = 32;
  c.epochs = 3;
  c.pretrain_epochs = 1;
  c.batch_size = 8;
  c.lr = 3e-3f;
  c.threads = 1;
  c.progress = false;
  c.out_dir = dir;
  return c;
}

class WaypointTrain : public testing::Test {
 protected:
  void SetUp() override {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  }
};

TEST_F(WaypointTrain, LearnsDeterministicallyAndResumesExactly) {
  const WaypointDataset train = Synthetic(48, 1), val = Synthetic(16, 2);
  const std::string root = testing::TempDir() + "/wp_train";
  const auto a = TrainWaypointPredictor(train, val, Config(root + "/a"));
  const auto& ep = a.log["epochs"];
  ASSERT_EQ(ep.size(), 4u);
  EXPECT_EQ(ep[0]["phase"], "pretrain");
  EXPECT_LT(ep[3]["train_loss"].get<double>(), ep[1]["train_loss"].get<double>());
  EXPECT_TRUE(FileExists(a.best_path));
  EXPECT_TRUE(FileExists(root + "/a/train_log.json"));
  const auto views = SampleDepthViews(train, train.samples[0]);
  const auto final_a = WaypointPredictor::Load(a.last_path).PredictLogits(views);

  // Same seed, same run.
  const auto b = TrainWaypointPredictor(train, val, Config(root + "/b"));
  EXPECT_EQ(b.log["epochs"][3]["val_loss"], ep[3]["val_loss"]);

  // Interrupted after 2 epochs (pretraining + 1), then resumed: the same final model.
  WaypointTrainConfig c = Config(root + "/c");
  c.stop_after_epochs = 2;
  const auto part = TrainWaypointPredictor(train, val, c);
  EXPECT_EQ(part.log["epochs"].size(), 2u);
  c.stop_after_epochs = 0;
  c.resume = true;
  const auto r = TrainWaypointPredictor(train, val, c);
  ASSERT_EQ(r.log["epochs"].size(), 4u);
  EXPECT_EQ(r.log["epochs"][3]["val_loss"], ep[3]["val_loss"]);
  EXPECT_EQ(WaypointPredictor::Load(r.last_path).PredictLogits(views).data, final_a.data);
  // The epoch time covers the epochs of both calls, not only the resumed ones.
  double logged = 0;
  for (const auto& e : r.log["epochs"]) logged += e["seconds"].get<double>();
  EXPECT_DOUBLE_EQ(r.epoch_seconds, logged);
  EXPECT_GT(r.epoch_seconds, part.epoch_seconds);
  EXPECT_GT(part.epoch_seconds, 0.0);
}

// The training log of 3 epochs with `loss` on the synthetic data, no pretraining.
nlohmann::json TrainLogWith(WaypointLoss loss, const std::string& dir) {
  const WaypointDataset train = Synthetic(32, 5), val = Synthetic(8, 6);
  WaypointTrainConfig c = Config(testing::TempDir() + dir);
  c.loss = loss;
  c.pretrain_epochs = 0;
  return TrainWaypointPredictor(train, val, c).log;
}

TEST(WaypointTrainSoft, CrossEntropyLossTrains) {
  const nlohmann::json log = TrainLogWith(WaypointLoss::kSoftCrossEntropy, "/wp_ce");
  const auto& ep = log["epochs"];
  EXPECT_LT(ep[2]["train_loss"].get<double>(), ep[0]["train_loss"].get<double>());
}

TEST(WaypointTrainSoft, SoftmaxCrossEntropyLossTrains) {
  const nlohmann::json log = TrainLogWith(WaypointLoss::kSoftmaxCrossEntropy, "/wp_cesm");
  const auto& ep = log["epochs"];
  EXPECT_LT(ep[2]["train_loss"].get<double>(), ep[0]["train_loss"].get<double>());
  EXPECT_EQ(log["config"]["loss"], "ce-softmax");
}

// The hinge on cells beyond the free range: the same run with it puts much less mass there.
TEST(WaypointTrainSoft, BeyondHingeLowersTheMassBeyondTheFreeRange) {
  auto limited = [](WaypointDataset d) {
    for (WaypointSample& s : d.samples) s.obstacle_range.fill(2.0f);  // bins 8..11 beyond
    return d;
  };
  const WaypointDataset train = limited(Synthetic(32, 5)), val = limited(Synthetic(8, 6));
  auto mass_beyond = [&](const std::string& dir, float weight) {
    WaypointTrainConfig c = Config(testing::TempDir() + dir);
    c.loss = WaypointLoss::kSoftCrossEntropy;
    c.pretrain_epochs = 0;
    c.beyond_weight = weight;
    const auto r = TrainWaypointPredictor(train, val, c);
    EXPECT_EQ(r.log["config"]["beyond_weight"].get<double>(), weight);
    const WaypointPredictor m = WaypointPredictor::Load(r.last_path);
    double sum = 0;
    for (const WaypointSample& s : val.samples) {
      const PolarGrid h = m.Predict(SampleDepthViews(val, s));
      for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
        for (int k = 0; k < PolarGrid::kNumRanges; ++k) {
          if (BeyondFreeRange(k, s.obstacle_range[a])) sum += h.at(a, k);
        }
      }
    }
    return sum / static_cast<double>(val.samples.size());
  };
  const double without = mass_beyond("/wp_beyond0", 0.0f);
  const double with = mass_beyond("/wp_beyond1", 10.0f);
  std::printf("mass beyond the free range: %.4f without, %.4f with the hinge\n", without, with);
  EXPECT_LT(with, 0.75 * without);  // 0.26 -> 0.16 in this short run
  WaypointTrainConfig bad = Config("x");
  bad.beyond_floor = 0.0f;
  EXPECT_THROW(bad.Validate(), ConfigError);
  bad.beyond_floor = 1e-5f;
  bad.beyond_weight = -1.0f;
  EXPECT_THROW(bad.Validate(), ConfigError);
}

// Entropy (nats) of softmax(t), computed in double.
double SoftmaxEntropy(const PolarGrid& t) {
  const double mx = *std::max_element(t.data.begin(), t.data.end());
  double z = 0;
  for (float v : t.data) z += std::exp(v - mx);
  double h = 0;
  for (float v : t.data) {
    const double p = std::exp(v - mx) / z;
    h -= p * std::log(p);
  }
  return h;
}

TEST(HeatmapLoss, EachLossAgainstItsDefinition) {
  const std::array<float, PolarGrid::kNumHeadings> open = [] {
    std::array<float, PolarGrid::kNumHeadings> r;
    r.fill(3.25f);
    return r;
  }();
  const PolarGrid t = TargetHeatmap({{0.5f, 1.5f}, {2.5f, 0.75f}}, open);
  PolarGrid shifted = t, sharper = t, flatter = t;
  for (int k = 0; k < PolarGrid::kSize; ++k) {
    shifted.data[k] = t.data[k] + 3.0f;
    sharper.data[k] = 2.0f * t.data[k];
    flatter.data[k] = 0.5f * t.data[k];
  }
  // Cross-entropy against softmax(targets): the minimum is at logits = targets (up to a
  // shift), where it equals the targets' softmax entropy.
  const auto sm = WaypointLoss::kSoftmaxCrossEntropy;
  const double h = SoftmaxEntropy(t);
  EXPECT_NEAR(HeatmapLossOf(t, t, sm), h, 1e-9);
  EXPECT_NEAR(HeatmapLossOf(shifted, t, sm), h, 1e-9);
  EXPECT_GT(HeatmapLossOf(sharper, t, sm), h + 1e-3);
  EXPECT_GT(HeatmapLossOf(flatter, t, sm), h + 1e-3);
  // MSE on logits: a constant offset of 3 costs 9.
  EXPECT_NEAR(HeatmapLossOf(shifted, t, WaypointLoss::kMse), 9.0, 1e-6);
  // Normalised-target cross-entropy: -sum (t / sum t) log softmax(logits), here with
  // logits = targets, computed in double.
  {
    const double mx = *std::max_element(t.data.begin(), t.data.end());
    double z = 0, mass = 0;
    for (float v : t.data) {
      z += std::exp(v - mx);
      mass += v;
    }
    double ce = 0;
    for (float v : t.data) ce -= v / mass * (v - mx - std::log(z));
    EXPECT_NEAR(HeatmapLossOf(t, t, WaypointLoss::kSoftCrossEntropy), ce, 1e-6 * ce);
  }
  // ... and skips a target without mass.
  EXPECT_EQ(HeatmapLossOf(t, PolarGrid{}, WaypointLoss::kSoftCrossEntropy), 0.0);
  EXPECT_STREQ(WaypointLossName(sm), "ce-softmax");
}

TEST(LogitRegression, MatchesTheClosedFormOnSmallData) {
  LogitRegression exact;  // t = 2.5 l + 1
  for (double l : {0.0, 1.0, 2.0}) exact.Add(l, 2.5 * l + 1);
  const LogitCalibration e = exact.Fit();
  EXPECT_NEAR(e.scale, 2.5, 1e-12);
  EXPECT_NEAR(e.bias, 1.0, 1e-12);
  EXPECT_NEAR(e.mse_fit, 0.0, 1e-12);
  EXPECT_NEAR(e.r2, 1.0, 1e-12);
  EXPECT_NEAR(e.mse_raw, (1 + 6.25 + 16) / 3.0, 1e-12);  // (l - t)^2 = 1, 2.5^2, 4^2
  EXPECT_EQ(e.cells, 3);

  // (0,0) (1,2) (2,1) (3,3): var l = 1.25, cov = 1, var t = 1.25, so a = 0.8, b = 0.3,
  // residuals -0.3 0.9 -0.9 0.3 (MSE 0.45), R^2 = 0.64.
  LogitRegression noisy;
  const double pts[4][2] = {{0, 0}, {1, 2}, {2, 1}, {3, 3}};
  for (const auto& p : pts) noisy.Add(p[0], p[1]);
  const LogitCalibration n = noisy.Fit();
  EXPECT_NEAR(n.scale, 0.8, 1e-12);
  EXPECT_NEAR(n.bias, 0.3, 1e-12);
  EXPECT_NEAR(n.mse_fit, 0.45, 1e-12);
  EXPECT_NEAR(n.r2, 0.64, 1e-12);

  LogitRegression flat;
  for (int i = 0; i < 4; ++i) flat.Add(2.0, i);
  EXPECT_THROW(flat.Fit(), ConfigError);
  LogitRegression falling;
  for (int i = 0; i < 4; ++i) falling.Add(i, -i);
  EXPECT_THROW(falling.Fit(), ConfigError);
}

// Mean squared error of scale * raw logits + bias against the CWP targets, computed directly.
double ReferenceMse(const WaypointPredictor& m, const WaypointDataset& d, double scale,
                    double bias) {
  double sum = 0;
  int64_t n = 0;
  for (const WaypointSample& s : d.samples) {
    const PolarGrid l = m.PredictLogits(SampleDepthViews(d, s));
    const PolarGrid t = TargetHeatmap(s.targets, s.obstacle_range);
    for (int k = 0; k < PolarGrid::kSize; ++k) {
      const double r = scale * l.data[k] / m.config().logit_scale + bias - t.data[k];
      sum += r * r;
      ++n;
    }
  }
  return sum / static_cast<double>(n);
}

TEST(WaypointCalibration, FitsTheReferenceLossOptimumOfACrossEntropyModel) {
  const WaypointDataset train = Synthetic(32, 7), val = Synthetic(8, 8);
  WaypointTrainConfig c = Config(testing::TempDir() + "/wp_cal");
  c.loss = WaypointLoss::kSoftCrossEntropy;
  c.pretrain_epochs = 0;
  WaypointPredictor m = WaypointPredictor::Load(TrainWaypointPredictor(train, val, c).last_path);
  const LogitCalibration fit = FitLogitScale(m, val);
  EXPECT_EQ(fit.samples, 8);
  EXPECT_EQ(fit.cells, 8 * PolarGrid::kSize);
  // Both reported errors are the directly measured ones, and moving the scale or the bias off
  // the optimum makes the error larger.
  EXPECT_NEAR(ReferenceMse(m, val, 1.0, 0.0), fit.mse_raw, 1e-4 * (1 + fit.mse_raw));
  const double best = ReferenceMse(m, val, fit.scale, fit.bias);
  EXPECT_NEAR(best, fit.mse_fit, 1e-4 * (1 + best));
  EXPECT_GT(ReferenceMse(m, val, 1.1 * fit.scale, fit.bias), best);
  EXPECT_GT(ReferenceMse(m, val, 0.9 * fit.scale, fit.bias), best);
  EXPECT_GT(ReferenceMse(m, val, fit.scale, fit.bias + 0.1), best);
  EXPECT_GT(ReferenceMse(m, val, fit.scale, fit.bias - 0.1), best);

  // The fit reads raw logits whatever scale the model carries, and the scale only rescales.
  const auto views = SampleDepthViews(val, val.samples[0]);
  const PolarGrid raw = m.PredictLogits(views);
  m.set_logit_scale(static_cast<float>(fit.scale));
  EXPECT_NEAR(FitLogitScale(m, val).scale, fit.scale, 1e-4 * fit.scale);
  const PolarGrid scaled = m.PredictLogits(views);
  for (int k = 0; k < PolarGrid::kSize; ++k) {
    EXPECT_NEAR(scaled.data[k], fit.scale * raw.data[k], 1e-4 * (1 + std::abs(scaled.data[k])));
  }
  const std::string path = testing::TempDir() + "/wp_cal/calibrated.ckpt";
  m.Save(path);
  EXPECT_FLOAT_EQ(WaypointPredictor::Load(path).config().logit_scale, fit.scale);
  EXPECT_THROW(m.set_logit_scale(0.0f), ConfigError);
  EXPECT_THROW(FitLogitScale(m, WaypointDataset{}), ConfigError);
}

// k of the 1440 cells at logit 1, the rest at 0: softmax(s l) puts q = e^s / (k e^s + n - k)
// on each of the k cells and r = 1 / (k e^s + n - k) on the others.
double TwoLevelEntropy(int k, double s) {
  const double n = PolarGrid::kSize, z = k * std::exp(s) + n - k;
  const double q = std::exp(s) / z, r = 1 / z;
  return -(k * q * std::log(q) + (n - k) * r * std::log(r));
}

TEST(LogitEntropy, MatchesTheClosedFormAndInvertsIt) {
  std::vector<PolarGrid> grids(2);
  for (int i = 0; i < 10; ++i) grids[0].data[i] = 1.0f;
  for (int i = 0; i < 40; ++i) grids[1].data[i] = 1.0f;
  for (double s : {0.5, 2.0, 6.0}) {
    const double want = 0.5 * (TwoLevelEntropy(10, s) + TwoLevelEntropy(40, s));
    EXPECT_NEAR(MeanSoftmaxEntropy(grids, s), want, 1e-9) << s;
    EXPECT_NEAR(EntropyMatchedScale(grids, want), s, 1e-6 * s) << s;
  }
  EXPECT_NEAR(MeanSoftmaxEntropy({PolarGrid{}}), std::log(1440.0), 1e-9);  // uniform
  EXPECT_THROW(EntropyMatchedScale({PolarGrid{}}, 3.0), ConfigError);      // constant logits
  EXPECT_THROW(EntropyMatchedScale(grids, 8.0), ConfigError);  // above the uniform entropy
}

}  // namespace
}  // namespace safevln
