#pragma once
// Helpers of the tests that run sweeps in-process: scratch database paths and a
// snapshot of every stored value, for comparing two runs bit for bit.

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "storage/schema.hpp"

namespace ctrlsweep {

inline std::string fmt_double(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

inline std::string temp_db(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("ctrlsweep_runner_" + name + ".db");
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + ext);
  return path.string();
}

// Every stored value of every point (solver wall time excluded), keyed by point key.
inline std::map<std::string, std::string> snapshot(const std::string& path, const std::string& view) {
  storage::Database db = storage::open_results_database_readonly(path);
  storage::Statement s = db.prepare("SELECT * FROM " + view);
  std::map<std::string, std::string> rows;
  while (s.step()) {
    std::string row, key;
    for (int c = 0; c < s.columns(); ++c) {
      const std::string name = s.column_name(c);
      if (name == "wall_seconds") continue;
      if (name == "point_key") key = s.column_text(c);
      // Doubles compared bit for bit through their 17-digit text.
      row += name + "=" + (s.column_type(c) == 2 ? fmt_double(s.column_double(c)) : s.column_text(c)) + ";";
    }
    EXPECT_TRUE(rows.emplace(key, row).second) << "duplicate point " << key;
  }
  return rows;
}

}  // namespace ctrlsweep
