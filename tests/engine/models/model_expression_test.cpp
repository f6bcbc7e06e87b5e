#include "engine/models/model_expression.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

using Map = std::map<std::string, double, std::less<>>;

ModelExpression::Values values_of(const Map& map) {
  return [map](std::string_view name) {
    const auto it = map.find(name);
    if (it == map.end()) throw std::out_of_range("no value for " + std::string(name));
    return it->second;
  };
}

TransferFunction tf_of(std::string_view text, const Map& map = {}) {
  return ModelExpression::parse(text, "plant").transfer_function(values_of(map));
}

// The message of the InputError that parsing or evaluating `text` throws ("" if none).
std::string error_of(std::string_view text, const Map& map = {}) {
  try {
    tf_of(text, map);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

std::string message(std::string_view text, int position, std::string_view reason) {
  return "plant \"" + std::string(text) + "\": position " + std::to_string(position) + ": " + std::string(reason);
}

void expect_error(std::string_view text, int position, std::string_view reason, const Map& map = {}) {
  EXPECT_EQ(error_of(text, map), message(text, position, reason)) << "text: " << text;
}

// Bit-for-bit equality of the coefficients (== would let 0 and -0 agree, and report
// nothing about the last bits in its message).
void expect_bits(const Polynomial& p, const std::vector<double>& expected) {
  ASSERT_EQ(p.coefficients().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(p.coefficient(static_cast<int>(i))), std::bit_cast<std::uint64_t>(expected[i]))
        << "coefficient " << i << ": " << p.coefficient(static_cast<int>(i)) << " != " << expected[i];
  }
}

void expect_near(const Polynomial& p, const std::vector<double>& expected, double relative) {
  ASSERT_EQ(p.coefficients().size(), expected.size());
  double scale = 0.0;
  for (const double e : expected) scale = std::max(scale, std::abs(e));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(p.coefficient(static_cast<int>(i)), expected[i], relative * scale) << "coefficient " << i;
  }
}

// --- The rational form: exact arithmetic where it is promised -------------------------

TEST(ModelExpression, LeadLagIsExactBitForBit) {
  const ModelExpression lead = ModelExpression::parse("kc*(s+3.5)/(s+2.5)", "controller");
  EXPECT_EQ(lead.form(), ModelExpression::Form::kRational);
  for (const double kc : {2.7, 1.0 / 3.0, 0.1 + 0.2, -7.25}) {
    const TransferFunction g = lead.transfer_function(values_of({{"kc", kc}}));
    expect_bits(g.numerator(), {3.5 * kc, kc});
    expect_bits(g.denominator(), {2.5, 1.0});
  }
}

TEST(ModelExpression, ThirdOrderPlantIsExact) {
  const TransferFunction g = tf_of("50/(s*(s^2+15*s+50))");
  expect_bits(g.numerator(), {50.0});
  expect_bits(g.denominator(), {0.0, 50.0, 15.0, 1.0});
}

TEST(ModelExpression, SumWithEqualDenominatorsKeepsIt) {
  // s + 100: both denominators are 1, so the sum's is 1 (not 1 * 1 computed).
  const TransferFunction sum = tf_of("s + 100");
  expect_bits(sum.numerator(), {100.0, 1.0});
  expect_bits(sum.denominator(), {1.0});
  const TransferFunction g = tf_of("100/(s+100)");
  expect_bits(g.numerator(), {100.0});
  expect_bits(g.denominator(), {100.0, 1.0});
  // 1/(s+1) + 2/(s+1): the same denominator, (1 + 2)/(s + 1).
  const TransferFunction same = tf_of("1/(s+1) + 2/(s+1)");
  expect_bits(same.numerator(), {3.0});
  expect_bits(same.denominator(), {1.0, 1.0});
  // Different denominators: (1 (s+2) + 1 (s+1)) / ((s+1)(s+2)).
  const TransferFunction different = tf_of("1/(s+1) + 1/(s+2)");
  expect_bits(different.numerator(), {3.0, 2.0});
  expect_bits(different.denominator(), {2.0, 3.0, 1.0});
}

