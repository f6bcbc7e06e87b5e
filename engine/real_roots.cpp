#include "real_roots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "input_error.hpp"

namespace ctrlsweep {
namespace {

double evaluate(const std::vector<double>& c, double x) {
  double value = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) value = value * x + *it;
  return value;
}

// The root of c in [a, b], where c(a) and c(b) have opposite signs and c is monotone.
double solve_monotone(const std::vector<double>& c, const std::vector<double>& dc, double a, double b,
                      double fa) {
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
  const Polynomial q = p.trimmed();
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
  // chain[j] = j-th derivative, down to degree 1.
  std::vector<std::vector<double>> chain{p.trimmed().coefficients()};
  while (chain.back().size() > 2) {
    const std::vector<double>& c = chain.back();
    std::vector<double> d(c.size() - 1);
    for (std::size_t i = 1; i < c.size(); ++i) d[i - 1] = c[i] * static_cast<double>(i);
    chain.push_back(std::move(d));
  }
  if (chain.front().size() < 2) return {};  // a nonzero constant

  std::vector<double> roots;  // roots of the current level, ascending
  {
    const std::vector<double>& linear = chain.back();
    const double root = -linear[0] / linear[1];
    if (root > lo && root < hi) roots.push_back(root);
  }
  std::vector<double> breaks;
  for (int level = static_cast<int>(chain.size()) - 2; level >= 0; --level) {
    const std::vector<double>& c = chain[level];
    const std::vector<double>& dc = chain[level + 1];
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
