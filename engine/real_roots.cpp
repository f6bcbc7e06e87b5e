#include "real_roots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "input_error.hpp"

namespace ctrlsweep {
namespace {

double evaluate(std::span<const double> c, double x) {
  double value = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) value = value * x + *it;
  return value;
}

// The root of c in [a, b], where c(a) and c(b) have opposite signs and c is monotone.
double solve_monotone(std::span<const double> c, std::span<const double> dc, double a, double b, double fa) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const auto midpoint = [](double lo, double hi) {
    return lo > 0.0 && hi > 4.0 * lo ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
  };
  double x = midpoint(a, b);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double f = evaluate(c, x);
    if (f == 0.0) return x;
    if ((f < 0.0) == (fa < 0.0)) {
      a = x;
      fa = f;
    } else {
      b = x;
    }
    if (b - a <= 4.0 * kEps * std::max(std::abs(a), std::abs(b))) return 0.5 * (a + b);
    const double df = evaluate(dc, x);
    double next = df != 0.0 ? x - f / df : std::numeric_limits<double>::quiet_NaN();
    if (!(next > a && next < b)) next = midpoint(a, b);
    if (std::abs(next - x) <= 2.0 * kEps * std::abs(next)) return next;
    x = next;
  }
  return x;
}

}  // namespace

double root_magnitude_bound(const Polynomial& p) {
  const Polynomial& q = p;  // degree() and coefficient() read past stored leading zeros
  const int n = q.degree();
  if (n < 1) throw InputError("root bound needs a polynomial of degree >= 1");
  const double lead = std::abs(q.leading_coefficient());
  double bound = 0.0;
  for (int i = 0; i < n; ++i) {
    const double ratio = std::abs(q.coefficient(i)) / lead;
    if (ratio == 0.0) continue;
    bound = std::max(bound, std::pow(i == 0 ? ratio / 2.0 : ratio, 1.0 / (n - i)));
  }
  return 2.0 * bound * (1.0 + 1e-12) + std::numeric_limits<double>::min();
}

std::vector<double> real_roots_in(const Polynomial& p, double lo, double hi) {
  if (p.is_zero()) throw InputError("the zero polynomial has no defined roots");
  const int degree = p.degree();
  if (degree < 1) return {};  // a nonzero constant
  // The chain of derivatives in one array: level j (the j-th derivative, degree - j + 1
  // coefficients, lowest first) starts at offset(j); down to the linear one.
  const auto offset = [degree](int j) { return static_cast<std::size_t>(j) * (degree + 1) - j * (j - 1) / 2; };
  const auto level_of = [&](std::vector<double>& chain, int j) {
    return std::span<double>(chain.data() + offset(j), static_cast<std::size_t>(degree - j + 1));
  };
  const int last = degree - 1;  // the linear level
  std::vector<double> chain(offset(last + 1));
  for (int i = 0; i <= degree; ++i) chain[i] = p.coefficient(i);
  for (int j = 1; j <= last; ++j) {
    const std::span<double> c = level_of(chain, j - 1), d = level_of(chain, j);
    for (std::size_t i = 1; i < c.size(); ++i) d[i - 1] = c[i] * static_cast<double>(i);
  }

  std::vector<double> roots;  // roots of the current level, ascending
  std::vector<double> breaks;
  roots.reserve(static_cast<std::size_t>(degree));
  breaks.reserve(static_cast<std::size_t>(degree) + 2);
  {
    const std::span<const double> linear = level_of(chain, last);
    const double root = -linear[0] / linear[1];
    if (root > lo && root < hi) roots.push_back(root);
  }
  for (int level = last - 1; level >= 0; --level) {
    const std::span<const double> c = level_of(chain, level), dc = level_of(chain, level + 1);
    breaks.assign(1, lo);
    breaks.insert(breaks.end(), roots.begin(), roots.end());
    breaks.push_back(hi);
    roots.clear();
    double f_left = evaluate(c, lo);
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
      const double a = breaks[i], b = breaks[i + 1];
      const double f_right = evaluate(c, b);
      if (i > 0 && f_left == 0.0) {
        if (roots.empty() || roots.back() != a) roots.push_back(a);
      } else if (f_right != 0.0 && (f_left < 0.0) != (f_right < 0.0) && f_left != 0.0) {
        roots.push_back(solve_monotone(c, dc, a, b, f_left));
      }
      f_left = f_right;
    }
  }
  return roots;
}

}  // namespace ctrlsweep
