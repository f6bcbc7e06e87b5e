#include "engine/numerics/real_roots.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

// Level j of the chain of derivatives (the j-th derivative, degree - j + 1 coefficients,
// lowest first) starts at chain_offset(degree, j); the levels run down to the linear one.
std::size_t chain_offset(int degree, int j) {
  return static_cast<std::size_t>(j) * static_cast<std::size_t>(degree + 1) - static_cast<std::size_t>(j * (j - 1) / 2);
}

// Fujiwara: |z| < 2 max_i (|a_i / a_n|, halved for i = 0)^(1 / (n - i)), each term
// rounded up to a power of two: with |a_i / a_n| < 2^(e + 1) the term is below
// 2^((e + 1) / (n - i)), so 2^ceil((e + 1) / (n - i)) bounds it (at most eight times the
// term; the bound only closes a search interval) without a pow per coefficient. With
// `reversed`, the bound for the reversed polynomial s^n p(1/s), whose reciprocal bounds
// the roots of p from below (p(0) != 0 required then).
// std::ilogb of a finite nonzero x from its exponent field, without the library call
// (subnormals, whose field is 0, are left to std::ilogb): the same value.
int binary_exponent(double x) {
  const int field = static_cast<int>((std::bit_cast<std::uint64_t>(x) >> 52) & 0x7ff);
  return field != 0 ? field - 1023 : std::ilogb(x);
}

double fujiwara_bound(std::span<const double> coefficients, int n, bool reversed) {
  const auto at = [&](int i) { return coefficients[static_cast<std::size_t>(reversed ? n - i : i)]; };
  // From the binary exponents, not the quotients (which could underflow to 0 and drop a
  // term): |a_i / a_n| < 2^(e_i - e_n + 1), halved once more for i = 0.
  const double lead = at(n);
  if (!std::isfinite(lead)) return std::numeric_limits<double>::infinity();
  const int lead_exponent = binary_exponent(lead);
  const auto ceil_div = [](int a, int b) { return a >= 0 ? (a + b - 1) / b : -((-a) / b); };
  int exponent = std::numeric_limits<int>::min();
  for (int i = 0; i < n; ++i) {
    const double c = at(i);
    if (c == 0.0) continue;
    if (!std::isfinite(c)) return std::numeric_limits<double>::infinity();
    const int ratio_exponent = binary_exponent(c) - lead_exponent - (i == 0 ? 1 : 0);
    exponent = std::max(exponent, ceil_div(ratio_exponent + 1, n - i));
  }
  if (exponent == std::numeric_limits<int>::min()) return std::numeric_limits<double>::min();  // a_n s^n
  // 2^(exponent + 1) bounds the roots; beyond the finite range, the largest double does
  // (no finite root is larger).
  return exponent >= 1023 ? std::numeric_limits<double>::max()
                          : std::ldexp(2.0, exponent) + std::numeric_limits<double>::min();
}

// c(x) and dc(x) (dc = c', one coefficient fewer) by Horner's rule in one loop: the same
// operations in the same order as two evaluate_lowest_first calls (the same values, bit for
// bit), but two independent chains of multiply-adds, which the processor overlaps; each
// alone is bound by the latency of the one before.
std::pair<double, double> evaluate_with_derivative(std::span<const double> c, std::span<const double> dc, double x) {
  const std::size_t n = c.size();
  if (dc.size() + 1 != n) return {evaluate_lowest_first(c, x), evaluate_lowest_first(dc, x)};
  double value = c[n - 1], slope = 0.0;
  for (std::size_t i = n - 1; i-- > 0;) {
    value = value * x + c[i];
    slope = slope * x + dc[i];
  }
  return {value, slope};
}

