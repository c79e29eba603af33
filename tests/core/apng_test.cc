#include "safevln/core/apng.h"

#include <gtest/gtest.h>

#include "safevln/core/error.h"

namespace safevln {
namespace {

ImageU8 Frame(int w, int h, int seed) {
  ImageU8 img(w, h, 3, 200);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) img.at(x, y, 0) = static_cast<uint8_t>(x * 7 + y * 3 + seed);
  }
  return img;
}

TEST(Apng, RoundTripKeepsFrameCountSizesDelaysAndPixels) {
  std::vector<ImageU8> frames = {Frame(31, 17, 0), Frame(31, 17, 0), Frame(31, 17, 0)};
  frames[1].at(4, 5, 2) = 1;    // one pixel changes
  frames[2].at(30, 16, 1) = 2;  // and another, far away
  const std::string bytes = EncodeApng(frames, 120);
  const ApngInfo info = ReadApngInfo(bytes, "t.png");
  EXPECT_EQ(info.width, 31);
  EXPECT_EQ(info.height, 17);
  EXPECT_EQ(info.declared_frames, 3);
  ASSERT_EQ(info.frames.size(), 3u);
  EXPECT_EQ(info.frames[0].width, 31);
  EXPECT_EQ(info.frames[0].height, 17);
  EXPECT_EQ(info.frames[0].delay_num, 120);
  EXPECT_EQ(info.frames[0].delay_den, 1000);
  // Later frames store only what changed.
  EXPECT_EQ(info.frames[1].width, 1);
  EXPECT_EQ(info.frames[1].x, 4);
  EXPECT_EQ(info.frames[1].y, 5);
  EXPECT_EQ(info.frames[2].width, 27);  // x 4 (the previous change is undone) .. 30
  EXPECT_EQ(info.frames[2].height, 12);
  const std::vector<ImageU8> back = DecodeApngFrames(bytes, "t.png");
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(back[i].data, frames[i].data) << i;
}

TEST(Apng, IdenticalFramesCostOnePixel) {
  const std::vector<ImageU8> frames(4, Frame(64, 48, 3));
  const ApngInfo info = ReadApngInfo(EncodeApng(frames, 100), "t.png");
  ASSERT_EQ(info.frames.size(), 4u);
  EXPECT_EQ(info.frames[3].width * info.frames[3].height, 1);
}

TEST(Apng, ATruncatedFileIsAnInputError) {
  const std::string bytes = EncodeApng({Frame(8, 8, 1), Frame(8, 8, 2)}, 100);
  EXPECT_THROW(ReadApngInfo(bytes.substr(0, bytes.size() - 30), "t.png"), InputError);
}

}  // namespace
}  // namespace safevln
