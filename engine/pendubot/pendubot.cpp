#include "engine/pendubot/pendubot.hpp"

#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "engine/common/downsample.hpp"
#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"
#include "engine/design/cdm.hpp"
#include "engine/controller/state_feedback.hpp"
#include "engine/design/cra.hpp"
#include "engine/design/k_scaling.hpp"
#include "engine/models/state_space.hpp"
#include "engine/transient/signal_track.hpp"
#include "engine/transient/step_response.hpp"
#include "engine/transient/step_response_signal.hpp"

namespace ctrlsweep {
namespace {

// X solving A X + X A^T + Q = 0 via the Kronecker form (small n only).
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const auto n = a.rows();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd kron = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      // vec(A X) = (I kron A) vec X, vec(X A^T) = (A kron I) vec X.
      kron.block(i * n, j * n, n, n) += identity(i, j) * a + a(i, j) * identity;
    }
  }
  const Eigen::VectorXd vec_q = Eigen::Map<const Eigen::VectorXd>(q.data(), n * n);
  const Eigen::VectorXd vec_x = kron.fullPivLu().solve(-vec_q);
  return Eigen::Map<const Eigen::MatrixXd>(vec_x.data(), n, n);
}

}  // namespace

std::string_view to_string(PendubotLinearization linearization) {
  return linearization == PendubotLinearization::kTop ? "top" : "mid";
}

std::string_view to_string(PendubotDesign design) {
  switch (design) {
    case PendubotDesign::kDominant: return "dominant";
    case PendubotDesign::kCdm: return "cdm";
    case PendubotDesign::kCra: return "cra";
    case PendubotDesign::kProposed: return "proposed";
  }
  return "unknown";
}

PendubotLinearization parse_pendubot_linearization(std::string_view name) {
  for (auto l : kPendubotLinearizations) if (to_string(l) == name) return l;
  throw InputError(unknown_name("Pendubot linearization", name, {"top", "mid"}));
}

PendubotDesign parse_pendubot_design(std::string_view name) {
  for (auto d : kPendubotDesigns) if (to_string(d) == name) return d;
  throw InputError(unknown_name("Pendubot design", name, {"dominant", "cdm", "cra", "proposed"}));
}

PendubotModel pendubot_model(PendubotLinearization linearization) {
  PendubotModel model{Eigen::MatrixXd(4, 4), Eigen::MatrixXd(4, 1)};
  if (linearization == PendubotLinearization::kTop) {
    model.a << 0, 1, 0, 0, 51.9265, 0, -13.9704, 0, 0, 0, 0, 1, -52.8402, 0, 68.4210, 0;
    model.b << 0, 15.9549, 0, -29.3596;
  } else {
    model.a << 0, 1, 0, 0, -51.9265, 0, 13.9704, 0, 0, 0, 0, 1, 51.0128, 0, 40.4801, 0;
    model.b << 0, 15.9549, 0, -2.5502;
  }
  return model;
}

Polynomial pendubot_target(PendubotDesign design, double k) {
  using C = std::complex<double>;
  switch (design) {
    case PendubotDesign::kDominant:
      return Polynomial::from_roots({C(-1, 1), C(-1, -1), C(-9, 0), C(-10, 0)});
    case PendubotDesign::kCdm:
      return cdm_polynomial(CdmDesignOptions{.order = 4, .tau = 1.0, .gamma = {}});
    case PendubotDesign::kCra:
      return cra_polynomial(CraDesignOptions{.order = 4, .alpha = 2.45, .tau = 1.0}).monic();
    case PendubotDesign::kProposed:
      return scale_ratios(Polynomial::from_highest_first({1.0, 9.66, 46.6578, 107.31294, 107.31294}),
                          k);
  }
  throw InputError("unknown Pendubot design");
}

PendubotResult design_pendubot(PendubotLinearization linearization, PendubotDesign design,
                               const PendubotOptions& options) {
  PendubotResult result;
  result.linearization = linearization;
  result.design = design;
  result.target = pendubot_target(design, options.k);
  const PendubotModel model = pendubot_model(linearization);
  // The general state-feedback design with theta1 as the output (C = e_1^T, D = 0).
  Eigen::MatrixXd theta1 = Eigen::MatrixXd::Zero(1, 4);
  theta1(0, 0) = 1.0;
  const StateFeedbackDesign feedback =
      design_state_feedback(StateSpace(model.a, model.b, theta1, Eigen::MatrixXd::Zero(1, 1)), result.target);
  result.placement = feedback.placement;
  result.open_loop = feedback.open_loop;
  result.precompensator = feedback.reference_gain;

  const Eigen::MatrixXd& gain = result.placement.gain;
  const Eigen::MatrixXd closed_loop = model.a - model.b * gain;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(closed_loop);
  const double nr = result.precompensator * options.reference;

  // Outputs theta1, theta2 and u = -K x + N r under the step r.
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(3, 4);
  c(0, 0) = 1.0;
  c(1, 2) = 1.0;
  c.row(2) = -gain;
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, 1);
  d(2, 0) = nr;
  const StateSpace loop(closed_loop, model.b * nr, c, d);
  const StepResponse response = StepResponse::simulate(loop, result.placement.poles);

  result.theta1 = step_metrics(response, 0);
  const StepResponseSignal theta2_signal(response, response.output_signal(1));
  const SignalTrack theta2(theta2_signal);
  result.theta2_peak = std::max(std::abs(theta2.maximum().value), std::abs(theta2.minimum().value));
  result.theta2_final = response.final_value(1);
  const StepResponseSignal u_signal(response, response.output_signal(2));
  const SignalTrack u(u_signal);
  const Extremum u_max = u.maximum(), u_min = u.minimum();
  const Extremum& u_peak = std::abs(u_max.value) >= std::abs(u_min.value) ? u_max : u_min;
  result.peak_u = std::abs(u_peak.value);
  result.peak_u_time = u_peak.time;
  result.u_final = response.final_value(2);

  const Eigen::VectorXd x_final = -lu.solve(model.b * nr);
  const Eigen::MatrixXd gramian = solve_lyapunov(closed_loop, x_final * x_final.transpose());
  result.control_energy = (gain * gramian * gain.transpose())(0, 0);

  if (options.trace_samples > 0) {
    const LinearSignal y1 = response.output_signal(0), y2 = response.output_signal(1),
                       uu = response.output_signal(2);
    for (int k : downsample_indices(response.samples(), options.trace_samples)) {
      result.trace.push_back({response.time(k), response.value(y1, k), response.value(y2, k),
                              response.value(uu, k)});
    }
  }
  return result;
}

}  // namespace ctrlsweep
