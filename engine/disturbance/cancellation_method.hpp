#pragma once
// The cancellation methods compared by the disturbance family.
//
// Loop: e = r - y, v = K[e], u = v + d - c (for DIDF with injection `add`:
// u = v + d + c), d = A_d cos(phi(t)). P = G/(1 + G K) is the path c -> e, so in steady
// state e = P[c - d]: a method cancels the disturbance when c tracks d.
//
// none           c = 0.
// didf           the dithered complex DIDF: x1 = v, x2 = l sin(w2 t + theta2), w2 = rho w0,
//                c = u_d = 2 kp x1 x2^2 + 2 kq x2^2 H[x1], H a phase shifter standing in
//                for j at w0: allpass (s - w0)/(s + w0), exactly unit gain and +90 degrees
//                there (state z' = -w0 z + x1, H[x1] = x1 - 2 w0 z), or derivative
//                (s/w0)/(1 + s/(10 w0)), gain 0.995 and +84.3 degrees there (its filter
//                pole costs 5.7 degrees; state z' = -10 w0 z + x1, H[x1] = 10 (x1 - 10 w0 z)).
// didf_averaged  its describing-function model: x2^2 replaced by its mean l^2/2,
//                c = kp l^2 x1 + kq l^2 H[x1], i.e. N_d(l) = (kp + j kq) l^2.
//
// The adaptive methods are THIS PROJECT'S STAND-INS for Bodson & Douglas (1997), whose
// equations were not available; they follow its published structure. Regressor
// w = [cos phi_a, sin phi_a], c = theta . w, and with P(jw) = P_R + j P_I,
// G(w) = [[P_R, P_I], [-P_I, P_R]] one has e ~ w^T G (theta - theta*) for slowly varying
// theta, so the update theta' = -g G^T w e averages to d(theta~)/dt = -(g/2)|P|^2 theta~.
// Default g = 2 / (tau_a |P(j w0)|^2) with tau_a = 2 design periods (2 pi / w0 each).
// afc_known          oracle: phi_a = phi(t) (true phase) and G at the true w_d(t).
// afc_fixed          phi_a = w0 t and G at w0 (the same prior knowledge as DIDF).
// adaptive_indirect  frequency estimator + AFC. q = e - P_copy[c] (a state-space copy of
//                    P driven by c) is the disturbance's own effect and keeps exciting the
//                    estimator as cancellation succeeds. With xi = q / (s + lambda)^2 the
//                    sinusoid obeys s^2 xi = -w^2 xi; in normalised form z = theta phi with
//                    theta = (w/w0)^2, phi = -w0^2 xi, z = s^2 xi = q - 2 lambda xi' -
//                    lambda^2 xi. Normalised RLS with forgetting rate beta:
//                    theta' = p phi eps / m^2, p' = beta p - p^2 phi^2 / m^2,
//                    eps = z - theta phi, m^2 = 1 + phi^2, p clamped to [0, 1e4],
//                    beta = 1/tau_a by default (lambda = w0 by default).
//                    w_hat = w0 sqrt(max(theta, 0.01)); the AFC runs at phi_a' = w_hat with
//                    G at P(j w_hat).
// adaptive_pll       direct algorithm: AFC (gain g1) at phi_a' = w_hat plus a phase/frequency
//                    loop on the rotation of theta: psi = atan2(theta2, theta1),
//                    psi' = (theta1 theta2' - theta2 theta1') / (theta1^2 + theta2^2 + eps)
//                    ~ w_hat - w_d while the AFC tracks; w_hat' = g2 F(s)[psi'] with
//                    F = (s + a)/(s + b) (state eta' = -b eta + psi', F[psi'] = psi' +
//                    (a - b) eta). g2 < 0 by this sign convention. Defaults g1 = g,
//                    g2 = -1/(2 tau_a), a = b (F = 1); the DIDF paper's Example 2 quotes
//                    Bodson gains g1 = 5, g2 = -23, a = 1, b = 55.
// Every method starts from w_hat(0) = w0.

#include <limits>
#include <string_view>

#include "engine/disturbance/didf_design.hpp"

namespace ctrlsweep::disturbance {

enum class Method {
  kNone,
  kDidf,
  kDidfAveraged,
  kAfcKnown,
  kAfcFixed,
  kAdaptiveIndirect,
  kAdaptivePll,
};

inline constexpr Method kAllMethods[] = {Method::kNone,      Method::kDidf,
                                         Method::kDidfAveraged, Method::kAfcKnown,
                                         Method::kAfcFixed,  Method::kAdaptiveIndirect,
                                         Method::kAdaptivePll};

Method parse_method(std::string_view name);  // InputError naming the value otherwise
std::string_view to_string(Method method);
bool is_didf(Method method);
bool is_adaptive(Method method);
// Whether `method` reads the scenario parameter `parameter` (w0, the DIDF settings, the
// adaptation gains); true for every parameter that is not one method's own (the
// disturbance, the loop, the numerics).
bool method_uses_parameter(Method method, std::string_view parameter);

// Method parameters. NaN means "derive the default" as documented above.
struct CancellationSettings {
  Method method = Method::kNone;
  double w0 = 100.0;  // design frequency (rad/s)
  // DIDF
  double l = 1.0;
  double kp = 0.0;
  double kq = 0.0;
  Injection injection = Injection::kSubtract;
  PhaseShifter shifter = PhaseShifter::kAllpass;
  double rho = 31.41592653589793;  // w2 / w0 = 10 pi
  double theta2 = 0.0;
  // adaptive
  double tau_a = std::numeric_limits<double>::quiet_NaN();
  double g = std::numeric_limits<double>::quiet_NaN();
  double lambda = std::numeric_limits<double>::quiet_NaN();
  double forgetting = std::numeric_limits<double>::quiet_NaN();  // default 1 / tau_a
  double g1 = std::numeric_limits<double>::quiet_NaN();
  double g2 = std::numeric_limits<double>::quiet_NaN();
  double a = std::numeric_limits<double>::quiet_NaN();
  double b = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace ctrlsweep::disturbance
