#pragma once
// JSON conventions of the CLI: metric names in snake_case, complex numbers as
// [re, im], polynomials highest power first, NaN and infinities as null.

#include <complex>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/numerics/polynomial.hpp"
#include "engine/transient/frequency_metrics.hpp"
#include "engine/transient/pole_metrics.hpp"
#include "engine/transient/step_metrics.hpp"

namespace ctrlsweep::cli {

using Json = nlohmann::ordered_json;

Json json_number(double value);
Json json_complex_list(const std::vector<std::complex<double>>& values);
Json json_number_list(const std::vector<double>& values);
Json json_polynomial(const Polynomial& p);  // highest power first

// Adds the metric keys as members of `object`.
void add_step_metrics(Json& object, const StepMetrics& m);
void add_frequency_metrics(Json& object, const FrequencyMetrics& m);
void add_pole_metrics(Json& object, const PoleMetrics& m);

}  // namespace ctrlsweep::cli
