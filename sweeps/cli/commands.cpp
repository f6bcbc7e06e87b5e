#include "sweeps/cli/commands.hpp"

#include <array>

namespace ctrlsweep::cli {

std::span<const TopLevelCommand> top_level_commands() {
  static constexpr std::array<TopLevelCommand, 10> kCommands{{
      {"design", "design target polynomials and gains", build_design_command},
      {"compare", "side-by-side comparisons of design methods", build_compare_command},
      {"analyze", "analyze a closed-loop transfer function", build_analyze_command},
      {"scenarios", "list the scenarios and their parameters", build_scenarios_command},
      {"simulate", "simulate one disturbance-cancellation run", build_simulate_command},
      {"run", "run (or resume) a sweep spec into a results database", build_run_command},
      {"status", "progress of every sweep in a results database", build_status_command},
      {"query", "run read-only SQL on a results database", build_query_command},
      {"merge", "merge shard databases into one, without duplicates", build_merge_command},
      {"report", "write an HTML/Markdown/CSV report with figures and findings", build_report_command},
  }};
  return kCommands;
}

}  // namespace ctrlsweep::cli
