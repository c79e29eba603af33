#include "safevln/core/sha256.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "safevln/core/error.h"

namespace safevln {
namespace {

// The FIPS 180-4 example messages (one block, two blocks, many blocks) and the empty one.
TEST(Sha256Test, PublishedVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Padding edge: 55 bytes fit one block with the length, 56 need a second one.
TEST(Sha256Test, FileMatchesBytesAcrossBlockBoundaries) {
  const std::string path = ::testing::TempDir() + "/sha256_test.bin";
  for (size_t n : {size_t{55}, size_t{56}, size_t{64}, size_t{65}, size_t{70000}}) {
    std::string bytes(n, '\0');
    for (size_t i = 0; i < n; ++i) bytes[i] = static_cast<char>(i * 31 + 7);
    std::ofstream(path, std::ios::binary) << bytes;
    EXPECT_EQ(FileSha256(path), Sha256Hex(bytes)) << n;
    if (n > 0) {
      bytes[n / 2] ^= 1;
      EXPECT_NE(FileSha256(path), Sha256Hex(bytes)) << n;
    }
  }
  std::remove(path.c_str());
  EXPECT_THROW(FileSha256(path), InputError);
}

}  // namespace
}  // namespace safevln
