#include "engine/frequency_metrics.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace ctrlsweep {
namespace {

FrequencyMetrics metrics_of(const TransferFunction& tf) { return frequency_metrics(tf, tf.poles()); }

TEST(FrequencyMetrics, MagnitudeSquaredPolynomial) {
  // |s^2 + 2 s + 5|^2 at s = jw: (5 - w^2)^2 + 4 w^2 = w^4 - 6 w^2 + 25.
  const Polynomial m = magnitude_squared(Polynomial{5.0, 2.0, 1.0});
  EXPECT_EQ(m.coefficients(), (std::vector<double>{25.0, -6.0, 1.0}));
}

TEST(FrequencyMetrics, FirstOrderBandwidthIsThePole) {
  const FrequencyMetrics m = metrics_of(TransferFunction(Polynomial{7.0}, Polynomial{7.0, 1.0}));
  EXPECT_NEAR(m.bandwidth, 7.0, 1e-9);
  EXPECT_TRUE(m.monotone_magnitude);
  EXPECT_NEAR(m.resonant_peak_db, 0.0, 1e-12);
}

class SecondOrderFrequency : public ::testing::TestWithParam<double> {};

TEST_P(SecondOrderFrequency, MatchesClosedForms) {
  const double zeta = GetParam(), wn = 3.0;
  const FrequencyMetrics m =
      metrics_of(TransferFunction(Polynomial{wn * wn}, Polynomial{wn * wn, 2 * zeta * wn, 1.0}));
  const double z2 = zeta * zeta;
  EXPECT_NEAR(m.bandwidth, wn * std::sqrt(1 - 2 * z2 + std::sqrt(4 * z2 * z2 - 4 * z2 + 2)), 1e-8);
  if (zeta < 1.0 / std::sqrt(2.0)) {
    EXPECT_FALSE(m.monotone_magnitude);
    EXPECT_NEAR(m.resonant_peak_db, -20 * std::log10(2 * zeta * std::sqrt(1 - z2)), 1e-8);
    EXPECT_NEAR(m.resonant_frequency, wn * std::sqrt(1 - 2 * z2), 1e-6);
  } else {
    EXPECT_TRUE(m.monotone_magnitude);
    EXPECT_NEAR(m.resonant_peak_db, 0.0, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Damping, SecondOrderFrequency, ::testing::Values(0.1, 0.3, 0.6, 0.75, 1.2));

TEST(FrequencyMetrics, ExactButterworthIsMonotoneWithUnitBandwidth) {
  std::vector<std::complex<double>> poles;
  for (int k = 0; k < 6; ++k) poles.push_back(std::polar(1.0, std::numbers::pi * (2 * k + 7) / 12.0));
  const FrequencyMetrics m = metrics_of(TransferFunction::all_pole(Polynomial::from_roots(poles)));
  EXPECT_TRUE(m.monotone_magnitude);
  EXPECT_NEAR(m.bandwidth, 1.0, 1e-9);
  EXPECT_NEAR(m.resonant_peak_db, 0.0, 1e-12);
}

TEST(FrequencyMetrics, RoundedButterworthHasATinyBumpFoundByADenseScan) {
  // The paper's 4-digit Butterworth coefficients lift |G| by ~3.5e-7 near w = 0.18.
  const TransferFunction tf = TransferFunction::all_pole(
      Polynomial::from_highest_first({1, 3.8637, 7.4641, 9.1416, 7.4641, 3.8637, 1}));
  double peak = 0.0, where = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double w = std::pow(10.0, -3.0 + 5.0 * i / 200000.0);
    if (std::abs(tf.frequency_response(w)) > peak) {
      peak = std::abs(tf.frequency_response(w));
      where = w;
    }
  }
  const FrequencyMetrics m = metrics_of(tf);
  EXPECT_FALSE(m.monotone_magnitude);
  EXPECT_NEAR(m.resonant_peak_db, 20 * std::log10(peak), 1e-3 * 20 * std::log10(peak));
  EXPECT_NEAR(m.resonant_frequency, where, 1e-3);
  EXPECT_NEAR(m.bandwidth, 1.0, 1e-4);
}

}  // namespace
}  // namespace ctrlsweep
