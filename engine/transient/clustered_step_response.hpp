#pragma once
// ClusteredStepResponse: the unit-step response of a stable, proper SISO transfer function
// G = N/D by partial fractions over clusters of poles (confluent partial fractions),
// exact at any t for repeated, clustered and distinct poles alike, and for G(0) = 0.
//
// The poles are grouped into clusters (poles closer than kappa times their magnitude
// belong to one cluster, a cluster and its mirror image are grouped so that each is either
// in the upper half-plane or closed under conjugation). The part of the response that a
// cluster c = {p_1 .. p_m} contributes is the divided difference over its poles,
//
//   y_c(t) = phi_t[p_1, ..., p_m],  phi_t(s) = N(s) e^{st} / (s a_n prod_{j not in c} (s - p_j)),
//
// which is finite and smooth however close the p_i are (Hermite-Genocchi), where the
// single residues of the ordinary partial fractions grow like 1/|p_i - p_j| and cancel.
// By Opitz's formula it is an entry of a matrix function of the upper bidiagonal
// J = diag(p_1 .. p_m) + superdiagonal ones:
//
//   y_c(t) = e_1^T Psi(J) e^{Jt} e_m = u e^{Jt} e_m,   Psi(s) = phi_t(s) e^{-st},
//
// so u is computed once (a triangular solve) and e^{Jt} e_m advances from sample to sample
// by the exact factor e^{Jh} (m x m upper triangular). A cluster of one pole is the
// ordinary mode r e^{pt}. A cluster in the upper half-plane counts twice (real part), its
// mirror is left out; a self-conjugate cluster counts once.
//
// Bounds: |(e^{Jt})_{i,m}| <= t^{m-i} e^{alpha t} / (m-i)! (alpha = max Re p_i), so a
// cluster's contribution is bounded by w e^{alpha t} sum_i |u_i| t^{m-i} / (m-i)!. As in
// the modal path (ModalStepResponse), a cluster limits the step to resolution / max|p_i|
// while this bound exceeds 1e-10 of the response scale, the step doubles as fast clusters
// die out, and the horizon is where the bounds' sum falls below 1e-9 of the scale: no
// event above the metrics' noise floor can lie beyond it. The scale is |G(0)|, or for
// G(0) = 0 the sum of the clusters' peak bounds.
//
// simulate() tries kappa = 0 (every pole alone; only where G(0) = 0 sends a transfer
// function here), 1e-3, 1e-2, 0.1, 0.5 and 1 in turn and keeps the first decomposition that
// (1) has finite coefficients, (2) sums cluster peak bounds to at most 1e6 times the scale
// (rounding in the sum of clusters stays ~1e-10), and (3) reproduces the step response's
// first n derivatives at t = 0+ (the Markov parameters of G, from the coefficients) to
// 1e-8 of the terms' size. Before any kappa, the poles must be D's: a_n prod (s - p_j)
// equal to D coefficient by coefficient within 1e-8 of a_n e_k(|p|) (the terms are exact
// for the system whose poles they are given; this ties them to G). It returns
// std::nullopt when the poles fail or no kappa passes; a decomposition whose grid would
// exceed max_samples throws (a larger kappa needs no fewer samples, nor the hold path).
//
// Value type (copyable, movable); simulate() is a pure function.

#include <complex>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/models/transfer_function.hpp"
#include "engine/transient/sampled_signal.hpp"
#include "engine/transient/step_response.hpp"

namespace ctrlsweep {

class ClusteredStepResponse final : public SampledSignal {
 public:
  using Complex = std::complex<double>;
  // The largest cluster handled (the degree up to which Polynomial::roots works on the
  // stack); a larger one makes simulate() decline. Fixed-capacity arrays: no allocation
  // per cluster.
  static constexpr int kMaxCluster = 24;
  using Row = Eigen::Matrix<Complex, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxCluster>;
  using Column = Eigen::Matrix<Complex, Eigen::Dynamic, 1, 0, kMaxCluster, 1>;
  using Square = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxCluster, kMaxCluster>;

  // `poles`: the roots of tf's denominator. Uses options.horizon (> 0: exactly this long),
  // resolution, modal_min_samples, horizon_factor (only when every cluster is negligible
  // from the start) and max_samples. Throws InputError for an improper tf or an unstable
  // pole, std::runtime_error beyond max_samples.
  static std::optional<ClusteredStepResponse> simulate(const TransferFunction& tf,
                                                       std::span<const Complex> poles,
                                                       const StepResponseOptions& options = {});

  double final_value() const { return final_value_; }
  int clusters() const { return static_cast<int>(clusters_.size()); }
  int largest_cluster() const;

  std::span<const double> times() const override { return times_; }
  std::span<const double> values() const override { return values_; }
  std::span<const double> slopes() const override { return slopes_; }
  SignalJet at(double t) const override;
  // |slopes()[k]| within 16 ulps of the bound on the slope terms at times()[k].
  bool slope_is_rounding(int k) const override;

 private:
  struct Cluster {
    Column poles;           // the diagonal of J
    Row value;              // u = e_1^T Psi(J)
    Row slope;              // u J
    Row curvature;          // u J^2
    double weight = 1.0;    // 2: upper half-plane (its mirror left out); 1: self-conjugate
    double decay = 0.0;     // -max Re p_i
    double fastest = 0.0;   // max |p_i|
    int size() const { return static_cast<int>(poles.size()); }
    Square bidiagonal() const;
    Row times_bidiagonal(const Row& row) const;  // row J, without forming J
    // w e^{-decay t} sum_i |row_i| t^{m-i} / (m-i)!: bounds |w row e^{Jt} e_m|.
    double bound(const Row& row, double t) const;
    double peak_bound(const Row& row) const;  // max over t >= 0 of bound()
    // Smallest T with bound(row, t) <= level for every t >= T.
    double quiet_after(const Row& row, double level) const;
  };

  ClusteredStepResponse() = default;
  static std::optional<ClusteredStepResponse> decompose(const TransferFunction& tf, std::span<const Complex> poles,
                                                        double kappa);
  void sample(const StepResponseOptions& options, bool start_ladder);

  double final_value_ = 0.0;
  double scale_ = 0.0;
  std::vector<Cluster> clusters_;
  std::vector<double> times_, values_, slopes_;
};

}  // namespace ctrlsweep
