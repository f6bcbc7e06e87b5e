// ctrlsweep design {cra, cdm, scale, pendubot} and ctrlsweep compare cra-cdm.
#include <memory>
#include <ostream>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/catalog/transient_scenario.hpp"
#include "engine/common/input_error.hpp"
#include "engine/design/cdm.hpp"
#include "engine/design/characteristic_ratios.hpp"
#include "engine/design/cra.hpp"
#include "engine/design/k_scaling.hpp"
#include "engine/pendubot/pendubot.hpp"
#include "engine/scenario/number_list.hpp"
#include "engine/transient/transient_analysis.hpp"
#include "sweeps/cli/commands.hpp"
#include "sweeps/cli/json_output.hpp"
#include "sweeps/cli/number_validators.hpp"
#include "sweeps/cli/text_table.hpp"
#include "sweeps/cli/transient_report.hpp"

namespace ctrlsweep::cli {
namespace {

std::string format_list(const std::vector<double>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += (i ? ", " : "") + format_number(values[i]);
  }
  return out;
}

Json ratios_json(const Polynomial& p) {
  const CoefficientRatios r = coefficient_ratios(p);
  const LipatovSokolovTest ls = lipatov_sokolov(r.alpha);
  Json o;
  o["alpha"] = json_number_list(r.alpha);
  o["beta"] = json_number_list(r.beta);
  o["tau"] = json_number(r.tau);
  o["lipatov_sokolov"] = {
      {"stability_condition", ls.stability_condition_holds ? "holds" : "fails"},
      {"stability_corollary", ls.stability_corollary_holds ? "holds" : "fails"},
      {"instability_condition", ls.instability_condition_holds ? "holds" : "fails"},
      {"min_adjacent_product", json_number(ls.min_adjacent_product)},
  };
  return o;
}

std::string ratios_text(const Polynomial& p) {
  const CoefficientRatios r = coefficient_ratios(p);
  const LipatovSokolovTest ls = lipatov_sokolov(r.alpha);
  return fmt::format(
      "alpha (characteristic ratios) : {}\n"
      "beta  (pulsatances)           : {}\n"
      "tau   (a1/a0)                 : {}\n"
      "Lipatov-Sokolov (sufficient)  : stability condition {}, corollary {}, instability "
      "condition {} (min alpha_i alpha_i+1 = {})\n",
      format_list(r.alpha), format_list(r.beta), format_number(r.tau),
      ls.stability_condition_holds ? "holds" : "fails",
      ls.stability_corollary_holds ? "holds" : "fails",
      ls.instability_condition_holds ? "holds" : "fails", format_number(ls.min_adjacent_product));
}

// Shared output of the single-polynomial design commands.
void print_design(std::ostream& out, bool json, Json header, const std::string& title,
                  const Polynomial& p) {
  const TransientAnalysis analysis = analyze_transient(TransferFunction::all_pole(p));
  if (json) {
    header["polynomial"] = json_polynomial(p);
    header["monic_polynomial"] = json_polynomial(p.monic());
    header.update(ratios_json(p));
    add_transient_json(header, analysis);
    out << header.dump(2) << "\n";
    return;
  }
  out << title << "\n";
  out << "P(s) (highest power first)    : " << format_list(p.highest_first()) << "\n";
  out << ratios_text(p);
  out << transient_text(analysis);
}

// The orders a sweep spec accepts (kMaxDesignOrder): a larger one is refused before any
// work, with the reason, rather than left to run for minutes.
void require_design_order(std::string_view option, int order) {
  if (order > kMaxDesignOrder) {
    throw InputError(fmt::format("{} {}: the design order must lie in 2..{} (as in sweep specs)", option, order,
                                 kMaxDesignOrder));
  }
}

void add_cra(CLI::App& design, std::ostream& out) {
  auto options = std::make_shared<CraDesignOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = design.add_subcommand("cra", "characteristic ratio assignment target polynomial");
  cmd->add_option("--order", options->order, "polynomial order n (>= 2)")->required();
  cmd->add_option("--alpha", options->alpha, "alpha_1 (paper: 2.45)")->check(finite_number(true))->capture_default_str();
  cmd->add_option("--tau", options->tau, "generalized time constant a1/a0")->check(finite_number(true))->capture_default_str();
  cmd->add_flag("--json", *json, "print JSON");
  cmd->callback([options, json, &out] {
    require_design_order("--order", options->order);
    const Polynomial p = cra_polynomial(*options);
    Json header;
    header["design"] = "cra";
    header["order"] = options->order;
    header["alpha_design"] = options->alpha;
    print_design(out, *json, header,
                 fmt::format("CRA design: order {}, alpha {}, tau {} (a0 = 1)", options->order,
                             format_number(options->alpha), format_number(options->tau)),
                 p);
  });
}

void add_cdm(CLI::App& design, std::ostream& out) {
  auto options = std::make_shared<CdmDesignOptions>();
  auto gamma_text = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = design.add_subcommand("cdm", "coefficient diagram method target polynomial");
  cmd->add_option("--order", options->order, "polynomial order n (>= 2)")->required();
  cmd->add_option("--gamma", *gamma_text,
                  "stability indices gamma_1,...,gamma_{n-1} (default: Manabe standard form)");
  cmd->add_option("--tau", options->tau, "equivalent time constant a1/a0")->check(finite_number(true))->capture_default_str();
  cmd->add_flag("--json", *json, "print JSON");
  cmd->callback([options, gamma_text, json, &out] {
    require_design_order("--order", options->order);
    if (!gamma_text->empty()) options->gamma = parse_number_list(*gamma_text, "--gamma");
    const Polynomial p = cdm_polynomial(*options);
    const std::vector<double> gamma =
        options->gamma.empty() ? cdm_standard_indices(options->order) : options->gamma;
    const std::vector<double> limits = cdm_stability_limits(gamma);
    Json header;
    header["design"] = "cdm";
    header["order"] = options->order;
    header["gamma"] = json_number_list(gamma);
    header["gamma_limits"] = json_number_list(limits);
    Json above = Json::array();
    for (std::size_t i = 0; i < gamma.size(); ++i) above.push_back(gamma[i] > limits[i]);
    header["gamma_above_limits"] = above;
    print_design(out, *json, header,
                 fmt::format("CDM design: order {}, tau {}, gamma = [{}], gamma* = [{}]",
                             options->order, format_number(options->tau), format_list(gamma),
                             format_list(limits)),
                 p);
  });
}

void add_scale(CLI::App& design, std::ostream& out) {
  struct Options {
    std::string poly;
    double k = 1.0;
    std::string mode = "ratio";
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = design.add_subcommand(
      "scale", "Theorem 1 (pulsatance) or Theorem 2 (ratio) k-scaling of an all-pole a0/P(s)");
  cmd->add_option("--poly", o->poly, "P(s), highest power first, e.g. \"1,3.8637,7.4641\"")->required();
  cmd->add_option("--k", o->k, "scaling factor k > 0")->required();
  cmd->add_option("--mode", o->mode, "ratio | pulsatance")->capture_default_str();
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &out] {
    const Polynomial p = parse_polynomial(o->poly, "--poly");
    const KScaling scaling = parse_k_scaling(o->mode);
    const Polynomial scaled = apply_k_scaling(p, o->k, scaling);
    const TransientAnalysis before = analyze_transient(TransferFunction::all_pole(p));
    const TransientAnalysis after = analyze_transient(TransferFunction::all_pole(scaled));
    if (o->json) {
      Json result;
      result["mode"] = std::string(to_string(scaling));
      result["k"] = o->k;
      for (auto [name, poly, analysis] : {std::tuple{"original", &p, &before},
                                          std::tuple{"scaled", &scaled, &after}}) {
        Json entry;
        entry["polynomial"] = json_polynomial(*poly);
        entry.update(ratios_json(*poly));
        add_transient_json(entry, *analysis);
        result[name] = entry;
      }
      out << result.dump(2) << "\n";
      return;
    }
    out << fmt::format("{} scaling by k = {}\n\n", to_string(scaling), format_number(o->k));
    out << "original P(s): " << format_list(p.highest_first()) << "\n" << ratios_text(p)
        << transient_text(before) << "\n";
    out << "scaled P'(s):  " << format_list(scaled.highest_first()) << "\n" << ratios_text(scaled)
        << transient_text(after);
  });
}

