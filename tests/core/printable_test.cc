#include "safevln/core/printable.h"

#include <gtest/gtest.h>

#include <string>

namespace safevln {
namespace {

TEST(PrintableExcerptTest, PrintableAsciiAndValidUtf8AreKept) {
  EXPECT_EQ(PrintableExcerpt("v 0 0 zero"), "v 0 0 zero");
  EXPECT_EQ(PrintableExcerpt("M\xC3\xBCnchen \xE2\x82\xAC"), "M\xC3\xBCnchen \xE2\x82\xAC");
}

TEST(PrintableExcerptTest, ControlsAndBrokenUtf8AreEscaped) {
  EXPECT_EQ(PrintableExcerpt(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(PrintableExcerpt("\x1B[2J\n\t\r\x7F"), "\\x1B[2J\\n\\t\\r\\x7F");
  EXPECT_EQ(PrintableExcerpt("\xFF\xFE"), "\\xFF\\xFE");           // never a UTF-8 byte
  EXPECT_EQ(PrintableExcerpt("\xC3"), "\\xC3");                    // sequence cut short
  EXPECT_EQ(PrintableExcerpt("\xC0\xAF"), "\\xC0\\xAF");           // overlong '/'
  EXPECT_EQ(PrintableExcerpt("\xED\xA0\x80"), "\\xED\\xA0\\x80");  // surrogate
  EXPECT_EQ(PrintableExcerpt("\xC2\x9B"), "\\xC2\\x9B");           // C1 control (CSI)
}

TEST(PrintableExcerptTest, LongTextIsCutAndSaysHowLongItWas) {
  const std::string text(1000, 'x');
  EXPECT_EQ(PrintableExcerpt(text, 4), "xxxx... (1000 bytes)");
  EXPECT_EQ(PrintableExcerpt("abcd", 4), "abcd");
}

TEST(PrintableExcerptTest, OutputHasOnlyPrintableAsciiForAnyByte) {
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  const std::string out = PrintableExcerpt(all, all.size());
  for (char c : out) {
    const auto u = static_cast<unsigned char>(c);
    EXPECT_TRUE(u >= 0x20 && u < 0x7F) << "byte " << static_cast<int>(u);
  }
}

}  // namespace
}  // namespace safevln
