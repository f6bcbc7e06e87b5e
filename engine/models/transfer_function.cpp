#include "engine/models/transfer_function.hpp"

#include <limits>
#include <utility>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {

TransferFunction::TransferFunction(Polynomial numerator, Polynomial denominator)
    : numerator_(std::move(numerator).trimmed()), denominator_(std::move(denominator).trimmed()) {
  if (denominator_.is_zero()) throw InputError("transfer function denominator is zero");
}

TransferFunction TransferFunction::all_pole(const Polynomial& denominator) {
  return TransferFunction(Polynomial{denominator.coefficient(0)}, denominator);
}

bool TransferFunction::is_strictly_proper() const {
  return numerator_.is_zero() || numerator_.degree() < denominator_.degree();
}

std::complex<double> TransferFunction::operator()(const Complex& s) const {
  return numerator_.evaluate(s) / denominator_.evaluate(s);
}

double TransferFunction::dc_gain() const {
  const double den0 = denominator_.coefficient(0);
  const double num0 = numerator_.coefficient(0);
  if (den0 == 0.0) {
    return num0 == 0.0 ? std::numeric_limits<double>::quiet_NaN()
                       : (num0 > 0 ? 1.0 : -1.0) * std::numeric_limits<double>::infinity();
  }
  return num0 / den0;
}

std::vector<std::complex<double>> TransferFunction::zeros() const {
  if (numerator_.is_zero()) return {};
  return numerator_.roots();
}

TransferFunction TransferFunction::operator*(const TransferFunction& other) const {
  return TransferFunction(numerator_ * other.numerator_, denominator_ * other.denominator_);
}

TransferFunction TransferFunction::feedback(const TransferFunction& feedback_path) const {
  return TransferFunction(numerator_ * feedback_path.denominator_,
                          denominator_ * feedback_path.denominator_ +
                              numerator_ * feedback_path.numerator_);
}

}  // namespace ctrlsweep
