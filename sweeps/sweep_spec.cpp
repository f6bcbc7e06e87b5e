#include "sweeps/sweep_spec.hpp"

#include <algorithm>
#include <map>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include "sweeps/toml.hpp"

#include "engine/catalog/scenario_catalog.hpp"
#include "engine/common/closest_name.hpp"
#include "storage/sweep_name.hpp"
#include "sweeps/model_parameters.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/sampled_values.hpp"

namespace ctrlsweep {
namespace {

constexpr std::string_view kSolverKeys[] = {"horizon", "window_fraction", "rtol", "atol", "integrator", "max_steps"};
// Specs small enough to check the scenario's consistency at every point before running.
constexpr std::int64_t kCheckEveryPointUpTo = 20000;

class Context {
 public:
  explicit Context(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const toml::source_region& where, std::string_view key, std::string_view message) const {
    fail(static_cast<int>(where.begin.line), key, message);
  }
  [[noreturn]] void fail(int line, std::string_view key, std::string_view message) const {
    throw SpecError(fmt::format("{}:{}: {}: {}", path_, std::max(line, 1), key, message));
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

std::string number_text(const toml::node& node) {
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  return canonical_number(node.as_floating_point()->get());
}

// One entry of a zpk list or a state-space matrix: a number, or a string (a complex
// number "-3+4j", or an expression of parameters).
std::string model_entry_text(const Context& ctx, const toml::node& node, std::string_view key) {
  if (node.is_number()) {
    const std::string text = number_text(node);
    if (node.is_floating_point() && !std::isfinite(node.as_floating_point()->get())) {
      ctx.fail(node.source(), key, fmt::format("model table entry {}: not finite", text));
    }
    return text;
  }
  if (!node.is_string()) ctx.fail(node.source(), key, fmt::format("expected a number or a string, got {}", type_name(node)));
  // One entry is one expression: no separators of its own, balanced parentheses (else
  // "-2), (-3" would splice two entries into the generated text).
  const std::string& text = node.as_string()->get();
  int depth = 0;
  for (const char c : text) {
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (depth < 0 || c == ',' || c == ';' || c == '[' || c == ']') {
      ctx.fail(node.source(), key,
               fmt::format("model table entry {:?}: one entry is one number or expression (no ',', ';', brackets or "
                           "unbalanced parentheses)",
                           text.substr(0, 80)));
    }
  }
  if (depth != 0) ctx.fail(node.source(), key, fmt::format("model table entry {:?}: unbalanced parentheses", text.substr(0, 80)));
  return "(" + text + ")";
}

// A TOML array of numbers as "[a, b, ...]"; of arrays (rows) as "[a, b; c, d]".
std::string model_matrix_text(const Context& ctx, const toml::node& node, std::string_view key, bool matrix) {
  if (!node.is_array()) {
    if (matrix) return model_entry_text(ctx, node, key);
    ctx.fail(node.source(), key, fmt::format("expected an array, got {}", type_name(node)));
  }
  std::vector<std::string> parts;
  const toml::array& a = *node.as_array();
  const bool rows = matrix && !a.empty() && a[0].is_array();
  for (const toml::node& element : a) {
    if (rows) {
      if (!element.is_array()) ctx.fail(element.source(), key, "a matrix is an array of rows (arrays)");
      std::vector<std::string> row;
      for (const toml::node& entry : *element.as_array()) row.push_back(model_entry_text(ctx, entry, key));
      parts.push_back(fmt::format("{}", fmt::join(row, ", ")));
    } else {
      parts.push_back(model_entry_text(ctx, element, key));
    }
  }
  return fmt::format("[{}]", fmt::join(parts, rows ? "; " : ", "));
}

// { zeros, poles, gain } as zpk(...), { A, B, C, D } as ss(...): the texts `--set` takes.
std::string model_table_text(const Context& ctx, const toml::table& table, std::string_view key) {
  const auto member = [&](std::string_view name) -> const toml::node& {
    const toml::node* n = table.get(name);
    if (n == nullptr) ctx.fail(table.source(), key, fmt::format("missing '{}'", name));
    return *n;
  };
  if (table.empty()) {
    ctx.fail(table.source(), key, "empty model table (zpk: { zeros, poles, gain }; state space: { A, B, C, D })");
  }
  const bool zpk = table.contains("poles") || table.contains("zeros") || table.contains("gain");
  const std::vector<std::string_view> allowed = zpk ? std::vector<std::string_view>{"zeros", "poles", "gain"}
                                                    : std::vector<std::string_view>{"A", "B", "C", "D"};
  for (auto&& [k, node] : table) {
    if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end()) {
      ctx.fail(k.source(), key,
               fmt::format("unknown key '{}' in a model table (zpk: zeros, poles, gain; state space: A, B, C, D){}",
                           k.str(), did_you_mean(k.str(), {"zeros", "poles", "gain", "A", "B", "C", "D"})));
    }
  }
  if (zpk) {
    const std::string zeros = table.contains("zeros") ? model_matrix_text(ctx, member("zeros"), key, false) : "[]";
    return fmt::format("zpk({}, {}, {})", zeros, model_matrix_text(ctx, member("poles"), key, false),
                       table.contains("gain") ? model_entry_text(ctx, member("gain"), key) : "1");
  }
  return fmt::format("ss({}, {}, {}, {})", model_matrix_text(ctx, member("A"), key, true),
                     model_matrix_text(ctx, member("B"), key, true), model_matrix_text(ctx, member("C"), key, true),
                     table.contains("D") ? model_matrix_text(ctx, member("D"), key, true) : "0");
}

// The text ParameterSchema::parse() checks, from a TOML value of the parameter's kind.
std::string value_text(const Context& ctx, const toml::node& node, const ParameterSpec& spec,
                       std::string_view key) {
  const auto wrong = [&](std::string_view expected) {
    ctx.fail(node.source(), key, fmt::format("expected {}, got {}", expected, type_name(node)));
  };
  switch (spec.kind) {
    case ParameterSpec::Kind::kReal:
    case ParameterSpec::Kind::kInteger:
      if (!node.is_number()) wrong(spec.kind == ParameterSpec::Kind::kInteger ? "an integer" : "a number");
      return number_text(node);
    case ParameterSpec::Kind::kChoice:
      if (!node.is_string()) wrong(fmt::format("one of \"{}\"", fmt::join(spec.choices, "\", \"")));
      return node.as_string()->get();
    case ParameterSpec::Kind::kExpression:
      if (node.is_string()) return node.as_string()->get();
      if (!node.is_table()) {
        wrong("an expression in s (a string), { zeros = [...], poles = [...], gain = k } or { A = [[...]], B = ..., C = ..., D = ... }");
      }
      return model_table_text(ctx, *node.as_table(), key);
    case ParameterSpec::Kind::kList:
    case ParameterSpec::Kind::kComplexList: {
      const bool complex = spec.kind == ParameterSpec::Kind::kComplexList;
      if (node.is_string()) return node.as_string()->get();
      if (!node.is_array()) wrong(complex ? "an array of numbers or \"a+bj\" strings" : "an array of numbers");
      std::vector<std::string> parts;
      for (const toml::node& element : *node.as_array()) {
        if (element.is_number()) parts.push_back(number_text(element));
        else if (complex && element.is_string()) parts.push_back(element.as_string()->get());
        else ctx.fail(element.source(), key, fmt::format("list entries must be numbers, got {}", type_name(element)));
      }
      if (parts.empty()) ctx.fail(node.source(), key, "empty list");
      return fmt::format("{}", fmt::join(parts, ","));
    }
  }
  return {};
}

// The schema a spec's values are checked against: the scenario's, with the model
// parameters of its expressions.
struct SpecSchema {
  const Scenario& scenario;
  const ParameterSchema& schema;
  bool has_expressions = false;
};

ParameterValue parse_value(const Context& ctx, const SpecSchema& in, const toml::node& node,
                           std::string_view key, std::string_view qualified) {
  const ParameterSpec* spec = in.schema.find(key);
  if (spec == nullptr) {
    std::vector<std::string_view> known;
    std::vector<std::string_view> models;
    for (const auto& s : in.schema.specs()) (s.model_parameter ? models : known).push_back(s.name);
    std::vector<std::string_view> all = known;
    all.insert(all.end(), models.begin(), models.end());
    if (in.has_expressions && (key == "s" || key == "pi" || key == "j")) {
      ctx.fail(node.source(), qualified,
               fmt::format("'{}' is reserved in model expressions (s: the Laplace variable, pi, j: the imaginary unit) "
                           "and cannot be a parameter",
                           key));
    }
    ctx.fail(node.source(), qualified,
             in.has_expressions
                 ? fmt::format("unknown parameter '{}' for scenario {}: not a parameter of the scenario, and no model "
                               "expression uses it{} (model parameters: {}; known: {})",
                               key, in.scenario.name(), did_you_mean(key, all),
                               models.empty() ? "none" : fmt::format("{}", fmt::join(models, ", ")), fmt::join(known, ", "))
                 : fmt::format("unknown parameter '{}' for scenario {}{} (known: {})", key, in.scenario.name(),
                               did_you_mean(key, known), fmt::join(known, ", ")));
  }
  const std::string text = value_text(ctx, node, *spec, qualified);
  try {
    return in.schema.parse(key, text, in.scenario.name());
  } catch (const InputError& e) {
    ctx.fail(node.source(), qualified, e.what());
  }
}

const toml::table* optional_table(const Context& ctx, const toml::table& root, std::string_view name) {
  const toml::node* node = root.get(name);
  if (node == nullptr) return nullptr;
  if (!node->is_table()) ctx.fail(node->source(), name, fmt::format("expected a table, got {}", type_name(*node)));
  return node->as_table();
}

std::string required_string(const Context& ctx, const toml::table& table, std::string_view key,
                            int table_line) {
  const toml::node* node = table.get(key);
  const std::string qualified = fmt::format("sweep.{}", key);
  if (node == nullptr) ctx.fail(table_line, qualified, "required key is missing");
  if (!node->is_string()) ctx.fail(node->source(), qualified, fmt::format("expected a string, got {}", type_name(*node)));
  const std::string value = node->as_string()->get();
  if (value.empty()) ctx.fail(node->source(), qualified, "must not be empty");
  return value;
}

std::vector<double> range_triple(const Context& ctx, const toml::node& node, std::string_view qualified,
                                 std::string_view form) {
  const toml::array* a = node.as_array();
  if (a == nullptr || a->size() != 3 || !(*a)[0].is_number() || !(*a)[1].is_number() || !(*a)[2].is_integer()) {
    ctx.fail(node.source(), qualified, fmt::format("{} expects [start, stop, count] with an integer count", form));
  }
  const auto end_value = [&](const toml::node& end) {
    try {
      return std::stod(number_text(end));
    } catch (const std::exception&) {  // out of the range of a double
      ctx.fail(end.source(), qualified, fmt::format("range end {} is not a finite number", number_text(end)));
    }
  };
  const double start = end_value((*a)[0]);
  const double stop = end_value((*a)[1]);
  const std::int64_t count = (*a)[2].as_integer()->get();
  if (!std::isfinite(start) || !std::isfinite(stop)) ctx.fail(node.source(), qualified, "range ends must be finite");
  if (count < 2) ctx.fail(node.source(), qualified, fmt::format("{} count must be >= 2, got {} (use a list for one value)", form, count));
  if (count > static_cast<std::int64_t>(kMaxAxisValues)) {
    ctx.fail(node.source(), qualified,
             fmt::format("{} count {} is larger than {} (each value is held in memory while the sweep runs)", form,
                         count, kMaxAxisValues));
  }
  if (start == stop) ctx.fail(node.source(), qualified, fmt::format("empty range: start = stop = {}", start));
  if (start > stop) ctx.fail(node.source(), qualified, fmt::format("reversed range: start {} > stop {}", start, stop));
  std::vector<double> values(static_cast<std::size_t>(count));
  for (std::int64_t i = 0; i < count; ++i) {
    const double x = i == count - 1 ? stop : start + (stop - start) * static_cast<double>(i) / static_cast<double>(count - 1);
    values[static_cast<std::size_t>(i)] = form == "logspace" ? std::pow(10.0, x) : x;
  }
  if (form == "logspace") {
    values.front() = std::pow(10.0, start);
    values.back() = std::pow(10.0, stop);
  }
  return values;
}

// A draw's seed: a non-negative TOML integer (a 64-bit signed integer in TOML, so up to
// 2^63 - 1).
std::uint64_t seed_value(const Context& ctx, const toml::node& node, std::string_view qualified) {
  if (!node.is_integer() || node.as_integer()->get() < 0) {
    ctx.fail(node.source(), qualified,
             node.is_integer() ? fmt::format("seed = {}: must be >= 0", node.as_integer()->get())
                               : fmt::format("seed: expected a non-negative integer, got {}", type_name(node)));
  }
  return static_cast<std::uint64_t>(node.as_integer()->get());
}

SpecAxis parse_axis(const Context& ctx, const SpecSchema& scenario, std::string_view key, const toml::node& node) {
  const std::string qualified = fmt::format("grid.{}", key);
  SpecAxis axis;
  axis.key = std::string(key);
  axis.line = static_cast<int>(node.source().begin.line);
  axis.position = static_cast<std::int64_t>(node.source().begin.line) * 100000 + node.source().begin.column;
  const ParameterSpec* spec = scenario.schema.find(key);
  if (node.is_array()) {
    const toml::array& a = *node.as_array();
    if (a.empty()) ctx.fail(node.source(), qualified, "empty list of values");
    for (const toml::node& element : a) axis.values.push_back(parse_value(ctx, scenario, element, key, qualified));
  } else if (node.is_table()) {
    const toml::table& t = *node.as_table();
    const bool drawn = t.contains("uniform") || t.contains("normal") || t.contains("loguniform");
    if (drawn ? t.size() != 2 || !t.contains("seed") : t.size() != 1 || (!t.contains("linspace") && !t.contains("logspace"))) {
      ctx.fail(node.source(), qualified,
               "an axis table must be { linspace = [a, b, n] }, { logspace = [a, b, n] }, or a draw with its seed: "
               "{ uniform = [a, b, n], seed = S }, { normal = [mean, sd, n], seed = S }, { loguniform = [a, b, n], seed = S }");
    }
    const std::string form = drawn ? (t.contains("uniform") ? "uniform" : t.contains("normal") ? "normal" : "loguniform")
                                   : t.contains("linspace") ? "linspace" : "logspace";
    // Validate the key first so that an unknown parameter is named as such.
    if (spec == nullptr) (void)parse_value(ctx, scenario, node, key, qualified);
    if (spec->is_text()) ctx.fail(node.source(), qualified, fmt::format("{} needs a numeric parameter", form));
    std::vector<double> values;
    if (drawn) {
      const toml::node& triple = *t.get(form);
      const toml::array* a = triple.as_array();
      if (a == nullptr || a->size() != 3 || !(*a)[0].is_number() || !(*a)[1].is_number() || !(*a)[2].is_integer()) {
        ctx.fail(triple.source(), qualified, fmt::format("{} expects [{}, count] with an integer count", form,
                                                          form == "normal" ? "mean, sd" : "a, b"));
      }
      DrawnAxis draw;
      draw.distribution = form == "uniform" ? Distribution::kUniform
                          : form == "normal" ? Distribution::kNormal
                                             : Distribution::kLogUniform;
      draw.a = std::stod(number_text((*a)[0]));
      draw.b = std::stod(number_text((*a)[1]));
      draw.count = (*a)[2].as_integer()->get();
      draw.seed = seed_value(ctx, *t.get("seed"), qualified);
      try {
        values = draw_axis(draw, key);
      } catch (const InputError& e) {
        ctx.fail(node.source(), qualified, e.what());
      }
    } else {
      values = range_triple(ctx, *t.get(form), qualified, form);
    }
    for (double x : values) {
      try {
        axis.values.push_back(scenario.schema.parse(key, canonical_number(x), scenario.scenario.name()));
      } catch (const InputError& e) {
        ctx.fail(node.source(), qualified, e.what());
      }
    }
  } else {
    ctx.fail(node.source(), qualified,
             fmt::format("expected a list, {{ linspace = [...] }} or {{ logspace = [...] }}, got {}", type_name(node)));
  }
  std::set<std::string> seen;
  for (const ParameterValue& v : axis.values) {
    if (!seen.insert(v.canonical).second) {
      ctx.fail(node.source(), qualified, fmt::format("value {} appears twice", v.canonical));
    }
  }
  return axis;
}

// The dimensions: `sampled` (the axes of a space-filling design, which advance together),
// then the zip groups of `node` (may be null), then every other axis on its own.
// grid.sampled = { sobol = N | lhs = N, seed = S, log = ["name", ...], name = [lo, hi], ... }:
// one axis per parameter, its values from the space-filling design.
std::vector<SpecAxis> parse_sampled(const Context& ctx, const SpecSchema& in, const toml::node& node) {
  constexpr std::string_view kKey = "grid.sampled";
  if (!node.is_table()) {
    ctx.fail(node.source(), kKey, "expected { sobol = N, seed = S, name = [lo, hi], ... } (or lhs = N)");
  }
  const toml::table& t = *node.as_table();
  if (t.contains("sobol") == t.contains("lhs")) ctx.fail(node.source(), kKey, "give exactly one of sobol = N or lhs = N");
  if (!t.contains("seed")) ctx.fail(node.source(), kKey, "seed is missing (the design is drawn from it)");
  SpaceFillingDesign design;
  design.method = t.contains("sobol") ? SpaceFilling::kSobol : SpaceFilling::kLatinHypercube;
  const toml::node& count = *t.get(t.contains("sobol") ? "sobol" : "lhs");
  if (!count.is_integer()) ctx.fail(count.source(), kKey, "the point count must be an integer");
  design.count = count.as_integer()->get();
  design.seed = seed_value(ctx, *t.get("seed"), kKey);
  std::vector<std::string> log_names;
  if (const toml::node* log = t.get("log")) {
    if (!log->is_array()) ctx.fail(log->source(), kKey, "log: expected a list of parameter names");
    for (const toml::node& name : *log->as_array()) {
      if (!name.is_string()) ctx.fail(name.source(), kKey, "log: expected a list of parameter names");
      if (std::find(log_names.begin(), log_names.end(), name.as_string()->get()) != log_names.end()) {
        ctx.fail(name.source(), kKey, fmt::format("log: '{}' is listed twice", name.as_string()->get()));
      }
      log_names.push_back(name.as_string()->get());
    }
  }
  std::vector<std::pair<std::string, const toml::node*>> ranges;
  for (auto&& [k, value] : t) {
    const std::string key(k.str());
    if (key == "sobol" || key == "lhs" || key == "seed" || key == "log") continue;
    const std::string qualified = fmt::format("{}.{}", kKey, key);
    const ParameterSpec* spec = in.schema.find(key);
    if (spec == nullptr) (void)parse_value(ctx, in, value, key, qualified);
    if (spec->is_text()) ctx.fail(value.source(), qualified, "a sampled parameter must be numeric");
    const toml::array* a = value.as_array();
    if (a == nullptr || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number()) {
      ctx.fail(value.source(), qualified, "expected [lo, hi]");
    }
    SampledRange range;
    range.parameter = key;
    range.lo = std::stod(number_text((*a)[0]));
    range.hi = std::stod(number_text((*a)[1]));
    range.log_scale = std::find(log_names.begin(), log_names.end(), key) != log_names.end();
    design.ranges.push_back(range);
    ranges.emplace_back(key, &value);
  }
  for (const std::string& name : log_names) {
    if (std::none_of(design.ranges.begin(), design.ranges.end(), [&](const SampledRange& r) { return r.parameter == name; })) {
      ctx.fail(node.source(), kKey, fmt::format("log: '{}' is not one of the sampled parameters", name));
    }
  }
  if (design.ranges.empty()) ctx.fail(node.source(), kKey, "no parameter ranges (name = [lo, hi])");
  // The file's order, not toml++'s alphabetical one: it is the Sobol dimension order.
  std::vector<std::size_t> order(ranges.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto& sa = ranges[a].second->source().begin;
    const auto& sb = ranges[b].second->source().begin;
    return sa.line != sb.line ? sa.line < sb.line : sa.column < sb.column;
  });
  // Every drawn value is held in memory while the sweep runs, as a linspace axis's are.
  constexpr std::int64_t kMaxSampledValues = 4 * static_cast<std::int64_t>(kMaxAxisValues);
  if (design.count > 0 && design.count > kMaxSampledValues / static_cast<std::int64_t>(design.ranges.size())) {
    ctx.fail(node.source(), kKey,
             fmt::format("{} points x {} parameters is more than {} values (each is held in memory while the sweep runs)",
                         design.count, design.ranges.size(), kMaxSampledValues));
  }
  SpaceFillingDesign ordered = design;
  for (std::size_t i = 0; i < order.size(); ++i) ordered.ranges[i] = design.ranges[order[i]];
  std::vector<std::vector<double>> values;
  try {
    values = space_filling_values(ordered);
  } catch (const InputError& e) {
    ctx.fail(node.source(), kKey, e.what());
  }
  std::vector<SpecAxis> axes;
  for (std::size_t p = 0; p < ordered.ranges.size(); ++p) {
    const toml::node& where = *ranges[order[p]].second;
    SpecAxis axis;
    axis.key = ordered.ranges[p].parameter;
    axis.line = static_cast<int>(where.source().begin.line);
    axis.position = static_cast<std::int64_t>(node.source().begin.line) * 100000 + node.source().begin.column +
                    static_cast<std::int64_t>(p);
    for (double x : values[p]) {
      try {
        axis.values.push_back(in.schema.parse(axis.key, canonical_number(x), in.scenario.name()));
      } catch (const InputError& e) {
        ctx.fail(where.source(), fmt::format("{}.{}", kKey, axis.key), e.what());
      }
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

void parse_zip(const Context& ctx, const toml::node* zip, const std::vector<std::vector<int>>& sampled, SweepSpec& spec) {
  std::vector<int> in_group(spec.axes.size(), -1);
  int group_index = 0;
  for (const std::vector<int>& group : sampled) {
    for (int a : group) in_group[static_cast<std::size_t>(a)] = group_index;
    ++group_index;
  }
  static const toml::array no_groups;
  const toml::node& node = zip != nullptr ? *zip : no_groups;
  const auto bad = [&] { ctx.fail(node.source(), "grid.zip", "expected a list of axis-name lists, e.g. [[\"kp\", \"kq\"]]"); };
  if (!node.is_array()) bad();
  for (const toml::node& group : *node.as_array()) {
    if (!group.is_array()) bad();
    std::vector<int> members;
    for (const toml::node& name : *group.as_array()) {
      if (!name.is_string()) bad();
      const std::string axis = name.as_string()->get();
      const auto it = std::find_if(spec.axes.begin(), spec.axes.end(), [&](const SpecAxis& a) { return a.key == axis; });
      if (it == spec.axes.end()) ctx.fail(name.source(), "grid.zip", fmt::format("'{}' is not a grid axis", axis));
      const int index = static_cast<int>(it - spec.axes.begin());
      if (in_group[index] >= 0) {
        ctx.fail(name.source(), "grid.zip",
                 in_group[index] < static_cast<int>(sampled.size())
                     ? fmt::format("axis '{}' belongs to grid.sampled, whose axes already advance together", axis)
                     : fmt::format("axis '{}' is in two zip groups", axis));
      }
      in_group[index] = group_index;
      members.push_back(index);
    }
    if (members.size() < 2) ctx.fail(group.source(), "grid.zip", "a zip group needs at least two axes");
    const std::size_t length = spec.axes[members.front()].values.size();
    for (int m : members) {
      if (spec.axes[m].values.size() != length) {
        ctx.fail(group.source(), "grid.zip",
                 fmt::format("zipped axes must have equal lengths: {} has {}, {} has {}", spec.axes[members.front()].key,
                             length, spec.axes[m].key, spec.axes[m].values.size()));
      }
    }
    std::set<std::string> tuples;
    for (std::size_t i = 0; i < length; ++i) {
      std::string tuple;
      for (int m : members) tuple += spec.axes[m].values[i].canonical + ";";
      if (!tuples.insert(tuple).second) {
        ctx.fail(group.source(), "grid.zip", fmt::format("the tuple ({}) appears twice", tuple));
      }
    }
    ++group_index;
  }
  // Dimensions in axis order; a zip group sits where its first axis is.
  std::vector<bool> placed(spec.axes.size(), false);
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (placed[a]) continue;
    std::vector<int> dimension;
    if (in_group[a] < 0) {
      dimension.push_back(static_cast<int>(a));
    } else {
      for (std::size_t b = a; b < spec.axes.size(); ++b) {
        if (in_group[b] == in_group[a]) dimension.push_back(static_cast<int>(b));
      }
    }
    for (int d : dimension) placed[d] = true;
    spec.dimensions.push_back(dimension);
  }
}

TracePolicy parse_traces(const Context& ctx, const toml::table& table) {
  TracePolicy policy;
  for (auto&& [k, node] : table) {
    const std::string key(k.str());
    const std::string qualified = "traces." + key;
    if (key == "keep") {
      if (!node.is_string()) ctx.fail(node.source(), qualified, fmt::format("expected a string, got {}", type_name(node)));
      const std::string keep = node.as_string()->get();
      if (keep == "none") {
        policy.keep = TracePolicy::Keep::kNone;
      } else if (keep == "all") {
        policy.keep = TracePolicy::Keep::kAll;
      } else if (keep.rfind("first:", 0) == 0) {
        const std::string count = keep.substr(6);
        std::size_t used = 0;
        long long n = 0;
        try {
          n = std::stoll(count, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != count.size() || count.empty() || n < 1) {
          ctx.fail(node.source(), qualified, fmt::format("'{}': expected first:N with N >= 1", keep));
        }
        policy.keep = TracePolicy::Keep::kFirst;
        policy.first = n;
      } else {
        ctx.fail(node.source(), qualified, fmt::format("'{}': expected none, all or first:N", keep));
      }
    } else if (key == "max_samples") {
      if (!node.is_integer() || node.as_integer()->get() < 2 || node.as_integer()->get() > 1'000'000) {
        ctx.fail(node.source(), qualified, "expected an integer in [2, 1000000]");
      }
      policy.max_samples = static_cast<int>(node.as_integer()->get());
    } else {
      ctx.fail(k.source(), qualified,
               fmt::format("unknown key (known: keep, max_samples){}", did_you_mean(key, {"keep", "max_samples"})));
    }
  }
  return policy;
}

// What TOML allows outside strings and comments is ASCII, and it allows no control
// character but tab and line breaks (LF, CRLF) anywhere. Checked before toml++ sees the
// text: version 3.3 of its parser reaches __builtin_unreachable() on some non-ASCII
// characters between tokens (U+01B5 where a key may start) and asserts on some
// malformed headers, instead of reporting an error.
void reject_characters_toml_forbids(const Context& ctx, std::string_view text) {
  enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };
  In in = In::kCode;
  int line = 1;
  const auto starts = [&](std::size_t i, std::string_view what) { return text.substr(i, what.size()) == what; };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const bool crlf = c == '\r' && i + 1 < text.size() && text[i + 1] == '\n';
    if ((c < 0x20 && c != '\t' && c != '\n' && !crlf) || c == 0x7F) {
      ctx.fail(line, "TOML", fmt::format("control character U+{:04X} (only tab and line breaks are allowed)", c));
    }
    if (c == '\n') {
      ++line;
      if (in == In::kComment || in == In::kBasic || in == In::kLiteral) in = In::kCode;  // (an unterminated string is toml++'s to report)
      continue;
    }
    switch (in) {
      case In::kCode:
        if (c >= 0x80) {
          ctx.fail(line, "TOML", "a non-ASCII character outside a string or comment (keys and values are ASCII)");
        }
        if (c == '#') in = In::kComment;
        else if (starts(i, "\"\"\"")) in = In::kMultiBasic, i += 2;
        else if (starts(i, "'''")) in = In::kMultiLiteral, i += 2;
        else if (c == '"') in = In::kBasic;
        else if (c == '\'') in = In::kLiteral;
        break;
      case In::kBasic:
        if (c == '\\') ++i;  // an escape: the next character is part of it
        else if (c == '"') in = In::kCode;
        break;
      case In::kMultiBasic:
        if (c == '\\') ++i;
        else if (starts(i, "\"\"\"")) in = In::kCode, i += 2;
        break;
      case In::kLiteral:
        if (c == '\'') in = In::kCode;
        break;
      case In::kMultiLiteral:
        if (starts(i, "'''")) in = In::kCode, i += 2;
        break;
      case In::kComment:
        break;
    }
  }
}

}  // namespace

SweepSpec parse_sweep_spec(const std::string& text, const std::string& path) {
  const Context ctx(path);
  reject_characters_toml_forbids(ctx, text);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    // toml++ reads a string left open as one that runs into the line break, and says so
    // ("unescaped control characters ..."): name the real mistake.
    const std::string_view description = e.description();
    if (description.find("unescaped control characters") != std::string_view::npos && e.source().begin.line > 0) {
      std::size_t start = 0;
      for (std::size_t line = 1; line < e.source().begin.line && start != std::string::npos; ++line) {
        start = text.find('\n', start);
        if (start != std::string::npos) ++start;
      }
      const std::string line = start == std::string::npos ? "" : text.substr(start, text.find('\n', start) - start);
      std::size_t quotes = 0;
      for (std::size_t i = 0; i < line.size() && line[i] != '#'; ++i) {
        if (line[i] == '\\') ++i;
        else if (line[i] == '"') ++quotes;
      }
      if (quotes % 2 == 1) {
        ctx.fail(e.source(), "TOML",
                 "unterminated string: the '\"' opened on this line is not closed before its end (a TOML string "
                 "ends on its line; use \"\"\" for one over several lines)");
      }
    }
    ctx.fail(e.source(), "TOML", description);
  }
  SweepSpec spec;
  spec.path = path;
  spec.text = text;

