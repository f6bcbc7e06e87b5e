// Exact step metrics on every kind of system: a generated family of repeated and
// clustered poles, G(0) = 0, slow poles beside oscillations up to 1e6 times faster, and
// time scales from 1e-9 to 1e9, each against the independent confluent partial-fraction
// reference (confluent_reference.hpp, long double). Tolerances: overshoot and undershoot
// within 0.01 percentage points, times within 1e-6 relative, peak and settling range
// within 1e-8 of the scale.
#include <cmath>
#include <complex>
#include <cstdio>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/numerics/polynomial.hpp"
#include "engine/transient/transient_analysis.hpp"
#include "tests/engine/transient/confluent_reference.hpp"

namespace ctrlsweep {
namespace {

using testing::ConfluentReference;
using testing::LComplex;
using testing::RootWithMultiplicity;

struct Case {
  std::string label;
  std::vector<RootWithMultiplicity> roots;
  std::vector<LComplex> zeros;  // of N, besides a zero at the origin
  bool zero_at_origin = false;
};

class Generator {
 public:
  explicit Generator(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double log_uniform(double lo, double hi) { return std::pow(10.0, uniform(std::log10(lo), std::log10(hi))); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

  // A real root or a conjugate pair with magnitude around `w` (damping from zeta_lo).
  void add_mode(std::vector<RootWithMultiplicity>& roots, double w, int multiplicity, double zeta_lo = 0.1) {
    if (chance(0.5)) {
      roots.push_back({LComplex(-w, 0.0L), multiplicity});
    } else {
      const double zeta = uniform(zeta_lo, 0.95);
      const LComplex r(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
      roots.push_back({r, multiplicity});
      roots.push_back({std::conj(r), multiplicity});
    }
  }
  // Distinct roots in a cluster around a real root or a pair, relative spread delta.
  void add_cluster(std::vector<RootWithMultiplicity>& roots, double w, int size, double delta) {
    const bool pair = chance(0.5);
    const double zeta = uniform(0.2, 0.9);
    const LComplex center = pair ? LComplex(-zeta * w, w * std::sqrt(1.0 - zeta * zeta)) : LComplex(-w, 0.0L);
    for (int i = 0; i < size; ++i) {
      const LComplex r = center * (1.0L + static_cast<long double>(delta * (i + 1)));
      roots.push_back({r, 1});
      if (pair) roots.push_back({std::conj(r), 1});
    }
  }
  void add_zeros(Case& c, int count, double w) {
    for (int i = 0; i < count; ++i) c.zeros.push_back(LComplex((chance(0.3) ? 1.0 : -1.0) * log_uniform(0.3 * w, 3 * w), 0.0L));
  }
  int order(const Case& c) const {
    int n = 0;
    for (const auto& r : c.roots) n += r.multiplicity;
    return n;
  }

 private:
  std::mt19937_64 rng_;
};

// N(s) = g s^{[zero_at_origin]} prod (s - z_i), g such that |G| is of order one.
std::vector<double> numerator_of(const Case& c, const std::vector<double>& den) {
  std::vector<LComplex> n{1.0L};
  std::vector<LComplex> zeros = c.zeros;
  if (c.zero_at_origin) zeros.push_back(0.0L);
  long double gain = den.back();
  for (const LComplex& z : c.zeros) gain /= std::abs(z);
  if (c.zero_at_origin) {
    long double geometric = std::pow(std::abs(static_cast<long double>(den.back())), 1.0L / (den.size() - 1));
    gain /= geometric;
  }
  for (const LComplex& z : zeros) {
    std::vector<LComplex> next(n.size() + 1, 0.0L);
    for (std::size_t i = 0; i < n.size(); ++i) next[i] += n[i], next[i + 1] -= z * n[i];
    n = next;
  }
  std::vector<double> out;
  for (const LComplex& v : n) out.push_back(static_cast<double>(gain * v.real()));
  return out;
}

Case scaled(Case c, double factor) {
  for (auto& r : c.roots) r.root *= static_cast<long double>(factor);
  for (auto& z : c.zeros) z *= static_cast<long double>(factor);
  c.label += " scaled " + std::to_string(factor);
  return c;
}

std::vector<Case> generated_family() {
  Generator g(20261222);
  std::vector<Case> cases;
  for (int i = 0; i < 120; ++i) {  // repeated poles, real and complex, beside distinct ones
    Case c{"repeated " + std::to_string(i), {}, {}, false};
    g.add_mode(c.roots, g.log_uniform(0.2, 5.0), g.integer(2, 4));
    const int others = g.integer(0, 2);
    for (int k = 0; k < others; ++k) g.add_mode(c.roots, g.log_uniform(0.05, 20.0), g.chance(0.3) ? 2 : 1);
    if (g.chance(0.4)) g.add_zeros(c, 1, 1.0);
    cases.push_back(c);
  }
  for (int i = 0; i < 120; ++i) {  // clusters of distinct poles
    Case c{"cluster " + std::to_string(i), {}, {}, false};
    const int size = g.integer(2, 3);
    g.add_cluster(c.roots, g.log_uniform(0.2, 5.0), size, size == 2 ? g.log_uniform(1e-7, 1e-2) : g.log_uniform(1e-4, 1e-2));
    if (g.chance(0.6)) g.add_mode(c.roots, g.log_uniform(0.05, 20.0), 1);
    if (g.chance(0.4)) g.add_zeros(c, 1, 1.0);
    cases.push_back(c);
  }
  for (int i = 0; i < 100; ++i) {  // G(0) = 0
    Case c{"zero gain " + std::to_string(i), {}, {}, true};
    g.add_mode(c.roots, g.log_uniform(0.2, 5.0), g.integer(1, 3));
    g.add_mode(c.roots, g.log_uniform(0.05, 20.0), 1);
    if (g.chance(0.3)) g.add_cluster(c.roots, g.log_uniform(0.5, 2.0), 2, g.log_uniform(1e-6, 1e-3));
    if (g.chance(0.3)) g.add_zeros(c, 1, 1.0);
    cases.push_back(c);
  }
  for (int i = 0; i < 100; ++i) {  // a slow pole (or repeated pole) beside a fast oscillation
    Case c{"slow and fast " + std::to_string(i), {}, {}, false};
    const double slow = g.log_uniform(0.1, 1.0);
    c.roots.push_back({LComplex(-slow, 0.0L), g.chance(0.3) ? 2 : 1});
    const double w = slow * g.log_uniform(10.0, 1e6), zeta = g.uniform(0.05, 0.7);
    const LComplex r(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
    c.roots.push_back({r, 1});
    c.roots.push_back({std::conj(r), 1});
    if (g.chance(0.4)) g.add_mode(c.roots, slow * g.log_uniform(1.0, 100.0), 1);
    if (g.chance(0.3)) g.add_zeros(c, 1, slow * 3.0);
    c.zero_at_origin = g.chance(0.2);
    cases.push_back(c);
  }
  const std::size_t base = cases.size();
  const double scales[] = {1e-9, 1e-6, 1e-3, 1e3, 1e6, 1e9};
  for (std::size_t i = 0; i < 120; ++i) cases.push_back(scaled(cases[(i * 37) % base], scales[i % 6]));
  return cases;
}

// Whether the reference response at the engine's peak time `t` is the peak (within tolerance).
bool same_peak(const ConfluentReference& ref, double t, double peak, double tolerance) {
  return std::abs(std::abs(static_cast<double>(ref.value(t))) - peak) <= tolerance;
}

void expect_time(const char* name, double engine, double reference, const std::string& label) {
  if (std::isnan(reference) || std::isnan(engine)) {
    EXPECT_EQ(std::isnan(engine), std::isnan(reference)) << label << ": " << name << " " << engine << " vs " << reference;
    return;
  }
  if (std::isinf(reference) || std::isinf(engine)) {
    EXPECT_EQ(engine, reference) << label << ": " << name;
    return;
  }
  EXPECT_NEAR(engine, reference, 1e-6 * std::abs(reference) + 1e-300) << label << ": " << name;
}

void expect_metrics(const ConfluentReference& ref, const ConfluentReference::Metrics& r, const StepMetrics& e,
                    const std::string& label) {
  const double yf = static_cast<double>(ref.final_value());
  const double scale = yf != 0.0 ? std::abs(yf) : std::max(std::abs(r.highest), std::abs(r.lowest));
  EXPECT_NEAR(e.peak, r.peak, 1e-8 * scale) << label;
  // Two extrema of the same height within rounding make the peak's time ambiguous: the
  // engine's time counts when the reference response there is the peak.
  if (!(std::isfinite(e.peak_time) && same_peak(ref, e.peak_time, r.peak, 1e-9 * scale))) {
    expect_time("peak_time", e.peak_time, r.peak_time, label);
  }
  expect_time("transient_time", e.transient_time, r.transient_time, label);
  if (yf == 0.0) {
    EXPECT_TRUE(std::isnan(e.overshoot_pct) && std::isnan(e.rise_time)) << label;
    return;
  }
  EXPECT_NEAR(e.overshoot_pct, r.overshoot_pct, 0.01) << label;
  EXPECT_NEAR(e.undershoot_pct, r.undershoot_pct, 0.01) << label;
  expect_time("rise_time", e.rise_time, r.rise_time, label);
  expect_time("settling_time", e.settling_time, r.settling_time, label);
  EXPECT_NEAR(e.settling_min, r.settling_min, 1e-8 * scale) << label;
  EXPECT_NEAR(e.settling_max, r.settling_max, 1e-8 * scale) << label;
}

// Every system on the automatic path (modal, else clustered, else hold), and again on the
// zero-order-hold path alone, which must be exact in the same sense wherever it answers
// (it refuses a system whose poles span more than its uniform grid can hold).
TEST(ExactStepMetrics, GeneratedFamilyMatchesTheConfluentReference) {
  const std::vector<Case> cases = generated_family();
  ASSERT_GE(cases.size(), 500u);
  int clustered = 0, modal = 0, hold = 0, hold_answered = 0, hold_refused = 0;
  TransientAnalysisOptions zero_order_hold;
  zero_order_hold.method = StepMethod::kZeroOrderHold;
  for (const Case& c : cases) {
    const ConfluentReference provisional(c.roots, {1.0});
    const std::vector<double> den = provisional.denominator();
    const ConfluentReference ref(c.roots, numerator_of(c, den));
    const TransferFunction tf(Polynomial::from_highest_first(ref.numerator()), Polynomial::from_highest_first(den));
    const ConfluentReference::Metrics r = ref.metrics();
    const std::string label = c.label + " (order " + std::to_string(den.size() - 1) + ")";
    SCOPED_TRACE(label);
    try {
      const TransientAnalysis a = analyze_transient(tf);
      (a.path == StepPath::kModal ? modal : a.path == StepPath::kClustered ? clustered : hold) += 1;
      expect_metrics(ref, r, a.step, label);
    } catch (const std::exception& error) {
      ADD_FAILURE() << label << ": " << error.what();
    }
    try {
      const TransientAnalysis a = analyze_transient(tf, zero_order_hold);
      ++hold_answered;
      expect_metrics(ref, r, a.step, label + " [zero-order hold]");
    } catch (const std::runtime_error& error) {
      // A refusal, never a wrong number: more samples than the grid may hold.
      EXPECT_NE(std::string(error.what()).find("400000 samples"), std::string::npos) << label << ": " << error.what();
      ++hold_refused;
    }
  }
  std::printf("paths: %d modal, %d clustered, %d zero-order hold; the hold path alone: %d answered, %d refused\n",
              modal, clustered, hold, hold_answered, hold_refused);
  EXPECT_GE(hold_answered, 400);
}

// The examples of the report that found the hold path's misses: a double pole beside a
// lightly damped pair 1000 times slower to decay, and G(0) = 0 beside a 100 rad/s
// oscillation. Values: the independent check's, to the digits it printed, and the
// confluent reference.
TEST(ExactStepMetrics, ReportedExamplesGiveTheExactValues) {
  {
    // (s + 1)^2 (s^2 + 0.002 s + 1) = s^4 + 2.002 s^3 + 2.004 s^2 + 2.002 s + 1.
    const TransientAnalysis a = analyze_transient(
        TransferFunction(Polynomial{1.0}, Polynomial::from_highest_first({1.0, 2.002, 2.004, 2.002, 1.0})));
    EXPECT_NEAR(a.step.overshoot_pct, 49.4918, 5e-5);
    EXPECT_NEAR(a.step.peak_time, 10.9968, 5e-5);
    EXPECT_NEAR(a.step.settling_min, 0.5015, 5e-5);
    const LComplex pair(-0.001L, std::sqrt(1.0L - 1e-6L));
    const ConfluentReference ref({{-1.0L, 2}, {pair, 1}, {std::conj(pair), 1}}, {1.0});
    const ConfluentReference::Metrics r = ref.metrics();
    EXPECT_NEAR(a.step.overshoot_pct, r.overshoot_pct, 1e-9);
    EXPECT_NEAR(a.step.peak_time, r.peak_time, 1e-9 * r.peak_time);
    EXPECT_NEAR(a.step.settling_min, r.settling_min, 1e-12);
    EXPECT_NEAR(a.step.settling_time, r.settling_time, 1e-6 * r.settling_time);
  }
  {
    const TransientAnalysis a = analyze_transient(TransferFunction(
        Polynomial::from_highest_first({1.0, 0.0}), Polynomial::from_highest_first({1.0, 3.001, 10002.003, 10010.002, 10.0})));
    EXPECT_NEAR(a.step.peak, 9.93119e-5, 5e-11);
    EXPECT_NEAR(a.step.peak_time, 6.896, 5e-4);
  }
}

// (s + c)^2 (s + 2c) ... (s + (n - 1)c): every time metric times c, and every other
// metric, is the same for c from 1e-9 to 1e9 (to rounding), on every path: the repeated
// pole (clustered path), the same with distinct poles (modal path), and G(0) = 0.
TEST(ExactStepMetrics, TimeScaledCopiesGiveTheSameMetrics) {
  for (int n : {6, 8, 10}) {
    for (int variant = 0; variant < 3; ++variant) {
      const auto system = [&](double c) {
        std::vector<std::complex<double>> roots{-c};
        for (int i = 1; i < n; ++i) roots.push_back(-c * (i == 1 && variant == 1 ? 1.5 : i));
        const Polynomial den = Polynomial::from_roots(roots);
        const Polynomial num = variant == 2 ? Polynomial{0.0, den.coefficient(0) / c} : Polynomial{den.coefficient(0)};
        return TransferFunction(num, den);
      };
      const TransientAnalysis unit = analyze_transient(system(1.0));
      for (int e = -9; e <= 9; e += 3) {
        const double c = std::pow(10.0, e);
        SCOPED_TRACE("n = " + std::to_string(n) + ", variant " + std::to_string(variant) + ", c = 1e" + std::to_string(e));
        const TransientAnalysis a = analyze_transient(system(c));
        EXPECT_EQ(a.path, unit.path);
        const auto same = [](double x, double y, double tolerance) {
          if (std::isnan(x) || std::isnan(y) || std::isinf(x) || std::isinf(y)) return std::isnan(x) == std::isnan(y) && (std::isnan(x) || x == y);
          return std::abs(x - y) <= tolerance * std::max(std::abs(y), 1e-300);
        };
        EXPECT_PRED3(same, a.step.rise_time * c, unit.step.rise_time, 1e-10);
        EXPECT_PRED3(same, a.step.settling_time * c, unit.step.settling_time, 1e-10);
        EXPECT_PRED3(same, a.step.transient_time * c, unit.step.transient_time, 1e-10);
        EXPECT_PRED3(same, a.step.peak_time * c, unit.step.peak_time, 1e-8);
        EXPECT_PRED3(same, a.step.peak, unit.step.peak, 1e-10);
        const auto near = [](double x, double y, double tolerance) {
          return std::isnan(x) ? std::isnan(y) : std::abs(x - y) <= tolerance;
        };
        EXPECT_PRED3(near, a.step.overshoot_pct, unit.step.overshoot_pct, 1e-9);
        EXPECT_PRED3(near, a.step.undershoot_pct, unit.step.undershoot_pct, 1e-9);
        EXPECT_PRED3(same, a.step.settling_max, unit.step.settling_max, 1e-10);
      }
    }
  }
}

// Orders 17-20 at time scales down to 1e-9 (an independent review found rise times 7.6e-5
// off at 1e-3 and an undershoot 0.016 points off at 1e-4: the QR's roots of the unscaled
// polynomial had lost up to 1e-5 there), and a pair of damping ratio 1e-4 beside a double
// pole (more samples than the hold path's grid: it had ended the run with an error).
TEST(ExactStepMetrics, HighOrdersAtSmallTimeScalesAndLightDamping) {
  Generator g(17);
  for (int system = 0; system < 12; ++system) {
    std::vector<std::complex<double>> roots;
    const int order = g.integer(17, 20);
    while (static_cast<int>(roots.size()) < order) {
      const double w = g.log_uniform(0.1, 10.0);
      if (order - static_cast<int>(roots.size()) >= 2 && g.chance(0.6)) {
        const double zeta = g.uniform(0.05, 0.9);
        roots.emplace_back(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
        roots.emplace_back(-zeta * w, -w * std::sqrt(1.0 - zeta * zeta));
      } else {
        roots.emplace_back(-w, 0.0);
      }
    }
    const auto at_scale = [&](double c) {
      std::vector<std::complex<double>> scaled;
      for (const auto& r : roots) scaled.push_back(r * c);
      const Polynomial den = Polynomial::from_roots(scaled);
      return analyze_transient(TransferFunction::all_pole(den));
    };
    const TransientAnalysis unit = at_scale(1.0);
    for (double c : {1e-3, 1e-6, 1e-9}) {
      SCOPED_TRACE("system " + std::to_string(system) + " (order " + std::to_string(order) + ") at scale " + std::to_string(c));
      const TransientAnalysis a = at_scale(c);
      EXPECT_NEAR(a.step.rise_time * c, unit.step.rise_time, 1e-8 * unit.step.rise_time);
      EXPECT_NEAR(a.step.settling_time * c, unit.step.settling_time, 1e-8 * unit.step.settling_time);
      EXPECT_NEAR(a.step.overshoot_pct, unit.step.overshoot_pct, 1e-6);
      EXPECT_NEAR(a.step.undershoot_pct, unit.step.undershoot_pct, 1e-6);
    }
  }
  // (s + 1)^2 (s^2 + 0.0002 s + 1): damping ratio 1e-4.
  const TransientAnalysis light = analyze_transient(
      TransferFunction(Polynomial{1.0}, Polynomial::from_highest_first({1.0, 2.0002, 2.0004, 2.0002, 1.0})));
  const LComplex pair(-1e-4L, std::sqrt(1.0L - 1e-8L));
  const ConfluentReference ref({{-1.0L, 2}, {pair, 1}, {std::conj(pair), 1}}, {1.0});
  const ConfluentReference::Metrics r = ref.metrics();
  EXPECT_EQ(light.path, StepPath::kClustered);
  EXPECT_NEAR(light.step.overshoot_pct, r.overshoot_pct, 0.01);
  EXPECT_NEAR(light.step.peak_time, r.peak_time, 1e-6 * r.peak_time);
  EXPECT_NEAR(light.step.settling_time, r.settling_time, 1e-6 * r.settling_time);
}

}  // namespace
}  // namespace ctrlsweep
