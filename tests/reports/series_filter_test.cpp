// The reader's choice of what figures draw: numbers compared as numbers, text as text,
// keys a point lacks ignored, malformed texts refused with the text named.
#include "reports/series_filter.hpp"

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep::reports {
namespace {

TEST(SeriesFilter, KeepsThePointsWhoseValuesAreListed) {
  const SeriesFilter filter({"k=1,2.5", "base=butterworth6"});
  EXPECT_TRUE(filter.keeps({{"k", 1.0}, {"base", "butterworth6"}}));
  EXPECT_TRUE(filter.keeps({{"k", 2.5000000000001}, {"base", "butterworth6"}}));  // the value as printed
  EXPECT_FALSE(filter.keeps({{"k", 2.0}, {"base", "butterworth6"}}));
  EXPECT_FALSE(filter.keeps({{"k", 1.0}, {"base", "chebyshev7"}}));
  EXPECT_TRUE(filter.keeps({{"order", 3}}));  // a point without the keys is not narrowed
  EXPECT_FALSE(filter.keeps({{"k", "1.0"}}));  // text is compared as text
  EXPECT_TRUE(filter.keeps({{"k", "1"}}));
  EXPECT_EQ(filter.description(), "k = 1, 2.5; base = butterworth6");
  // Relative, so small values are told apart: rtol = 1e-10 is not 1e-9.
  const SeriesFilter small({"rtol=1e-10", "r=0"});
  EXPECT_TRUE(small.keeps({{"rtol", 1e-10}}));
  EXPECT_FALSE(small.keeps({{"rtol", 1e-9}}));
  EXPECT_TRUE(small.keeps({{"r", 0.0}}));
  EXPECT_FALSE(small.keeps({{"r", 1e-300}}));
  EXPECT_TRUE(SeriesFilter().keeps({{"k", 7.0}}));
  EXPECT_TRUE(SeriesFilter().empty());
}

TEST(SeriesFilter, MalformedTextsAreRefusedByName) {
  const auto error_of = [](std::vector<std::string> texts) {
    try {
      SeriesFilter filter(texts);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of({"k"}), "--show 'k': expected KEY=VALUE[,VALUE...], e.g. --show k=1,2");
  EXPECT_EQ(error_of({"=1"}), "--show '=1': expected KEY=VALUE[,VALUE...], e.g. --show k=1,2");
  EXPECT_EQ(error_of({"k="}), "--show 'k=': expected KEY=VALUE[,VALUE...], e.g. --show k=1,2");
  EXPECT_EQ(error_of({"k=1,,2"}), "--show 'k=1,,2': an empty value in the list");
  EXPECT_EQ(error_of({"k=1", "k=2"}), "--show 'k=2': k is already shown; list every value in one --show");
  EXPECT_EQ(error_of({"k=1", "tau=2"}), "");
}

}  // namespace
}  // namespace ctrlsweep::reports