  for (auto&& [k, node] : root) {
    const std::string_view key = k.str();
    if (key != "sweep" && key != "fixed" && key != "solver" && key != "grid" && key != "traces") {
      ctx.fail(k.source(), key,
               fmt::format("unknown table (known: sweep, fixed, solver, grid, traces){}",
                           did_you_mean(key, {"sweep", "fixed", "solver", "grid", "traces"})));
    }
  }
  const toml::table* sweep = optional_table(ctx, root, "sweep");
  if (sweep == nullptr) ctx.fail(1, "sweep", "the [sweep] table is missing");
  const int sweep_line = static_cast<int>(sweep->source().begin.line);
  for (auto&& [k, node] : *sweep) {
    const std::string_view key = k.str();
    if (key != "name" && key != "scenario" && key != "methods" && key != "description") {
      ctx.fail(k.source(), fmt::format("sweep.{}", key),
               fmt::format("unknown key (known: name, scenario, methods, description){}",
                           did_you_mean(key, {"name", "scenario", "methods", "description"})));
    }
  }
  spec.name = required_string(ctx, *sweep, "name", sweep_line);
  if (!storage::is_valid_sweep_name(spec.name)) {
    ctx.fail(sweep->get("name")->source(), "sweep.name",
             fmt::format("{:?}: {}", spec.name.substr(0, 80), storage::sweep_name_rule()));
  }
  const std::string scenario_name = required_string(ctx, *sweep, "scenario", sweep_line);
  try {
    spec.scenario = &find_scenario(scenario_name);
  } catch (const InputError& e) {
    ctx.fail(sweep->get("scenario")->source(), "sweep.scenario", e.what());
  }
  const Scenario& scenario = *spec.scenario;
  if (const toml::node* d = sweep->get("description")) {
    if (!d->is_string()) ctx.fail(d->source(), "sweep.description", fmt::format("expected a string, got {}", type_name(*d)));
    spec.description = d->as_string()->get();
  }

