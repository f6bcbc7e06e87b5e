#include "engine/numerics/hessenberg_eigenvalues.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace ctrlsweep {
namespace {

// Iterations allowed per eigenvalue, with an exceptional shift every kExceptionalEvery
// (EISPACK uses 30 and shifts at 10 and 20; random polynomials with doubled complex pairs
// were seen to need 54, and the extra room costs nothing when unused).
constexpr int kMaxIterations = 60;
constexpr int kExceptionalEvery = 10;
// Squares of a bulge column within [kSafeSquares, 1 / kSafeSquares] lose nothing to
// underflow or overflow (entries between ~1e-146 and ~1e146).
constexpr double kSafeSquares = 1e-292;

}  // namespace

bool hessenberg_eigenvalues(Eigen::Ref<Eigen::MatrixXd> a, std::vector<std::complex<double>>& eigenvalues) {
  const int n = static_cast<int>(a.rows());
  const std::size_t first = eigenvalues.size();
  eigenvalues.resize(first + static_cast<std::size_t>(n));
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  // Scaled by the power of two nearest the largest entry (exact), so that the products
  // below neither overflow nor underflow; the eigenvalues are scaled back when stored.
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(i - 1, 0); j < n; ++j) largest = std::max(largest, std::abs(a(i, j)));
  }
  const int exponent = largest > 0.0 && std::isfinite(largest) ? std::ilogb(largest) : 0;
  // Products with exact powers of two: correctly rounded as ldexp is, bit for bit, without
  // a call per entry (where both powers are normal; ldexp itself otherwise).
  const bool normal_powers = exponent >= -1022 && exponent <= 1022;
  const double down = std::ldexp(1.0, -exponent), up = std::ldexp(1.0, exponent);
  const auto scaled_by = [normal_powers](double x, double power, int e) {
    return normal_powers ? x * power : std::ldexp(x, e);
  };
  const auto unscaled = [&](std::complex<double> z) {
    return std::complex<double>(scaled_by(z.real(), up, exponent), scaled_by(z.imag(), up, exponent));
  };
  // The scaled matrix's 1-norm stands in for a zero pair of diagonal entries in the
  // deflation test (as eps * norm there: a subdiagonal entry is negligible below
  // eps^2 * norm).
  double norm = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(i - 1, 0); j < n; ++j) {
      a(i, j) = scaled_by(a(i, j), down, -exponent);
      norm += std::abs(a(i, j));
    }
  }

  const auto store = [&](int index, std::complex<double> value) {
    eigenvalues[first + static_cast<std::size_t>(index)] = unscaled(value);
  };
  // The active block is rows/columns l..nn; eigenvalues below nn are found, those above
  // l belong to blocks still to come. `shift` accumulates the exceptional shifts, which
  // are subtracted from the whole remaining diagonal.
  int nn = n - 1;
  int iterations = 0;
  double shift = 0.0;
  while (nn >= 0) {
    int l = nn;
    for (; l >= 1; --l) {  // a negligible subdiagonal entry splits the matrix
      double s = std::abs(a(l - 1, l - 1)) + std::abs(a(l, l));
      if (s == 0.0) s = kEps * norm;
      if (std::abs(a(l, l - 1)) <= kEps * s) {
        a(l, l - 1) = 0.0;
        break;
      }
    }
    double x = a(nn, nn);
    if (l == nn) {  // a 1 x 1 block
      store(nn, x + shift);
      --nn;
      iterations = 0;
      continue;
    }
    double y = a(nn - 1, nn - 1);
    double w = a(nn, nn - 1) * a(nn - 1, nn);
    if (l == nn - 1) {  // a 2 x 2 block: its eigenvalues in closed form
      const double p = 0.5 * (y - x);
      const double q = p * p + w;
      const double z = std::sqrt(std::abs(q));
      const double mid = x + p;  // the mean of the two diagonal entries
      if (q >= 0.0) {
        // The larger root without cancellation, the smaller from the determinant (EISPACK's
        // x + (p + sign(p) z) cancels when x and p differ in sign: the small root of a
        // quadratic's companion matrix then lost all its digits).
        const double big = mid + std::copysign(z, mid);
        const double small = big != 0.0 ? (x * y - w) / big : 0.0;
        store(nn - 1, big + shift);
        store(nn, small + shift);
      } else {
        store(nn - 1, {mid + shift, z});
        store(nn, {mid + shift, -z});
      }
      nn -= 2;
      iterations = 0;
      continue;
    }
    if (iterations == kMaxIterations) return false;
    if (iterations > 0 && iterations % kExceptionalEvery == 0) {  // break a cycle
      shift += x;
      for (int i = 0; i <= nn; ++i) a(i, i) -= x;
      const double s = std::abs(a(nn, nn - 1)) + std::abs(a(nn - 1, nn - 2));
      x = y = 0.75 * s;
      w = -0.4375 * s * s;
    }
    ++iterations;

    // The double shift's first column (x, y, w: the trailing 2 x 2 block), started at the
    // lowest row m where two consecutive small subdiagonal entries allow it.
    double p = 0.0, q = 0.0, r = 0.0, z = 0.0;
    int m = nn - 2;
    for (; m >= l; --m) {
      z = a(m, m);
      r = x - z;
      double s = y - z;
      p = (r * s - w) / a(m + 1, m) + a(m, m + 1);
      q = a(m + 1, m + 1) - z - r - s;
      r = a(m + 2, m + 1);
      const double inverse = 1.0 / (std::abs(p) + std::abs(q) + std::abs(r));
      p *= inverse;
      q *= inverse;
      r *= inverse;
      if (m == l) break;
      const double u = std::abs(a(m, m - 1)) * (std::abs(q) + std::abs(r));
      const double v = std::abs(p) * (std::abs(a(m - 1, m - 1)) + std::abs(z) + std::abs(a(m + 1, m + 1)));
      if (u <= kEps * v) break;
    }
    for (int i = m + 2; i <= nn; ++i) {
      a(i, i - 2) = 0.0;
      if (i != m + 2) a(i, i - 3) = 0.0;
    }
    // Chase the bulge down the block with 3 x 3 (last: 2 x 2) Householder reflectors.
    for (int k = m; k <= nn - 1; ++k) {
      const bool three = k != nn - 1;
      double squares = 0.0;
      if (k == m) {
        squares = p * p + q * q + r * r;  // (p, q, r) of unit 1-norm from the shift above
      } else {
        p = a(k, k - 1);
        q = a(k + 1, k - 1);
        r = three ? a(k + 2, k - 1) : 0.0;
        squares = p * p + q * q + r * r;
        // The reflector depends only on the direction of (p, q, r): scaled to unit 1-norm
        // (EISPACK) only where its squares could underflow or overflow, which keeps a
        // division off the chase's critical path in the common case.
        x = 1.0;
        if (!(squares > kSafeSquares && squares < 1.0 / kSafeSquares)) {
          x = std::abs(p) + std::abs(q) + std::abs(r);
          if (x != 0.0) {
            const double inverse = 1.0 / x;
            p *= inverse;
            q *= inverse;
            r *= inverse;
          }
          squares = p * p + q * q + r * r;
        }
      }
      const double s = std::copysign(std::sqrt(squares), p);
      if (s == 0.0) continue;
      if (k == m) {
        if (l != m) a(k, k - 1) = -a(k, k - 1);
      } else {
        a(k, k - 1) = -s * x;
      }
      // Divisions are the long-latency operations of the chase: two reciprocals instead
      // of five quotients.
      p += s;
      const double inverse_s = 1.0 / s, inverse_p = 1.0 / p;
      x = p * inverse_s;
      y = q * inverse_s;
      z = r * inverse_s;
      q *= inverse_p;
      r *= inverse_p;
      for (int j = k; j <= nn; ++j) {  // from the left: rows k..k+2
        p = a(k, j) + q * a(k + 1, j);
        if (three) {
          p += r * a(k + 2, j);
          a(k + 2, j) -= p * z;
        }
        a(k + 1, j) -= p * y;
        a(k, j) -= p * x;
      }
      const int last = std::min(nn, k + 3);
      for (int i = l; i <= last; ++i) {  // from the right: columns k..k+2
        p = x * a(i, k) + y * a(i, k + 1);
        if (three) {
          p += z * a(i, k + 2);
          a(i, k + 2) -= p * r;
        }
        a(i, k + 1) -= p * q;
        a(i, k) -= p;
      }
    }
  }
  return true;
}

std::vector<std::complex<double>> general_eigenvalues(const Eigen::MatrixXd& m) {
  std::vector<std::complex<double>> eigenvalues;
  if (m.rows() == 0) return eigenvalues;
  Eigen::MatrixXd h = Eigen::HessenbergDecomposition<Eigen::MatrixXd>(m).matrixH();
  if (hessenberg_eigenvalues(h, eigenvalues)) return eigenvalues;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(m, /*computeEigenvectors=*/false);
  const auto& values = solver.eigenvalues();
  return {values.data(), values.data() + values.size()};
}

}  // namespace ctrlsweep
