#pragma once
// PointGrid: the points of a sweep, computed on demand from their index (mixed radix:
// methods outermost, then the spec's dimensions, the last fastest), so a sweep of any
// size needs memory for one point at a time. Immutable; point() may be called from any
// number of threads. The spec must outlive the grid.

#include <cstdint>
#include <string>
#include <vector>

#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep {

struct GridPoint {
  std::int64_t index = 0;
  ParameterSet values;      // the full parameter set
  std::string method;
  std::string params_json;  // {"method": ..., "<axis>": value, ...}: the grid's values only
  std::string key;          // stable point key (point_key.hpp)
};

// The most points one sweep may have: a results file numbers them below 2^32.
inline constexpr std::int64_t kMaxGridPoints = std::int64_t{1} << 32;

class PointGrid {
 public:
  explicit PointGrid(const SweepSpec& spec);  // throws SpecError above kMaxGridPoints

  std::int64_t size() const { return size_; }
  std::int64_t points_per_method() const { return per_method_; }
  GridPoint point(std::int64_t index) const;
  // Index of the first point of method m (the methods are the outermost dimension).
  std::int64_t first_of_method(std::size_t m) const { return static_cast<std::int64_t>(m) * per_method_; }
  // The method (its position in the spec's list) of the point with this index.
  std::size_t method_of(std::int64_t index) const { return static_cast<std::size_t>(index / per_method_); }

 private:
  const SweepSpec* spec_;
  std::vector<std::int64_t> extents_;  // per dimension
  std::int64_t per_method_ = 1;
  std::int64_t size_ = 0;
};

// How many indices in [first, last] (0 <= first <= last) are == shard modulo shard_count.
inline std::int64_t shard_points_in(std::int64_t first, std::int64_t last, std::int64_t shard,
                                    std::int64_t shard_count) {
  const auto up_to = [&](std::int64_t x) { return x < shard ? 0 : (x - shard) / shard_count + 1; };  // in [0, x]
  return up_to(last) - (first == 0 ? 0 : up_to(first - 1));
}

// A JSON object of name -> value (numbers bare, text quoted) for parameter values.
std::string parameters_json(const ParameterSchema& schema, const std::vector<const ParameterValue*>& values);

}  // namespace ctrlsweep