  // Model parameters: the names the expressions (their defaults, [fixed] values and grid
  // values) use that the scenario does not declare. Each must be given; each given name
  // that is no parameter must be used.
  const toml::table* fixed_table = optional_table(ctx, root, "fixed");
  const toml::table* solver_table = optional_table(ctx, root, "solver");
  const toml::table* grid_table = optional_table(ctx, root, "grid");
  std::set<std::string, std::less<>> given_keys;
  for (const toml::table* t : {fixed_table, solver_table, grid_table}) {
    if (t == nullptr) continue;
    for (auto&& [k, node] : *t) {
      if (t == grid_table && k.str() == "sampled" && node.is_table()) {
        for (auto&& [name, range] : *node.as_table()) {
          if (name.str() != "sobol" && name.str() != "lhs" && name.str() != "seed" && name.str() != "log") {
            given_keys.insert(std::string(name.str()));
          }
        }
      } else if (t != grid_table || k.str() != "zip") {
        given_keys.insert(std::string(k.str()));
      }
    }
  }
  bool has_expressions = false;
  std::vector<UndeclaredName> undeclared;
  std::map<std::string, std::string> expression_keys;  // where each undeclared name's first use is
  const auto collect = [&](const std::string& key, const std::string& expression, int line, std::string_view qualified) {
    try {
      // The schema's checks first (printable ASCII, length): a message must not echo a
      // control character.
      const ParameterValue value = scenario.schema().parse(key, expression, scenario.name());
      for (UndeclaredName& use : undeclared_names(scenario.schema(), key, value.text)) {
        bool seen = false;
        for (const UndeclaredName& u : undeclared) seen |= u.name == use.name;
        if (!seen) {
          expression_keys[use.name] = std::string(qualified);
          undeclared.push_back(std::move(use));
        }
      }
    } catch (const InputError& e) {
      ctx.fail(line, qualified, e.what());
    }
  };
  std::map<std::string, int> expression_lines;  // where each undeclared name's first use is
  for (const ParameterSpec& p : scenario.schema().specs()) {
    if (p.kind != ParameterSpec::Kind::kExpression) continue;
    has_expressions = true;
    const toml::node* fixed_node = fixed_table != nullptr ? fixed_table->get(p.name) : nullptr;
    const toml::node* grid_node = grid_table != nullptr ? grid_table->get(p.name) : nullptr;
    const std::size_t before = undeclared.size();
    int line = sweep_line;
    if (fixed_node != nullptr) {
      line = static_cast<int>(fixed_node->source().begin.line);
      collect(p.name, value_text(ctx, *fixed_node, p, "fixed." + p.name), line, "fixed." + p.name);
    } else if (grid_node != nullptr && grid_node->is_array()) {
      for (const toml::node& element : *grid_node->as_array()) {
        line = static_cast<int>(element.source().begin.line);
        collect(p.name, value_text(ctx, element, p, "grid." + p.name), line, "grid." + p.name);
      }
    } else if (!p.default_text.empty()) {
      collect(p.name, p.default_text, sweep_line, "sweep.scenario");
    }
    for (std::size_t i = before; i < undeclared.size(); ++i) expression_lines[undeclared[i].name] = line;
  }
  std::vector<std::string> model_names;
  for (const UndeclaredName& use : undeclared) {
    if (!given_keys.count(use.name)) {
      std::vector<std::string_view> known;
      for (const auto& p : scenario.schema().specs()) {
        if (!p.is_text()) known.push_back(p.name);
      }
      for (const std::string& k : given_keys) {
        if (scenario.schema().find(k) == nullptr) known.push_back(k);
      }
      ctx.fail(expression_lines[use.name], expression_keys[use.name], unknown_name_message(use, scenario.name(), known));
    }
    model_names.push_back(use.name);
  }
  if (!model_names.empty()) {
    spec.model_schema = std::make_shared<const ParameterSchema>(scenario.schema().with_model_parameters(model_names));
  }
  // A name that is a scenario parameter means that parameter in an expression too (the
  // step reference r, the PLL's a and b, the scaling k): said, as it is easily meant as a
  // model parameter of the plant's own.
  for (const ParameterSpec& p : scenario.schema().specs()) {
    if (p.kind != ParameterSpec::Kind::kExpression) continue;
    std::vector<std::string> texts;
    if (const toml::node* f = fixed_table != nullptr ? fixed_table->get(p.name) : nullptr; f != nullptr && f->is_string()) {
      texts.push_back(f->as_string()->get());
    }
    if (const toml::node* g = grid_table != nullptr ? grid_table->get(p.name) : nullptr; g != nullptr && g->is_array()) {
      for (const toml::node& e : *g->as_array()) {
        if (e.is_string()) texts.push_back(e.as_string()->get());
      }
    }
    std::set<std::string> said;
    for (const std::string& expression : texts) {
      try {
        const ModelExpression model = ModelExpression::parse(expression, p.name);
        for (const NameUse& use : model.names()) {
          const ParameterSpec* used = scenario.schema().find(use.name);
          if (used == nullptr || used->is_text() || !said.insert(use.name).second) continue;
          spec.warnings.push_back(fmt::format(
              "{}: {}: '{}' in the expression is the scenario's parameter {} ({}), not a model parameter of its own",
              path, p.name, use.name, use.name, used->description));
        }
      } catch (const InputError&) {
        // reported above
      }
    }
  }
  const SpecSchema in{scenario, spec.model_schema ? *spec.model_schema : scenario.schema(), has_expressions};

