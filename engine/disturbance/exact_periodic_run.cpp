// Run of a linear time-periodic disturbance loop (the dithered DIDF) by its one-period map.
//
// X' = M(t) X with M(t) = m + q(t) b r, q(t) = cos(w_p t + phi_p) (LinearForm), period
// T = 2 pi / w_p. The disturbance is an oscillator state inside X, so X(kT) = Phi(T)^k X(0)
// whatever the ratio of the disturbance period to T: the run advances period by period
// with one n x n product. Phi is built once per run on N pieces of [0, T] of length h,
// each by its Taylor series from tau_i = i h,
//   Phi(tau_i + s) = sum_k M_k s^k,  M_0 = Phi(tau_i),
//   (k + 1) M_{k+1} = m M_k + b sum_{j <= k} q_j (r M_{k-j}),  q_j = q's Taylor coefficients,
// truncated at kOrder with rate h <= kReach (rate: ||m|| + ||b|| ||r|| + w_p), so that the
// first omitted term is below kReach^(kOrder+1) / (kOrder+1)! ~ 2e-17 (fewer terms on more
// pieces measured slower: building the map dominates then). Any signal at
// t = kT + tau_i + s is then sum_k s^k (row_k . X(kT)) with rows row_k = r_signal M_k (+ the
// periodic part of c and u), n multiply-adds per term; the quadratic integrals of e and c
// over a piece are polynomial in s and integrate in closed form, so ISE and the effort
// come out exact to rounding, as do the samples, extrema, int |e| (3-point Gauss-Legendre
// per grid interval, as on the other paths) and the trace.
#include <chrono>
#include <cmath>
#include <algorithm>
#include <array>
#include <utility>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/disturbance/run_recorder.hpp"

