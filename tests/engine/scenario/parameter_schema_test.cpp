// ParameterSchema: validation messages, canonical values and the list kinds.
#include "engine/scenario/parameter_schema.hpp"

#include <gtest/gtest.h>

#include "engine/catalog/scenario_catalog.hpp"
#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

ParameterSchema schema() {
  ParameterSpec gain, order, mode, list, poles;
  gain.name = "gain";
  gain.default_value = 1.0;
  gain.unit = "V";
  gain.min = 0.0;
  gain.min_exclusive = true;
  order.name = "order";
  order.kind = ParameterSpec::Kind::kInteger;
  order.default_value = 4;
  order.min = 2;
  order.max = 20;
  mode.name = "mode";
  mode.kind = ParameterSpec::Kind::kChoice;
  mode.default_text = "a";
  mode.choices = {"a", "b"};
  list.name = "gamma";
  list.kind = ParameterSpec::Kind::kList;
  poles.name = "poles";
  poles.kind = ParameterSpec::Kind::kComplexList;
  return ParameterSchema({gain, order, mode, list, poles});
}

std::string message(const ParameterSchema& s, const std::string& key, const std::string& text) {
  try {
    (void)s.parse(key, text, "demo");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ParameterSchema, MessagesNameKeyValueAndRule) {
  const ParameterSchema s = schema();
  EXPECT_EQ(message(s, "gain", "0"), "gain = 0: must be > 0 V");
  EXPECT_EQ(message(s, "gain", "x"), "gain = 'x': not a number");
  EXPECT_EQ(message(s, "gain", "inf"), "gain = 'inf': not finite");
  EXPECT_EQ(message(s, "order", "4.5"), "order = '4.5': must be a whole number");
  EXPECT_EQ(message(s, "order", "21"), "order = 21: must be <= 20");
  EXPECT_EQ(message(s, "mode", "c"), "mode = 'c': expected one of a, b");
  EXPECT_EQ(message(s, "gamma", "2,,3"), "gamma: entry 2 of '2,,3' is empty");
  EXPECT_EQ(message(s, "nope", "1"), "unknown parameter 'nope' for scenario demo (known: gain, order, mode, gamma, poles)");
}

TEST(ParameterSchema, CanonicalTextIgnoresSpelling) {
  const ParameterSchema s = schema();
  EXPECT_EQ(s.parse("gain", "1", "demo").canonical, s.parse("gain", "+1.0e0", "demo").canonical);
  EXPECT_EQ(s.parse("gain", "0.1", "demo").canonical, "0.1");
  EXPECT_EQ(s.parse("gamma", " 2.5, 2 ,2.0", "demo").canonical, "2.5,2,2");
  EXPECT_EQ(s.parse("poles", "-1+1j, -1-1.0j, -9", "demo").canonical, "-1+1j,-1-1j,-9");
  ParameterSet a = s.defaults(), b = s.defaults();
  a.assign(s.parse("gain", "2", "demo"));
  b.assign(s.parse("gain", "2.000", "demo"));
  EXPECT_EQ(a.canonical(), b.canonical());
  EXPECT_EQ(a.canonical(), "gain=2;gamma=;mode=a;order=4;poles=;");  // name order
  EXPECT_TRUE(a.given("gain"));
  EXPECT_FALSE(a.given("order"));
}

// Where giving a value, even the default, changes an evaluation (the transient
// scenario checks a given order against a given polynomial), the canonical text and so
// the point key say it was given; elsewhere a given default is the default.
TEST(ParameterSchema, CanonicalTextMarksASignificantGivenValue) {
  const Scenario* transient = nullptr;
  const Scenario* disturbance = nullptr;
  for (const auto& sc : scenario_registry()) {
    if (sc->name() == "transient") transient = sc.get();
    if (sc->name() == "didf_ex1") disturbance = sc.get();
  }
  ASSERT_NE(transient, nullptr);
  ASSERT_NE(disturbance, nullptr);
  ParameterSet given = transient->schema().defaults();
  given.assign(transient->schema().parse("order", "4", "transient"));
  const std::string defaults = transient->schema().defaults().canonical();
  EXPECT_NE(given.canonical(), defaults);
  EXPECT_NE(given.canonical().find("order=4 (given);"), std::string::npos) << given.canonical();
  ParameterSet amplitude = disturbance->schema().defaults();
  amplitude.assign(disturbance->schema().parse("A_d", "1", "didf_ex1"));
  EXPECT_EQ(amplitude.canonical(), disturbance->schema().defaults().canonical());
}

TEST(ParameterSchema, ListsRoundTrip) {
  const ParameterSchema s = schema();
  ParameterSet set = s.resolve({{"gamma", "2.5,2,2"}, {"poles", "-1+2j,-1-2j,-3"}}, "demo");
  EXPECT_EQ(set.list("gamma"), (std::vector<double>{2.5, 2.0, 2.0}));
  const auto poles = set.complex_list("poles");
  ASSERT_EQ(poles.size(), 3u);
  EXPECT_EQ(poles[0], std::complex<double>(-1, 2));
  EXPECT_EQ(poles[1], std::complex<double>(-1, -2));
  EXPECT_EQ(poles[2], std::complex<double>(-3, 0));
  EXPECT_TRUE(s.defaults().list("gamma").empty());
}

TEST(CanonicalNumber, IsTheShortestRoundTrip) {
  for (double x : {0.1, 1.0 / 3.0, 1e-300, 123456789.0, -2.5e-7, 100.0}) {
    EXPECT_EQ(std::stod(canonical_number(x)), x);
  }
  EXPECT_EQ(canonical_number(-0.0), "0");
  EXPECT_EQ(canonical_number(100.0), "100");
}

}  // namespace
}  // namespace ctrlsweep
