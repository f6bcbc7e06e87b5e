#pragma once
// Text and JSON renderings of a TransientAnalysis, shared by the design and analyze
// commands.

#include <complex>
#include <string>
#include <vector>

#include "engine/transient/transient_analysis.hpp"
#include "sweeps/cli/json_output.hpp"

namespace ctrlsweep::cli {

std::string format_roots(const std::vector<std::complex<double>>& roots);
// Adds "poles" and every step, frequency and pole metric as members of `object`.
void add_transient_json(Json& object, const TransientAnalysis& analysis);
std::string transient_text(const TransientAnalysis& analysis);

}  // namespace ctrlsweep::cli
