#include "reports/paper_references.hpp"

#include <map>

namespace ctrlsweep::reports {

std::string paper_reference(const std::string& sweep_name) {
  static const std::map<std::string, std::string> references = {
      {"didf-ex1-time-responses",
       "DIDF paper, Fig. 6-7 (Example 1, G = 100/(s+100), K = 1, w0 = w_d = 100 rad/s): the error with the designed "
       "coefficients kp, kq = -2, -1 shrinks to about half the uncompensated amplitude, with the manual -100, -3 to a "
       "small fraction of it. Here both injection signs are run: the paper's simulations match `subtract`; under "
       "`add`, the sign its design equations assume, the designed loop resonates and the manual one diverges."},
      {"didf-ex1-frequency",
       "DIDF paper, Fig. 8-9: robustness of the DIDF compensator designed at 100 rad/s when the disturbance "
       "frequency moves over 50-150 rad/s, against adaptive cancellation (this project's stand-ins for Bodson & "
       "Douglas 1997)."},
      {"demo-didf-frequency", "A coarse version of DIDF Fig. 8-9 (21 frequencies)."},
      {"didf-ex1-low-high-frequency",
       "DIDF paper, Fig. 8 (low frequency) and Fig. 9 (high frequency): the error when the disturbance frequency "
       "differs from the design frequency, DIDF against the adaptive method."},
      {"didf-ex1-frequency-manual", "DIDF Fig. 8-9 over 50-150 rad/s with the paper's manual kp, kq = -100, -3."},
      {"didf-ex2-l-study",
       "DIDF paper, Fig. 10-11 (Example 2): the root locus in the dither amplitude l at fixed kp, kq, and the "
       "resulting residual; the paper draws the locus with an ideal j (complex coefficients), shown here beside the "
       "real phase-shifter realization."},
      {"didf-ex2-adaptive-comparison",
       "DIDF paper, Fig. 12-13 (Example 2): DIDF against the adaptive PLL with the Bodson gains g1 = 5, g2 = -23, "
       "a = 1, b = 55, at w_d = pi and near it."},
      {"didf-ex2-printed-gain",
       "DIDF paper, Example 2: the controller gain printed (kc = 50) gives an unstable nominal loop."},
      {"cra-theorem1-family",
       "CRA paper, Fig. 1 (Theorem 1): pulsatance scaling of the 4th-order example gives time-scaled copies of one "
       "step response with the same overshoot."},
      {"cra-theorem2-families",
       "CRA paper, Fig. 3-11 (Theorem 2): step responses, poles and frequency responses of the Butterworth, "
       "Chebyshev and arbitrary examples under ratio scaling; the paper claims the overshoot falls as k grows."},
      {"cra-vs-cdm-orders", "CRA against CDM (and dominant poles) across the order, as the CRA paper compares them."},
      {"demo-cra-cdm-orders", "CRA against CDM across the order (the README demo)."},
      {"pendubot-table1",
       "CRA paper, Table 1 and Fig. 13-19: Pendubot gains for the four target polynomials on both linearizations, "
       "the theta1/theta2 step responses, the inputs u and the coefficient diagram."},
      {"pendubot-k-scaling", "Extension of CRA Fig. 16-18: the proposed Pendubot design across the factor k."},
      {"didf-ex1-kp-kq-map", "Extension: attenuation over the (kp, kq) plane of Example 1."},
      {"didf-ex1-frequency-drift", "Extension: a linearly drifting disturbance frequency."},
  };
  const auto it = references.find(sweep_name);
  return it == references.end() ? std::string() : it->second;
}

}  // namespace ctrlsweep::reports
