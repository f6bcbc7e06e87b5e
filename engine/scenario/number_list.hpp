#pragma once
// Parsing of comma-separated number lists from the command line and sweep specs ("1,21,130,218,180").
// Errors name the option, the offending entry and its position, and are thrown as
// InputError (exit code 2).

#include <complex>
#include <string>
#include <string_view>
#include <vector>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

// Finite numbers separated by commas (spaces allowed). Throws InputError for an empty
// list, an empty entry, a non-numeric entry or a non-finite value.
std::vector<double> parse_number_list(std::string_view text, std::string_view option);

// A polynomial written highest power first. Throws InputError as above and when
// the leading coefficient is zero.
Polynomial parse_polynomial(std::string_view text, std::string_view option);

// Complex numbers separated by commas: "-1+1j, -1-1j, -9, 2.5j" (i or j). Throws
// InputError as above.
std::vector<std::complex<double>> parse_complex_list(std::string_view text, std::string_view option);

}  // namespace ctrlsweep
