#include "engine/catalog/loop_metric_columns.hpp"

#include <cmath>

#include "engine/transient/loop_margins.hpp"

namespace ctrlsweep {
namespace {

// NULL for an infinite margin or peak and for NaN: SQL has neither.
Cell finite_cell(double value) { return std::isfinite(value) ? Cell{value} : Cell{}; }

std::vector<Cell> cells_of(const LoopMargins& m) {
  return {finite_cell(m.gain_margin_db),           finite_cell(m.phase_margin_deg),
          finite_cell(m.gain_crossover_frequency), finite_cell(m.phase_crossover_frequency),
          finite_cell(m.delay_margin),             finite_cell(m.sensitivity_peak),
          finite_cell(m.complementary_sensitivity_peak)};
}

}  // namespace

std::vector<ResultColumn> loop_metric_columns() {
  using T = ColumnType;
  return {
      {"gain_margin_db", T::kReal, "gain margin, dB (NULL: infinite, no phase crossover)"},
      {"phase_margin_deg", T::kReal, "phase margin, degrees (NULL: infinite, |L| never crosses 1)"},
      {"gain_crossover_frequency", T::kReal, "where |L(jw)| = 1 for the phase margin, rad/s"},
      {"phase_crossover_frequency", T::kReal, "where L(jw) is real negative for the gain margin, rad/s"},
      {"delay_margin", T::kReal, "smallest added delay that destabilises the loop, s (NULL: infinite)"},
      {"sensitivity_peak", T::kReal, "||S||inf, S = 1/(1+L), absolute (NULL: closed loop unstable)"},
      {"complementary_sensitivity_peak", T::kReal, "||T||inf, T = L/(1+L), absolute (NULL: closed loop unstable)"},
  };
}


std::vector<Cell> loop_metric_cells(const TransferFunction& open_loop) {
  if (!open_loop.is_proper()) return std::vector<Cell>(7, std::monostate{});
  return cells_of(loop_margins(open_loop));
}

std::vector<Cell> loop_metric_cells(const TransferFunction& open_loop,
                                    std::span<const std::complex<double>> closed_loop_poles) {
  if (!open_loop.is_proper()) return std::vector<Cell>(7, std::monostate{});
  return cells_of(loop_margins(open_loop, closed_loop_poles));
}

void set_loop_metrics(CellRow& row, const TransferFunction& open_loop,
                      std::span<const std::complex<double>> closed_loop_poles) {
  static const std::vector<ResultColumn> columns = loop_metric_columns();  // built once, read-only
  std::vector<Cell> cells = loop_metric_cells(open_loop, closed_loop_poles);
  for (std::size_t i = 0; i < columns.size(); ++i) row.set(columns[i].name, std::move(cells[i]));
}

}  // namespace ctrlsweep
