// Training: the loss goes down, the same seed gives the same run, --resume continues exactly.
#include <gtest/gtest.h>
#include <malloc.h>

#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/nn/waypoint_train.h"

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
}

TEST(WaypointTrainSoft, CrossEntropyLossTrains) {
  const WaypointDataset train = Synthetic(32, 5), val = Synthetic(8, 6);
  WaypointTrainConfig c = Config(testing::TempDir() + "/wp_ce");
  c.loss = WaypointLoss::kSoftCrossEntropy;
  c.pretrain_epochs = 0;
  const auto r = TrainWaypointPredictor(train, val, c);
  const auto& ep = r.log["epochs"];
  EXPECT_LT(ep[2]["train_loss"].get<double>(), ep[0]["train_loss"].get<double>());
}

}  // namespace
}  // namespace safevln
