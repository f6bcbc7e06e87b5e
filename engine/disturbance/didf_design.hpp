#pragma once
// Complex DIDF coefficient design and its root locus in the dither amplitude l.
// Everything here is frequency-domain algebra on the loop; no simulation.
//
// Design at w0: N = 1 + N_d must satisfy 1 + N G_n(j w0) = 0, i.e. N = -1 / G_n(j w0).
//   math     eq. (22) of the paper, with G(jw0) = x1 + j y1, G_n(jw0) = x2 + j y2:
//            a = x1 x2 + y1 y2, b = x2 y1 - x1 y2, c = x1, d = y1,
//            lambda = -(a c + b d)/(a^2 + b^2), mu = -(b c - a d)/(a^2 + b^2)
//            (the seed prints "ax"; it is "ac"). Since a + j b = G conj(G_n), this is
//            algebraically -1/G_n: both methods give the same N.
//   nyquist  p + j q = G_n(j w0), N = -1/(p + j q).
// Then N_d = N - 1 and kp = Re(N_d)/l^2, kq = Im(N_d)/l^2; `manual` takes kp, kq as given.

#include <complex>
#include <optional>
#include <string_view>
#include <vector>

#include "engine/disturbance/feedback_loop.hpp"

namespace ctrlsweep::disturbance {

enum class CoefficientDesign { kMath, kNyquist, kManual };
enum class Injection { kSubtract, kAdd };      // u = v + d - u_d | u = v + d + u_d
enum class PhaseShifter { kAllpass, kDerivative };

CoefficientDesign parse_coefficient_design(std::string_view name);
Injection parse_injection(std::string_view name);
PhaseShifter parse_phase_shifter(std::string_view name);
std::string_view to_string(CoefficientDesign design);
std::string_view to_string(Injection injection);
std::string_view to_string(PhaseShifter shifter);

struct DidfCoefficients {
  std::complex<double> plant_response;      // G(j w0)
  std::complex<double> open_loop_response;  // G_n(j w0)
  std::complex<double> n;                   // N = 1 + N_d
  std::complex<double> n_d;                 // N_d = (kp + j kq) l^2
  double kp = 0.0;
  double kq = 0.0;
};

// Throws InputError for w0 <= 0 or l <= 0, or G_n(j w0) = 0.
DidfCoefficients design_didf_coefficients(const FeedbackLoop& loop, double w0, double l,
                                          CoefficientDesign method);

// Phase shifter H as a transfer function: allpass (s - w0)/(s + w0), derivative
// (s/w0)/(1 + s/(10 w0)).
TransferFunction phase_shifter(PhaseShifter shifter, double w0);

struct RootLocusPoint {
  double l = 0.0;
  std::vector<std::complex<double>> ideal_roots;  // complex-coefficient (ideal j) locus
  std::vector<std::complex<double>> real_roots;   // with the real phase shifter's state
  double ideal_max_real = 0.0;
  double real_max_real = 0.0;
};

struct StabilityCrossing {
  double l = 0.0;          // where the largest real part crosses zero
  double frequency = 0.0;  // |Im| of the crossing root
};

struct RootLocusResult {
  std::vector<RootLocusPoint> points;
  std::optional<StabilityCrossing> ideal_crossing;  // first crossing along the l grid
  std::optional<StabilityCrossing> real_crossing;
};

// Roots of den_Gn(s) + (1 +- N_d(l)) num_Gn(s) (ideal; sign + for add, - for subtract)
// and of the real polynomial with the shifter H: den_Gn den_H + num_Gn (den_H +- l^2
// (kp den_H + kq num_H)), for each l of the grid; crossings refined by bisection in l.
RootLocusResult didf_root_locus(const FeedbackLoop& loop, double kp, double kq, double w0,
                                Injection injection, PhaseShifter shifter,
                                const std::vector<double>& l_grid);

}  // namespace ctrlsweep::disturbance
