// stable_hash is stored in results files (point_key) and compared across runs and
// machines: its value for a given text may never change. Pinned against values written
// by the two-pass implementation that created the existing files.
#include <gtest/gtest.h>

#include <string>

#include "sweeps/point_key.hpp"

namespace ctrlsweep {
namespace {

TEST(StableHash, KeepsTheValuesExistingFilesHold) {
  EXPECT_EQ(stable_hash(""), "efd01f60ba992926b94678ea86d5cb1a");
  EXPECT_EQ(stable_hash("point;engine=3;scenario=transient;k=1.5"), "c81cca1a5a984f696eef48b58706d927");
  std::string text;  // every printable character, 300 of them
  for (int i = 0; i < 300; ++i) text += static_cast<char>(32 + (i * 37) % 95);
  EXPECT_EQ(stable_hash(text), "dd191ec78ad02e781a09f4996b363577");
  EXPECT_EQ(stable_hash(text.substr(0, 37)), "a259e62f7f2f7ad761e74e2c8de40190");
}

TEST(StableHash, DependsOnEveryCharacter) {
  EXPECT_NE(stable_hash("a"), stable_hash("b"));
  EXPECT_NE(stable_hash("ab"), stable_hash("ba"));
  EXPECT_EQ(stable_hash("ab").size(), 32u);
}

}  // namespace
}  // namespace ctrlsweep
