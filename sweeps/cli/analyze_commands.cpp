// ctrlsweep analyze step: exact step, frequency and pole metrics of num(s)/den(s).
#include <memory>
#include <ostream>
#include <string>

#include "engine/common/input_error.hpp"
#include "engine/scenario/number_list.hpp"
#include "engine/transient/transient_analysis.hpp"
#include "sweeps/cli/commands.hpp"
#include "sweeps/cli/json_output.hpp"
#include "sweeps/cli/transient_report.hpp"

namespace ctrlsweep::cli {

void build_analyze_command(CLI::App& analyze, const CommandContext& context) {
  std::ostream& out = context.out;
  struct Options {
    std::string den, num;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  analyze.require_subcommand(1);
  CLI::App* step = analyze.add_subcommand(
      "step", "step response metrics (MATLAB stepinfo definitions), frequency and pole metrics");
  step->add_option("--den", o->den, "denominator, highest power first")->required();
  step->add_option("--num", o->num,
                   "numerator, highest power first (default: den's constant term, "
                   "i.e. the all-pole a0/P(s) with unit DC gain)");
  step->add_flag("--json", o->json, "print JSON");
  step->callback([o, &out] {
    const Polynomial den = parse_polynomial(o->den, "--den");
    const Polynomial num =
        o->num.empty() ? Polynomial{den.coefficient(0)} : parse_polynomial(o->num, "--num");
    const TransferFunction tf(num, den);
    if (!tf.is_proper()) {
      throw InputError("--num: the transfer function is improper (numerator degree " +
                       std::to_string(num.degree()) + " > denominator degree " +
                       std::to_string(den.degree()) + ")");
    }
    const TransientAnalysis analysis = analyze_transient(tf);
    if (o->json) {
      Json result;
      result["numerator"] = json_polynomial(num);
      result["denominator"] = json_polynomial(den);
      add_transient_json(result, analysis);
      out << result.dump(2) << "\n";
    } else {
      out << transient_text(analysis);
    }
  });
}

}  // namespace ctrlsweep::cli
