#include "engine/disturbance/dormand_prince.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ctrlsweep::disturbance {
namespace {

// Dormand-Prince 5(4) tableau.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                 a76 = 11.0 / 84;
// Fifth-order solution minus the embedded fourth-order one.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
// Hairer's dense output (order 4).
constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                 d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                 d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;

constexpr double kSafety = 0.9, kMinFactor = 0.2, kMaxFactor = 10.0, kBeta = 0.04;
constexpr double kAlpha = 0.2 - kBeta * 0.75;

}  // namespace

void DormandPrince54::reset(OdeFunction f, double t0, const std::vector<double>& x0,
                            const DormandPrinceOptions& options) {
  f_ = f;
  options_ = options;
  size_ = static_cast<int>(x0.size());
  for (auto* v : {&y_, &y_stage_, &y_new_, &k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &error_}) {
    v->assign(size_, 0.0);
  }
  dense_.assign(5 * static_cast<std::size_t>(size_), 0.0);
  options_.atol.resize(size_, std::numeric_limits<double>::infinity());
  y_ = x0;
  t_ = t_previous_ = t0;
  steps_ = 0;
  rhs_evaluations_ = 1;
  previous_error_ = 1e-4;
  rejected_last_ = false;
  f_(t_, y_.data(), k1_.data());
  h_ = initial_step();
  ++rhs_evaluations_;  // the trial Euler step of initial_step()
  controlled_ = 0;
  for (double a : options_.atol) controlled_ += std::isfinite(a) ? 1 : 0;
  // A zero-length "last step" at t0: the dense output reproduces y(t0).
  for (int i = 0; i < size_; ++i) dense_[i] = y_[i];
}

double DormandPrince54::error_norm(const double* error, const double* y_old, const double* y_new) const {
  double sum = 0.0;
  for (int i = 0; i < size_; ++i) {
    const double scale = options_.atol[i] + options_.rtol * std::max(std::abs(y_old[i]), std::abs(y_new[i]));
    const double ratio = error[i] / scale;  // 0 for an infinite atol
    sum += ratio * ratio;
  }
  return std::sqrt(sum / std::max(1, controlled_));
}

// Hairer's starting step: h0 from |y0| / |f0|, then one explicit Euler step to estimate
// the second derivative, h = (0.01 / max(|f|, |f'| ))^(1/5).
double DormandPrince54::initial_step() const {
  const double span = options_.end_time - t_;
  double dnf = 0.0, dny = 0.0;
  for (int i = 0; i < size_; ++i) {
    const double scale = options_.atol[i] + options_.rtol * std::abs(y_[i]);
    if (!std::isfinite(scale)) continue;
    dnf += (k1_[i] / scale) * (k1_[i] / scale);
    dny += (y_[i] / scale) * (y_[i] / scale);
  }
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
  h = std::min(h, span);
  std::vector<double> y1(size_), f1(size_);
  for (int i = 0; i < size_; ++i) y1[i] = y_[i] + h * k1_[i];
  f_(t_ + h, y1.data(), f1.data());
  double der2 = 0.0;
  for (int i = 0; i < size_; ++i) {
    const double scale = options_.atol[i] + options_.rtol * std::abs(y_[i]);
    if (!std::isfinite(scale)) continue;
    const double d = (f1[i] - k1_[i]) / scale;
    der2 += d * d;
  }
  der2 = std::sqrt(der2) / h;
  const double der12 = std::max(der2, std::sqrt(dnf));
  const double h1 = der12 <= 1e-15 ? std::max(1e-6, std::abs(h) * 1e-3) : std::pow(0.01 / der12, 0.2);
  return std::min({100.0 * std::abs(h), h1, span});
}

