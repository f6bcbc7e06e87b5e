#pragma once
// Scenario: the one interface a sweep sees for every family of experiments.
// A scenario has a parameter schema (names, defaults, units, ranges), names the
// parameter that the sweep's `methods` axis sets, declares the typed result columns of
// its family, and evaluates one point with a per-thread workspace.
//
// Contract of evaluate(): a pure function of the parameter set (bit-identical results
// whatever thread or workspace runs it, whatever ran in the workspace before). Failures
// of the point itself (an unstable design, a diverging simulation) are returned as a
// status word and a message, never thrown; a thrown InputError means the point's
// parameters are inconsistent (recorded as status `invalid` by the sweep).
//
// Scenarios are immutable and shared by all threads; workspaces belong to one thread.

#include <atomic>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/scenario/parameter_schema.hpp"

namespace ctrlsweep {

enum class Family { kDisturbance, kTransient, kPendubot };
inline constexpr Family kFamilies[] = {Family::kDisturbance, Family::kTransient, Family::kPendubot};
std::string_view to_string(Family family);  // "disturbance" | "transient" | "pendubot"
Family parse_family(std::string_view name);  // InputError for any other name

enum class ColumnType { kReal, kInteger, kText };

struct ResultColumn {
  std::string name;
  ColumnType type = ColumnType::kReal;
  std::string description;
};

// One result cell: NULL (monostate), REAL, INTEGER or TEXT.
using Cell = std::variant<std::monostate, double, long long, std::string>;

// A downsampled time series: samples[k] = {t, signal_1, ..., signal_m}.
struct PointTrace {
  std::vector<std::string> signals;  // names of signal_1..signal_m
  std::vector<std::vector<double>> samples;
};

struct PointOutcome {
  std::string status = "ok";  // "ok" or the family's failure word
  std::string message;        // why, when status != ok
  std::vector<Cell> cells;    // one per result column, in declaration order
  long steps = 0;             // solver steps (0 for exact discretisation)
  long rhs_evaluations = 0;
  PointTrace trace;           // filled only when asked for
};

struct EvaluateOptions {
  bool keep_trace = false;
  int max_trace_samples = 2000;
  const std::atomic<bool>* cancel = nullptr;  // a long run stops with status interrupted
};

// Scratch state owned by one thread (solver memory, buffers). Not copyable.
class ScenarioWorkspace {
 public:
  ScenarioWorkspace() = default;
  ScenarioWorkspace(const ScenarioWorkspace&) = delete;
  ScenarioWorkspace& operator=(const ScenarioWorkspace&) = delete;
  virtual ~ScenarioWorkspace() = default;
};

class Scenario {
 public:
  virtual ~Scenario() = default;

  virtual std::string_view name() const = 0;
  virtual std::string_view description() const = 0;
  virtual Family family() const = 0;
  virtual const ParameterSchema& schema() const = 0;
  // The choice parameter a sweep's `methods` list sets ("method" or "design").
  virtual std::string_view method_parameter() const = 0;
  virtual const std::vector<ResultColumn>& result_columns() const = 0;

  // Throws InputError when the values cannot describe a point (e.g. design = manual
  // without kp and kq). Cheap: builds the design but simulates nothing.
  virtual void check(const ParameterSet& values) const = 0;

  // Swept parameters that cannot change any result, given the fixed values `base` and
  // the names of every swept parameter `varying` (e.g. the DIDF dither amplitude l when
  // kp and kq are designed for each l): one explanation per such parameter, as
  // (parameter, why). A sweep spec warns about them; nothing fails.
  virtual std::vector<std::pair<std::string, std::string>> inert_parameters(
      const ParameterSet& base, const std::vector<std::string_view>& varying) const {
    (void)base;
    (void)varying;
    return {};
  }

  // Whether a point whose method_parameter() is `method` reads `parameter` at all (the
  // DIDF coefficients mean nothing to `none`, CRA's alpha nothing to CDM): a report's
  // legends and series leave out what a method does not use. True for any name the
  // scenario does not know.
  virtual bool uses_parameter(std::string_view method, std::string_view parameter) const {
    (void)method;
    (void)parameter;
    return true;
  }

  virtual std::unique_ptr<ScenarioWorkspace> make_workspace() const = 0;
  virtual PointOutcome evaluate(const ParameterSet& values, ScenarioWorkspace& workspace,
                                const EvaluateOptions& options) const = 0;
};

// Helpers shared by the scenario implementations.
Cell real_cell(double value);  // NULL for NaN (SQL has no NaN); infinities kept

// A result row filled by column name (all NULL to start with); naming a column the
// family does not declare is a programming error (std::logic_error).
class CellRow {
 public:
  explicit CellRow(const std::vector<ResultColumn>& columns)
      : columns_(&columns), cells_(columns.size(), std::monostate{}) {}
  void set(std::string_view name, Cell value);
  std::vector<Cell> take() { return std::move(cells_); }

 private:
  const std::vector<ResultColumn>* columns_;
  std::vector<Cell> cells_;
  std::size_t next_ = 0;  // where the next name is looked up first
};

}  // namespace ctrlsweep
