#include "engine/scenario/number_list.hpp"

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

std::string message_of(std::string_view text) {
  try {
    parse_polynomial(text, "--den");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(NumberList, ParsesHighestPowerFirst) {
  const Polynomial p = parse_polynomial(" 1, 21,130 ,218,180", "--den");
  EXPECT_EQ(p.highest_first(), (std::vector<double>{1, 21, 130, 218, 180}));
  EXPECT_EQ(parse_number_list("1e-3,-2.5,+4", "--gamma"), (std::vector<double>{1e-3, -2.5, 4}));
}

TEST(NumberList, ErrorsNameTheOptionAndTheEntry) {
  EXPECT_EQ(message_of(""), "--den: empty coefficient list");
  EXPECT_EQ(message_of("1,x,3"), "--den: entry 2 ('x') is not a number");
  EXPECT_EQ(message_of("1,,3"), "--den: entry 2 of '1,,3' is empty");
  EXPECT_EQ(message_of("1,nan"), "--den: entry 2 ('nan') is not finite");
  EXPECT_NE(message_of("0,1,2").find("leading coefficient is zero"), std::string::npos);
  EXPECT_EQ(message_of("1,2abc"), "--den: entry 2 ('2abc') is not a number");
}

TEST(ComplexList, ParsesRealAndComplexEntries) {
  const auto z = parse_complex_list("-1+1j, -1-1j,-9, 2.5j, -j, 1e-3-2e-1i", "--poles");
  ASSERT_EQ(z.size(), 6u);
  EXPECT_EQ(z[0], std::complex<double>(-1, 1));
  EXPECT_EQ(z[1], std::complex<double>(-1, -1));
  EXPECT_EQ(z[2], std::complex<double>(-9, 0));
  EXPECT_EQ(z[3], std::complex<double>(0, 2.5));
  EXPECT_EQ(z[4], std::complex<double>(0, -1));
  EXPECT_EQ(z[5], std::complex<double>(1e-3, -0.2));
}

TEST(ComplexList, RejectsMalformedEntries) {
  for (const char* bad : {"1+", "a+bj", "1+2jj", "--1j"}) {
    EXPECT_THROW(parse_complex_list(bad, "--poles"), InputError) << bad;
  }
  EXPECT_THROW(parse_complex_list("", "--poles"), InputError);
}

}  // namespace
}  // namespace ctrlsweep
