// The RGB encoder: feature layout, learning labels from coloured views, checkpoints, a
// TorchScript replacement written with the C++ jit API, and labelled views of a generated house.
#include "safevln/nn/rgb_encoder.h"

#include <gtest/gtest.h>
#include <torch/script.h>
#include <torch/torch.h>

#include <cmath>

#include "safevln/core/error.h"
#include "safevln/core/rng.h"
#include "safevln/nn/rgb_data.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln {
namespace {

RgbEncoderConfig Small() {
  RgbEncoderConfig c;
  c.input_resolution = 16;
  c.channels = {8, 16};
  c.embedding_dim = 16;
  c.object_classes = {"red", "green"};
  c.room_types = {"dark", "bright"};
  return c;
}

// A view with a red square (class 0) and/or a green square (class 1) on a dark or bright
// background (room 0 / 1).
RgbLabelSample Synthetic(bool red, bool green, int room, Rng& rng) {
  const int r = 16;
  ImageU8 img(r, r, 3);
  const uint8_t bg = room ? 200 : 30;
  for (auto& v : img.data) v = static_cast<uint8_t>(bg + rng.UniformInt(int64_t{0}, int64_t{20}));
  auto square = [&](int x0, int y0, int c) {
    for (int y = y0; y < y0 + 5; ++y) {
      for (int x = x0; x < x0 + 5; ++x) {
        for (int k = 0; k < 3; ++k) img.at(x, y, k) = k == c ? 255 : 0;
      }
    }
  };
  if (red) square(static_cast<int>(rng.UniformInt(int64_t{0}, int64_t{4})), 2, 0);
  if (green) square(static_cast<int>(rng.UniformInt(int64_t{8}, int64_t{11})), 9, 1);
  return {img.data, {static_cast<uint8_t>(red), static_cast<uint8_t>(green)}, room};
}

std::vector<RgbLabelSample> SyntheticSet(int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<RgbLabelSample> out;
  for (int i = 0; i < n; ++i) out.push_back(Synthetic(i & 1, i & 2, (i >> 2) & 1, rng));
  return out;
}

ImageU8 ToImage(const RgbLabelSample& s, int r) {
  ImageU8 img(r, r, 3);
  img.data = s.rgb;
  return img;
}

TEST(RgbEncoder, FeatureLayoutIsEmbeddingThenProbabilities) {
  SetTorchThreads(1);
  const auto enc = RgbEncoder::Create(Small(), 1);
  EXPECT_EQ(enc.feature_dim(), 16 + 2 + 2 + 2);  // embedding, objects, room, room in view
  Rng rng(1);
  ImageU8 big(48, 48, 3);  // resampled to 16 x 16
  for (auto& v : big.data) v = static_cast<uint8_t>(rng.UniformInt(uint64_t{256}));
  const auto f = enc.Encode({big, big});
  ASSERT_EQ(f.size(), 2u);
  ASSERT_EQ(f[0].size(), 22u);
  EXPECT_EQ(f[0], f[1]);
  for (int k = 0; k < 16; ++k) EXPECT_GE(f[0][k], 0.0f);  // ReLU
  for (int k = 16; k < 18; ++k) EXPECT_TRUE(f[0][k] > 0 && f[0][k] < 1);
  EXPECT_NEAR(f[0][18] + f[0][19], 1.0f, 1e-5);
  EXPECT_NEAR(f[0][20] + f[0][21], 1.0f, 1e-5);
}

TEST(RgbEncoder, LearnsObjectAndRoomLabelsAndRoundTrips) {
  SetTorchThreads(1);
  auto enc = RgbEncoder::Create(Small(), 2);
  RgbTrainConfig tc;
  tc.epochs = 12;
  tc.batch_size = 16;
  tc.progress = false;
  const auto log = TrainRgbEncoder(&enc, SyntheticSet(256, 1), SyntheticSet(64, 2), tc);
  ASSERT_EQ(log.size(), 12u);
  EXPECT_GT(log.back()["object_f1"].get<double>(), 0.9);
  EXPECT_GT(log.back()["room_accuracy"].get<double>(), 0.95);

  const std::string path = ::testing::TempDir() + "/rgb_roundtrip.ckpt";
  enc.Save(path, {{"k", 1}});
  const auto back = RgbEncoder::Load(path);
  EXPECT_EQ(back.config().object_classes, Small().object_classes);
  EXPECT_EQ(back.meta().value("k", 0), 1);
  const auto val = SyntheticSet(8, 3);
  std::vector<ImageU8> views;
  for (const auto& s : val) views.push_back(ToImage(s, 16));
  EXPECT_EQ(enc.Encode(views), back.Encode(views));
  const auto pred = back.PredictLabels(views);
  EXPECT_GT(pred[3].objects[0], 0.5f);  // i = 3: red and green
  EXPECT_GT(pred[3].objects[1], 0.5f);
  EXPECT_LT(pred[0].objects[0], 0.5f);
}

TEST(RgbEncoder, TorchScriptModuleLoadsWithTheSameInterface) {
  // A linear "CLIP": mean colour per channel times a weight, 3 -> 5 features.
  torch::jit::Module m("RgbScript");
  torch::manual_seed(3);
  m.register_parameter("w", torch::randn({3, 5}), false);
  m.register_attribute("input_resolution", c10::IntType::get(), int64_t{24});
  m.define(R"(
    def forward(self, x):
        return x.mean(dim=[2, 3]).matmul(self.w)
  )");
  const std::string path = ::testing::TempDir() + "/rgb_script.pt";
  m.save(path);
  const auto enc = RgbEncoder::Load(path);
  EXPECT_TRUE(enc.is_torchscript());
  EXPECT_EQ(enc.input_resolution(), 24);
  EXPECT_EQ(enc.feature_dim(), 5);
  ImageU8 img(24, 24, 3);
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 24; ++x) {
      img.at(x, y, 0) = 255;
      img.at(x, y, 1) = 0;
      img.at(x, y, 2) = 51;
    }
  }
  const auto f = enc.Encode({img});
  ASSERT_EQ(f[0].size(), 5u);
  const auto w = m.attr("w").toTensor();
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(f[0][k], w[0][k].item<float>() + 0.2f * w[2][k].item<float>(), 1e-5);
  }
  const std::string bad = ::testing::TempDir() + "/rgb_bad.ckpt";
  std::FILE* fp = std::fopen(bad.c_str(), "wb");
  std::fputs("PKnot a zip", fp);
  std::fclose(fp);
  EXPECT_THROW(RgbEncoder::Load(bad), InputError);
}

