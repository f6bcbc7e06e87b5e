#pragma once
// Whether two arrays of doubles are the same bits, element for element: the test of a
// cache that hands back what a fresh computation from the same inputs would give. (==
// takes -0.0 for 0.0, and a result computed from one may differ from the other's in the
// sign of a zero; it also needs equal sizes, which Eigen's operator== only asserts.)

#include <complex>
#include <cstring>
#include <span>

#include <Eigen/Core>

namespace ctrlsweep {

inline bool same_bits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

inline bool same_bits(std::span<const std::complex<double>> a, std::span<const std::complex<double>> b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(std::complex<double>)) == 0);
}

inline bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         same_bits(std::span<const double>(a.data(), static_cast<std::size_t>(a.size())),
                   std::span<const double>(b.data(), static_cast<std::size_t>(b.size())));
}

}  // namespace ctrlsweep
