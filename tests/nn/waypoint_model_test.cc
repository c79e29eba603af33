// The waypoint network: output layout (neighbour attention + roll), checkpoints, TorchScript.
#include "safevln/nn/waypoint_model.h"

#include <gtest/gtest.h>
#include <torch/script.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/nn/rgb_encoder.h"

namespace safevln {
namespace {

std::vector<ImageF> RandomViews(int res, uint64_t seed) {
  Rng rng(seed);
  std::vector<ImageF> v(12, ImageF(res, res));
  for (auto& img : v) {
    for (float& x : img.data) x = static_cast<float>(rng.Uniform());
  }
  return v;
}

WaypointModelConfig Small(int layers) {
  WaypointModelConfig c;
  c.input_resolution = 16;
  c.encoder_channels = {4, 8};
  c.embedding_dim = 16;
  c.d_model = 16;
  c.num_heads = 2;
  c.ff_dim = 32;
  c.num_layers = layers;
  return c;
}

TEST(WaypointPredictor, PredictIsASoftmaxOverAllCells) {
  const auto p = WaypointPredictor::Create(Small(2), 1);
  const PolarGrid h = p.Predict(RandomViews(16, 1));
  EXPECT_NEAR(h.Sum(), 1.0f, 1e-4);
  const PolarGrid l = p.PredictLogits(RandomViews(16, 1));
  double z = 0;
  for (float v : l.data) z += std::exp(v);
  EXPECT_NEAR(h.at(7, 3), std::exp(l.at(7, 3)) / z, 1e-6);
  EXPECT_EQ(p.EncodeDepth(RandomViews(16, 1)).size(), 12u);
  EXPECT_EQ(p.EncodeDepth(RandomViews(16, 1))[0].size(), 16u);
}

// With one layer and neighbour radius 1, changing view 6 can only change the logits of views
// 5..7, i.e. heading rows 45..74 (view i covers rows 10i-5 .. 10i+4 after the roll).
TEST(WaypointPredictor, ViewsOnlyInfluenceTheirNeighboursRows) {
  const auto p = WaypointPredictor::Create(Small(1), 2);
  auto views = RandomViews(16, 2);
  const PolarGrid a = p.PredictLogits(views);
  for (float& x : views[6].data) x = 1.0f - x;
  const PolarGrid b = p.PredictLogits(views);
  int changed_inside = 0;
  for (int row = 0; row < PolarGrid::kNumHeadings; ++row) {
    for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
      const bool inside = row >= 45 && row <= 74;
      if (!inside) {
        EXPECT_EQ(a.at(row, d), b.at(row, d)) << row;
      } else if (std::abs(a.at(row, d) - b.at(row, d)) > 1e-6f) {
        ++changed_inside;
      }
    }
  }
  EXPECT_GT(changed_inside, 300);
  // Two layers reach two views further: rows 35..84.
  const auto q = WaypointPredictor::Create(Small(2), 2);
  const PolarGrid c = q.PredictLogits(RandomViews(16, 2));
  const PolarGrid e = q.PredictLogits(views);
  EXPECT_EQ(c.at(34, 0), e.at(34, 0));
  EXPECT_EQ(c.at(85, 11), e.at(85, 11));
  EXPECT_NE(c.at(35, 0), e.at(35, 0));
}

TEST(WaypointPredictor, CheckpointRoundTrip) {
  const auto p = WaypointPredictor::Create(Small(2), 3);
  const std::string path = testing::TempDir() + "/wp.ckpt";
  p.Save(path, {{"note", "test"}});
  const auto q = WaypointPredictor::Load(path);
  EXPECT_EQ(q.config().ToJson(), p.config().ToJson());
  EXPECT_EQ(q.meta()["note"], "test");
  const auto views = RandomViews(16, 3);
  EXPECT_EQ(p.PredictLogits(views).data, q.PredictLogits(views).data);
  // Other resolutions are resampled.
  EXPECT_NEAR(q.Predict(RandomViews(32, 4)).Sum(), 1.0f, 1e-4);
  WriteFileAtomic(path + ".bad", "garbage bytes here");
  EXPECT_THROW(WaypointPredictor::Load(path + ".bad"), InputError);
  EXPECT_THROW(WaypointPredictor::Load(path + ".missing"), InputError);
}

TEST(WaypointModelConfig, LogitScaleIsOptionalAndChecked) {
  nlohmann::json j = Small(1).ToJson();
  EXPECT_FLOAT_EQ(WaypointModelConfig::FromJson(j, "m.ckpt").logit_scale, 1.0f);
  j["logit_scale"] = 2.5;
  EXPECT_FLOAT_EQ(WaypointModelConfig::FromJson(j, "m.ckpt").logit_scale, 2.5f);
  j.erase("logit_scale");  // checkpoints written before the field existed
  EXPECT_FLOAT_EQ(WaypointModelConfig::FromJson(j, "m.ckpt").logit_scale, 1.0f);
  j["logit_scale"] = "big";
  EXPECT_THROW(WaypointModelConfig::FromJson(j, "m.ckpt"), InputError);
  for (double bad : {-1.0, 0.0, 1e39, static_cast<double>(NAN)}) {
    j["logit_scale"] = bad;
    try {
      WaypointModelConfig::FromJson(j, "m.ckpt");
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("m.ckpt: logit_scale"), std::string::npos) << e.what();
    }
  }
}

