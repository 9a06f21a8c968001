#include <gtest/gtest.h>

#include <random>

#include "estimator/time.hpp"

namespace mrio {
namespace {

TEST(Time, ParsesDecimalSecondsExactly) {
  EXPECT_EQ(parse_seconds("1403636580.838555527"), 1403636580838555527LL);
  EXPECT_EQ(parse_seconds("0.5"), 500000000LL);
  EXPECT_EQ(parse_seconds("12"), 12000000000LL);
  EXPECT_EQ(parse_seconds("-0.25"), -250000000LL);
  EXPECT_EQ(parse_seconds("+3.000000001"), 3000000001LL);
  EXPECT_EQ(parse_seconds(".5"), 500000000LL);
  EXPECT_EQ(parse_seconds("1."), 1000000000LL);
}

TEST(Time, RoundsDigitsBeyondNanoseconds) {
  EXPECT_EQ(parse_seconds("1.0000000004"), 1000000000LL);
  EXPECT_EQ(parse_seconds("1.0000000005"), 1000000001LL);
  EXPECT_EQ(parse_seconds("1.00000000049999"), 1000000000LL);
}

TEST(Time, ParsesExponentForms) {
  EXPECT_EQ(parse_seconds("1.5e3"), 1500000000000LL);
  EXPECT_EQ(parse_seconds("2E-3"), 2000000LL);
}

TEST(Time, RejectsNonNumbers) {
  for (const char* bad : {"", "abc", "1.2.3", "1,5", "nan", "inf", "-", ".", "1e", "1e999", "12345678901.0",
                          // past half of int64's range: two such stamps 9e9 s apart overflowed the interpolation
                          "9000000000.0", "-9000000000", "4611686019"}) {
    EXPECT_FALSE(parse_seconds(bad).has_value()) << bad;
  }
}

TEST(Time, FormatParseRoundTrips) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<TimeNs> dist(-4'000'000'000'000'000'000LL, 4'000'000'000'000'000'000LL);
  for (int i = 0; i < 2000; ++i) {
    const TimeNs t = dist(rng);
    ASSERT_EQ(parse_seconds(format_seconds(t)), t) << format_seconds(t);
  }
  EXPECT_EQ(format_seconds(1500000000), "1.500000000");
  EXPECT_EQ(format_seconds(-1), "-0.000000001");
}

TEST(Time, SecondsConversions) {
  EXPECT_EQ(seconds_to_ns(0.01), 10000000);
  EXPECT_DOUBLE_EQ(ns_to_seconds(2500000000LL), 2.5);
}

}  // namespace
}  // namespace mrio
