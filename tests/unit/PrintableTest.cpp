#include "util/printable.hpp"

#include <gtest/gtest.h>

using atl::util::printable;

TEST(PrintableTest, PrintableAsciiIsKept) {
    EXPECT_EQ(printable("plain text: 0-9 ~ \\ \"q\""), "plain text: 0-9 ~ \\ \"q\"");
    EXPECT_EQ(printable(""), "");
}

TEST(PrintableTest, EveryOtherByteIsEscaped) {
    EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
    EXPECT_EQ(printable("\x1b[31mred\x7f"), "\\x1b[31mred\\x7f");
    EXPECT_EQ(printable("line\nnext\ttab\r"), "line\\x0anext\\x09tab\\x0d");
    EXPECT_EQ(printable("\xff\x80\x9b"), "\\xff\\x80\\x9b"); // invalid UTF-8 and an 8-bit CSI
    EXPECT_EQ(printable("\xc3\xa9"), "\\xc3\\xa9");          // valid UTF-8 too: one rule
    std::string all;
    for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
    for (const char c : printable(all)) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << int(c);
}

TEST(PrintableTest, EscapingTwiceChangesNothing) {
    const std::string once = printable("\x01 bytes \\x41 \xfe");
    EXPECT_EQ(printable(once), once);
}