TEST(WaypointPredictor, LogitScaleMultipliesLogitsAndSharpensTheSoftmax) {
  auto p = WaypointPredictor::Create(Small(2), 5);
  const auto views = RandomViews(16, 5);
  const PolarGrid l1 = p.PredictLogits(views);
  const PolarGrid h1 = p.Predict(views);
  p.set_logit_scale(3.0f);
  const PolarGrid l3 = p.PredictLogits(views);
  const PolarGrid h3 = p.Predict(views);
  EXPECT_NEAR(l3.at(11, 4), 3.0f * l1.at(11, 4), 1e-5);
  EXPECT_NEAR(p.PredictLogitsBatch({views})[0].at(50, 2), 3.0f * l1.at(50, 2), 1e-5);
  EXPECT_NEAR(h3.Sum(), 1.0f, 1e-4);
  // Predict (its own path, with embeddings) is softmax(3 l), cell by cell.
  std::vector<std::vector<float>> emb;
  const PolarGrid h3e = p.Predict(views, &emb);
  double z = 0;
  for (float v : l1.data) z += std::exp(3.0 * v);
  for (int k = 0; k < PolarGrid::kSize; k += 37) {
    EXPECT_NEAR(h3e.data[k], std::exp(3.0 * l1.data[k]) / z, 1e-6) << k;
  }
  EXPECT_EQ(h3e.data, h3.data);
  EXPECT_EQ(emb, p.EncodeDepth(views));  // the embeddings are not scaled
  const auto argmax = [](const PolarGrid& g) {
    return std::max_element(g.data.begin(), g.data.end()) - g.data.begin();
  };
  EXPECT_EQ(argmax(h3), argmax(h1));
  EXPECT_GT(h3.data[argmax(h3)], h1.data[argmax(h1)]);
}

TEST(WaypointPredictor, LoadsATorchScriptModule) {
  // logits[b, a, d] = w * mean(depth[b, a % 12]) + a: written with the C++ API (no Python).
  torch::jit::Module m("m");
  m.register_parameter("w", torch::full({1}, 2.0f), false);
  m.register_attribute("input_resolution", c10::IntType::get(), c10::IValue(int64_t{8}));
  m.define(R"(
    def forward(self, x):
        b = x.size(0)
        means = x.reshape([b, 12, -1]).mean(2)
        idx = torch.arange(120) % 12
        rows = means[:, idx] * self.w + torch.arange(120).float()
        return rows.unsqueeze(2).repeat(1, 1, 12)
  )");
  const std::string path = testing::TempDir() + "/wp_script.pt";
  m.save(path);
  const auto p = WaypointPredictor::Load(path);
  EXPECT_TRUE(p.is_torchscript());
  EXPECT_EQ(p.input_resolution(), 8);
  std::vector<ImageF> views(12, ImageF(8, 8));
  for (int v = 0; v < 12; ++v) {
    for (float& x : views[v].data) x = 0.05f * v;
  }
  const PolarGrid l = p.PredictLogits(views);
  for (int a : {0, 7, 13, 119}) {
    EXPECT_NEAR(l.at(a, 5), 2.0f * 0.05f * (a % 12) + a, 1e-5) << a;
  }
  EXPECT_NEAR(p.Predict(views).Sum(), 1.0f, 1e-4);
  EXPECT_TRUE(p.EncodeDepth(views).empty());  // no encode() method
  // A scale given by the user (--waypoint-logit-scale) applies to the module's logits too.
  auto q = WaypointPredictor::Load(path);
  q.set_logit_scale(0.5f);
  EXPECT_NEAR(q.PredictLogits(views).at(13, 5), 0.5f * (2.0f * 0.05f + 13), 1e-5);
}

// A fuzzer finding: a TorchScript archive whose code names an unknown type made LibTorch throw
// torch::jit::ErrorReport, which is not a c10::Error and escaped as an internal failure.
TEST(WaypointPredictor, TorchScriptWithUnknownTypeIsInputError) {
  const std::string path =
      std::string(SAFEVLN_SOURCE_DIR) + "/tests/nn/regress/torchscript_unknown_type.ckpt";
  ASSERT_TRUE(FileExists(path));
  for (int model = 0; model < 2; ++model) {
    try {
      if (model == 0) WaypointPredictor::Load(path);
      if (model == 1) RgbEncoder::Load(path);
      FAIL() << "loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("torchscript"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace safevln
