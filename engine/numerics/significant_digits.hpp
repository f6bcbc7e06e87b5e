#pragma once
// printf's %.Pg text of a double (P significant digits, trailing zeros dropped, an
// exponent below -4 or from P on), as std::to_chars(general, P) writes it, at a fraction
// of its cost: one extended-precision scaling gives the P digits, exactly except within a
// hair of a rounding tie, where std::to_chars itself decides. A results row formats each
// polynomial coefficient this way (seven per transient point).

#include <string>

namespace ctrlsweep {

// Appends the text of `value` with `digits` significant digits (any digits >= 1; beyond
// 12, and for 0, infinities and NaN, std::to_chars writes it).
void append_significant(std::string& out, double value, int digits);

}  // namespace ctrlsweep