namespace ctrlsweep::disturbance::detail {
namespace {

constexpr int kOrder = 14;
constexpr double kReach = 0.5;
constexpr int kTerms = kOrder + 1;

// Taylor coefficients of q(t0 + s) = cos(w s + theta): w^j cos(theta + j pi / 2) / j!.
std::array<double, kTerms> cosine_series(double w, double theta) {
  std::array<double, kTerms> q{};
  const double c = std::cos(theta), s = std::sin(theta);
  double scale = 1.0;
  for (int j = 0; j < kTerms; ++j) {
    // cos(theta + j pi/2) cycles c, -s, -c, s.
    const double phase_term = j % 4 == 0 ? c : j % 4 == 1 ? -s : j % 4 == 2 ? -c : s;
    q[static_cast<std::size_t>(j)] = scale * phase_term;
    scale *= w / static_cast<double>(j + 1);
  }
  return q;
}

// A signal's Taylor rows on one piece: row k times X(kT), times (s / h)^k, summed.
using Rows = Eigen::Matrix<double, kTerms, Eigen::Dynamic>;

// The map's budget: its pieces per period and the memory they hold (Phi, two quadratic
// forms and three rows per piece), and the fewest dither periods in the horizon for which
// building the map pays. Its pieces and dopri5's steps both grow with the loop's fastest
// rate, so their costs compare as the map's n^3 per piece over the integrator's n^2 per
// step: measured on didf_ex1 (n = 5) with kp = -100 and on a 9-state resonant loop over
// rho, the map was faster from about 40 n periods on (rho = 10 on the first: 1.8 against
// 4.6 ms; rho = 3: 4.8 against 2.9 ms), and a slow dither without a budget took gigabytes.
constexpr double kMaxPieces = 4096;
constexpr double kMaxMapBytes = 64.0 * 1024 * 1024;
constexpr double kMinPeriodsPerState = 40;

double rate_bound(const LinearForm& f) {
  return f.m.cwiseAbs().colwise().sum().maxCoeff() +
         f.periodic_column.lpNorm<1>() * f.periodic_u.lpNorm<Eigen::Infinity>() + f.periodic_frequency;
}
double period_of(const LinearForm& f) { return 2.0 * std::numbers::pi / f.periodic_frequency; }
// As a double: the count can exceed any integer type for a slow dither.
double pieces_for(const LinearForm& f) { return std::max(1.0, std::ceil(rate_bound(f) * period_of(f) / kReach)); }

class PeriodicMap {
 public:
  explicit PeriodicMap(const LinearForm& f) : f_(f), n_(static_cast<int>(f.m.rows())) {
    period_ = period_of(f);
    pieces_ = static_cast<int>(pieces_for(f));  // within the budget: periodic_map_refusal() checked it
    h_ = period_ / pieces_;
    // h / (k + l + 1): the integral over a piece of s^(k + l) with s scaled by h.
    Eigen::MatrixXd hilbert(kTerms, kTerms);
    for (int k = 0; k < kTerms; ++k) {
      for (int l = 0; l < kTerms; ++l) hilbert(k, l) = h_ / static_cast<double>(k + l + 1);
    }
    Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(n_, n_);
    std::vector<Eigen::MatrixXd> terms(kTerms, Eigen::MatrixXd(n_, n_));
    Eigen::MatrixXd r_terms(kTerms, n_), c_terms(kTerms, n_);  // periodic_u M_j, periodic_c M_j
    Eigen::RowVectorXd forcing(n_), c_forcing(n_);
    ise_period_ = Eigen::MatrixXd::Zero(n_, n_);
    effort_period_ = Eigen::MatrixXd::Zero(n_, n_);
    for (int i = 0; i < pieces_; ++i) {
      phi_.push_back(phi);
      ise_before_.push_back(ise_period_);
      effort_before_.push_back(effort_period_);
      const std::array<double, kTerms> q =
          cosine_series(f.periodic_frequency, f.periodic_frequency * (i * h_) + f.periodic_phase);
      Rows e_rows(kTerms, n_), u_rows(kTerms, n_), c_rows(kTerms, n_);
      terms[0] = phi;
      for (int k = 0; k < kTerms; ++k) {
        r_terms.row(k) = f.periodic_u * terms[k];
        c_terms.row(k) = f.periodic_c * terms[k];
        // The k-th coefficients of q(t) periodic_u Phi(t) and q(t) periodic_c Phi(t).
        forcing.setZero();
        c_forcing.setZero();
        for (int j = 0; j <= k; ++j) {
          forcing += q[static_cast<std::size_t>(j)] * r_terms.row(k - j);
          c_forcing += q[static_cast<std::size_t>(j)] * c_terms.row(k - j);
        }
        e_rows.row(k) = f.e * terms[k];
        u_rows.row(k) = f.u * terms[k] + forcing;
        c_rows.row(k) = f.c * terms[k] + c_forcing;
        if (k + 1 < kTerms) {
          terms[k + 1].noalias() = f.m * terms[k];
          terms[k + 1].noalias() += f.periodic_column * forcing;
          terms[k + 1] /= static_cast<double>(k + 1);
        }
      }
      // Rows scaled by h^k: sum_k (row_k h^k) (s / h)^k, and the piece's quadratic forms.
      double power = 1.0;
      for (int k = 0; k < kTerms; ++k, power *= h_) {
        e_rows.row(k) *= power;
        u_rows.row(k) *= power;
        c_rows.row(k) *= power;
      }
      ise_period_.noalias() += e_rows.transpose() * hilbert * e_rows;
      effort_period_.noalias() += c_rows.transpose() * hilbert * c_rows;
      // Phi(tau_{i+1}) by Horner in h.
      Eigen::MatrixXd next = terms[kTerms - 1];
      for (int k = kTerms - 2; k >= 0; --k) next = next * h_ + terms[k];
      phi = next;
      e_rows_.push_back(std::move(e_rows));
      u_rows_.push_back(std::move(u_rows));
      c_rows_.push_back(std::move(c_rows));
    }
    monodromy_ = phi;
  }

  double period() const { return period_; }
  int pieces() const { return pieces_; }
  const Eigen::MatrixXd& monodromy() const { return monodromy_; }
  const Eigen::MatrixXd& ise_period() const { return ise_period_; }
  const Eigen::MatrixXd& effort_period() const { return effort_period_; }

  // Where tau in [0, T) falls: the piece and s / h in [0, 1].
  std::pair<int, double> locate(double tau) const {
    const int i = std::clamp(static_cast<int>(std::floor(tau / h_)), 0, pieces_ - 1);
    return {i, std::clamp((tau - i * h_) / h_, 0.0, 1.0)};
  }

  double e_at(int piece, double u, const Eigen::VectorXd& x) const { return series(e_rows_[piece], u, x); }
  double u_at(int piece, double u, const Eigen::VectorXd& x) const { return series(u_rows_[piece], u, x); }

