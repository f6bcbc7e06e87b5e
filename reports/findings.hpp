#pragma once
// The findings section: each claim of the two papers (and two found in reproducing
// them: the DIDF injection sign and Example 2's printed gain) next to what
// the database says, with numbers. Every sentence is computed from the stored results;
// each claim takes as evidence only the points that meet its conditions (the axes and
// fixed values the claim is about), and a claim no stored point can test says "not
// tested", which points it needs and which shipped spec has them.

#include <string>
#include <vector>

#include "storage/database.hpp"

namespace ctrlsweep::reports {

struct Finding {
  std::string claim;     // what the paper (or spec) states
  std::string verdict;   // holds | fails | mixed | not tested
  std::string evidence;  // what the data says, with numbers
  // Evidence that reads better as a table (e.g. one row per order): a header row, then
  // the rows; empty when the sentence says it all.
  std::vector<std::vector<std::string>> table = {};
};

std::vector<Finding> compute_findings(const storage::Database& db);

}  // namespace ctrlsweep::reports
