#pragma once
// TransferFunction: a SISO rational function num(s)/den(s) with real coefficients.
// Value type (copyable, movable). The constructor trims leading zeros and rejects a zero
// denominator; properness is a query, not an invariant, because improper functions are
// legitimate intermediate results (e.g. a derivative shifter before its roll-off).

#include <complex>
#include <vector>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

class TransferFunction {
 public:
  using Complex = std::complex<double>;

  // Throws InputError when den is the zero polynomial.
  TransferFunction(Polynomial numerator, Polynomial denominator);
  // All-pole a0/P(s): numerator equal to den's constant term, so the DC gain is 1.
  static TransferFunction all_pole(const Polynomial& denominator);

  const Polynomial& numerator() const { return numerator_; }
  const Polynomial& denominator() const { return denominator_; }
  int order() const { return denominator_.degree(); }
  bool is_proper() const { return numerator_.degree() <= denominator_.degree(); }
  bool is_strictly_proper() const;

  Complex operator()(const Complex& s) const;
  Complex frequency_response(double omega) const { return (*this)(Complex(0.0, omega)); }
  // G(0); +/-infinity when den(0) = 0.
  double dc_gain() const;
  std::vector<Complex> poles() const { return denominator_.roots(); }
  std::vector<Complex> zeros() const;

  TransferFunction operator*(const TransferFunction& other) const;
  // Negative feedback around this (forward path) with `feedback` in the return path:
  // G / (1 + G H).
  TransferFunction feedback(const TransferFunction& feedback_path) const;

 private:
  Polynomial numerator_;
  Polynomial denominator_;
};

}  // namespace ctrlsweep
