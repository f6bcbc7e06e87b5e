#include "engine/models/transfer_function.hpp"

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

using C = std::complex<double>;

TEST(TransferFunction, EvaluatesExampleOnePlantAtTheDesignFrequency) {
  // DIDF Example 1: G = 100/(s + 100), G(j100) = 0.5 - 0.5j.
  const TransferFunction g(Polynomial{100.0}, Polynomial{100.0, 1.0});
  const C value = g.frequency_response(100.0);
  EXPECT_NEAR(value.real(), 0.5, 1e-15);
  EXPECT_NEAR(value.imag(), -0.5, 1e-15);
  EXPECT_DOUBLE_EQ(g.dc_gain(), 1.0);
  EXPECT_TRUE(g.is_strictly_proper());
}

TEST(TransferFunction, FeedbackGivesTheClosedLoop) {
  // G = 100/(s+100), K = 1: G/(1+G) = 100/(s+200); |.|(j100) = |100/(200+100j)| = 0.4472.
  const TransferFunction g(Polynomial{100.0}, Polynomial{100.0, 1.0});
  const TransferFunction one(Polynomial{1.0}, Polynomial{1.0});
  const TransferFunction loop = g.feedback(one);
  EXPECT_EQ(loop.denominator().coefficients(), (std::vector<double>{200.0, 1.0}));
  EXPECT_NEAR(std::abs(loop.frequency_response(100.0)), 1.0 / std::sqrt(5.0), 1e-15);
}

TEST(TransferFunction, PropernessAndErrors) {
  EXPECT_FALSE(TransferFunction(Polynomial{0.0, 0.0, 1.0}, Polynomial{1.0, 1.0}).is_proper());
  EXPECT_THROW(TransferFunction(Polynomial{1.0}, Polynomial{0.0}), InputError);
  const TransferFunction all_pole = TransferFunction::all_pole(Polynomial{4.0, 2.0, 1.0});
  EXPECT_DOUBLE_EQ(all_pole.dc_gain(), 1.0);
}

}  // namespace
}  // namespace ctrlsweep