// Where Newton starts in a bracket [a, b] of the chain (c(a) = fa and c(b) = fb of opposite
// signs): an end that is a root of c' (`flat_left`, `flat_right`) is a turning point of c.
// Between two turning points, the cubic with zero slope at both ends, fa + (fb - fa)
// (3u^2 - 2u^3), u = (x - a) / (b - a), is solved in closed form; with one, the parabola
// c(end) + c''(end) (x - end)^2 / 2. Newton then usually needs three or four steps where
// a start at the midpoint needed eight to twelve (at the outer bracket, out to the root
// bound, Newton shrinks x only by ~1 - 1/degree per step). NaN when no estimate applies;
// root_in_bracket keeps its safeguards either way.
template <class Curvature>
double start_estimate(double a, double b, double fa, double fb, bool flat_left, bool flat_right,
                      const Curvature& curvature_at) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (flat_left && flat_right) {
    const double rho = fa / (fa - fb);  // in (0, 1): the signs differ
    const double u = 0.5 - std::sin(std::asin(std::clamp(1.0 - 2.0 * rho, -1.0, 1.0)) / 3.0);
    return a + u * (b - a);
  }
  if (flat_left == flat_right) return kNaN;
  const double end = flat_left ? a : b, f_end = flat_left ? fa : fb;
  const double half_width = std::sqrt(-2.0 * f_end / curvature_at(end));  // NaN unless c'' opposes c there
  return flat_left ? end + half_width : end - half_width;
}

// Newton's last step, relative to x, below which a root is returned: 2 eps for the roots
// asked for (the step is then below x's rounding); for the roots of the derivatives, which
// only split the next level into monotone pieces, 1e-6: quadratic convergence puts x - step
// within ~1e-12 relative of the root (a step fewer than full precision), and c at a turning
// point is second order in the error of its position, so a sign read there could only
// change for a pair of roots of c closer than that, below what double precision resolves
// of a double root (~1e-8) anyway.
constexpr double kFullPrecision = 2.0 * std::numeric_limits<double>::epsilon();
constexpr double kBreakPrecision = 1e-6;

double solve_in_bracket(std::span<const double> c, std::span<const double> dc, double a, double b, double fa,
                        double start, double step_tolerance);

}  // namespace

// The root of c in [a, b], where c(a) and c(b) have opposite signs and the bracket holds
// exactly one root (c is monotone there, or the caller has proven it otherwise).
// Newton inside the bracket, with a bisection step (in log scale across decades) whenever
// Newton leaves the bracket or fails to halve the step before last (rtsafe's rule): far
// from the root of a high-degree polynomial Newton shrinks x only by a factor ~ 1 - 1/n
// per step, and without the rule it ran out of iterations decades away from the root.
// `start`, where inside (a, b), replaces the first midpoint (a caller's estimate of the root).
double root_in_bracket(std::span<const double> c, std::span<const double> dc, double a, double b, double fa,
                       double start) {
  return solve_in_bracket(c, dc, a, b, fa, start, kFullPrecision);
}