void add_pendubot(CLI::App& design, std::ostream& out) {
  auto options = std::make_shared<PendubotOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = design.add_subcommand(
      "pendubot", "Pendubot state feedback (Table 1): dominant, CDM, CRA and proposed designs");
  cmd->add_option("--k", options->k, "ratio scaling k of the proposed design")->check(finite_number(true))->capture_default_str();
  cmd->add_option("--reference", options->reference, "step amplitude r on theta1")
      ->check(finite_number())
      ->capture_default_str();
  cmd->add_flag("--json", *json, "print JSON");
  cmd->callback([options, json, &out] {
    Json all = Json::array();
    TextTable table({"lin", "design", "target P(s)", "closed-loop poles", "K", "OS %", "Ts (s)",
                     "Tr (s)", "|theta2|max", "|u|max", "energy"});
    for (PendubotLinearization lin : kPendubotLinearizations) {
      for (PendubotDesign design_kind : kPendubotDesigns) {
        const PendubotResult r = design_pendubot(lin, design_kind, *options);
        const std::vector<double> gain(r.placement.gain.data(),
                                       r.placement.gain.data() + r.placement.gain.size());
        if (*json) {
          Json o;
          o["linearization"] = std::string(to_string(lin));
          o["design"] = std::string(to_string(design_kind));
          o["polynomial"] = json_polynomial(r.target);
          o["poles"] = json_complex_list(r.placement.poles);
          o["target_roots"] = json_complex_list(r.placement.target_roots);
          o["max_relative_pole_error"] = json_number(r.placement.max_relative_pole_error);
          o["gain"] = json_number_list(gain);
          o["precompensator"] = json_number(r.precompensator);
          add_step_metrics(o, r.theta1);
          o["theta2_peak"] = json_number(r.theta2_peak);
          o["theta2_final"] = json_number(r.theta2_final);
          o["peak_u"] = json_number(r.peak_u);
          o["peak_u_time"] = json_number(r.peak_u_time);
          o["u_final"] = json_number(r.u_final);
          o["control_energy"] = json_number(r.control_energy);
          all.push_back(o);
        } else {
          table.add_row({std::string(to_string(lin)), std::string(to_string(design_kind)),
                         format_list(r.target.highest_first()), format_roots(r.placement.poles),
                         format_list(gain), format_number(r.theta1.overshoot_pct, 4),
                         format_number(r.theta1.settling_time, 4),
                         format_number(r.theta1.rise_time, 4), format_number(r.theta2_peak, 4),
                         format_number(r.peak_u, 4), format_number(r.control_energy, 4)});
        }
      }
    }
    if (*json) {
      out << all.dump(2) << "\n";
    } else {
      out << fmt::format("Pendubot pole placement (Ackermann, u = -Kx), step r = {} on theta1, "
                         "proposed k = {}\n",
                         format_number(options->reference), format_number(options->k));
      out << table.render();
    }
  });
}


}  // namespace

