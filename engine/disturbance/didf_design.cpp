#include "engine/disturbance/didf_design.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"

namespace ctrlsweep::disturbance {
namespace {

using Complex = std::complex<double>;

double max_real(const std::vector<Complex>& roots) {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& r : roots) m = std::max(m, r.real());
  return m;
}

ComplexPolynomial to_complex(const Polynomial& p) {
  std::vector<Complex> c(p.coefficients().begin(), p.coefficients().end());
  return ComplexPolynomial(c);
}

struct LocusEvaluator {
  Polynomial den_gn, num_gn, den_h, num_h;
  double kp, kq, sign;

  std::vector<Complex> ideal(double l) const {
    const Complex gain = 1.0 + sign * Complex(kp, kq) * (l * l);
    return (to_complex(den_gn) + to_complex(num_gn) * gain).roots();
  }
  std::vector<Complex> real(double l) const {
    const Polynomial m = den_h + (den_h * kp + num_h * kq) * (sign * l * l);
    return (den_gn * den_h + num_gn * m).roots();
  }
};

template <typename Roots>
std::optional<StabilityCrossing> first_crossing(Roots roots, const std::vector<double>& grid) {
  for (std::size_t i = 0; i + 1 < grid.size(); ++i) {
    const bool a = max_real(roots(grid[i])) < 0.0;
    const bool b = max_real(roots(grid[i + 1])) < 0.0;
    if (a == b) continue;
    double lo = grid[i], hi = grid[i + 1];
    for (int it = 0; it < 80 && hi - lo > 1e-13 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((max_real(roots(mid)) < 0.0) == a ? lo : hi) = mid;
    }
    const double l = 0.5 * (lo + hi);
    const auto r = roots(l);
    const auto critical = std::max_element(r.begin(), r.end(), [](const Complex& x, const Complex& y) {
      return x.real() < y.real();
    });
    return StabilityCrossing{l, std::abs(critical->imag())};
  }
  return std::nullopt;
}

}  // namespace

CoefficientDesign parse_coefficient_design(std::string_view name) {
  if (name == "math") return CoefficientDesign::kMath;
  if (name == "nyquist") return CoefficientDesign::kNyquist;
  if (name == "manual") return CoefficientDesign::kManual;
  throw InputError(unknown_name("design", name, {"math", "nyquist", "manual"}));
}

Injection parse_injection(std::string_view name) {
  if (name == "subtract") return Injection::kSubtract;
  if (name == "add") return Injection::kAdd;
  throw InputError(unknown_name("injection", name, {"subtract", "add"}));
}

PhaseShifter parse_phase_shifter(std::string_view name) {
  if (name == "allpass") return PhaseShifter::kAllpass;
  if (name == "derivative") return PhaseShifter::kDerivative;
  throw InputError(unknown_name("shifter", name, {"allpass", "derivative"}));
}

std::string_view to_string(CoefficientDesign design) {
  return design == CoefficientDesign::kMath ? "math"
         : design == CoefficientDesign::kNyquist ? "nyquist" : "manual";
}
std::string_view to_string(Injection injection) {
  return injection == Injection::kSubtract ? "subtract" : "add";
}
std::string_view to_string(PhaseShifter shifter) {
  return shifter == PhaseShifter::kAllpass ? "allpass" : "derivative";
}

DidfCoefficients design_didf_coefficients(const FeedbackLoop& loop, double w0, double l,
                                          CoefficientDesign method) {
  if (!(w0 > 0.0) || !std::isfinite(w0)) throw InputError(fmt::format("w0 must be positive, got {}", w0));
  if (!(l > 0.0) || !std::isfinite(l)) throw InputError(fmt::format("l must be positive, got {}", l));
  if (method == CoefficientDesign::kManual) {
    throw InputError("design 'manual' takes kp and kq as given; nothing to design");
  }
  DidfCoefficients result;
  result.plant_response = loop.plant().frequency_response(w0);
  result.open_loop_response = loop.open_loop().frequency_response(w0);
  if (std::abs(result.open_loop_response) == 0.0) {
    throw InputError(fmt::format("G_n(j w0) = 0 at w0 = {}: no finite DIDF coefficients", w0));
  }
  if (method == CoefficientDesign::kMath) {
    const double x1 = result.plant_response.real(), y1 = result.plant_response.imag();
    const double x2 = result.open_loop_response.real(), y2 = result.open_loop_response.imag();
    const double a = x1 * x2 + y1 * y2, b = x2 * y1 - x1 * y2, c = x1, d = y1;
    const double norm = a * a + b * b;
    if (norm == 0.0) throw InputError(fmt::format("G(j w0) = 0 at w0 = {}: eq. (22) is singular", w0));
    result.n = Complex(-(a * c + b * d) / norm, -(b * c - a * d) / norm);
  } else {
    result.n = -1.0 / result.open_loop_response;
  }
  result.n_d = result.n - 1.0;
  result.kp = result.n_d.real() / (l * l);
  result.kq = result.n_d.imag() / (l * l);
  return result;
}

TransferFunction phase_shifter(PhaseShifter shifter, double w0) {
  if (shifter == PhaseShifter::kAllpass) return TransferFunction(Polynomial{-w0, 1.0}, Polynomial{w0, 1.0});
  return TransferFunction(Polynomial{0.0, 10.0}, Polynomial{10.0 * w0, 1.0});  // 10 s/(s + 10 w0)
}

RootLocusResult didf_root_locus(const FeedbackLoop& loop, double kp, double kq, double w0,
                                Injection injection, PhaseShifter shifter,
                                const std::vector<double>& l_grid) {
  const TransferFunction gn = loop.open_loop();
  const TransferFunction h = phase_shifter(shifter, w0);
  const LocusEvaluator locus{gn.denominator(), gn.numerator(), h.denominator(), h.numerator(),
                             kp, kq, injection == Injection::kAdd ? 1.0 : -1.0};
  RootLocusResult result;
  for (double l : l_grid) {
    RootLocusPoint point;
    point.l = l;
    point.ideal_roots = locus.ideal(l);
    point.real_roots = locus.real(l);
    point.ideal_max_real = max_real(point.ideal_roots);
    point.real_max_real = max_real(point.real_roots);
    result.points.push_back(std::move(point));
  }
  result.ideal_crossing = first_crossing([&](double l) { return locus.ideal(l); }, l_grid);
  result.real_crossing = first_crossing([&](double l) { return locus.real(l); }, l_grid);
  return result;
}

}  // namespace ctrlsweep::disturbance