namespace {

double solve_in_bracket(std::span<const double> c, std::span<const double> dc, double a, double b, double fa,
                        double start, double step_tolerance) {
  const bool started = start > a && start < b;
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const auto midpoint = [](double lo, double hi) {
    return lo > 0.0 && hi > 4.0 * lo ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
  };
  // From 0 the bisection would be linear (a halving per decade and a third); above the
  // roots' lower bound it runs in log scale. c has no root in (0, that bound).
  double x = started ? start : std::numeric_limits<double>::quiet_NaN();
  if (a == 0.0 && fa != 0.0 && !started) {
    const int n = static_cast<int>(c.size()) - 1;
    const double below = 1.0 / fujiwara_bound(c, n, true);
    if (below > 0.0 && below < b) {
      const double f_below = evaluate_lowest_first(c, below);
      if (f_below != 0.0 && (f_below < 0.0) == (fa < 0.0)) {
        a = below;
        fa = f_below;
      }
    }
    // Newton from the Newton polygon's estimate of the smallest root, |c_0 / c_1|, where it
    // lies inside: for a root well below the others it is close, and the bracket's log
    // midpoint may be decades away.
    const double estimate = n >= 1 && c[1] != 0.0 ? std::abs(c[0] / c[1]) : 0.0;
    if (estimate > a && estimate < b) x = estimate;
  }
  if (!(x > a && x < b)) x = midpoint(a, b);
  double step_before_last = b - a, last_step = b - a;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const auto [f, df] = evaluate_with_derivative(c, dc, x);
    if (f == 0.0) return x;
    if ((f < 0.0) == (fa < 0.0)) {
      a = x;
      fa = f;
    } else {
      b = x;
    }
    if (b - a <= 4.0 * kEps * std::max(std::abs(a), std::abs(b))) return 0.5 * (a + b);
    const double step = df != 0.0 ? f / df : std::numeric_limits<double>::quiet_NaN();
    // A Newton step below x's rounding: converged. (x is an end of the bracket by now, and
    // x - step, rounding to x or a neighbour, would fail the bracket test below and send a
    // converged iterate into bisection from the far end.)
    // (A derivative that overflowed makes the step 0 without x being a root.)
    if (std::isfinite(df) && std::abs(step) <= step_tolerance * std::abs(x)) return std::clamp(x - step, a, b);
    double next = x - step;
    if (!(next > a && next < b) || std::abs(next - x) > 0.5 * step_before_last) next = midpoint(a, b);
    if (std::abs(next - x) <= 2.0 * kEps * std::abs(next)) return next;
    step_before_last = last_step;
    last_step = std::abs(next - x);
    x = next;
  }
  return x;
}

}  // namespace

int trimmed_degree(std::span<const double> c) {
  int d = static_cast<int>(c.size()) - 1;
  while (d > 0 && c[static_cast<std::size_t>(d)] == 0.0) --d;
  return d;
}

double root_magnitude_bound(std::span<const double> coefficients) {
  const int n = trimmed_degree(coefficients);
  if (n < 1) throw InputError("root bound needs a polynomial of degree >= 1");
  return fujiwara_bound(coefficients, n, false);
}

double root_magnitude_bound(const Polynomial& p) { return root_magnitude_bound(std::span(p.coefficients())); }

std::size_t real_roots_scratch_size(std::size_t stored_degree) {
  const int degree = static_cast<int>(stored_degree);
  return chain_offset(degree, degree) + stored_degree + 2;  // the chain, then the breaks
}

std::size_t real_roots_in(std::span<const double> coefficients, double lo, double hi, std::span<double> scratch,
                          std::span<double> roots_out) {
  return real_roots_in(coefficients, lo, hi, scratch, roots_out, RealRootsOptions{});
}

