#include "engine/numerics/separated_real_roots.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "engine/numerics/magnitude_squared.hpp"
#include "engine/numerics/real_roots.hpp"

namespace ctrlsweep {

namespace {

using Array = std::array<double, kSeparatedRootsMaxDegree + 1>;

// g <- |coefficients of g(s) g(-s) in y = s^2| (those of |g(jw)|^2 in x = w^2): for
// roots -r_i, those of prod (y + r_i^2). False, g unchanged, where a coefficient overflows
// or vanishes.
bool graeffe_squaring(std::span<double> g, Array& squared) {
  const std::span<double> out(squared.data(), g.size());
  magnitude_squared_into(g, false, out);
  for (double& c : out) {
    c = std::abs(c);
    if (!(c > 0.0) || !std::isfinite(c)) return false;
  }
  std::copy(out.begin(), out.end(), g.begin());
  return true;
}

// Root estimates e_i = |g_{i-1} / g_i|^(1 / 2^squarings) and the break points between
// them; true where they increase and q's signs at the breaks are certain and alternate.
bool brackets(std::span<const double> q, const Array& g, int squarings, Array& estimates, Array& breaks,
              Array& values) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const int n = static_cast<int>(q.size()) - 1;
  for (int i = 1; i <= n; ++i) {
    double e = g[static_cast<std::size_t>(i - 1)] / g[static_cast<std::size_t>(i)];
    for (int j = 0; j < squarings; ++j) e = std::sqrt(e);
    estimates[static_cast<std::size_t>(i)] = e;
  }
  breaks[0] = 0.0;
  values[0] = q[0];
  for (int i = 1; i <= n; ++i) {
    double x = 0.0;
    if (i == n) {
      x = root_magnitude_bound(q);  // Fujiwara: above every root
    } else {
      const double e = estimates[static_cast<std::size_t>(i)], next = estimates[static_cast<std::size_t>(i + 1)];
      if (!(next > e)) return false;  // the estimates do not separate the roots
      x = std::sqrt(e * next);
    }
    if (!(x > breaks[static_cast<std::size_t>(i - 1)]) || !std::isfinite(x)) return false;
    double value = 0.0, magnitude = 0.0;  // q(x) and sum |q_j| x^j, by Horner
    for (int j = n; j >= 0; --j) {
      value = value * x + q[static_cast<std::size_t>(j)];
      magnitude = magnitude * x + std::abs(q[static_cast<std::size_t>(j)]);
    }
    // Horner's rounding stays below 2n eps sum |q_j| x^j (Higham, Accuracy and Stability
    // of Numerical Algorithms, 5.1); twice that makes the sign certain.
    if (!(std::abs(value) > 4.0 * n * kEps * magnitude)) return false;
    if ((value > 0.0) == (values[static_cast<std::size_t>(i - 1)] > 0.0)) return false;  // no sign change
    breaks[static_cast<std::size_t>(i)] = x;
    values[static_cast<std::size_t>(i)] = value;
  }
  return true;
}

}  // namespace

bool separated_real_roots(std::span<const double> c, std::span<std::complex<double>> roots) {
  const int n = static_cast<int>(c.size()) - 1;
  if (n < 3 || n > kSeparatedRootsMaxDegree || roots.size() < c.size() - 1) return false;
  // q(x) = p(-x): the signs of the odd coefficients flipped (exact).
  Array q{};
  std::array<double, kSeparatedRootsMaxDegree> dq{};
  const bool positive = c[0] > 0.0;
  for (int i = 0; i <= n; ++i) {
    const double ci = c[static_cast<std::size_t>(i)];
    // Normal only: Horner's rounding bound below does not cover underflow to subnormals.
    if (!std::isnormal(ci) || (ci > 0.0) != positive) return false;
    q[static_cast<std::size_t>(i)] = i % 2 == 0 ? ci : -ci;
  }
  // Newton's inequalities hold for every polynomial with real roots:
  // c_i^2 >= c_{i-1} c_{i+1} (i + 1)(n - i + 1) / (i (n - i)). One that fails clearly (beyond
  // rounding) has complex roots: no squaring will bracket them.
  for (int i = 1; i < n; ++i) {
    const double ci = c[static_cast<std::size_t>(i)];
    const double factor = static_cast<double>((i + 1) * (n - i + 1)) / static_cast<double>(i * (n - i));
    if (ci * ci < 0.999 * factor * (c[static_cast<std::size_t>(i - 1)] * c[static_cast<std::size_t>(i + 1)])) {
      return false;
    }
  }
  const std::span<const double> qs(q.data(), static_cast<std::size_t>(n) + 1);
  derivative_lowest_first(qs, dq);
  const std::span<const double> dqs(dq.data(), static_cast<std::size_t>(n));

  // Break points 0 < m_1 < ... < m_{n-1} < bound, with q's sign certain and alternating,
  // from the Newton polygon of one Graeffe squaring of p (it squares the roots, and with
  // them the ratios that the quotients resolve; its estimates start Newton a step closer,
  // 5.4 instead of 6.6 steps per root on the Butterworth-6 ratio sweep), or of p itself
  // where the squaring would overflow; where these do not bracket (neighbouring roots
  // within a factor ~2), of a second squaring.
  Array breaks{}, values{}, estimates{}, g{}, squared{};
  for (int i = 0; i <= n; ++i) g[static_cast<std::size_t>(i)] = std::abs(c[static_cast<std::size_t>(i)]);
  const std::span<double> gs(g.data(), static_cast<std::size_t>(n) + 1);
  const int squarings = graeffe_squaring(gs, squared) ? 1 : 0;  // g untouched where it fails
  bool bracketed = brackets(qs, g, squarings, estimates, breaks, values);
  if (!bracketed && squarings == 1 && graeffe_squaring(gs, squared)) {
    bracketed = brackets(qs, g, 2, estimates, breaks, values);
  }
  if (!bracketed) return false;
  // One root per interval; p's roots are their negatives, ascending from the fastest.
  for (int i = 1; i <= n; ++i) {
    const double x = root_in_bracket(qs, dqs, breaks[static_cast<std::size_t>(i - 1)],
                                     breaks[static_cast<std::size_t>(i)], values[static_cast<std::size_t>(i - 1)],
                                     estimates[static_cast<std::size_t>(i)]);
    roots[static_cast<std::size_t>(n - i)] = std::complex<double>(-x, 0.0);
  }
  return true;
}

}  // namespace ctrlsweep
