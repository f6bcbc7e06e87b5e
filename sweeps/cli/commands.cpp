#include "sweeps/cli/commands.hpp"

#include <array>
#include <map>
#include <memory>
#include <string>

#include "engine/catalog/scenario_catalog.hpp"
#include "sweeps/cli/completion.hpp"

namespace ctrlsweep::cli {
namespace {

// One example per command path, shown at the end of its --help.
const std::map<std::string, std::string, std::less<>>& examples() {
  static const std::map<std::string, std::string, std::less<>> table = {
      {"", "ctrlsweep run sweeps/specs/demo_didf_frequency.toml --db out/demo.db && "
           "ctrlsweep report --db out/demo.db --out out/demo-report"},
      {"design", "ctrlsweep design cra --order 4"},
      {"design cra", "ctrlsweep design cra --order 4 --alpha 2.45 --tau 1 --json"},
      {"design cdm", "ctrlsweep design cdm --order 4 --gamma 2.5,2,2 --tau 1"},
      {"design scale", "ctrlsweep design scale --poly \"1,3.8637,7.4641,9.1416,7.4641,3.8637,1\" --k 1.1 --mode ratio"},
      {"design pendubot", "ctrlsweep design pendubot --k 1.1 --reference 1"},
      {"design didf", "ctrlsweep design didf --scenario didf_ex2 --method nyquist --check-l 1.02,1.05"},
      {"compare", "ctrlsweep compare cra-cdm --min-order 3 --max-order 8"},
      {"compare cra-cdm", "ctrlsweep compare cra-cdm --min-order 3 --max-order 8 --alpha 2.45"},
      {"analyze", "ctrlsweep analyze step --den \"1,21,130,218,180\""},
      {"analyze step", "ctrlsweep analyze step --den \"1,21,130,218,180\" --num 180 --json"},
      {"scenarios", "ctrlsweep scenarios --json"},
      {"simulate", "ctrlsweep simulate didf_ex1 --set method=afc_fixed --set w_d=110 --trace run.csv"},
      {"run", "ctrlsweep run sweeps/specs/demo_didf_frequency.toml --check --db demo.db   "
              "(then the same without --check)"},
      {"status", "ctrlsweep status --db out/demo.db"},
      {"query", "ctrlsweep query --db out/demo.db --format csv "
                "\"SELECT method, avg(attenuation_db) FROM v_disturbance GROUP BY method\""},
      {"merge", "ctrlsweep merge --out all.db shard-0.db shard-1.db"},
      {"report", "ctrlsweep report --db out/demo.db --out out/demo-report"},
      {"completion", "source <(ctrlsweep completion bash)"},
  };
  return table;
}

}  // namespace

std::string_view command_example(std::string_view path) {
  const auto it = examples().find(path);
  return it == examples().end() ? std::string_view() : std::string_view(it->second);
}

void add_examples(CLI::App& command, const std::string& path) {
  if (const std::string_view example = command_example(path); !example.empty()) {
    command.footer("\nExample:\n  " + std::string(example) + "\n");
  }
  for (CLI::App* sub : command.get_subcommands([](CLI::App*) { return true; })) {
    add_examples(*sub, path.empty() ? sub->get_name() : path + " " + sub->get_name());
  }
}

void build_every_command(CLI::App& app, const CommandContext& context) {
  for (const TopLevelCommand& command : top_level_commands()) {
    command.build(*app.add_subcommand(command.name, command.description), context);
  }
}

void build_completion_command(CLI::App& completion, const CommandContext& context) {
  auto shell = std::make_shared<std::string>("bash");
  completion.add_option("shell", *shell, "the shell: bash (the only one so far)")
      ->check(CLI::IsMember({"bash"}))
      ->capture_default_str();
  completion.callback([shell, context] {
    // Every command's tree, built here only: the completion is generated from it (the
    // shell option keeps `shell` alive; bash is its only value).
    CLI::App full{"ctrlsweep", "ctrlsweep"};
    full.set_version_flag("--version", "");
    build_every_command(full, context);
    std::vector<std::string> scenarios;  // what `simulate` accepts: the disturbance family
    for (const auto& s : scenario_registry()) {
      if (s->family() == Family::kDisturbance) scenarios.emplace_back(s->name());
    }
    context.out << bash_completion_script(full, scenarios);
  });
}

std::span<const TopLevelCommand> top_level_commands() {
  static constexpr std::array<TopLevelCommand, 11> kCommands{{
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
      {"completion", "print a shell completion script (bash)", build_completion_command},
  }};
  return kCommands;
}

}  // namespace ctrlsweep::cli
