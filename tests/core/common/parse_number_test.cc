#include "core/common/parse_number.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cstdint>

namespace quadgrasp {
namespace {

TEST(ParseNumber, ReadsWholeDecimalNumbersAsStrtodDoes) {
  EXPECT_EQ(parse_double("0.002"), 0.002);
  EXPECT_EQ(parse_double("+0.002"), 0.002);
  EXPECT_EQ(parse_double("-1e-3"), -1e-3);
  EXPECT_EQ(parse_double(".5"), 0.5);
  EXPECT_EQ(parse_double(" 0.5", Blanks::leading), 0.5);
  EXPECT_EQ(parse_double("\t0.5", Blanks::leading), 0.5);
  for (const char* bad : {"", " 0.5", "0.5 ", "0.5x", "+", "+-1", "++1", "0,5", "0x1p-3"})
    EXPECT_FALSE(parse_double(bad)) << "'" << bad << "'";
  EXPECT_FALSE(parse_double("0.5 ", Blanks::leading));
}

TEST(ParseNumber, IgnoresTheLocaleThatStrtodFollows) {
  // Under a locale with a decimal comma strtod would stop at the '.'; parse_double
  // reads the same either way. (Skipped when no such locale is installed.)
  const char* comma = nullptr;
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8"})
    if (std::setlocale(LC_NUMERIC, name)) {
      comma = name;
      break;
    }
  EXPECT_EQ(parse_double("0.25"), 0.25);
  EXPECT_FALSE(parse_double("0,25"));
  std::setlocale(LC_NUMERIC, "C");
  if (!comma) GTEST_SKIP() << "no locale with a decimal comma installed";
}

TEST(ParseNumber, ReadsIntegersWithinTheirType) {
  EXPECT_EQ(parse_integer<long>("8080"), 8080);
  EXPECT_EQ(parse_integer<long>("+7"), 7);
  EXPECT_EQ(parse_integer<long>(" 7", Blanks::leading), 7);
  EXPECT_EQ(parse_integer<long>("-7"), -7);
  EXPECT_FALSE(parse_integer<uint8_t>("256"));
  EXPECT_FALSE(parse_integer<long>("7.5"));
  EXPECT_FALSE(parse_integer<long>(""));
  EXPECT_FALSE(parse_integer<size_t>("-1"));
}

}  // namespace
}  // namespace quadgrasp