std::size_t real_roots_in(std::span<const double> coefficients, double lo, double hi, std::span<double> scratch,
                          std::span<double> roots_out, const RealRootsOptions& options) {
  const int degree = trimmed_degree(coefficients);
  if (degree == 0 && coefficients[0] == 0.0) throw InputError("the zero polynomial has no defined roots");
  if (degree < 1) return 0;  // a nonzero constant
  // p = x^k g with g(0) != 0: the roots of g (a chain k levels shorter, the same roots
  // away from 0; exact, the zeros being exact), and 0 where it lies inside (lo, hi). A loop
  // around a chain of integrators gives |S|^2 slope numerators with a factor x^(n - 1).
  std::size_t k = 0;
  while (coefficients[k] == 0.0) ++k;
  if (k > 0) {
    const std::span<const double> g = coefficients.subspan(k, static_cast<std::size_t>(degree) - k + 1);
    std::size_t count = 0;
    if (options.crossing != 0 && k % 2 == 1 && lo < 0.0) {
      // Below 0 an odd x^k flips the sign of g, and with it the direction asked for; 0
      // itself is a sign change of p = g(0) x^k, rising where g(0) > 0.
      RealRootsOptions negative = options;
      negative.crossing = -options.crossing;
      count = real_roots_in(g, lo, std::min(hi, 0.0), scratch, roots_out, negative);
      if (0.0 < hi) {
        if ((options.crossing > 0) == (g[0] > 0.0)) roots_out[count++] = 0.0;
        count += real_roots_in(g, 0.0, hi, scratch, roots_out.subspan(count), options);
      }
      return count;
    }
    count = real_roots_in(g, lo, hi, scratch, roots_out, options);
    if (lo < 0.0 && 0.0 < hi) {
      std::size_t at = count;
      while (at > 0 && roots_out[at - 1] > 0.0) {
        roots_out[at] = roots_out[at - 1];
        --at;
      }
      roots_out[at] = 0.0;
      ++count;
    }
    return count;
  }
  const auto level_of = [&](int j) {
    return scratch.subspan(chain_offset(degree, j), static_cast<std::size_t>(degree - j + 1));
  };
  const int last = degree - 1;  // the linear level
  for (int i = 0; i <= degree; ++i) scratch[static_cast<std::size_t>(i)] = coefficients[static_cast<std::size_t>(i)];
  for (int j = 1; j <= last; ++j) {
    const std::span<double> c = level_of(j - 1), d = level_of(j);
    derivative_lowest_first(c, d);
  }
  // The roots of the current level, ascending, at the front of roots_out; the breaks of
  // the next level (lo, those roots, hi) after the chain.
  const std::span<double> breaks = scratch.subspan(chain_offset(degree, degree), static_cast<std::size_t>(degree) + 2);
  std::size_t count = 0;
  {
    const std::span<const double> linear = level_of(last);
    const double root = -linear[0] / linear[1];
    // A linear p is the level asked for itself: its slope is the direction of its root.
    const bool wanted = last > 0 || options.crossing == 0 || (options.crossing > 0) == (linear[1] > 0.0);
    if (root > lo && root < hi && wanted) roots_out[count++] = root;
  }
  for (int level = last - 1; level >= 0; --level) {
    const std::span<const double> c = level_of(level), dc = level_of(level + 1);
    std::size_t break_count = 0;
    breaks[break_count++] = lo;
    for (std::size_t i = 0; i < count; ++i) breaks[break_count++] = roots_out[i];
    breaks[break_count++] = hi;
    count = 0;
    // c'' at x: the level two below, or the constant slope of a linear c'.
    const auto curvature_at = [&](double x) {
      return level + 2 <= last ? evaluate_lowest_first(level_of(level + 2), x) : level_of(last)[1];
    };
    double f_left = evaluate_lowest_first(c, lo);
    for (std::size_t i = 0; i + 1 < break_count; ++i) {
      const double a = breaks[i], b = breaks[i + 1];
      const double f_right = evaluate_lowest_first(c, b);
      if (i > 0 && f_left == 0.0) {
        if (count == 0 || roots_out[count - 1] != a) roots_out[count++] = a;
      } else if (f_right != 0.0 && (f_left < 0.0) != (f_right < 0.0) && f_left != 0.0 &&
                 (level > 0 || options.crossing == 0 || (options.crossing > 0) == (f_right > 0.0))) {
        const bool flat_left = i > 0, flat_right = i + 2 < break_count;  // c' = 0 there
        roots_out[count++] =
            solve_in_bracket(c, dc, a, b, f_left, start_estimate(a, b, f_left, f_right, flat_left, flat_right, curvature_at),
                             level == 0 ? options.tolerance : kBreakPrecision);
      }
      f_left = f_right;
    }
  }
  return count;
}

std::vector<double> real_roots_in(const Polynomial& p, double lo, double hi) {
  const std::vector<double>& c = p.coefficients();
  std::vector<double> scratch(real_roots_scratch_size(c.size() - 1));
  std::vector<double> roots(std::max<std::size_t>(c.size() - 1, 1));
  roots.resize(real_roots_in(std::span(c), lo, hi, scratch, roots));
  return roots;
}

}  // namespace ctrlsweep