DormandPrince54::Status DormandPrince54::step() {
  const int n = size_;
  double* y = y_.data();
  double* ys = y_stage_.data();
  double* yn = y_new_.data();
  const double* k1 = k1_.data();
  double *k2 = k2_.data(), *k3 = k3_.data(), *k4 = k4_.data(), *k5 = k5_.data(), *k6 = k6_.data(),
         *k7 = k7_.data();
  for (;;) {
    if (steps_ >= options_.max_steps) return Status::kStepLimit;
    const double remaining = options_.end_time - t_;
    bool last = false;
    double h = h_;
    if (h >= remaining * (1.0 - 1e-12)) {
      h = remaining;
      last = true;
    }
    if (!(h > 16.0 * std::numeric_limits<double>::epsilon() * std::abs(t_)) || !std::isfinite(h)) {
      return Status::kStepTooSmall;
    }
    for (int i = 0; i < n; ++i) ys[i] = y[i] + h * a21 * k1[i];
    f_(t_ + c2 * h, ys, k2);
    for (int i = 0; i < n; ++i) ys[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
    f_(t_ + c3 * h, ys, k3);
    for (int i = 0; i < n; ++i) ys[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    f_(t_ + c4 * h, ys, k4);
    for (int i = 0; i < n; ++i) ys[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    f_(t_ + c5 * h, ys, k5);
    for (int i = 0; i < n; ++i) {
      ys[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    }
    const double t_new = last ? options_.end_time : t_ + h;
    f_(t_new, ys, k6);
    for (int i = 0; i < n; ++i) {
      yn[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
    }
    f_(t_new, yn, k7);
    rhs_evaluations_ += 6;
    ++steps_;
    for (int i = 0; i < n; ++i) {
      error_[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
    }
    const double err = error_norm(error_.data(), y, yn);
    if (!std::isfinite(err)) {
      // A non-finite stage: shrink hard and retry; give up once the step is negligible.
      h_ = h * kMinFactor;
      rejected_last_ = true;
      bool finite = true;
      for (int i = 0; i < n; ++i) finite &= std::isfinite(yn[i]);
      if (!finite && h_ <= 1e-12 * std::max(1.0, std::abs(t_))) return Status::kNonfinite;
      continue;
    }
    if (err <= 1.0) {
      // PI controller (Gustafsson / Hairer's DOPRI5).
      const double e = std::max(err, 1e-10);
      double factor = std::pow(e, -kAlpha) * std::pow(previous_error_, kBeta) * kSafety;
      factor = std::clamp(factor, kMinFactor, kMaxFactor);
      if (rejected_last_) factor = std::min(factor, 1.0);
      previous_error_ = e;
      rejected_last_ = false;
      // Dense output of [t_, t_new] (Hairer's contd5 coefficients).
      double* r1 = dense_.data();
      double* r2 = r1 + n;
      double* r3 = r2 + n;
      double* r4 = r3 + n;
      double* r5 = r4 + n;
      for (int i = 0; i < n; ++i) {
        const double difference = yn[i] - y[i];
        const double bspl = h * k1[i] - difference;
        r1[i] = y[i];
        r2[i] = difference;
        r3[i] = bspl;
        r4[i] = difference - h * k7[i] - bspl;
        r5[i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
      }
      t_previous_ = t_;
      t_ = t_new;
      y_.swap(y_new_);
      k1_.swap(k7_);  // FSAL
      h_ = h * factor;
      return Status::kOk;
    }
    h_ = h * std::max(kMinFactor, kSafety * std::pow(err, -0.2));
    rejected_last_ = true;
  }
}

DormandPrince54::Status DormandPrince54::evaluate(double t, double* x) {
  while (t_ < t && t_ < options_.end_time) {
    const Status status = step();
    if (status != Status::kOk) return status;
  }
  const int n = size_;
  const double span = t_ - t_previous_;
  const double* r1 = dense_.data();
  if (span <= 0.0) {
    for (int i = 0; i < n; ++i) x[i] = y_[i];
    return Status::kOk;
  }
  const double theta = (t - t_previous_) / span, theta1 = 1.0 - theta;
  const double* r2 = r1 + n;
  const double* r3 = r2 + n;
  const double* r4 = r3 + n;
  const double* r5 = r4 + n;
  for (int i = 0; i < n; ++i) {
    x[i] = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
  }
  return Status::kOk;
}

}  // namespace ctrlsweep::disturbance
