// did_you_mean() suggests the one close known name: edit distances against hand-counted
// values (a swap of neighbours is one edit), no suggestion when nothing is close or two
// names are equally close.
#include "engine/common/closest_name.hpp"

#include <gtest/gtest.h>

namespace ctrlsweep {
namespace {

TEST(ClosestName, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("ddif", "didf"), 1u);  // neighbours swapped: one edit
  EXPECT_EQ(edit_distance("dfid", "didf"), 2u);  // not a swap of neighbours
  EXPECT_EQ(edit_distance("W_D", "w_d"), 0u);
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);      // optimal string alignment, not full Damerau
}

TEST(ClosestName, SuggestsOnlyAnUnambiguousCloseName) {
  const std::vector<std::string_view> known = {"injection", "shifter", "w_d", "w_d2", "design"};
  EXPECT_EQ(did_you_mean("injecton", known), "; did you mean 'injection'?");
  EXPECT_EQ(did_you_mean("degisn", known), "; did you mean 'design'?");
  EXPECT_EQ(did_you_mean("w_dd", known), "");      // w_d and w_d2 are both one edit away
  EXPECT_EQ(did_you_mean("colour", known), "");    // nothing close
  EXPECT_EQ(did_you_mean("design", known), "");    // a known name needs no suggestion
  EXPECT_EQ(did_you_mean("x", {}), "");
}

}  // namespace
}  // namespace ctrlsweep