  const std::string method_key(scenario.method_parameter());
  const toml::node* methods = sweep->get("methods");
  if (methods == nullptr) ctx.fail(sweep_line, "sweep.methods", "required key is missing");
  if (!methods->is_array() || methods->as_array()->empty()) {
    ctx.fail(methods->source(), "sweep.methods", fmt::format("expected a non-empty array of {} names", method_key));
  }
  std::set<std::string> seen_methods;
  for (const toml::node& m : *methods->as_array()) {
    const ParameterValue v = parse_value(ctx, in, m, method_key, "sweep.methods");
    if (!seen_methods.insert(v.text).second) ctx.fail(m.source(), "sweep.methods", fmt::format("'{}' is listed twice", v.text));
    spec.methods.push_back(v);
  }

  spec.base = in.schema.defaults();
  std::set<std::string> fixed_keys;
  const auto apply_fixed = [&](const toml::table& table, std::string_view table_name, bool solver) {
    for (auto&& [k, node] : table) {
      const std::string key(k.str());
      const std::string qualified = fmt::format("{}.{}", table_name, key);
      if (key == method_key) {
        ctx.fail(k.source(), qualified, fmt::format("the {} comes from [sweep].methods", method_key));
      }
      if (solver) {
        const bool known = std::find(std::begin(kSolverKeys), std::end(kSolverKeys), key) != std::end(kSolverKeys) &&
                           in.schema.find(key) != nullptr;
        if (!known) {
          std::vector<std::string_view> keys;
          for (auto s : kSolverKeys) if (in.schema.find(s)) keys.push_back(s);
          ctx.fail(k.source(), qualified,
                   keys.empty() ? fmt::format("scenario {} has no solver options", scenario.name())
                                : fmt::format("unknown solver option (known: {})", fmt::join(keys, ", ")));
        }
      }
      if (!fixed_keys.insert(key).second) ctx.fail(k.source(), qualified, "set in both [fixed] and [solver]");
      spec.base.assign(parse_value(ctx, in, node, key, qualified));
    }
  };
  if (fixed_table != nullptr) apply_fixed(*fixed_table, "fixed", false);
  if (solver_table != nullptr) apply_fixed(*solver_table, "solver", true);