  // int_{kT}^{kT + tau} e^2 and c^2 as quadratic forms in X(kT).
  double ise_to(int piece, double u, const Eigen::VectorXd& x) const {
    return x.dot(ise_before_[piece] * x) + partial(e_rows_[piece], u, x);
  }
  double effort_to(int piece, double u, const Eigen::VectorXd& x) const {
    return x.dot(effort_before_[piece] * x) + partial(c_rows_[piece], u, x);
  }

  // X(kT + tau) from X(kT): the vector form of the same series (the trace and the last sample).
  Eigen::VectorXd state_at(int piece, double u, const Eigen::VectorXd& x) const {
    const std::array<double, kTerms> q =
        cosine_series(f_.periodic_frequency, f_.periodic_frequency * (piece * h_) + f_.periodic_phase);
    std::vector<Eigen::VectorXd> y(kTerms);
    std::array<double, kTerms> ry{};
    y[0] = phi_[piece] * x;
    Eigen::VectorXd sum = y[0];
    double power = 1.0;
    const double s = u * h_;
    for (int k = 0; k + 1 < kTerms; ++k) {
      ry[static_cast<std::size_t>(k)] = f_.periodic_u.dot(y[k]);
      double forcing = 0.0;
      for (int j = 0; j <= k; ++j) forcing += q[static_cast<std::size_t>(j)] * ry[static_cast<std::size_t>(k - j)];
      y[k + 1] = (f_.m * y[k] + f_.periodic_column * forcing) / static_cast<double>(k + 1);
      power *= s;
      sum += power * y[k + 1];
    }
    return sum;
  }

 private:
  static double series(const Rows& rows, double u, const Eigen::VectorXd& x) {
    Eigen::Matrix<double, kTerms, 1> v;
    v.noalias() = rows * x;
    double value = v(kTerms - 1);
    for (int k = kTerms - 2; k >= 0; --k) value = value * u + v(k);
    return value;
  }
  // int_0^{u h} (sum_k v_k (s/h)^k)^2 ds = h sum_{k,l} v_k v_l u^(k+l+1) / (k+l+1).
  double partial(const Rows& rows, double u, const Eigen::VectorXd& x) const {
    Eigen::Matrix<double, kTerms, 1> v;
    v.noalias() = rows * x;
    // sum_m u^(m+1)/(m+1) sum_{k+l=m} v_k v_l
    double total = 0.0, power = u;
    for (int m = 0; m <= 2 * kOrder; ++m, power *= u) {
      double convolution = 0.0;
      for (int k = std::max(0, m - kOrder); k <= std::min(m, kOrder); ++k) convolution += v(k) * v(m - k);
      total += convolution * power / static_cast<double>(m + 1);
    }
    return h_ * total;
  }