TEST(ModelExpression, ProductsWithAnExactOneAddNoRounding) {
  // Values whose products with anything but 1 round: a multiplication by the constant
  // polynomial 1 (numerator of a number, denominator of s) must leave them bit for bit.
  const double a = 0.1 + 0.2, b = 1.0 / 3.0;
  const TransferFunction g = tf_of("1*(a*s + b)/1*1", {{"a", a}, {"b", b}});
  expect_bits(g.numerator(), {b, a});
  expect_bits(g.denominator(), {1.0});
  const TransferFunction h = tf_of("(s + b)*(s + a)", {{"a", a}, {"b", b}});
  expect_bits(h.numerator(), {b * a, b + a, 1.0});
  expect_bits(h.denominator(), {1.0});
}

TEST(ModelExpression, SubexpressionsWithoutParametersFoldedAtParsingGiveTheSameBits) {
  // (s+0.1)^3 and the denominator carry no parameter, so parsing computes them once; with
  // `one` (= 1) inside, nothing can be folded and every product is redone at evaluation.
  // Products with an exact 1 are exact, so the two must agree bit for bit.
  const std::string folded = "kp*(s+0.1)^3/((s+1/3)*(s^2+0.7*s+0.3)^2) - 0.2/(s+0.9)";
  const std::string unfolded = "kp*(one*s+0.1)^3/((one*s+1/3)*((one*s)^2+0.7*s*one+0.3)^2) - 0.2/(one*s+0.9)";
  for (const double kp : {1.0, 0.1 + 0.2, 1.0 / 7.0, -3e5}) {
    const TransferFunction a = tf_of(folded, {{"kp", kp}});
    const TransferFunction b = tf_of(unfolded, {{"kp", kp}, {"one", 1.0}});
    expect_bits(a.numerator(), b.numerator().coefficients());
    expect_bits(a.denominator(), b.denominator().coefficients());
  }
  // A subexpression without parameters whose evaluation fails is not folded: parsing
  // succeeds, and every evaluation fails with the position and reason as before.
  const ModelExpression bad = ModelExpression::parse("kp/(s-s)", "plant");
  EXPECT_EQ(error_of("kp/(s-s)", {{"kp", 2.0}}),
            message("kp/(s-s)", 3, "division by zero: the divisor evaluates to the zero polynomial"));
  EXPECT_THROW(bad.transfer_function(values_of({{"kp", 1.0}})), InputError);
}

TEST(ModelExpression, NoCancellationOfCommonFactors) {
  // (s+1)/(s+1) stays degree 1 over degree 1, as MATLAB's tf arithmetic leaves it: a hidden
  // cancelled mode matters in a feedback loop.
  const TransferFunction g = tf_of("(s+1)/(s+1)");
  expect_bits(g.numerator(), {1.0, 1.0});
  expect_bits(g.denominator(), {1.0, 1.0});
  const TransferFunction h = tf_of("(s+1)^2/(s+1) * 1/(s+1)");
  expect_bits(h.numerator(), {1.0, 2.0, 1.0});
  expect_bits(h.denominator(), {1.0, 2.0, 1.0});
}

TEST(ModelExpression, SecondOrderSystemAndWhitespace) {
  const Map v{{"wn", 3.0}, {"zeta", 0.5}};
  const TransferFunction g = tf_of("wn^2/(s^2 + 2*zeta*wn*s + wn^2)", v);
  expect_bits(g.numerator(), {9.0});
  expect_bits(g.denominator(), {9.0, 3.0, 1.0});
  // Spaces and tabs anywhere between tokens change nothing, bit for bit, also at values
  // whose products round.
  const Map w{{"wn", 2.3}, {"zeta", 0.7071}};
  const TransferFunction dense = tf_of("wn^2/(s^2+2*zeta*wn*s+wn^2)", w);
  for (const char* text : {"wn^2/(s^2 + 2*zeta*wn*s + wn^2)", " \t wn ^ 2 / ( s ^2+2 * zeta *wn* s +wn^ 2 )\t ",
                           "wn^2 /(s^2+ 2*zeta*wn*s+wn^2)  "}) {
    const TransferFunction spaced = tf_of(text, w);
    expect_bits(spaced.numerator(), dense.numerator().coefficients());
    expect_bits(spaced.denominator(), dense.denominator().coefficients());
  }
}

