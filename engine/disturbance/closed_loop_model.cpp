#include "engine/disturbance/closed_loop_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/models/state_space.hpp"

namespace ctrlsweep::disturbance {
namespace {

// Offsets of the method states, relative to the start of the method block.
constexpr int kTheta1 = 0, kTheta2 = 1, kAfcPhase = 2;
constexpr int kXi1 = 3, kXi2 = 4, kThetaHat = 5, kCovariance = 6, kPathCopy = 7;  // indirect
constexpr int kWHat = 3, kLoopFilter = 4;                                         // pll
constexpr double kCovarianceMax = 1e4;
constexpr double kCovarianceInitial = 1e3;

int method_states(Method method, int path_states) {
  switch (method) {
    case Method::kNone: return 0;
    case Method::kDidf:
    case Method::kDidfAveraged: return 1;
    case Method::kAfcKnown:
    case Method::kAfcFixed: return 2;
    case Method::kAdaptiveIndirect: return kPathCopy + path_states;
    case Method::kAdaptivePll: return 5;
  }
  return 0;
}

void require(bool ok, const char* key, double value, const char* what) {
  if (!ok) throw InputError(fmt::format("{} = {}: {}", key, value, what));
}

}  // namespace

SisoRealization SisoRealization::from(const TransferFunction& tf) {
  // Balanced (a diagonal similarity by powers of two, exact): the controllable canonical
  // form of a plant with poles far from 1 rad/s ((s + 1e3)^4, a resonance at 2.5e4 rad/s
  // beside an integrator) has entries over many decades, which the matrix exponential
  // of the exact path and the integrators' error control cannot resolve.
  const StateSpace ss = StateSpace::from_transfer_function(tf).balanced();
  SisoRealization r;
  r.n = ss.states();
  for (int i = 0; i < r.n; ++i) {
    for (int j = 0; j < r.n; ++j) r.a.push_back(ss.a()(i, j));
    r.b.push_back(ss.b()(i, 0));
    r.c.push_back(ss.c()(0, i));
  }
  r.d = ss.d()(0, 0);
  return r;
}

double SisoRealization::output(const double* x, double u) const {
  double y = d * u;
  for (int i = 0; i < n; ++i) y += c[i] * x[i];
  return y;
}

void SisoRealization::derivative(const double* x, double u, double* dx) const {
  for (int i = 0; i < n; ++i) {
    double s = b[i] * u;
    for (int j = 0; j < n; ++j) s += a[i * n + j] * x[j];
    dx[i] = s;
  }
}

ClosedLoopModel::ClosedLoopModel(Experiment experiment)
    : experiment_(std::move(experiment)), settings_(experiment_.settings) {
  CancellationSettings& s = settings_;
  require(s.w0 > 0.0 && std::isfinite(s.w0), "w0", s.w0, "must be a positive frequency");
  const DisturbanceSignal& dist = experiment_.disturbance;
  require(dist.w_d > 0.0 && std::isfinite(dist.w_d), "w_d", dist.w_d, "must be a positive frequency");
  require(std::isfinite(dist.amplitude), "A_d", dist.amplitude, "must be finite");
  require(std::isfinite(experiment_.reference), "r", experiment_.reference, "must be finite");

  const TransferFunction path = experiment_.loop.cancellation_path();
  path_num_ = path.numerator();
  path_den_ = path.denominator();
  plant_ = SisoRealization::from(experiment_.loop.plant());
  controller_ = SisoRealization::from(experiment_.loop.controller());

  if (is_didf(s.method)) {
    require(s.l > 0.0 && std::isfinite(s.l), "l", s.l, "dither amplitude must be positive");
    require(std::isfinite(s.kp), "kp", s.kp, "must be finite");
    require(std::isfinite(s.kq), "kq", s.kq, "must be finite");
    require(s.rho > 0.0 && std::isfinite(s.rho), "rho", s.rho, "dither ratio must be positive");
    require(std::isfinite(s.theta2), "theta2", s.theta2, "must be finite");
    shifter_pole_ = s.shifter == PhaseShifter::kAllpass ? s.w0 : 10.0 * s.w0;
  }
  if (is_adaptive(s.method)) {
    if (std::isnan(s.tau_a)) s.tau_a = 2.0 * 2.0 * std::numbers::pi / s.w0;
    require(s.tau_a > 0.0 && std::isfinite(s.tau_a), "tau_a", s.tau_a, "must be positive");
    const double p2 = std::norm(cancellation_response(s.w0));
    if (std::isnan(s.g)) s.g = 2.0 / (s.tau_a * p2);
    if (std::isnan(s.g1)) s.g1 = s.g;
    if (std::isnan(s.g2)) s.g2 = -1.0 / (2.0 * s.tau_a);
    if (std::isnan(s.a) && std::isnan(s.b)) s.a = s.b = 1.0;
    if (std::isnan(s.a)) s.a = s.b;
    if (std::isnan(s.b)) s.b = s.a;
    if (std::isnan(s.lambda)) s.lambda = s.w0;
    if (std::isnan(s.forgetting)) s.forgetting = 1.0 / s.tau_a;
    require(s.g >= 0.0 && std::isfinite(s.g), "g", s.g, "adaptation gain must be >= 0");
    require(s.g1 >= 0.0 && std::isfinite(s.g1), "g1", s.g1, "AFC gain must be >= 0");
    require(std::isfinite(s.g2), "g2", s.g2, "must be finite");
    require(std::isfinite(s.a), "a", s.a, "must be finite");
    require(s.b > 0.0 && std::isfinite(s.b), "b", s.b, "loop-filter pole must be positive");
    require(s.lambda > 0.0 && std::isfinite(s.lambda), "lambda", s.lambda, "must be positive");
    require(s.forgetting >= 0.0 && std::isfinite(s.forgetting), "forgetting", s.forgetting,
            "must be >= 0");
    if (s.method == Method::kAdaptiveIndirect) path_copy_ = SisoRealization::from(path);
  }

  plant_at_ = 0;
  controller_at_ = plant_.n;
  method_at_ = controller_at_ + controller_.n;
  integrals_ = method_at_ + method_states(s.method, path_copy_.n);
  size_ = integrals_ + 2;  // int e^2, int c^2
}

std::complex<double> ClosedLoopModel::cancellation_response(double w) const {
  const std::complex<double> jw(0.0, w);
  return path_num_.evaluate(jw) / path_den_.evaluate(jw);
}

bool ClosedLoopModel::is_linear_time_invariant() const {
  const Method m = settings_.method;
  return (m == Method::kNone || m == Method::kDidfAveraged || m == Method::kAfcKnown || m == Method::kAfcFixed) &&
         experiment_.disturbance.profile == FrequencyProfile::kConstant;
}

bool ClosedLoopModel::is_linear_time_periodic() const {
  return settings_.method == Method::kDidf && experiment_.disturbance.profile == FrequencyProfile::kConstant;
}

LinearForm ClosedLoopModel::linear_form() const {
  if (!is_linear_time_invariant() && !is_linear_time_periodic()) {
    throw std::logic_error("linear_form of a loop that is not linear time-invariant or periodic");
  }
  const CancellationSettings& s = settings_;
  const int core = integrals_, cos_at = core, sin_at = core + 1, one_at = core + 2, n = core + 3;
  LinearForm f;
  f.m = Eigen::MatrixXd::Zero(n, n);
  const auto zero = [n] { return Eigen::RowVectorXd::Zero(n); };
  f.y = zero();
  for (int i = 0; i < plant_.n; ++i) f.y(plant_at_ + i) = plant_.c[i];  // strictly proper
  f.e = -f.y;
  f.e(one_at) = experiment_.reference;
  f.v = controller_.d * f.e;
  for (int i = 0; i < controller_.n; ++i) f.v(controller_at_ + i) += controller_.c[i];
  f.d = zero();
  f.d(cos_at) = experiment_.disturbance.amplitude;
  f.c = zero();
  f.w_hat = s.w0;
  if (is_didf(s.method)) {
    Eigen::RowVectorXd h = f.v;
    h(method_at_) -= s.shifter == PhaseShifter::kAllpass ? 2.0 * s.w0 : 10.0 * s.w0;
    if (s.shifter == PhaseShifter::kDerivative) h *= 10.0;
    // c = 2 x2^2 (kp x1 + kq H[x1]) with 2 x2^2 = l^2 (1 - cos(2 (rho w0 t + theta2))):
    // its mean l^2 is the averaged DIDF's; the dithered one adds the periodic part.
    f.c = s.l * s.l * (s.kp * f.v + s.kq * h);
    f.m.row(method_at_) = f.v;
    f.m(method_at_, method_at_) -= shifter_pole_;
    if (s.method == Method::kDidf) {
      f.periodic_frequency = 2.0 * s.rho * s.w0;
      f.periodic_phase = 2.0 * s.theta2;
      f.periodic_c = -f.c;
    }
  } else if (s.method == Method::kAfcKnown || s.method == Method::kAfcFixed) {
    // In the regressor's rotating frame, q = R(phi_a) theta with R(phi) = cos phi I + sin
    // phi J, J = [[0, 1], [-1, 0]]: c = theta . [cos phi_a, sin phi_a] = q1, and since R
    // commutes with G^T, q' = w_a J q - g G^T e1 e, constant coefficients (q(0) = theta(0)
    // = 0). w_a and G at w_d (known: phi_a = phi) or at w0 (fixed: phi_a = w0 t).
    const double w_a = s.method == Method::kAfcKnown ? experiment_.disturbance.w_d : s.w0;
    const std::complex<double> p = cancellation_response(w_a);
    f.m.row(method_at_) = -s.g * p.real() * f.e;
    f.m.row(method_at_ + 1) = -s.g * p.imag() * f.e;
    f.m(method_at_, method_at_ + 1) += w_a;
    f.m(method_at_ + 1, method_at_) -= w_a;
    f.c(method_at_) = 1.0;
    f.w_hat = w_a;
  }
  const double sign = s.injection == Injection::kAdd && is_didf(s.method) ? 1.0 : -1.0;
  f.u = f.v + f.d + sign * f.c;
  if (f.periodic_frequency != 0.0) f.periodic_u = sign * f.periodic_c;
  f.periodic_column = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < plant_.n; ++i) {
    Eigen::RowVectorXd row = plant_.b[i] * f.u;
    for (int j = 0; j < plant_.n; ++j) row(plant_at_ + j) += plant_.a[i * plant_.n + j];
    f.m.row(plant_at_ + i) = row;
    f.periodic_column(plant_at_ + i) = plant_.b[i];
  }
  for (int i = 0; i < controller_.n; ++i) {
    Eigen::RowVectorXd row = controller_.b[i] * f.e;
    for (int j = 0; j < controller_.n; ++j) row(controller_at_ + j) += controller_.a[i * controller_.n + j];
    f.m.row(controller_at_ + i) = row;
  }
  if (f.periodic_frequency == 0.0) {
    f.periodic_c = zero();
    f.periodic_u = zero();
  }
  const double w = experiment_.disturbance.w_d;
  f.m(cos_at, sin_at) = -w;  // (cos phi)' = -w sin phi
  f.m(sin_at, cos_at) = w;   // (sin phi)' = w cos phi
  f.initial = Eigen::VectorXd::Zero(n);
  f.initial(cos_at) = std::cos(experiment_.disturbance.phase0);
  f.initial(sin_at) = std::sin(experiment_.disturbance.phase0);
  f.initial(one_at) = 1.0;
  return f;
}

