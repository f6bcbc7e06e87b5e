// A deterministic mutation fuzzer for the spec parser: every shipped spec, cut, flipped,
// spliced and stuffed with hostile text, must be either accepted or refused with a
// SpecError (exit 2); no other exception, no crash, no sanitizer report (the suite also
// runs under ASan + UBSan: scripts/run_sanitizer_tests.sh).
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep {
namespace {

std::vector<std::string> shipped_specs() {
  std::vector<std::string> texts;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(CTRLSWEEP_SOURCE_DIR) + "/sweeps/specs")) {
    if (entry.path().extension() != ".toml") continue;
    std::ifstream f(entry.path());
    std::ostringstream s;
    s << f.rdbuf();
    texts.push_back(s.str());
  }
  std::sort(texts.begin(), texts.end());  // directory order is not deterministic
  return texts;
}

// Fragments that have broken parsers: huge and non-finite numbers, control bytes,
// invalid UTF-8, deep nesting, unterminated strings, names with paths and newlines.
const std::vector<std::string>& hostile_fragments() {
  static const std::vector<std::string> fragments = {
      "1e308", "-1e308", "1e999", "nan", "inf", "-0.0", "9223372036854775807", "-9223372036854775808",
      "99999999999999999999", "0x7fffffff", "\"", "'''", "\"\"\"", "[", "]", "{", "}", "[[", "]]", "=", ",",
      "\n", "\r\n", "\t", std::string(1, '\0'), "\x01", "\x7f", "\xff\xfe", "\xc0\xaf", "\xed\xa0\x80",
      "name = \"../../x\"", "name = \"a\\nb\"", "w_d = { linspace = [1.0, 1e6, 1000000] }",
      "keep = \"first:99999999999999999999\"", std::string(200, '['), std::string(5000, 'a'),
      "[grid]\nzip = [[\"w_d\", \"w_d\"]]", "methods = []", "horizon = 1e-300", "rtol = 0"};
  return fragments;
}

std::string mutate(std::string text, std::mt19937_64& random) {
  const auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : std::uniform_int_distribution<std::size_t>(0, n - 1)(random); };
  const int edits = 1 + static_cast<int>(pick(4));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = pick(text.size() + 1);
    switch (pick(6)) {
      case 0: text = text.substr(0, at); break;                                            // truncate
      case 1: if (at < text.size()) text[at] = static_cast<char>(pick(256)); break;       // replace a byte
      case 2: text.insert(at, hostile_fragments()[pick(hostile_fragments().size())]); break;
      case 3: if (at < text.size()) text.erase(at, 1 + pick(20)); break;                   // delete a run
      case 4: {                                                                            // duplicate a line
        const std::size_t begin = text.rfind('\n', at == 0 ? 0 : at - 1);
        const std::size_t end = text.find('\n', at);
        const std::size_t b = begin == std::string::npos ? 0 : begin;
        text.insert(at, text.substr(b, (end == std::string::npos ? text.size() : end) - b));
        break;
      }
      default: {                                                                           // a digit run made huge
        const std::size_t digit = text.find_first_of("0123456789", at);
        if (digit != std::string::npos) text.insert(digit, std::string(1 + pick(30), '9'));
      }
    }
  }
  return text;
}

TEST(SweepSpecMutation, EveryMutantIsAcceptedOrRefusedWithASpecError) {
  const std::vector<std::string> specs = shipped_specs();
  ASSERT_GE(specs.size(), 10u);
  std::mt19937_64 random(20261215);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const std::string text = mutate(specs[static_cast<std::size_t>(trial) % specs.size()], random);
    try {
      (void)parse_sweep_spec(text, "mutant.toml");
      ++accepted;
    } catch (const SpecError&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": " << typeid(e).name() << ": " << e.what() << "\n--- spec ---\n" << text;
    }
  }
  // Both outcomes occur: the mutants are neither all trivially broken nor all harmless.
  EXPECT_GT(accepted, 200);
  EXPECT_GT(refused, 2000);
}

}  // namespace
}  // namespace ctrlsweep