TEST(ModelExpression, PrecedenceAndAssociativity) {
  expect_bits(tf_of("1+2*s^2").numerator(), {1.0, 0.0, 2.0});
  EXPECT_EQ(tf_of("-s^2").numerator().coefficients(), (std::vector<double>{0.0, 0.0, -1.0}));
  EXPECT_EQ(tf_of("(-s)^2").numerator().coefficients(), (std::vector<double>{0.0, 0.0, 1.0}));
  const auto number = [](std::string_view text) {
    const TransferFunction g = tf_of(text);
    EXPECT_EQ(g.denominator().coefficients(), std::vector<double>{1.0}) << text;
    return g.numerator().coefficient(0);
  };
  EXPECT_EQ(number("2^-1"), 0.5);
  EXPECT_EQ(number("-2^2"), -4.0);      // unary minus binds looser than ^
  EXPECT_EQ(number("2^3^2"), 64.0);     // left-associative, as MATLAB: (2^3)^2
  EXPECT_EQ(number("2^-1^2"), 0.25);    // (2^-1)^2
  EXPECT_EQ(number("2*3^2"), 18.0);
  EXPECT_EQ(number("1-2-3"), -4.0);     // left-associative
  EXPECT_EQ(number("8/4/2"), 1.0);
  EXPECT_EQ(number("(1+2)*3"), 9.0);
  EXPECT_EQ(number("2*-3"), -6.0);
  EXPECT_EQ(number("--2 + +1"), 3.0);
  EXPECT_EQ(number("2^0"), 1.0);
  // Numbers without s are doubles, as in MATLAB: 1/2*s is 0.5 s over 1.
  const TransferFunction half = tf_of("1/2*s");
  expect_bits(half.numerator(), {0.0, 0.5});
  expect_bits(half.denominator(), {1.0});
  // Negative powers of s-expressions swap numerator and denominator.
  const TransferFunction inverse = tf_of("(s+1)^-1");
  expect_bits(inverse.numerator(), {1.0});
  expect_bits(inverse.denominator(), {1.0, 1.0});
  const TransferFunction integrator = tf_of("s^-1");
  expect_bits(integrator.numerator(), {1.0});
  expect_bits(integrator.denominator(), {0.0, 1.0});
  const TransferFunction one = tf_of("(s+1)^0");
  expect_bits(one.numerator(), {1.0});
  expect_bits(one.denominator(), {1.0});
}

TEST(ModelExpression, PowersOfBinomials) {
  expect_bits(tf_of("(s+1)^3").numerator(), {1.0, 3.0, 3.0, 1.0});
  expect_bits(tf_of("(s+2)^4").numerator(), {16.0, 32.0, 24.0, 8.0, 1.0});
  expect_bits(tf_of("(s-1)^5").numerator(), {-1.0, 5.0, -10.0, 10.0, -5.0, 1.0});
  // s/w is s over the constant w (rational / number keeps the divisor in the
  // denominator), so 1/(s/w + 1)^2 = 16/(s^2 + 8 s + 16), not 1/(s^2/16 + s/2 + 1).
  const TransferFunction g = tf_of("1/(s/w + 1)^2", {{"w", 4.0}});
  expect_bits(g.numerator(), {16.0});
  expect_bits(g.denominator(), {16.0, 8.0, 1.0});
  EXPECT_EQ(tf_of("s^64").numerator().degree(), 64);
}

TEST(ModelExpression, NumbersAndPi) {
  const auto number = [](std::string_view text) { return tf_of(text).numerator().coefficient(0); };
  EXPECT_EQ(number("0.5"), 0.5);
  EXPECT_EQ(number(".5"), 0.5);
  EXPECT_EQ(number("1e-3"), 1e-3);
  EXPECT_EQ(number("2.5E+1"), 25.0);
  EXPECT_EQ(number("007"), 7.0);
  EXPECT_EQ(number("pi"), std::numbers::pi);
  const TransferFunction g = tf_of("2*pi*f/(s + 2*pi*f)", {{"f", 1.0}});
  expect_bits(g.numerator(), {2.0 * std::numbers::pi});
  expect_bits(g.denominator(), {2.0 * std::numbers::pi, 1.0});
}

TEST(ModelExpression, NamesInOrderOfFirstUseWithPositions) {
  const ModelExpression e = ModelExpression::parse("b*a/(s + a*c) + pi*b*j_1", "plant");
  // s and pi are not parameters; j_1 is a name (only a bare j is the imaginary unit).
  const std::vector<NameUse> expected{{"b", 1}, {"a", 3}, {"c", 12}, {"j_1", 22}};
  EXPECT_EQ(e.names(), expected);
  // ss and zpk are ordinary names where no call follows.
  const ModelExpression f = ModelExpression::parse("ss*s + zpk", "plant");
  EXPECT_EQ(f.names(), (std::vector<NameUse>{{"ss", 1}, {"zpk", 8}}));
  EXPECT_TRUE(ModelExpression::parse("(s+1)/(s+2)", "plant").names().empty());
}