std::vector<double> ClosedLoopModel::initial_state() const {
  std::vector<double> x(size_, 0.0);
  if (settings_.method == Method::kAdaptiveIndirect) {
    x[method_at_ + kThetaHat] = 1.0;  // w_hat(0) = w0
    x[method_at_ + kCovariance] = kCovarianceInitial;
  } else if (settings_.method == Method::kAdaptivePll) {
    x[method_at_ + kWHat] = settings_.w0;
  }
  return x;
}

LoopSignals ClosedLoopModel::signals(double t, const double* x) const {
  const CancellationSettings& s = settings_;
  const double* m = x + method_at_;
  LoopSignals out;
  out.y = plant_.output(x + plant_at_, 0.0);  // strictly proper plant
  out.e = experiment_.reference - out.y;
  out.v = controller_.output(x + controller_at_, out.e);
  out.d = experiment_.disturbance.value(t);
  out.w_hat = s.w0;
  switch (s.method) {
    case Method::kNone: break;
    case Method::kDidf:
    case Method::kDidfAveraged: {
      const double x1 = out.v;
      const double h = s.shifter == PhaseShifter::kAllpass ? x1 - 2.0 * s.w0 * m[0]
                                                           : 10.0 * (x1 - 10.0 * s.w0 * m[0]);
      double dither_square = 0.5 * s.l * s.l;  // mean of x2^2
      if (s.method == Method::kDidf) {
        const double x2 = s.l * std::sin(s.rho * s.w0 * t + s.theta2);
        dither_square = x2 * x2;
      }
      out.c = 2.0 * dither_square * (s.kp * x1 + s.kq * h);
      break;
    }
    case Method::kAfcKnown:
    case Method::kAfcFixed:
    case Method::kAdaptiveIndirect:
    case Method::kAdaptivePll: {
      double phase = 0.0;
      if (s.method == Method::kAfcKnown) {
        phase = experiment_.disturbance.phase(t);
        out.w_hat = experiment_.disturbance.frequency(t);
      } else if (s.method == Method::kAfcFixed) {
        phase = s.w0 * t;
      } else {
        phase = m[kAfcPhase];
        out.w_hat = s.method == Method::kAdaptivePll
                        ? m[kWHat]
                        : s.w0 * std::sqrt(std::max(m[kThetaHat], 0.01));
      }
      out.c = m[kTheta1] * std::cos(phase) + m[kTheta2] * std::sin(phase);
      break;
    }
  }
  const double sign = (is_didf(s.method) && s.injection == Injection::kAdd) ? 1.0 : -1.0;
  out.u = out.v + out.d + sign * out.c;
  return out;
}

