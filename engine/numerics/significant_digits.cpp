#include "engine/numerics/significant_digits.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ctrlsweep {
namespace {

// 10^0 ... 10^27: exact in the x87 format's 64-bit mantissa (5^27 < 2^63).
constexpr std::array<long double, 28> kPowersOfTen = [] {
  std::array<long double, 28> p{};
  long double x = 1.0L;
  for (long double& v : p) {
    v = x;
    x *= 10.0L;
  }
  return p;
}();
constexpr int kMaxFastDigits = 12;

void append_exponent(std::string& out, int exponent) {
  out += 'e';
  out += exponent < 0 ? '-' : '+';
  const int magnitude = exponent < 0 ? -exponent : exponent;
  if (magnitude >= 100) out += static_cast<char>('0' + magnitude / 100);
  out += static_cast<char>('0' + magnitude / 10 % 10);
  out += static_cast<char>('0' + magnitude % 10);
}

}  // namespace

void append_significant(std::string& out, double value, int digits) {
  const auto exact = [&] {
    char buffer[64];
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, digits);
    (void)error;  // 64 characters hold any double at 12 or more digits' worth of text
    out.append(buffer, end);
  };
  // The error analysis below needs the x87 format's 64-bit mantissa (where long double is
  // double, 10^23 and up are inexact and the margin too thin): std::to_chars elsewhere.
  if constexpr (std::numeric_limits<long double>::digits < 64) return exact();
  if (digits < 1 || digits > kMaxFastDigits || !std::isfinite(value) || value == 0.0) return exact();
  const long double magnitude = std::abs(value);
  // The decimal exponent from the binary one (floor(e2 log10 2), off by at most one),
  // corrected against the scaled value below.
  int exponent = (std::ilogb(value) * 78913) >> 18;
  const long double lowest = kPowersOfTen[static_cast<std::size_t>(digits - 1)];
  const long double highest = kPowersOfTen[static_cast<std::size_t>(digits)];
  long double scaled = 0.0L;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int shift = digits - 1 - exponent;  // scaled = |value| 10^shift in [10^(P-1), 10^P)
    if (shift > 27 || shift < -27) return exact();
    scaled = shift >= 0 ? magnitude * kPowersOfTen[static_cast<std::size_t>(shift)]
                        : magnitude / kPowersOfTen[static_cast<std::size_t>(-shift)];
    if (scaled < lowest) {
      --exponent;
    } else if (scaled >= highest) {
      ++exponent;
    } else {
      break;
    }
  }
  if (!(scaled >= lowest && scaled < highest)) return exact();
  // One rounding of the product or quotient: a relative error of at most 2^-64, i.e. below
  // 10^P 2^-64 in units of the last digit. Within 2^-56 10^P of a tie, to_chars decides.
  // floor from rint (frndint in the current round-to-nearest mode): std::floor on long
  // double switches the x87 rounding mode around it (two fldcw, a pipeline stall each).
  const long double nearest = std::rint(scaled);
  const long double whole = nearest > scaled ? nearest - 1.0L : nearest;
  const long double fraction = scaled - whole;  // exact: scaled < 10^12 < 2^40
  const long double margin = highest * 0x1p-56L;
  if (std::abs(fraction - 0.5L) <= margin) return exact();
  // Integers below 10^12 < 2^53, converted through double (exact): the direct long double
  // to integer conversion switches the x87 rounding mode (fldcw) around a fistp, which
  // stalled this function to several times its cost.
  const auto to_integer = [](long double integral) {
    return static_cast<std::uint64_t>(static_cast<double>(integral));
  };
  auto number = to_integer(whole) + (fraction > 0.5L ? 1u : 0u);
  if (number == to_integer(highest)) {  // 9.99...95 rounds up to 10.0...
    number = to_integer(lowest);
    ++exponent;
  }
  char text[kMaxFastDigits];
  for (int i = digits - 1; i >= 0; --i) {
    text[i] = static_cast<char>('0' + number % 10);
    number /= 10;
  }
  int significant = digits;  // trailing zeros are not written
  while (significant > 1 && text[significant - 1] == '0') --significant;
  if (value < 0.0) out += '-';
  if (exponent < -4 || exponent >= digits) {
    out += text[0];
    if (significant > 1) {
      out += '.';
      out.append(text + 1, static_cast<std::size_t>(significant - 1));
    }
    append_exponent(out, exponent);
  } else if (exponent >= 0) {
    const int integer_digits = exponent + 1;
    out.append(text, static_cast<std::size_t>(integer_digits));
    if (significant > integer_digits) {
      out += '.';
      out.append(text + integer_digits, static_cast<std::size_t>(significant - integer_digits));
    }
  } else {
    out += "0.";
    out.append(static_cast<std::size_t>(-exponent - 1), '0');
    out.append(text, static_cast<std::size_t>(significant));
  }
}

}  // namespace ctrlsweep
