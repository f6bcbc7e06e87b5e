#include "sweeps/point_key.hpp"

#include <cstdint>

#include <fmt/format.h>

#include "engine/engine_version.hpp"

namespace ctrlsweep {
namespace {

std::uint64_t fnv1a(std::string_view text, std::uint64_t basis) {
  std::uint64_t h = basis;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t fmix64(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ULL;
  k ^= k >> 33;
  return k;
}

}  // namespace

std::string stable_hash(std::string_view text) {
  const std::uint64_t a = fmix64(fnv1a(text, 0xcbf29ce484222325ULL));
  const std::uint64_t b = fmix64(fnv1a(text, 0x84222325cbf29ce4ULL) ^ text.size());
  return fmt::format("{:016x}{:016x}", a, b);
}

std::string point_key(std::string_view scenario, const ParameterSet& values) {
  std::string text = fmt::format("point;engine={};scenario={};", kEngineVersion, scenario);
  text += values.canonical();
  return stable_hash(text);
}

}  // namespace ctrlsweep