void ClosedLoopModel::afc_update(double phase, double w, double gain, double e,
                                 double* dtheta) const {
  const std::complex<double> p = cancellation_response(w);
  const double cw = std::cos(phase), sw = std::sin(phase);
  // theta' = -g G(w)^T w e with G = [[P_R, P_I], [-P_I, P_R]].
  dtheta[0] = -gain * (p.real() * cw - p.imag() * sw) * e;
  dtheta[1] = -gain * (p.imag() * cw + p.real() * sw) * e;
}

void ClosedLoopModel::rhs(double t, const double* x, double* dx) const {
  const CancellationSettings& s = settings_;
  const LoopSignals sig = signals(t, x);
  plant_.derivative(x + plant_at_, sig.u, dx + plant_at_);
  controller_.derivative(x + controller_at_, sig.e, dx + controller_at_);
  const double* m = x + method_at_;
  double* dm = dx + method_at_;
  switch (s.method) {
    case Method::kNone: break;
    case Method::kDidf:
    case Method::kDidfAveraged: dm[0] = -shifter_pole_ * m[0] + sig.v; break;
    case Method::kAfcKnown:
      afc_update(experiment_.disturbance.phase(t), sig.w_hat, s.g, sig.e, dm);
      break;
    case Method::kAfcFixed: afc_update(s.w0 * t, s.w0, s.g, sig.e, dm); break;
    case Method::kAdaptiveIndirect: {
      const double* xp = m + kPathCopy;
      const double q = sig.e - path_copy_.output(xp, sig.c);
      path_copy_.derivative(xp, sig.c, dm + kPathCopy);
      const double xi = m[kXi1], xi_dot = m[kXi2];
      const double z = q - 2.0 * s.lambda * xi_dot - s.lambda * s.lambda * xi;  // s^2 xi
      dm[kXi1] = xi_dot;
      dm[kXi2] = z;
      const double phi = -s.w0 * s.w0 * xi;
      const double m2 = 1.0 + phi * phi;
      const double p = m[kCovariance];
      dm[kThetaHat] = p * phi * (z - m[kThetaHat] * phi) / m2;
      double dp = s.forgetting * p - p * p * phi * phi / m2;
      if ((p >= kCovarianceMax && dp > 0.0) || (p <= 0.0 && dp < 0.0)) dp = 0.0;
      dm[kCovariance] = dp;
      dm[kAfcPhase] = sig.w_hat;
      afc_update(m[kAfcPhase], sig.w_hat, s.g, sig.e, dm);
      break;
    }
    case Method::kAdaptivePll: {
      afc_update(m[kAfcPhase], sig.w_hat, s.g1, sig.e, dm);
      const double t1 = m[kTheta1], t2 = m[kTheta2];
      const double amplitude = experiment_.disturbance.amplitude;
      const double eps = 1e-12 + 1e-6 * amplitude * amplitude;
      const double psi_dot = (t1 * dm[kTheta2] - t2 * dm[kTheta1]) / (t1 * t1 + t2 * t2 + eps);
      dm[kLoopFilter] = -s.b * m[kLoopFilter] + psi_dot;
      dm[kWHat] = s.g2 * (psi_dot + (s.a - s.b) * m[kLoopFilter]);
      dm[kAfcPhase] = sig.w_hat;
      break;
    }
  }
  dx[integrals_ + 0] = sig.e * sig.e;
  dx[integrals_ + 1] = sig.c * sig.c;
}

}  // namespace ctrlsweep::disturbance
