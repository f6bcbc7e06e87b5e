#pragma once
// BasicPolynomial<T>: a polynomial with real (double) or complex coefficients.
//
// Storage order is LOWEST power first: coefficient(i) is the coefficient of s^i, matching
// the spec's a_i notation. Use from_highest_first() for the MATLAB order used on the
// command line and in specs. Value type: cheap to copy and move; no shared state.
//
// Invariant: the coefficient vector is never empty (the zero polynomial is {0}). Leading
// zeros may be present after construction; trimmed() removes them, and degree() reports
// the degree of the trimmed polynomial.

#include <complex>
#include <initializer_list>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace ctrlsweep {

template <typename T>
class BasicPolynomial {
 public:
  using Scalar = T;
  using Complex = std::complex<double>;

  BasicPolynomial() : coefficients_{T(0)} {}
  // Coefficients lowest power first.
  explicit BasicPolynomial(std::vector<T> lowest_first);
  BasicPolynomial(std::initializer_list<T> lowest_first)
      : BasicPolynomial(std::vector<T>(lowest_first)) {}

  static BasicPolynomial from_highest_first(const std::vector<T>& highest_first);
  // Monic polynomial with the given roots: prod (s - r_i). For the real instantiation
  // the roots must come in conjugate pairs; imaginary residue is discarded.
  static BasicPolynomial from_roots(const std::vector<Complex>& roots);

  const std::vector<T>& coefficients() const { return coefficients_; }
  std::vector<T> highest_first() const;
  const T& coefficient(int power) const { return coefficients_.at(power); }
  // Number of stored coefficients minus one (may exceed degree() with leading zeros).
  int size_minus_one() const { return static_cast<int>(coefficients_.size()) - 1; }
  // Degree after trimming leading zeros; the zero polynomial has degree 0.
  int degree() const;
  T leading_coefficient() const { return coefficients_[degree()]; }
  bool is_zero() const;

  BasicPolynomial trimmed() const&;
  BasicPolynomial trimmed() &&;  // the coefficients moved, the leading zeros dropped in place
  BasicPolynomial monic() const;  // throws InputError for the zero polynomial
  BasicPolynomial derivative() const;

  T operator()(const T& s) const;
  Complex evaluate(const Complex& s) const;

  BasicPolynomial operator+(const BasicPolynomial& other) const;
  BasicPolynomial operator-(const BasicPolynomial& other) const;
  BasicPolynomial operator*(const BasicPolynomial& other) const;
  BasicPolynomial operator*(const T& factor) const;

  // Roots of the trimmed polynomial by the eigenvalues of its balanced companion matrix
  // (Francis QR; real coefficients: eigenvalues only, on the stack up to degree 24;
  // complex coefficients: Eigen's PolynomialSolver). Throws InputError for the zero
  // polynomial; a nonzero constant has no roots.
  std::vector<Complex> roots() const;

 private:
  std::vector<T> coefficients_;
};

// The exponent e of the power of two nearest the geometric mean of the roots' magnitudes,
// |c_0 / c_n|^(1/n) (coefficients lowest power first, c_0 and c_n nonzero): p(2^e s') has
// roots of order one. 0 where it is not defined (a zero or non-finite end coefficient).
int root_scale_exponent(std::span<const double> coefficients);

using Polynomial = BasicPolynomial<double>;
using ComplexPolynomial = BasicPolynomial<std::complex<double>>;

extern template class BasicPolynomial<double>;
extern template class BasicPolynomial<std::complex<double>>;

}  // namespace ctrlsweep