TEST(ModelExpression, OneParseEvaluatesAtManyValueSets) {
  const ModelExpression e = ModelExpression::parse("k/(s^2 + 2*z*w*s + w^2)", "plant");
  int calls = 0;
  for (const double k : {1.0, 2.5, -3.0}) {
    for (const double w : {0.5, 10.0}) {
      const Map map{{"k", k}, {"z", 0.25}, {"w", w}};
      const auto lookup = values_of(map);
      const TransferFunction g = e.transfer_function([&](std::string_view name) {
        ++calls;
        return lookup(name);
      });
      expect_bits(g.numerator(), {k});
      expect_bits(g.denominator(), {w * w, 2.0 * 0.25 * w, 1.0});
    }
  }
  EXPECT_EQ(calls, 6 * 3);  // once per name per evaluation
}

TEST(ModelExpression, StateSpaceOfARationalIsTheControllableCanonicalForm) {
  const ModelExpression e = ModelExpression::parse("1/(s^2+3*s+2)", "plant");
  const StateSpace model = e.state_space(values_of({}));
  EXPECT_EQ(model.a(), (Eigen::MatrixXd(2, 2) << 0, 1, -2, -3).finished());
  EXPECT_EQ(model.b(), (Eigen::MatrixXd(2, 1) << 0, 1).finished());
  EXPECT_EQ(model.c(), (Eigen::MatrixXd(1, 2) << 1, 0).finished());
  EXPECT_EQ(model.d()(0, 0), 0.0);
  // Improper: a transfer function, but no realization.
  const ModelExpression improper = ModelExpression::parse("s^2/(s+1)", "plant");
  EXPECT_FALSE(improper.transfer_function(values_of({})).is_proper());
  try {
    improper.state_space(values_of({}));
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "plant \"s^2/(s+1)\": position 1: improper: numerator degree 2 > denominator degree 1");
  }
}

// --- zpk ------------------------------------------------------------------------------

TEST(ModelExpression, ZpkExamples) {
  const ModelExpression e = ModelExpression::parse("zpk([-1], [-2, -3+4j, -3-4j], 10)", "plant");
  EXPECT_EQ(e.form(), ModelExpression::Form::kZpk);
  const TransferFunction g = e.transfer_function(values_of({}));
  expect_bits(g.numerator(), {10.0, 10.0});
  expect_bits(g.denominator(), {50.0, 37.0, 8.0, 1.0});

  const TransferFunction h = tf_of("zpk([], [0, -1], k)", {{"k", 5.0}});
  expect_bits(h.numerator(), {5.0});
  expect_bits(h.denominator(), {0.0, 1.0, 1.0});

  // Parameters, the bare j, 1.5i, a conjugate listed first, an empty list, spacing.
  const ModelExpression p = ModelExpression::parse("zpk( [ -a ] , [-b + w*j, -b - w*j], k )", "plant");
  EXPECT_EQ(p.names(), (std::vector<NameUse>{{"a", 9}, {"b", 17}, {"w", 21}, {"k", 37}}));
  const TransferFunction q = p.transfer_function(values_of({{"a", 1.0}, {"b", 2.0}, {"w", 3.0}, {"k", 4.0}}));
  expect_bits(q.numerator(), {4.0, 4.0});
  expect_bits(q.denominator(), {13.0, 4.0, 1.0});
  expect_bits(tf_of("zpk([], [-1.5i, 1.5i], 1)").denominator(), {2.25, 0.0, 1.0});
  const TransferFunction constant = tf_of("zpk([], [], 2)");
  expect_bits(constant.numerator(), {2.0});
  expect_bits(constant.denominator(), {1.0});
  // A partner within 1e-12 of the entry's magnitude is taken as its exact conjugate.
  expect_bits(tf_of("zpk([], [-3+4j, -3-4.000000000001j], 1)").denominator(), {25.0, 6.0, 1.0});
}

