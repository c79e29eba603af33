#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/image.h"
#include "safevln/core/math.h"
#include "safevln/core/rng.h"

namespace safevln {
namespace {

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  bool any_diff = false;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    any_diff |= x != c.NextU64();
  }
  EXPECT_TRUE(any_diff);
}

TEST(Rng, UniformMomentsAndRange) {
  Rng r(7);
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sq += u * u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sq / n - (sum / n) * (sum / n), 1.0 / 12.0, 0.002);
  for (int i = 0; i < 1000; ++i) {
    const int64_t k = r.UniformInt(-3, 3);
    ASSERT_GE(k, -3);
    ASSERT_LE(k, 3);
  }
}

TEST(Rng, NormalMoments) {
  Rng r(9);
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = r.Normal();
    sum += z;
    sq += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.02);
}

TEST(Math, YawQuaternionForwardRoundTrip) {
  for (double deg = -180; deg < 180; deg += 15) {
    const float yaw = static_cast<float>(DegToRad(deg));
    const Quatf q = QuatFromYaw(yaw);
    const Vec3f f = q * Vec3f(0, 0, -1);
    EXPECT_TRUE(f.isApprox(ForwardFromYaw(yaw), 1e-5f));
    EXPECT_NEAR(WrapAngle(YawFromQuat(q) - yaw), 0.0, 1e-5);
  }
  // yaw = +90 deg (CCW seen from above) faces -x.
  EXPECT_TRUE(ForwardFromYaw(static_cast<float>(kPi / 2)).isApprox(Vec3f(-1, 0, 0), 1e-6f));
  EXPECT_NEAR(YawTowards(Vec3f(0, 0, 0), Vec3f(-1, 0, 0)), kPi / 2, 1e-6);
}

TEST(Math, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle2Pi(-kPi / 2), 1.5 * kPi, 1e-12);
}

TEST(FileIo, GzipRoundTripIsDeterministic) {
  std::string raw;
  for (int i = 0; i < 5000; ++i) raw += std::to_string(i * 31 % 97) + ",";
  const std::string gz = Gzip(raw);
  EXPECT_LT(gz.size(), raw.size());
  EXPECT_EQ(gz, Gzip(raw));
  EXPECT_EQ(Gunzip(gz, "x"), raw);
}

TEST(FileIo, TruncatedGzipNamesTheFile) {
  const std::string gz = Gzip(std::string(10000, 'a') + "tail");
  try {
    Gunzip(gz.substr(0, gz.size() / 2), "episodes.json.gz");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "episodes.json.gz");
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
}

TEST(FileIo, JsonAtomicWriteAndReadBackGz) {
  const std::string path = ::testing::TempDir() + "/core_test.json.gz";
  nlohmann::json j = {{"a", 1}, {"b", {1.5, 2.5}}};
  WriteJsonFile(path, j);
  EXPECT_EQ(ReadJsonFile(path), j);
  EXPECT_FALSE(FileExists(path + ".tmp." + std::to_string(::getpid())));
}

TEST(FileIo, MalformedJsonIsInputError) {
  const std::string path = ::testing::TempDir() + "/bad.json";
  WriteFileAtomic(path, "{\"a\": [1, 2,");
  EXPECT_THROW(ReadJsonFile(path), InputError);
  EXPECT_THROW(ReadJsonFile(path + ".missing"), InputError);
  // nlohmann reports a number beyond double as out_of_range, not as a parse error.
  WriteFileAtomic(path, "{\"a\": 1e400}");
  EXPECT_THROW(ReadJsonFile(path), InputError);
}

// A directory opens as a stream on Linux and reads as nothing; it must not pass as an empty
// file (an empty file is still read as zero bytes).
TEST(FileIo, DirectoryIsNamedAsSuch) {
  const std::string dir = ::testing::TempDir() + "/a_directory.json";
  MakeDirs(dir);
  try {
    ReadFileBytes(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir);
    EXPECT_EQ(e.problem(), "is a directory");
  }
  EXPECT_THROW(ReadJsonFile(dir), InputError);
  const std::string empty = ::testing::TempDir() + "/empty.bin";
  WriteFileAtomic(empty, "");
  EXPECT_EQ(ReadFileBytes(empty), "");
}

TEST(Image, PngRoundTrip) {
  ImageU8 img(5, 3, 3);
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<uint8_t>(i * 7);
  const std::string path = ::testing::TempDir() + "/img.png";
  WritePng(path, img);
  const ImageU8 back = ReadImage8(path);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.data, img.data);
}

// A TGA header (stb reads TGA without a magic) claiming 4000 x 4000 pixels in 18 bytes: refused
// from the header, before stb would decode 16 M pixels out of nothing.
TEST(Image, HeaderClaimingMorePixelsThanTheFileCanHoldIsRefused) {
  const std::string path = ::testing::TempDir() + "/huge_header.tga";
  // id length 0, no colour map, type 3 (uncompressed grey), colour map spec, origin 0 0,
  // width 4000, height 4000 (little endian), 8 bits per pixel, descriptor 0.
  const unsigned char header[18] = {0, 0, 3, 0,    0,    0,    0,    0, 0,
                                    0, 0, 0, 0xa0, 0x0f, 0xa0, 0x0f, 8, 0};
  WriteFileAtomic(path, std::string(reinterpret_cast<const char*>(header), sizeof(header)));
  try {
    ReadImage8(path);
    FAIL() << "decoded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("4000 x 4000 pixels cannot be stored in 18 bytes"),
              std::string::npos)
        << e.what();
  }
  // A real PNG of a uniform 512 x 512 image (a few hundred bytes) still loads.
  ImageU8 flat(512, 512, 1);
  std::fill(flat.data.begin(), flat.data.end(), 200);
  const std::string png = ::testing::TempDir() + "/flat.png";
  WritePng(png, flat);
  EXPECT_EQ(ReadImage8(png).data, flat.data);
}

}  // namespace
}  // namespace safevln
