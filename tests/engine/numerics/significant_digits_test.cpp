#include "engine/numerics/significant_digits.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace ctrlsweep {
namespace {

// The reference: std::to_chars(general, P), which C++ defines as printf's %.Pg.
std::string reference(double value, int digits) {
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, digits);
  EXPECT_EQ(error, std::errc{});
  return std::string(buffer, end);
}

std::string fast(double value, int digits) {
  std::string out = "x";  // appended to, not replaced
  append_significant(out, value, digits);
  return out.substr(1);
}

TEST(SignificantDigits, PrintfExamples) {
  EXPECT_EQ(fast(3.8637, 10), "3.8637");
  EXPECT_EQ(fast(1.0, 10), "1");
  EXPECT_EQ(fast(-2.5e-7, 10), "-2.5e-07");
  EXPECT_EQ(fast(14348907.0, 10), "14348907");
  EXPECT_EQ(fast(12345678901.0, 10), "1.23456789e+10");
  EXPECT_EQ(fast(0.0001234, 10), "0.0001234");
  EXPECT_EQ(fast(0.00001234, 10), "1.234e-05");
  EXPECT_EQ(fast(9999999999.6, 10), "1e+10");
  EXPECT_EQ(fast(1e300, 10), "1e+300");
  EXPECT_EQ(fast(0.0, 10), "0");
  EXPECT_EQ(fast(-std::numeric_limits<double>::infinity(), 10), "-inf");
}

TEST(SignificantDigits, AgreesWithToCharsOverEveryDecade) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> exponent(-40.0, 40.0), unit(0.0, 1.0);
  for (int digits : {1, 3, 6, 10, 12, 15}) {
    for (int i = 0; i < 200000; ++i) {
      const double value = (unit(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, exponent(rng));
      ASSERT_EQ(fast(value, digits), reference(value, digits)) << "digits " << digits << ", value " << value;
    }
  }
}

TEST(SignificantDigits, AgreesWithToCharsNearTiesAndPowersOfTen) {
  // Decimal ties at the 10th digit (x.xxxxxxxxx5 times a power of ten), their neighbours
  // one ulp away, powers of ten and the values just below them, integers of 1-17 digits.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> mantissa(1000000000, 9999999999);
  for (int i = 0; i < 100000; ++i) {
    const int decade = static_cast<int>(rng() % 60) - 30;
    const double tie = (static_cast<double>(mantissa(rng)) + 0.5) * std::pow(10.0, decade - 9);
    for (double value : {tie, std::nextafter(tie, 0.0), std::nextafter(tie, 1e300)}) {
      ASSERT_EQ(fast(value, 10), reference(value, 10)) << value;
    }
  }
  for (int decade = -30; decade <= 30; ++decade) {
    const double power = std::pow(10.0, decade);
    for (double value : {power, std::nextafter(power, 0.0), std::nextafter(power, 1e300), 9.9999999995 * power,
                         9.9999999994999 * power, 9.99999999950001 * power}) {
      for (int digits = 1; digits <= 12; ++digits) ASSERT_EQ(fast(value, digits), reference(value, digits)) << value;
    }
  }
  double integer = 1.0;
  for (int length = 1; length <= 17; ++length, integer = integer * 10.0 + 7.0) {
    for (int digits = 1; digits <= 12; ++digits) ASSERT_EQ(fast(integer, digits), reference(integer, digits));
  }
}

}  // namespace
}  // namespace ctrlsweep