TEST(ModelExpression, ZpkConjugatePairsAreChecked) {
  expect_error("zpk([], [-3+4j], 1)", 10, "the zpk pole -3+4j (entry 1) has no complex-conjugate partner "
                                         "(within 1e-12 of its magnitude)");
  expect_error("zpk([-1, 2j, -2j, 1+j], [-5], 1)", 19, "the zpk zero 1+1j (entry 4) has no complex-conjugate "
                                                      "partner (within 1e-12 of its magnitude)");
  expect_error("zpk([], [-3+4j, -3-4.00001j], 1)", 10, "the zpk pole -3+4j (entry 1) has no complex-conjugate "
                                                     "partner (within 1e-12 of its magnitude)");
  // Two entries cannot share one partner.
  expect_error("zpk([], [-1+j, -1-j, -1+j], 1)", 22, "the zpk pole -1+1j (entry 3) has no complex-conjugate "
                                                    "partner (within 1e-12 of its magnitude)");
  // Parameters that make a pair unequal are found at evaluation.
  expect_error("zpk([], [-1+w*j, -1-v*j], 1)", 10,
               "the zpk pole -1+2j (entry 1) has no complex-conjugate partner (within 1e-12 of its magnitude)",
               {{"w", 2.0}, {"v", 3.0}});
}

TEST(ModelExpression, ZpkSyntaxErrors) {
  expect_error("zpk([-s], [-1], 1)", 7, "the Laplace variable s cannot appear in zpk zeros");
  expect_error("zpk([-1], [s], 1)", 12, "the Laplace variable s cannot appear in zpk poles");
  expect_error("zpk([-1], [-2], s)", 17, "the Laplace variable s cannot appear in the zpk gain");
  expect_error("zpk([-1], [-2], 2j)", 17, "the imaginary number '2j' is allowed only in zpk zero and pole lists");
  expect_error("zpk([-1], [-2])", 15, "too few arguments: zpk(ZEROS, POLES, GAIN)");
  expect_error("zpk([-1], [-2], 1, 2)", 18, "too many arguments: zpk(ZEROS, POLES, GAIN)");
  expect_error("zpk(-1, [-2], 1)", 5, "expected '[': zpk zeros are a bracketed list such as [-1, -2] or []");
  expect_error("zpk([-1; -2], [-3], 1)", 8, "unexpected ';': separate zpk entries with ','");
  expect_error("zpk([-1 2], [], 1)", 9, "missing operator or ',': write 1, 2 for two entries or 1*2 for a product");
  expect_error("zpk([-1], [-2], 1) + 1", 20,
               "unexpected '+' after zpk(...), which must be the whole expression");
  expect_error("2*zpk([-1], [-2], 1)", 3, "zpk(...) must be the whole expression");
  expect_error("zpk([-1], [-2], 1", 18, "unbalanced parenthesis: the '(' at position 4 is not closed");
  expect_error("zpk([-1, [-2], 1)", 10, "unexpected '[': expected a number, a name or '('");
  expect_error("zpk([-1", 8, "unbalanced bracket: the '[' at position 5 is not closed");
  std::string many = "zpk([0";
  for (int i = 0; i < 100; ++i) many += ",0";
  many += "], [], 1)";
  expect_error(many, 5, "101 zpk zeros: at most 100 (the degree is limited to 100)");
}

TEST(ModelExpression, StateSpaceOfAZpkIsTheControllableCanonicalForm) {
  const ModelExpression e = ModelExpression::parse("zpk([], [-1, -2], 2)", "plant");
  const StateSpace model = e.state_space(values_of({}));
  EXPECT_EQ(model.a(), (Eigen::MatrixXd(2, 2) << 0, 1, -2, -3).finished());
  EXPECT_EQ(model.b(), (Eigen::MatrixXd(2, 1) << 0, 1).finished());
  EXPECT_EQ(model.c(), (Eigen::MatrixXd(1, 2) << 2, 0).finished());
  EXPECT_EQ(model.d()(0, 0), 0.0);
  const ModelExpression improper = ModelExpression::parse("zpk([-1, -2], [-3], 1)", "plant");
  try {
    improper.state_space(values_of({}));
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "plant \"zpk([-1, -2], [-3], 1)\": position 1: improper: numerator degree 2 > denominator degree 1");
  }
}

// --- ss -------------------------------------------------------------------------------

