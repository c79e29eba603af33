#include "safevln/core/canvas.h"

#include <gtest/gtest.h>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/png_chunks.h"

namespace safevln {
namespace {

const Rgb kRed{255, 0, 0};

int CountColour(const ImageU8& img, Rgb c) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      n += img.at(x, y, 0) == c.r && img.at(x, y, 1) == c.g && img.at(x, y, 2) == c.b;
    }
  }
  return n;
}

TEST(Canvas, FilledRectangleCoversExactlyItsPixels) {
  Canvas c(40, 30);
  c.Rect(5, 6, 10, 4, {kRed, {}, 1});
  EXPECT_EQ(CountColour(c.raster(), kRed), 10 * 4);
  EXPECT_EQ(c.raster().at(5, 6, 1), 0);
  EXPECT_EQ(c.raster().at(15, 6, 1), 255);  // the right edge is exclusive
}

TEST(Canvas, HorizontalLineIsAsThickAsAsked) {
  Canvas c(50, 20);
  c.Line({10, 10.5}, {40, 10.5}, kRed, 3.0);  // pixel centres within 1.5 px: rows 9, 10, 11
  for (int y = 0; y < 20; ++y) EXPECT_EQ(c.raster().at(25, y, 1) == 0, y >= 9 && y <= 11) << y;
}

TEST(Canvas, DiscAreaApproachesPiRSquared) {
  Canvas c(100, 100);
  c.Circle({50, 50}, 20, {kRed, {}, 1});
  EXPECT_NEAR(CountColour(c.raster(), kRed), 3.14159 * 400, 30);
}

TEST(Canvas, ClipKeepsDrawingInsideTheRectangle) {
  Canvas c(60, 60);
  c.SetClip(10, 10, 20, 20);
  c.Circle({30, 30}, 30, {kRed, {}, 1});  // covers the whole clip rectangle
  c.ClearClip();
  EXPECT_EQ(CountColour(c.raster(), kRed), 20 * 20);
  const std::string svg = c.Svg();
  EXPECT_NE(svg.find("<clipPath"), std::string::npos);
  EXPECT_NE(svg.find("</g>"), std::string::npos);
}

TEST(Canvas, TextPaintsPixelsAndAnchorsMoveIt) {
  Canvas c(200, 40);
  c.Text(100, 10, "Hi", kRed, 2, TextAnchor::kEnd);
  int rightmost = -1, leftmost = 200;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 200; ++x) {
      if (c.raster().at(x, y, 1) == 0)
        rightmost = std::max(rightmost, x), leftmost = std::min(leftmost, x);
    }
  }
  EXPECT_LT(rightmost, 100);
  EXPECT_GE(leftmost, 100 - Canvas::TextWidth("Hi", 2));
  EXPECT_EQ(Canvas::TextWidth("Hi", 2), 2 * Canvas::TextWidth("Hi", 1));
}

TEST(Canvas, SvgHasTheShapesAndEscapesText) {
  Canvas c(30, 20);
  c.Circle({5, 5}, 2, {kRed, Rgb{0, 0, 0}, 1});
  c.Text(1, 1, "a<b & \"c\"", kRed);
  const std::string svg = c.Svg(100);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_NE(svg.find("width=\"0.3in\" height=\"0.2in\" viewBox=\"0 0 30 20\""), std::string::npos);
  EXPECT_NE(svg.find("<circle cx=\"5\" cy=\"5\" r=\"2\" fill=\"#ff0000\" stroke=\"#000000\""),
            std::string::npos);
  EXPECT_NE(svg.find(">a&lt;b &amp; &quot;c&quot;</text>"), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

TEST(Png, EncodedImageDecodesToTheSamePixelsAndRecordsDpi) {
  ImageU8 img(7, 5, 3);
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<uint8_t>(i * 37);
  const std::string path = ::testing::TempDir() + "/canvas_test.png";
  WriteFileAtomic(path, EncodePng(img, 254));
  const ImageU8 back = ReadImage8(path);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.data, img.data);
  const std::vector<PngChunk> chunks = ParsePngChunks(ReadFileBytes(path), path);
  ASSERT_GE(chunks.size(), 3u);
  EXPECT_EQ(chunks[1].type, "pHYs");
  EXPECT_EQ(ReadBigEndian32(chunks[1].data, 0), 10000u);  // 254 dpi = 10000 px per metre
}

TEST(Png, CorruptChunkIsAnInputError) {
  std::string png = EncodePng(ImageU8(3, 3, 3, 9));
  png[40] ^= 1;
  EXPECT_THROW(ParsePngChunks(png, "x.png"), InputError);
  EXPECT_THROW(ParsePngChunks("GIF89a", "x.png"), InputError);
}

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
}

TEST(FigureFormat, ByFlagOrExtension) {
  EXPECT_EQ(ResolveFigureFormat("a.svg", "", "--format"), FigureFormat::kSvg);
  EXPECT_EQ(ResolveFigureFormat("a.png", "", "--format"), FigureFormat::kPng);
  EXPECT_EQ(ResolveFigureFormat("", "svg", "--format"), FigureFormat::kSvg);
  EXPECT_EQ(ResolveFigureFormat("a.pic", "png", "--format"), FigureFormat::kPng);
  EXPECT_THROW(ResolveFigureFormat("a.png", "svg", "--format"), InputError);
  EXPECT_THROW(ResolveFigureFormat("a.png", "jpg", "--format"), InputError);
}

}  // namespace
}  // namespace safevln
