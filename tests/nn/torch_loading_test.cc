// libsafevln_nn loads its torch half (and with it libtorch) only when a model is created or
// loaded: configurations, data helpers and thread settings run without it. ctest runs each
// test in a process of its own; run in one process, the tests that load nothing come first.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/nn/planner_train.h"
#include "safevln/nn/waypoint_model.h"
#include "safevln/nn/waypoint_train.h"

namespace safevln {
namespace {

// Whether a library whose file name contains `name` is mapped into this process.
bool Mapped(const std::string& name) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const size_t slash = line.find_last_of('/');
    if (slash != std::string::npos && line.find(name, slash) != std::string::npos) return true;
  }
  return false;
}

WaypointModelConfig Small() {
  WaypointModelConfig c;
  c.input_resolution = 16;
  c.encoder_channels = {4, 8};
  c.embedding_dim = 16;
  c.d_model = 16;
  c.num_heads = 2;
  c.ff_dim = 32;
  c.num_layers = 1;
  return c;
}

TEST(TorchLoading, TorchFreeCallsDoNotMapLibtorch) {
  ASSERT_TRUE(Mapped("libsafevln_nn.so"));  // the check can see a library this binary uses
  ASSERT_FALSE(Mapped("libtorch"));
  const WaypointModelConfig c = Small();
  c.Validate();
  EXPECT_EQ(WaypointModelConfig::FromJson(c.ToJson(), "m.json").ToJson(), c.ToJson());
  WaypointTrainConfig train;
  train.Validate();
  EXPECT_STREQ(WaypointLossName(train.loss), "mse");
  PlannerOptimConfig optim;
  optim.Validate();
  SetTorchThreads(1);
  EXPECT_FALSE(DefaultWaypointModelPath().empty());
  EXPECT_FALSE(Mapped("libtorch"));
  EXPECT_FALSE(Mapped("libsafevln_nn_torch.so"));
}

TEST(TorchLoading, ABadConfigIsRefusedBeforeLoading) {
  WaypointModelConfig c = Small();
  c.num_heads = 3;  // does not divide d_model
  EXPECT_THROW(WaypointPredictor::Create(c, 1), ConfigError);
  EXPECT_FALSE(Mapped("libtorch"));
}

TEST(TorchLoading, TheFirstModelLoadsTheTorchHalf) {
  ASSERT_FALSE(Mapped("libtorch"));
  SetTorchThreads(1);  // before loading: applied when it loads
  const WaypointPredictor p = WaypointPredictor::Create(Small(), 1);
  EXPECT_TRUE(Mapped("libsafevln_nn_torch.so"));
  EXPECT_TRUE(Mapped("libtorch"));
  const PolarGrid h = p.Predict(std::vector<ImageF>(12, ImageF(16, 16)));
  EXPECT_NEAR(h.Sum(), 1.0, 1e-4);
}

TEST(TorchLoading, ErrorsOfTheTorchHalfReachTheCaller) {
  const std::string path = ::testing::TempDir() + "/torch_loading_bad.ckpt";
  WriteFileAtomic(path, "not a checkpoint");
  try {
    WaypointPredictor::Load(path);
    FAIL() << "loaded a file that is not a checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(Mapped("libtorch"));
}

}  // namespace
}  // namespace safevln