TEST(ModelExpression, StateSpaceHandExamples) {
  const ModelExpression e = ModelExpression::parse("ss([0, 1; -2, -3], [0; 1], [1, 0], 0)", "plant");
  EXPECT_EQ(e.form(), ModelExpression::Form::kStateSpace);
  const TransferFunction g = e.transfer_function(values_of({}));
  expect_bits(g.numerator(), {1.0});
  expect_bits(g.denominator(), {2.0, 3.0, 1.0});
  const StateSpace model = e.state_space(values_of({}));
  EXPECT_EQ(model.a(), (Eigen::MatrixXd(2, 2) << 0, 1, -2, -3).finished());
  EXPECT_EQ(model.b(), (Eigen::MatrixXd(2, 1) << 0, 1).finished());
  EXPECT_EQ(model.c(), (Eigen::MatrixXd(1, 2) << 1, 0).finished());
  EXPECT_EQ(model.d(), (Eigen::MatrixXd(1, 1) << 0).finished());

  // C (sI - A)^{-1} B = (s + 3)/(s^2 + 3s + 2); + 2 gives (2s^2 + 7s + 7)/(s^2 + 3s + 2).
  const TransferFunction h = tf_of("ss([0, 1; -2, -3], [0; 1], [3, 1], 2)");
  expect_near(h.numerator(), {7.0, 7.0, 2.0}, 1e-15);
  expect_bits(h.denominator(), {2.0, 3.0, 1.0});

  // The controllable canonical form (lower Hessenberg) is exact.
  const TransferFunction c = tf_of("ss([0, 1, 0; 0, 0, 1; -6, -11, -6], [0; 0; 1], [1, 0, 0], 0)");
  expect_bits(c.numerator(), {1.0});
  expect_bits(c.denominator(), {6.0, 11.0, 6.0, 1.0});

  // Scalars without brackets, parameters: 12/(s + 2).
  const TransferFunction first = tf_of("ss(-a, b, c, d)", {{"a", 2.0}, {"b", 3.0}, {"c", 4.0}, {"d", 0.0}});
  expect_near(first.numerator(), {12.0}, 1e-15);
  expect_bits(first.denominator(), {2.0, 1.0});
}

TEST(ModelExpression, StateSpaceOfAFullMatrix) {
  // A is neither upper nor lower Hessenberg (reduced first). det(sI - A) =
  // s^3 - 16 s^2 - 12 s + 3 (trace 16, principal 2x2 minors -3, -11, 2, det -3); with
  // B = C^T = e1 the numerator is the minor det(sI - A_{23,23}) = s^2 - 15 s + 2.
  const std::string a = "[1, 2, 3; 4, 5, 6; 7, 8, 10]";
  const TransferFunction g = tf_of("ss(" + a + ", [1; 0; 0], [1, 0, 0], 0)");
  expect_near(g.denominator(), {3.0, -12.0, -16.0, 1.0}, 1e-14);
  expect_near(g.numerator(), {2.0, -15.0, 1.0}, 1e-14);
  // B = [1; 1; 0], C = [1, -1, 0]: CB = 0, so the relative degree is 2; CAB = -6 and
  // C (A^2 - 16 A - 12 I) B = -81 + 96 = 15: the numerator is -6 s + 15, its s^2 term
  // exactly zero (the difference of the two determinants leaves rounding noise there).
  const TransferFunction h = tf_of("ss(" + a + ", [1; 1; 0], [1, -1, 0], 0)");
  EXPECT_EQ(h.numerator().degree(), 1);
  expect_near(h.numerator(), {15.0, -6.0}, 1e-14);
  EXPECT_TRUE(h.is_strictly_proper());
}

TEST(ModelExpression, StateSpaceKeepsATinyInputOutputCoupling) {
  // BC = 1e-20 against A of order one: without scaling B and C, A - BC would round to A
  // and the numerator would vanish.
  const TransferFunction g = tf_of("ss([0, 1; -2, -3], [0; 1e-20], [1, 0], 0)");
  ASSERT_EQ(g.numerator().coefficients().size(), 1u);
  EXPECT_NEAR(g.numerator().coefficient(0), 1e-20, 1e-34);
  const TransferFunction h = tf_of("ss([0, 1; -2, -3], [0; 1e20], [1e5, 0], 0)");
  ASSERT_EQ(h.numerator().coefficients().size(), 1u);
  EXPECT_NEAR(h.numerator().coefficient(0), 1e25, 1e11);
}

