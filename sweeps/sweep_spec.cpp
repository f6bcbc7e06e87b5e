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
#include "sweeps/point_grid.hpp"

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

ParameterValue parse_value(const Context& ctx, const Scenario& scenario, const toml::node& node,
                           std::string_view key, std::string_view qualified) {
  const ParameterSpec* spec = scenario.schema().find(key);
  if (spec == nullptr) {
    std::vector<std::string_view> known;
    for (const auto& s : scenario.schema().specs()) known.push_back(s.name);
    ctx.fail(node.source(), qualified,
             fmt::format("unknown parameter '{}' for scenario {}{} (known: {})", key, scenario.name(),
                         did_you_mean(key, known), fmt::join(known, ", ")));
  }
  const std::string text = value_text(ctx, node, *spec, qualified);
  try {
    return scenario.schema().parse(key, text, scenario.name());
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

SpecAxis parse_axis(const Context& ctx, const Scenario& scenario, std::string_view key, const toml::node& node) {
  const std::string qualified = fmt::format("grid.{}", key);
  SpecAxis axis;
  axis.key = std::string(key);
  axis.line = static_cast<int>(node.source().begin.line);
  axis.position = static_cast<std::int64_t>(node.source().begin.line) * 100000 + node.source().begin.column;
  const ParameterSpec* spec = scenario.schema().find(key);
  if (node.is_array()) {
    const toml::array& a = *node.as_array();
    if (a.empty()) ctx.fail(node.source(), qualified, "empty list of values");
    for (const toml::node& element : a) axis.values.push_back(parse_value(ctx, scenario, element, key, qualified));
  } else if (node.is_table()) {
    const toml::table& t = *node.as_table();
    if (t.size() != 1 || (!t.contains("linspace") && !t.contains("logspace"))) {
      ctx.fail(node.source(), qualified, "an axis table must be { linspace = [a, b, n] } or { logspace = [a, b, n] }");
    }
    const std::string form = t.contains("linspace") ? "linspace" : "logspace";
    // Validate the key first so that an unknown parameter is named as such.
    if (spec == nullptr) (void)parse_value(ctx, scenario, node, key, qualified);
    if (spec->is_text()) ctx.fail(node.source(), qualified, fmt::format("{} needs a numeric parameter", form));
    for (double x : range_triple(ctx, *t.get(form), qualified, form)) {
      try {
        axis.values.push_back(scenario.schema().parse(key, canonical_number(x), scenario.name()));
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

void parse_zip(const Context& ctx, const toml::node& node, SweepSpec& spec) {
  const auto bad = [&] { ctx.fail(node.source(), "grid.zip", "expected a list of axis-name lists, e.g. [[\"kp\", \"kq\"]]"); };
  if (!node.is_array()) bad();
  std::vector<int> in_group(spec.axes.size(), -1);
  int group_index = 0;
  for (const toml::node& group : *node.as_array()) {
    if (!group.is_array()) bad();
    std::vector<int> members;
    for (const toml::node& name : *group.as_array()) {
      if (!name.is_string()) bad();
      const std::string axis = name.as_string()->get();
      const auto it = std::find_if(spec.axes.begin(), spec.axes.end(), [&](const SpecAxis& a) { return a.key == axis; });
      if (it == spec.axes.end()) ctx.fail(name.source(), "grid.zip", fmt::format("'{}' is not a grid axis", axis));
      const int index = static_cast<int>(it - spec.axes.begin());
      if (in_group[index] >= 0) ctx.fail(name.source(), "grid.zip", fmt::format("axis '{}' is in two zip groups", axis));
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
    ctx.fail(e.source(), "TOML", e.description());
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

  const std::string method_key(scenario.method_parameter());
  const toml::node* methods = sweep->get("methods");
  if (methods == nullptr) ctx.fail(sweep_line, "sweep.methods", "required key is missing");
  if (!methods->is_array() || methods->as_array()->empty()) {
    ctx.fail(methods->source(), "sweep.methods", fmt::format("expected a non-empty array of {} names", method_key));
  }
  std::set<std::string> seen_methods;
  for (const toml::node& m : *methods->as_array()) {
    const ParameterValue v = parse_value(ctx, scenario, m, method_key, "sweep.methods");
    if (!seen_methods.insert(v.text).second) ctx.fail(m.source(), "sweep.methods", fmt::format("'{}' is listed twice", v.text));
    spec.methods.push_back(v);
  }

  spec.base = scenario.schema().defaults();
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
                           scenario.schema().find(key) != nullptr;
        if (!known) {
          std::vector<std::string_view> keys;
          for (auto s : kSolverKeys) if (scenario.schema().find(s)) keys.push_back(s);
          ctx.fail(k.source(), qualified,
                   keys.empty() ? fmt::format("scenario {} has no solver options", scenario.name())
                                : fmt::format("unknown solver option (known: {})", fmt::join(keys, ", ")));
        }
      }
      if (!fixed_keys.insert(key).second) ctx.fail(k.source(), qualified, "set in both [fixed] and [solver]");
      spec.base.assign(parse_value(ctx, scenario, node, key, qualified));
    }
  };
  if (const toml::table* fixed = optional_table(ctx, root, "fixed")) apply_fixed(*fixed, "fixed", false);
  if (const toml::table* solver = optional_table(ctx, root, "solver")) apply_fixed(*solver, "solver", true);

  if (const toml::table* grid = optional_table(ctx, root, "grid")) {
    const toml::node* zip = nullptr;
    for (auto&& [k, node] : *grid) {
      const std::string key(k.str());
      if (key == "zip") {
        zip = &node;
        continue;
      }
      const std::string qualified = "grid." + key;
      if (key == method_key) ctx.fail(k.source(), qualified, fmt::format("the {} comes from [sweep].methods", method_key));
      if (fixed_keys.count(key)) ctx.fail(k.source(), qualified, "also set in [fixed]/[solver]");
      spec.axes.push_back(parse_axis(ctx, scenario, key, node));
    }
    // toml++ iterates keys alphabetically; the grid's order is the file's.
    std::stable_sort(spec.axes.begin(), spec.axes.end(),
                     [](const SpecAxis& a, const SpecAxis& b) { return a.position < b.position; });
    if (zip != nullptr) {
      parse_zip(ctx, *zip, spec);
    } else {
      for (int a = 0; a < static_cast<int>(spec.axes.size()); ++a) spec.dimensions.push_back({a});
    }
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