  if (const toml::table* grid = grid_table) {
    const toml::node* zip = nullptr;
    const toml::node* sampled = nullptr;
    for (auto&& [k, node] : *grid) {
      const std::string key(k.str());
      if (key == "zip") {
        zip = &node;
        continue;
      }
      if (key == "sampled") {
        sampled = &node;
        continue;
      }
      const std::string qualified = "grid." + key;
      if (key == method_key) ctx.fail(k.source(), qualified, fmt::format("the {} comes from [sweep].methods", method_key));
      if (fixed_keys.count(key)) ctx.fail(k.source(), qualified, "also set in [fixed]/[solver]");
      spec.axes.push_back(parse_axis(ctx, in, key, node));
    }
    // toml++ iterates keys alphabetically; the grid's order is the file's.
    std::stable_sort(spec.axes.begin(), spec.axes.end(),
                     [](const SpecAxis& a, const SpecAxis& b) { return a.position < b.position; });
    std::vector<std::string> sampled_keys;
    if (sampled != nullptr) {
      for (SpecAxis& axis : parse_sampled(ctx, in, *sampled)) {
        if (fixed_keys.count(axis.key)) ctx.fail(axis.line, "grid.sampled", fmt::format("{} is also set in [fixed]/[solver]", axis.key));
        for (const SpecAxis& other : spec.axes) {
          if (other.key == axis.key) ctx.fail(axis.line, "grid.sampled", fmt::format("{} is also a grid axis", axis.key));
        }
        sampled_keys.push_back(axis.key);
        spec.axes.push_back(std::move(axis));
      }
      std::stable_sort(spec.axes.begin(), spec.axes.end(),
                       [](const SpecAxis& a, const SpecAxis& b) { return a.position < b.position; });
    }
    std::vector<std::vector<int>> sampled_groups;
    if (!sampled_keys.empty()) {
      std::vector<int> group;
      for (std::size_t a = 0; a < spec.axes.size(); ++a) {
        if (std::find(sampled_keys.begin(), sampled_keys.end(), spec.axes[a].key) != sampled_keys.end()) {
          group.push_back(static_cast<int>(a));
        }
      }
      sampled_groups.push_back(group);
    }
    parse_zip(ctx, zip, sampled_groups, spec);
  }
  if (const toml::table* traces = optional_table(ctx, root, "traces")) spec.traces = parse_traces(ctx, *traces);

