#include "engine/numerics/polynomial.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <span>
#include <utility>

#include <unsupported/Eigen/Polynomials>

#include "engine/common/input_error.hpp"
#include "engine/numerics/balancing.hpp"
#include "engine/numerics/hessenberg_eigenvalues.hpp"
#include "engine/numerics/root_polishing.hpp"
#include "engine/numerics/separated_real_roots.hpp"

namespace ctrlsweep {
namespace {

template <typename T>
bool is_zero_value(const T& value) {
  return value == T(0);
}

template <typename T>
T from_complex(const std::complex<double>& value) {
  if constexpr (std::is_same_v<T, double>) {
    return value.real();
  } else {
    return value;
  }
}

// Eigenvalues of the balanced companion matrix of a real polynomial (lowest power first,
// nonzero constant and leading coefficients) and, up to degree kStackDegree, without heap
// allocation. The companion matrix is upper Hessenberg already, so the QR iteration runs
// on it directly (hessenberg_eigenvalues.hpp); Eigen's PolynomialSolver also computed
// Schur vectors and eigenvectors, and its EigenSolver a Hessenberg reduction.
constexpr int kStackDegree = 24;

template <typename Matrix>
void companion_roots(std::span<const double> coefficients, std::vector<std::complex<double>>& roots) {
  const int n = static_cast<int>(coefficients.size()) - 1;
  // The roots of p(2^e s') = sum c_i 2^{e i} s'^i, e rounding log2 |c_0 / c_n|^(1/n), are of
  // order one: the QR and the polishing then work at unit scale whatever the time scale of
  // the system (at 1e-3 and below the unscaled QR's roots had lost up to 1e-5), and the
  // scaling by powers of two is exact both ways. (c_i 2^{e (i - n)}: the same roots, the
  // coefficients of order one too.)
  const int exponent = root_scale_exponent(coefficients);
  std::array<double, kStackDegree + 1> stack{};
  std::vector<double> heap;
  std::span<const double> c = coefficients;
  if (exponent != 0) {
    std::span<double> scaled(stack.data(), stack.size());
    if (coefficients.size() > stack.size()) {
      heap.resize(coefficients.size());
      scaled = heap;
    }
    scaled = scaled.first(coefficients.size());
    for (int i = 0; i <= n; ++i) scaled[i] = std::ldexp(coefficients[i], exponent * (i - n));
    c = scaled;
  }
  Matrix a = Matrix::Zero(n, n);
  for (int i = 1; i < n; ++i) a(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) a(i, n - 1) = -c[i] / c[n];
  // Balanced first: the companion matrix of a polynomial whose coefficients span many
  // decades is otherwise badly scaled.
  balance_by_powers_of_two(a, static_cast<Eigen::VectorXd*>(nullptr));
  const std::size_t first = roots.size();
  if (!hessenberg_eigenvalues(a, roots)) throw InputError("polynomial roots: the QR iteration did not converge");
  // As accurate as the coefficients allow (root_polishing.hpp): a no-op where the QR's
  // roots already have backward errors of a few ulps.
  polish_roots(c, std::span(roots).subspan(first));
  if (exponent != 0) {
    for (std::size_t i = first; i < roots.size(); ++i) {
      roots[i] = {std::ldexp(roots[i].real(), exponent), std::ldexp(roots[i].imag(), exponent)};
    }
  }
}

}  // namespace

int root_scale_exponent(std::span<const double> coefficients) {
  const int n = static_cast<int>(coefficients.size()) - 1;
  if (n < 1) return 0;
  const double spread = (std::log2(std::abs(coefficients[0])) - std::log2(std::abs(coefficients[n]))) / n;
  return std::isfinite(spread) ? static_cast<int>(std::lround(spread)) : 0;
}

template <typename T>
BasicPolynomial<T>::BasicPolynomial(std::vector<T> lowest_first)
    : coefficients_(std::move(lowest_first)) {
  if (coefficients_.empty()) coefficients_.push_back(T(0));
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::from_highest_first(const std::vector<T>& highest_first) {
  return BasicPolynomial(std::vector<T>(highest_first.rbegin(), highest_first.rend()));
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::from_roots(const std::vector<Complex>& roots) {
  std::vector<Complex> product{Complex(1.0)};
  for (const Complex& root : roots) {
    std::vector<Complex> next(product.size() + 1, Complex(0.0));
    for (std::size_t i = 0; i < product.size(); ++i) {
      next[i + 1] += product[i];
      next[i] -= root * product[i];
    }
    product = std::move(next);
  }
  std::vector<T> coefficients;
  coefficients.reserve(product.size());
  for (const Complex& c : product) coefficients.push_back(from_complex<T>(c));
  return BasicPolynomial(std::move(coefficients));
}

template <typename T>
std::vector<T> BasicPolynomial<T>::highest_first() const {
  const auto end = coefficients_.begin() + degree() + 1;
  return {std::make_reverse_iterator(end), coefficients_.rend()};
}

template <typename T>
int BasicPolynomial<T>::degree() const {
  int d = size_minus_one();
  while (d > 0 && is_zero_value(coefficients_[d])) --d;
  return d;
}

template <typename T>
bool BasicPolynomial<T>::is_zero() const {
  return std::all_of(coefficients_.begin(), coefficients_.end(),
                     [](const T& c) { return is_zero_value(c); });
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::trimmed() const& {
  return BasicPolynomial(std::vector<T>(coefficients_.begin(), coefficients_.begin() + degree() + 1));
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::trimmed() && {
  coefficients_.resize(static_cast<std::size_t>(degree()) + 1);
  return std::move(*this);
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::monic() const {
  if (is_zero()) throw InputError("cannot normalise the zero polynomial");
  BasicPolynomial result = trimmed();
  const T lead = result.leading_coefficient();
  for (T& c : result.coefficients_) c /= lead;
  return result;
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::derivative() const {
  if (coefficients_.size() <= 1) return BasicPolynomial();
  std::vector<T> result(coefficients_.size() - 1);
  for (std::size_t i = 1; i < coefficients_.size(); ++i) {
    result[i - 1] = coefficients_[i] * static_cast<double>(i);
  }
  return BasicPolynomial(std::move(result));
}

template <typename T>
T BasicPolynomial<T>::operator()(const T& s) const {
  T value(0);
  for (auto it = coefficients_.rbegin(); it != coefficients_.rend(); ++it) value = value * s + *it;
  return value;
}

template <typename T>
std::complex<double> BasicPolynomial<T>::evaluate(const Complex& s) const {
  // The product written out: std::complex's operator* adds a NaN/infinity check with a
  // library call, several times the arithmetic (same result for finite values).
  double re = 0.0, im = 0.0;
  for (auto it = coefficients_.rbegin(); it != coefficients_.rend(); ++it) {
    const Complex c(*it);
    const double next_re = re * s.real() - im * s.imag() + c.real();
    im = re * s.imag() + im * s.real() + c.imag();
    re = next_re;
  }
  return {re, im};
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::operator+(const BasicPolynomial& other) const {
  std::vector<T> result(std::max(coefficients_.size(), other.coefficients_.size()), T(0));
  for (std::size_t i = 0; i < coefficients_.size(); ++i) result[i] += coefficients_[i];
  for (std::size_t i = 0; i < other.coefficients_.size(); ++i) result[i] += other.coefficients_[i];
  return BasicPolynomial(std::move(result));
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::operator-(const BasicPolynomial& other) const {
  return *this + other * T(-1);
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::operator*(const BasicPolynomial& other) const {
  std::vector<T> result(coefficients_.size() + other.coefficients_.size() - 1, T(0));
  for (std::size_t i = 0; i < coefficients_.size(); ++i) {
    for (std::size_t j = 0; j < other.coefficients_.size(); ++j) {
      result[i + j] += coefficients_[i] * other.coefficients_[j];
    }
  }
  return BasicPolynomial(std::move(result));
}

template <typename T>
BasicPolynomial<T> BasicPolynomial<T>::operator*(const T& factor) const {
  std::vector<T> result = coefficients_;
  for (T& c : result) c *= factor;
  return BasicPolynomial(std::move(result));
}

template <typename T>
std::vector<std::complex<double>> BasicPolynomial<T>::roots() const {
  if (is_zero()) throw InputError("the zero polynomial has no defined roots");
  const int d = degree();
  if (d == 0) return {};
  // Roots at the origin are split off exactly: the companion matrix of a polynomial with
  // a zero constant term is singular and balancing handles it poorly.
  int zeros_at_origin = 0;
  while (zeros_at_origin < d && is_zero_value(coefficients_[zeros_at_origin])) ++zeros_at_origin;
  std::vector<Complex> result(zeros_at_origin, Complex(0.0));
  const int reduced_degree = d - zeros_at_origin;
  if constexpr (std::is_same_v<T, double>) {
    if (reduced_degree > 0 && reduced_degree <= kStackDegree) {
      const std::span<const double> reduced(coefficients_.data() + zeros_at_origin,
                                            static_cast<std::size_t>(reduced_degree) + 1);
      // Real, negative roots that the coefficients separate are proven and solved directly
      // (separated_real_roots.hpp); everything else goes to the QR iteration.
      const std::size_t first = result.size();
      result.resize(first + static_cast<std::size_t>(reduced_degree));
      if (!separated_real_roots(reduced, std::span(result).subspan(first))) {
        result.resize(first);
        using Stack = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kStackDegree, kStackDegree>;
        companion_roots<Stack>(reduced, result);
      }
    } else if (reduced_degree > 0) {
      const std::span<const double> reduced(coefficients_.data() + zeros_at_origin,
                                            static_cast<std::size_t>(reduced_degree) + 1);
      companion_roots<Eigen::MatrixXd>(reduced, result);
    }
  } else if (reduced_degree > 0) {
    Eigen::Matrix<T, Eigen::Dynamic, 1> reduced(reduced_degree + 1);
    for (int i = 0; i <= reduced_degree; ++i) reduced[i] = coefficients_[zeros_at_origin + i];
    Eigen::PolynomialSolver<T, Eigen::Dynamic> solver(reduced);
    const auto& eigen_roots = solver.roots();
    for (Eigen::Index i = 0; i < eigen_roots.size(); ++i) result.emplace_back(eigen_roots[i]);
  }
  // Deterministic order: by real part, then imaginary part.
  std::sort(result.begin(), result.end(), [](const Complex& a, const Complex& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return result;
}

template class BasicPolynomial<double>;
template class BasicPolynomial<std::complex<double>>;

}  // namespace ctrlsweep