void build_compare_command(CLI::App& compare, const CommandContext& context) {
  std::ostream& out = context.out;
  struct Options {
    int min_order = 3, max_order = 10;
    double alpha = 2.45, tau = 1.0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  compare.require_subcommand(1);
  CLI::App* cmd = compare.add_subcommand("cra-cdm", "CRA vs CDM standard form across orders");
  cmd->add_option("--min-order", o->min_order, "lowest order")->capture_default_str();
  cmd->add_option("--max-order", o->max_order, "highest order")->capture_default_str();
  cmd->add_option("--alpha", o->alpha, "CRA alpha")->check(finite_number(true))->capture_default_str();
  cmd->add_option("--tau", o->tau, "tau of both designs")->check(finite_number(true))->capture_default_str();
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &out] {
    if (o->min_order < 2 || o->max_order < o->min_order) {
      throw InputError(fmt::format("--min-order/--max-order: need 2 <= min <= max, got {} and {}",
                                   o->min_order, o->max_order));
    }
    require_design_order("--max-order", o->max_order);
    Json all = Json::array();
    TextTable table({"order", "design", "OS %", "Tr (s)", "Ts (s)", "Tp (s)", "BW (rad/s)",
                     "Mr (dB)", "monotone", "min zeta", "L-S stable"});
    for (int n = o->min_order; n <= o->max_order; ++n) {
      const Polynomial designs[] = {
          cra_polynomial({.order = n, .alpha = o->alpha, .tau = o->tau}),
          cdm_polynomial({.order = n, .tau = o->tau, .gamma = {}})};
      const char* names[] = {"cra", "cdm"};
      for (int i = 0; i < 2; ++i) {
        const TransientAnalysis a = analyze_transient(TransferFunction::all_pole(designs[i]));
        const LipatovSokolovTest ls = lipatov_sokolov(coefficient_ratios(designs[i]).alpha);
        if (o->json) {
          Json entry;
          entry["order"] = n;
          entry["design"] = names[i];
          entry["polynomial"] = json_polynomial(designs[i]);
          add_transient_json(entry, a);
          entry["lipatov_sokolov_stability_condition"] =
              ls.stability_condition_holds ? "holds" : "fails";
          all.push_back(entry);
        } else {
          table.add_row({std::to_string(n), names[i], format_number(a.step.overshoot_pct, 4),
                         format_number(a.step.rise_time, 4), format_number(a.step.settling_time, 4),
                         format_number(a.step.peak_time, 4), format_number(a.frequency.bandwidth, 4),
                         format_number(a.frequency.resonant_peak_db, 3),
                         a.frequency.monotone_magnitude ? "yes" : "no",
                         format_number(a.pole.min_damping_ratio, 3),
                         ls.stability_condition_holds ? "holds" : "fails"});
        }
      }
    }
    if (o->json) {
      out << all.dump(2) << "\n";
    } else {
      out << fmt::format("CRA (alpha = {}) vs CDM standard form, tau = {}, G(s) = a0/P(s)\n",
                         format_number(o->alpha), format_number(o->tau));
      out << table.render();
    }
  });
}

void build_design_command(CLI::App& design, const CommandContext& context) {
  design.require_subcommand(1);
  add_cra(design, context.out);
  add_cdm(design, context.out);
  add_scale(design, context.out);
  add_pendubot(design, context.out);
  add_design_didf(design, context.out);
}

}  // namespace ctrlsweep::cli