  // The scenario's own consistency rules, before anything runs.
  const PointGrid grid(spec);
  const auto check = [&](std::int64_t index) {
    const GridPoint p = grid.point(index);
    try {
      scenario.check(p.values);
    } catch (const InputError& e) {
      const std::int64_t method_index = index / std::max<std::int64_t>(1, grid.size() / static_cast<std::int64_t>(spec.methods.size()));
      ctx.fail(methods->as_array()->get(static_cast<std::size_t>(method_index))->source(), "sweep.methods",
               fmt::format("{} = {} at grid point {} {}: {}", method_key, p.method, index, p.params_json, e.what()));
    }
  };
  if (grid.size() <= kCheckEveryPointUpTo) {
    for (std::int64_t i = 0; i < grid.size(); ++i) check(i);
  } else {
    for (std::size_t m = 0; m < spec.methods.size(); ++m) check(grid.first_of_method(m));
  }
  std::vector<std::string_view> varying;
  for (const SpecAxis& axis : spec.axes) varying.push_back(axis.key);
  for (const auto& [parameter, why] : scenario.inert_parameters(spec.base, varying)) {
    const auto axis = std::find_if(spec.axes.begin(), spec.axes.end(), [&](const SpecAxis& a) { return a.key == parameter; });
    spec.warnings.push_back(fmt::format("{}:{}: grid.{}: {}", path, axis != spec.axes.end() ? axis->line : 0, parameter, why));
  }
  // A method that reads none of a dimension's axes (`none` and the DIDF kp, the adaptive
  // methods and l) computes the same run at each of its values: said when that repeats
  // many points, as an overnight grid would.
  constexpr std::int64_t kManyRepeats = 1000;
  const std::int64_t per_method = grid.size() / static_cast<std::int64_t>(spec.methods.size());
  struct Unread {
    std::vector<std::string> methods;
    int line = 0;
    std::int64_t repeats = 0;  // per method
  };
  std::map<std::vector<std::string>, Unread> unread_by_keys;  // the axes no method of the list reads
  for (const ParameterValue& method : spec.methods) {
    std::int64_t unread = 1;
    std::vector<std::string> keys;
    int first_line = 0;
    for (const std::vector<int>& dimension : spec.dimensions) {
      const bool read = std::any_of(dimension.begin(), dimension.end(), [&](int a) {
        return scenario.uses_parameter(method.text, spec.axes[static_cast<std::size_t>(a)].key);
      });
      if (read) continue;
      unread *= static_cast<std::int64_t>(spec.axes[static_cast<std::size_t>(dimension.front())].values.size());
      for (int a : dimension) keys.push_back(spec.axes[static_cast<std::size_t>(a)].key);
      if (first_line == 0) first_line = spec.axes[static_cast<std::size_t>(dimension.front())].line;
    }
    const std::int64_t repeats = per_method - per_method / std::max<std::int64_t>(1, unread);
    if (repeats < kManyRepeats) continue;
    Unread& u = unread_by_keys[keys];
    u.methods.push_back(method.text);
    u.line = first_line;
    u.repeats = repeats;
  }
  for (const auto& [keys, u] : unread_by_keys) {
    spec.warnings.push_back(fmt::format(
        "{}:{}: grid.{}: {} {} {}, so {} points repeat a run computed at another value; a sweep of {} "
        "without {} would compute {}",
        path, u.line, fmt::join(keys, ", grid."), u.methods.size() == 1 ? method_key : method_key + "s",
        fmt::join(u.methods, ", "),
        keys.size() == 1 ? fmt::format("{} not read {}", u.methods.size() == 1 ? "does" : "do", keys.front())
                         : fmt::format("{} none of {}", u.methods.size() == 1 ? "reads" : "read", fmt::join(keys, ", ")),
        u.methods.size() == 1 ? fmt::format("{} of its {}", u.repeats, per_method)
                              : fmt::format("{} x {} of their {} x {}", u.methods.size(), u.repeats, u.methods.size(),
                                            per_method),
        u.methods.size() == 1 ? "its own" : "their own", keys.size() == 1 ? "that axis" : "those axes",
        static_cast<std::int64_t>(u.methods.size()) * (per_method - u.repeats)));
  }
  return spec;
}

SweepSpec load_sweep_spec(const std::string& path) {
  // A spec is a small text file: a FIFO would block, /dev/zero would fill the memory, a
  // directory would read as empty.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw SpecError(fmt::format("{}: no such spec file", path));
  if (!std::filesystem::is_regular_file(status)) {
    throw SpecError(fmt::format("{}: not a regular file ({}); a spec is a TOML text file", path,
                                std::filesystem::is_directory(status) ? "a directory" : "a device, FIFO or socket"));
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw SpecError(fmt::format("{}: cannot read the spec file", path));
  std::string text(kMaxSpecBytes + 1, '\0');
  file.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(file.gcount()));
  if (text.size() > kMaxSpecBytes) {
    throw SpecError(fmt::format("{}: larger than {} bytes; a spec describes a grid, it does not list it", path,
                                kMaxSpecBytes));
  }
  return parse_sweep_spec(text, path);
}

}  // namespace ctrlsweep