TEST(RgbData, LabelsOfAGeneratedHouseNameWhatIsInView) {
  GeneratedHousesConfig g;
  g.count = 1;
  g.seed = 4;
  auto houses = GenerateWaypointHouses(g);
  ASSERT_EQ(houses.size(), 1u);
  RgbHouse h;
  h.semantics = ExtractSemantics(houses[0].mesh);
  h.house = std::move(houses[0]);
  std::vector<RgbHouse> hs;
  hs.push_back(std::move(h));
  RgbEncoderConfig labels;
  CollectRgbLabels(hs, &labels.object_classes, &labels.room_types);
  ASSERT_FALSE(labels.object_classes.empty());
  ASSERT_FALSE(labels.room_types.empty());
  for (const auto& c : labels.object_classes) EXPECT_FALSE(IsStructuralClass(c));
  RgbDataConfig dc;
  dc.resolution = 32;
  dc.views_per_viewpoint = 3;
  dc.panoramas_per_viewpoint = 1;
  const auto a = BuildRgbDataset(hs, labels, dc, 2, false);
  ASSERT_EQ(a.size(), 3 * hs[0].house.floor.size());
  int with_object = 0, with_room = 0, with_view_room = 0, view_differs = 0;
  for (const auto& s : a) {
    ASSERT_EQ(s.rgb.size(), 32u * 32u * 3u);
    ASSERT_EQ(s.objects.size(), labels.object_classes.size());
    with_object += std::count(s.objects.begin(), s.objects.end(), 1) > 0;
    with_room += s.room >= 0;
    with_view_room += s.view_room >= 0;
    view_differs += s.view_room >= 0 && s.room >= 0 && s.view_room != s.room;
  }
  EXPECT_GT(with_object, static_cast<int>(a.size()) / 4);  // furnished rooms
  EXPECT_GT(with_room, static_cast<int>(a.size()) / 2);    // viewpoints stand in rooms
  EXPECT_GT(with_view_room, static_cast<int>(a.size()) / 2);
  EXPECT_GT(view_differs, 0);                                // some views look into the next room
  EXPECT_LT(view_differs, with_view_room / 2);               // most show the own room
  const auto b = BuildRgbDataset(hs, labels, dc, 1, false);  // thread count does not matter
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].rgb, b[i].rgb);
    EXPECT_EQ(a[i].objects, b[i].objects);
  }
}

}  // namespace
}  // namespace safevln