  const LinearForm& f_;
  int n_ = 0, pieces_ = 1;
  double period_ = 0.0, h_ = 0.0;
  std::vector<Eigen::MatrixXd> phi_, ise_before_, effort_before_;
  std::vector<Rows> e_rows_, u_rows_, c_rows_;
  Eigen::MatrixXd monodromy_, ise_period_, effort_period_;
};

}  // namespace

std::string periodic_map_refusal(const ClosedLoopModel& model, const SimulationOptions& options) {
  const LinearForm form = balanced(model.linear_form());
  const double pieces = pieces_for(form), n = static_cast<double>(form.m.rows());
  const double bytes = pieces * (3.0 * n * n + 3.0 * kTerms * n) * sizeof(double);
  const double periods = options.horizon / period_of(form);
  if (pieces > kMaxPieces || bytes > kMaxMapBytes) {
    return fmt::format("the one-period map would need {:.3g} pieces of the {:.4g} s dither period ({:.3g} MB; at "
                       "most {:.0f} pieces and {:.0f} MB): the dither is slow against the loop's fastest rate",
                       pieces, period_of(form), bytes / 1e6, kMaxPieces, kMaxMapBytes / 1e6);
  }
  if (periods < kMinPeriodsPerState * n) {
    return fmt::format("the horizon holds {:.3g} dither periods of {:.4g} s; the one-period map of this {:.0f}-state "
                       "loop pays from {:.0f}",
                       periods, period_of(form), n, kMinPeriodsPerState * n);
  }
  return {};
}

SimulationResult run_exact_periodic(const ClosedLoopModel& model, const SimulationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const RunPlan plan = make_run_plan(model, options);
  SimulationResult result;
  const LinearForm form = balanced(model.linear_form());
  const PeriodicMap map(form);
  MetricsRecorder recorder(model, options, plan, result);
  const double period = map.period();

  // X at the start of the current period, and the integrals over the periods before it.
  Eigen::VectorXd x = form.initial, next(x.size()), weighted(x.size());
  long period_index = 0;
  double ise_done = 0.0, effort_done = 0.0;
  // The window's integrals summed from its start (no difference of running totals): minus
  // the part of its first period before it, then whole periods, then the last part.
  bool in_window = plan.window_index < plan.first_positive();  // a window from t = 0
  double window_ise = 0.0, window_effort = 0.0;
  struct Where {
    int piece;
    double u;
  };
  // Moves to the period holding t (times only grow) and returns where t falls in it.
  const auto reach = [&](double t) {
    long k = static_cast<long>(std::floor(t / period));
    if (t - static_cast<double>(k) * period < 0.0) --k;
    if (t - static_cast<double>(k) * period >= period) ++k;
    while (period_index < k) {
      weighted.noalias() = map.ise_period() * x;
      const double period_ise = x.dot(weighted);
      weighted.noalias() = map.effort_period() * x;
      const double period_effort = x.dot(weighted);
      ise_done += period_ise;
      effort_done += period_effort;
      if (in_window) {
        window_ise += period_ise;
        window_effort += period_effort;
      }
      next.noalias() = map.monodromy() * x;
      x.swap(next);
      ++period_index;
    }
    const auto [piece, u] = map.locate(t - static_cast<double>(period_index) * period);
    return Where{piece, u};
  };
  const auto q_at = [&](double t) { return std::cos(form.periodic_frequency * t + form.periodic_phase); };
  const auto full_signals = [&](double t) {
    const Where w = reach(t);
    return signals_of(form, map.state_at(w.piece, w.u, x), q_at(t));
  };
  // int_0^t e^2 and c^2, and the parts within t's period.
  const auto integrals_at = [&](double t) {
    const Where w = reach(t);
    const double ise_part = map.ise_to(w.piece, w.u, x), effort_part = map.effort_to(w.piece, w.u, x);
    return std::array{ise_done + ise_part, effort_done + effort_part, ise_part, effort_part};
  };

  LoopSignals last = full_signals(0.0);
  double iae = 0.0, previous_t = 0.0;
  if (recorder.record(0.0, last, true)) {
    for (long j = plan.first_positive(); j <= plan.grid_points; ++j) {
      const double t = plan.time(j), h = t - previous_t;
      double abs_e = 0.0;
      for (int i = 0; i < 3; ++i) {
        const Where w = reach(previous_t + kGaussNodes[i] * h);
        abs_e += kGaussWeights[i] * std::abs(map.e_at(w.piece, w.u, x));
      }
      iae += abs_e * h;
      previous_t = t;
      if (options.keep_trace || j == plan.grid_points) {
        last = full_signals(t);
      } else {
        const Where w = reach(t);
        last = LoopSignals{};
        last.e = map.e_at(w.piece, w.u, x);
        last.u = map.u_at(w.piece, w.u, x);
        last.w_hat = form.w_hat;
      }
      if (!recorder.record(t, last, std::isfinite(iae) && std::isfinite(ise_done))) break;
      if (j == plan.window_index) {
        const auto [ise, effort, ise_part, effort_part] = integrals_at(t);
        recorder.mark_window(ise, effort);
        in_window = true;
        window_ise = -ise_part;
        window_effort = -effort_part;
      }
    }
  }
  // (A failed run's integrals are not reported: no need to march to the horizon.)
  const auto [ise, effort, ise_part, effort_part] =
      result.status == RunStatus::kOk ? integrals_at(plan.time(plan.grid_points)) : std::array{0.0, 0.0, 0.0, 0.0};
  recorder.set_window_integrals(window_ise + ise_part, window_effort + effort_part);
  finish_exact_run(recorder, result, start, period_index, ise, iae, effort, last);
  return result;
}

}  // namespace ctrlsweep::disturbance::detail
