#include "engine/numerics/root_polishing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/numerics/complex_magnitude.hpp"

namespace ctrlsweep {
namespace {

using Complex = std::complex<double>;

struct Evaluation {
  Complex value, slope;
  double scale;  // sum |c_k| |z|^k
};

Evaluation evaluate(std::span<const double> c, Complex z) {
  Evaluation e{c.back(), 0.0, std::abs(c.back())};
  const double r = magnitude(z);
  for (std::size_t i = c.size() - 1; i-- > 0;) {
    e.slope = e.slope * z + e.value;
    e.value = e.value * z + c[i];
    e.scale = e.scale * r + std::abs(c[i]);
  }
  return e;
}

double backward_error(const Evaluation& e) { return e.scale > 0.0 ? magnitude(e.value) / e.scale : 0.0; }

// Whether every root's backward error is within `accepted`: the common case, checked
// without allocating and with |p(z)|^2 (no square root).
bool all_accepted(std::span<const double> c, std::span<const Complex> roots, double accepted) {
  for (const Complex& z : roots) {
    const Evaluation e = evaluate(c, z);
    const double bound = accepted * e.scale;
    if (std::norm(e.value) > bound * bound) return false;
  }
  return true;
}

}  // namespace

double root_backward_error(std::span<const double> coefficients, Complex z) {
  return backward_error(evaluate(coefficients, z));
}

void polish_roots(std::span<const double> c, std::span<Complex> roots) {
  const int n = static_cast<int>(roots.size());
  if (n == 0) return;
  const double accepted = kAcceptedBackwardError * n * std::numeric_limits<double>::epsilon();
  if (all_accepted(c, roots, accepted)) return;
  // Work on one root of each conjugate pair (the upper one) and the real roots; the lower
  // members follow as conjugates.
  std::vector<int> representative;  // indices into roots
  std::vector<int> mirror_of(static_cast<std::size_t>(n), -1);  // lower member -> its upper one
  for (int i = 0; i < n; ++i) {
    if (roots[i].imag() >= 0.0) representative.push_back(i);
  }
  for (int i = 0; i < n; ++i) {
    if (roots[i].imag() >= 0.0) continue;
    int best = -1;
    double distance = std::numeric_limits<double>::infinity();
    for (int j : representative) {
      const double d = std::abs(roots[j] - std::conj(roots[i]));
      if (roots[j].imag() > 0.0 && d < distance) distance = d, best = j;
    }
    if (best < 0) return;  // not conjugate-symmetric: nothing to keep consistent
    mirror_of[i] = best;
  }
  std::vector<double> error(static_cast<std::size_t>(n));
  for (int i : representative) error[i] = backward_error(evaluate(c, roots[i]));
  std::vector<Complex> next(static_cast<std::size_t>(n));
  for (int round = 0; round < kMaxRounds; ++round) {
    bool improved = false;
    for (int i : representative) {
      const Evaluation e = evaluate(c, roots[i]);
      if (e.slope == 0.0) {
        next[i] = roots[i];
        continue;
      }
      const Complex w = e.value / e.slope;
      Complex others = 0.0;
      double nearest = std::numeric_limits<double>::infinity();
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        nearest = std::min(nearest, std::abs(roots[i] - roots[j]));
        if (roots[j] != roots[i]) others += 1.0 / (roots[i] - roots[j]);
      }
      Complex z = roots[i] - w / (1.0 - w * others);
      if (roots[i].imag() == 0.0) z = z.real();
      // Only a step well inside the distance to the nearest other root: a root of a
      // cluster is as uncertain as the cluster's width (two near-equal real roots may be a
      // pair with a tiny imaginary part), and moving it by its own backward error, along
      // the real axis, would only pick another point of that uncertainty.
      const bool isolated = std::abs(z - roots[i]) <= kIsolation * nearest;
      next[i] = isolated && std::isfinite(z.real()) && std::isfinite(z.imag()) ? z : roots[i];
    }
    for (int i : representative) {
      if (next[i] == roots[i]) continue;
      const double candidate = backward_error(evaluate(c, next[i]));
      if (candidate < error[i]) {
        roots[i] = next[i];
        error[i] = candidate;
        improved = true;
      }
    }
    for (int i = 0; i < n; ++i) {
      if (mirror_of[i] >= 0) roots[i] = std::conj(roots[mirror_of[i]]);
    }
    if (!improved) break;
  }
}

}  // namespace ctrlsweep
