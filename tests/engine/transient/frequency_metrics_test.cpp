#include "engine/transient/frequency_metrics.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/catalog/transient_scenario.hpp"
#include "engine/design/cra.hpp"
#include "engine/design/k_scaling.hpp"

namespace ctrlsweep {
namespace {

FrequencyMetrics metrics_of(const TransferFunction& tf) { return frequency_metrics(tf); }

// 10^(3/10): the power ratio of 3 dB, from the definition rather than the engine's constant.
const double kPower3Db = std::pow(10.0, 0.3);

TEST(FrequencyMetrics, DefaultLevelIsExactlyMinus3Db) {
  EXPECT_DOUBLE_EQ(FrequencyMetricsOptions{}.bandwidth_level, 1.0 / kPower3Db);
  EXPECT_DOUBLE_EQ(10.0 * std::log10(FrequencyMetricsOptions{}.bandwidth_level), -3.0);
}

TEST(FrequencyMetrics, FirstOrderBandwidthAtMinus3Db) {
  // a^2 / (a^2 + w^2) = 10^(-3/10)  =>  w = a sqrt(10^0.3 - 1) = 0.99763 a (MATLAB:
  // bandwidth(tf(1, [1 1])) = 0.9976); the half-power point would be a itself.
  const FrequencyMetrics m = metrics_of(TransferFunction(Polynomial{7.0}, Polynomial{7.0, 1.0}));
  EXPECT_NEAR(m.bandwidth, 7.0 * std::sqrt(kPower3Db - 1.0), 1e-9);
  EXPECT_NEAR(m.bandwidth, 7.0 * 0.99763, 7.0 * 1e-5);

  FrequencyMetricsOptions half_power;
  half_power.bandwidth_level = 0.5;
  EXPECT_NEAR(frequency_metrics(TransferFunction(Polynomial{7.0}, Polynomial{7.0, 1.0}), half_power).bandwidth, 7.0,
              1e-9);
  EXPECT_TRUE(m.monotone_magnitude);
  EXPECT_NEAR(m.resonant_peak_db, 0.0, 1e-12);
}

class SecondOrderFrequency : public ::testing::TestWithParam<double> {};

TEST_P(SecondOrderFrequency, MatchesClosedForms) {
  const double zeta = GetParam(), wn = 3.0;
  const FrequencyMetrics m =
      metrics_of(TransferFunction(Polynomial{wn * wn}, Polynomial{wn * wn, 2 * zeta * wn, 1.0}));
  // (1 - u^2)^2 + 4 zeta^2 u^2 = 10^0.3 with u = w / wn, solved for u^2.
  const double z2 = zeta * zeta;
  EXPECT_NEAR(m.bandwidth, wn * std::sqrt(1 - 2 * z2 + std::sqrt((1 - 2 * z2) * (1 - 2 * z2) + kPower3Db - 1)), 1e-8);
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

TEST(FrequencyMetrics, ExactButterworthIsMonotone) {
  // |B_n(jw)|^2 = 1 / (1 + w^(2n)): -3 dB at w = (10^0.3 - 1)^(1/(2n)), just below 1.
  std::vector<std::complex<double>> poles;
  for (int k = 0; k < 6; ++k) poles.push_back(std::polar(1.0, std::numbers::pi * (2 * k + 7) / 12.0));
  const FrequencyMetrics m = metrics_of(TransferFunction::all_pole(Polynomial::from_roots(poles)));
  EXPECT_TRUE(m.monotone_magnitude);
  EXPECT_NEAR(m.bandwidth, std::pow(kPower3Db - 1.0, 1.0 / 12.0), 1e-9);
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
  EXPECT_NEAR(m.bandwidth, std::pow(kPower3Db - 1.0, 1.0 / 12.0), 1e-4);
}

// Independent of the polynomial algebra: a dense logarithmic scan of |G(jw)| itself, then
// bisection on the first drop below -3 dB.
struct ScannedResponse {
  double bandwidth = 0.0, peak_gain = 0.0, peak_frequency = 0.0;
};
ScannedResponse scan(const TransferFunction& tf, double w_lo, double w_hi) {
  const double g0 = std::abs(tf.frequency_response(0.0));
  ScannedResponse s{std::numeric_limits<double>::infinity(), g0, 0.0};
  const int points = 400000;
  double previous = w_lo;
  for (int i = 0; i <= points; ++i) {
    const double w = w_lo * std::pow(w_hi / w_lo, static_cast<double>(i) / points);
    const double g = std::abs(tf.frequency_response(w));
    if (g > s.peak_gain) {
      s.peak_gain = g;
      s.peak_frequency = w;
    }
    if (std::isinf(s.bandwidth) && g * g * kPower3Db < g0 * g0) {
      double lo = previous, hi = w;
      for (int j = 0; j < 100; ++j) {
        const double mid = std::sqrt(lo * hi);
        (std::pow(std::abs(tf.frequency_response(mid)), 2) * kPower3Db < g0 * g0 ? hi : lo) = mid;
      }
      s.bandwidth = std::sqrt(lo * hi);
    }
    previous = w;
  }
  return s;
}

TEST(FrequencyMetrics, RatioScaledButterworthWithPolesOverThreeDecades) {
  const Polynomial base = transient_base_polynomial("butterworth6");
  for (double k : {1.5, 2.0, 3.0}) {
    SCOPED_TRACE(::testing::Message() << "k = " << k);
    const TransferFunction tf = TransferFunction::all_pole(scale_ratios(base, k));
    const ScannedResponse s = scan(tf, 1e-4, 1e4);
    const FrequencyMetrics m = metrics_of(tf);
    EXPECT_NEAR(m.bandwidth, s.bandwidth, 1e-9 * s.bandwidth);
    EXPECT_TRUE(m.monotone_magnitude);  // real poles only
    EXPECT_EQ(m.resonant_peak_db, 0.0);
  }
}

TEST(FrequencyMetrics, HighOrderCraDesignsAgreeWithTheScan) {
  // CRA polynomials of order 16-20 with a large alpha: |D(jw)|^2's coefficients span ~35
  // decades, and the bandwidth lies ~6 decades (in w^2) below the root bound of the drop
  // polynomial. The root finder's Newton steps once crept down from the bound by a factor
  // 1 - 1/n each and stopped at the iteration cap far from the root (bandwidths of
  // 3.6 ... 5,000 rad/s instead of ~1.4); each is now held to the scan.
  for (int order : {16, 18, 20}) {
    for (double alpha : {2.45, 3.3, 3.9}) {
      SCOPED_TRACE(::testing::Message() << "order " << order << ", alpha " << alpha);
      const TransferFunction tf =
          TransferFunction::all_pole(cra_polynomial(CraDesignOptions{.order = order, .alpha = alpha, .tau = 1.0}));
      const ScannedResponse s = scan(tf, 1e-1, 1e1);
      const FrequencyMetrics m = metrics_of(tf);
      EXPECT_NEAR(m.bandwidth, s.bandwidth, 1e-9 * s.bandwidth);
      EXPECT_GE(m.resonant_peak_db, 20 * std::log10(s.peak_gain / std::abs(tf.frequency_response(0.0))) - 1e-9);
    }
  }
}

TEST(FrequencyMetrics, HighestOfTwoResonancesIsThePeak) {
  // Two lightly damped pairs at 1 and 20 rad/s; the second is sharper.
  const Polynomial den = Polynomial{1.0, 2 * 0.2 * 1.0, 1.0} * Polynomial{400.0, 2 * 0.02 * 20.0, 1.0};
  const TransferFunction tf(Polynomial{400.0}, den);
  const ScannedResponse s = scan(tf, 1e-3, 1e3);
  const FrequencyMetrics m = metrics_of(tf);
  EXPECT_FALSE(m.monotone_magnitude);
  EXPECT_NEAR(m.resonant_frequency, s.peak_frequency, 1e-4 * s.peak_frequency);
  EXPECT_NEAR(m.resonant_peak_db, 20 * std::log10(s.peak_gain), 1e-6);
  EXPECT_NEAR(m.bandwidth, s.bandwidth, 1e-9 * s.bandwidth);
}

}  // namespace
}  // namespace ctrlsweep