TEST(ModelExpression, StateSpaceErrors) {
  expect_error("ss([0, 1; -2], [0; 1], [1, 0], 0)", 11, "ragged rows in A: row 2 has 1 entry, row 1 has 2");
  expect_error("ss([0, 1], [0; 1], [1, 0], 0)", 4, "A is 1x2; it must be square");
  expect_error("ss([], [], [], 0)", 4, "A is empty; it must be n x n with n >= 1");
  expect_error("ss([0, 1; -2, -3], [0, 1], [1, 0], 0)", 20,
               "B is 1x2; with A 2x2 it must be 2x1 (single input)");
  expect_error("ss([0, 1; -2, -3], [0; 1], [1; 0], 0)", 28,
               "C is 2x1; with A 2x2 it must be 1x2 (single output)");
  expect_error("ss([0, 1; -2, -3], [0; 1], [1, 0], [0, 0])", 36,
               "D is 1x2; it must be 1x1 (single input, single output)");
  expect_error("ss([s], [1], [1], 0)", 5, "the Laplace variable s cannot appear in the ss matrix A");
  expect_error("ss([1], [1], [1], s)", 19, "the Laplace variable s cannot appear in the ss matrix D");
  expect_error("ss([1j], [1], [1], 0)", 5, "the imaginary number '1j' is allowed only in zpk zero and pole lists");
  expect_error("ss([1], [1], [1])", 17, "too few arguments: ss(A, B, C, D)");
  expect_error("ss([0 1; -2 -3], [0; 1], [1, 0], 0)", 7,
               "missing operator or ',': write 0, 1 for two entries or 0*1 for a product");
  expect_error("ss(1, 1, 1 2, 0)", 12, "missing operator: write 1*2");
  expect_error("ss([0, 1; -2, -3", 17, "unbalanced bracket: the '[' at position 4 is not closed");
  expect_error("ss([1], [1], [1], 0) * 2", 22, "unexpected '*' after ss(...), which must be the whole expression");
}

// --- Syntax errors: every kind, its position and reason -------------------------------

TEST(ModelExpression, SyntaxErrorMessages) {
  expect_error("k/(s+a", 7, "unbalanced parenthesis: the '(' at position 3 is not closed");
  expect_error("s+1)", 4, "unbalanced parenthesis: ')' has no matching '('");
  expect_error("k#s", 2, "unexpected character '#'");
  expect_error("s+", 3, "unexpected end of the text: expected a number, a name or '('");
  expect_error("s+*2", 3, "unexpected '*': expected a number, a name or '('");
  expect_error("()", 2, "unexpected ')': expected a number, a name or '('");
  expect_error("s+[1]", 3, "unexpected '[': expected a number, a name or '('");
  expect_error("1, 2", 2, "unexpected ','");
  expect_error("2s", 2, "missing operator: write 2*s");
  expect_error("2 s", 3, "missing operator: write 2*s");
  expect_error("(s+1)(s+2)", 6, "missing operator: write (...)*(...)");
  expect_error("k(s+1)", 2, "missing operator: write k*(...)");
  expect_error("2e", 2, "missing operator: write 2*e");
  expect_error("s^n", 3, "the exponent must be an integer literal (e.g. s^2, s^-1)");
  expect_error("s^2.5", 3, "the exponent must be an integer literal (e.g. s^2, s^-1)");
  expect_error("s^(2)", 3, "the exponent must be an integer literal (e.g. s^2, s^-1)");
  expect_error("s^--1", 4, "the exponent must be an integer literal (e.g. s^2, s^-1)");
  expect_error("s^65", 3, "exponent magnitude above 64");
  expect_error("s^-65", 3, "exponent magnitude above 64");
  expect_error("s^99999999999999999999999", 3, "exponent magnitude above 64");
  expect_error("s^65", 3, "exponent magnitude above 64");
  expect_error("s^2^60", 4, "degree above 100 (degree 102)");  // (s^2)^60, refused as it grows
  expect_error("s+2j", 3, "the imaginary number '2j' is allowed only in zpk zero and pole lists");
  expect_error("s*j", 3, "the imaginary number 'j' is allowed only in zpk zero and pole lists");
  expect_error("2*\xCF\x80", 3, "unexpected character '\xCF\x80' (only ASCII characters are allowed)");
  expect_error("s\n+1", 2, "unexpected character U+000A");
  expect_error("1e400*s", 1, "the number '1e400' is outside the range of double");
  expect_error("", 1, "empty expression");
  expect_error(" \t ", 1, "empty expression");
  expect_error("(s+1]", 5, "unbalanced parenthesis: the '(' at position 1 is not closed before ']'");
}

