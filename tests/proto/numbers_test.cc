// Strict number parsing and exact JSON number formatting (proto/numbers.h).
#include "planet/proto/numbers.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "gtest/gtest.h"

namespace planet::proto {
namespace {

TEST(NumbersTest, JsonDoublesReadBackBitForBit) {
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -2.0,
                                0.1,
                                0.65,
                                1e300,
                                5e-324,
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max(),
                                1.0 / 3.0,
                                123456789012345678.0};
  std::mt19937_64 rng(5);
  for (int i = 0; i < 10000; ++i) {
    double x = std::bit_cast<double>(rng());
    if (std::isfinite(x)) values.push_back(x);
  }
  for (double x : values) {
    std::string text;
    AppendJsonDouble(text, x);
    const nlohmann::json j = nlohmann::json::parse(text);
    ASSERT_TRUE(j.is_number_float()) << text;  // never read back as an integer
    EXPECT_EQ(std::bit_cast<uint64_t>(j.get<double>()), std::bit_cast<uint64_t>(x)) << text;
  }
}

TEST(NumbersTest, NonFiniteDoublesBecomeNull) {
  std::string text;
  AppendJsonDouble(text, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(text, "null");
}

TEST(NumbersTest, Uint64AcceptsOnlyPlainDecimal) {
  EXPECT_EQ(*ParseUint64("0", "seed"), 0u);
  EXPECT_EQ(*ParseUint64("18446744073709551615", "seed"), UINT64_MAX);
  EXPECT_EQ(*ParseUint64("010", "seed"), 10u);  // decimal, not octal
  for (const char* bad : {"", "-1", "+1", " 1", "1 ", "0x10", "1e3", "18446744073709551616"}) {
    const auto parsed = ParseUint64(bad, "seed");
    ASSERT_FALSE(parsed.ok()) << bad;
    EXPECT_EQ(parsed.status().message().rfind("seed ", 0), 0u);
  }
}

TEST(NumbersTest, IntAndDoubleRejectTrailingText) {
  EXPECT_EQ(*ParseInt("-3", "depth"), -3);
  EXPECT_FALSE(ParseInt("3x", "depth").ok());
  EXPECT_FALSE(ParseInt("4294967296", "depth").ok());
  EXPECT_EQ(*ParseDouble("0.65", "roughness"), 0.65);
  EXPECT_EQ(*ParseDouble("1e-3", "roughness"), 1e-3);
  EXPECT_FALSE(ParseDouble("0.65.", "roughness").ok());
  EXPECT_FALSE(ParseDouble("0x1p-1", "roughness").ok());
  EXPECT_FALSE(ParseDouble("", "roughness").ok());
}

TEST(NumbersTest, OneLineCutsLongTextAndFoldsNewlines) {
  EXPECT_EQ(OneLine("a\nb", 10), "a b");
  EXPECT_EQ(OneLine(std::string(1000, 'x'), 10), std::string(10, 'x') + "...");
}

}  // namespace
}  // namespace planet::proto