TEST(ModelExpression, LimitsOnLengthAndNesting) {
  // 100 levels of parentheses and of unary minus are fine; 101 are not.
  const auto nested = [](int depth) { return std::string(depth, '(') + "s" + std::string(depth, ')'); };
  EXPECT_EQ(tf_of(nested(100)).numerator().degree(), 1);
  expect_error(nested(101), 101, "nesting deeper than 100 levels");
  EXPECT_EQ(tf_of(std::string(100, '-') + "s").numerator().coefficient(1), 1.0);
  expect_error(std::string(101, '-') + "s", 101, "nesting deeper than 100 levels");
  // Deep within the length limit: refused at level 101 without deeper recursion.
  // (Texts above 256 characters are quoted by their first 100.)
  const std::string deep = std::string(4000, '(') + "s";
  EXPECT_EQ(error_of(deep), "plant \"" + std::string(100, '(') + "...\" (4001 characters): position 101: nesting deeper "
                            "than 100 levels");
  // 100,000 levels: refused for the length, the message quoting only the beginning.
  const std::string huge = std::string(100000, '(') + "s" + std::string(100000, ')');
  EXPECT_EQ(error_of(huge), "plant \"" + std::string(100, '(') + "...\" (200001 characters): position 4097: the text is "
                            "longer than 4096 characters");
  // 4096 characters are allowed (2048 ones summed), and the long sum is evaluated without
  // recursion.
  std::string sum = "1";
  while (sum.size() + 2 <= 4096) sum += "+1";
  ASSERT_EQ(sum.size(), 4095u);
  sum += " ";
  EXPECT_EQ(tf_of(sum).numerator().coefficient(0), 2048.0);
  sum += "x";
  EXPECT_EQ(error_of(sum), "plant \"" + sum.substr(0, 100) + "...\" (4097 characters): position 4097: the text is "
                           "longer than 4096 characters");
}

// --- Evaluation errors ----------------------------------------------------------------

TEST(ModelExpression, EvaluationErrorMessages) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_error("k/(s+a)", 6, "parameter 'a' is nan; it must be finite", {{"k", 1.0}, {"a", nan}});
  expect_error("k/(s+a)", 1, "parameter 'k' is -inf; it must be finite", {{"k", -inf}, {"a", 1.0}});
  expect_error("zpk([-a], [-1], 1)", 7, "parameter 'a' is inf; it must be finite", {{"a", inf}});
  expect_error("1/(a-a)", 2, "division by zero: the divisor evaluates to 0", {{"a", 2.0}});
  expect_error("s/(a-a)", 2, "division by zero: the divisor evaluates to 0", {{"a", 2.0}});
  expect_error("1/(s-s)", 2, "division by zero: the divisor evaluates to the zero polynomial");
  expect_error("(s-s)^-1", 6,
               "division by zero: a negative power of an expression that evaluates to the zero polynomial");
  expect_error("(a-a)^-2*s", 6, "division by zero: a negative power of an expression that evaluates to 0",
               {{"a", 1.0}});
  expect_error("zpk([1/(a-1)], [], 1)", 7, "division by zero: the divisor evaluates to 0", {{"a", 1.0}});
  expect_error("ss([1/(a-1)], [1], [1], 0)", 6, "division by zero: the divisor evaluates to 0", {{"a", 1.0}});
  expect_error("k*k*s", 2, "overflow: the value is not finite", {{"k", 1e200}});
  expect_error("1e200*s*1e200", 8, "overflow: a coefficient is not finite");
  expect_error("s^60*s^60", 5, "degree above 100 (degree 120)");
  expect_error("(s^50)^3", 7, "degree above 100 (degree 150)");
  expect_error("1/(1e-200*s)/(1e-200*s)", 13, "zero denominator: its coefficients underflow to 0");
  expect_error("ss([1e200, 1; 1, 1e200], [1; 0], [1, 0], 0)", 1,
               "overflow: a coefficient of the transfer function is not finite");
}

TEST(ModelExpression, UnknownNamesAreTheCallersAndUseTheSameFormat) {
  const ModelExpression e = ModelExpression::parse("kp2*(s+1)", "controller");
  // The callback's own exception passes through.
  EXPECT_THROW(e.transfer_function(values_of({{"kp", 1.0}})), std::out_of_range);
  EXPECT_EQ(e.message_at(e.names()[0].position, "unknown parameter 'kp2'; did you mean 'kp'?"),
            "controller \"kp2*(s+1)\": position 1: unknown parameter 'kp2'; did you mean 'kp'?");
  EXPECT_EQ(e.label(), "controller");
  EXPECT_EQ(e.text(), "kp2*(s+1)");
}

}  // namespace
}  // namespace ctrlsweep
