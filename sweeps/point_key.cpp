#include "sweeps/point_key.hpp"

#include <cstdint>

#include <fmt/format.h>

#include "engine/scenario/engine_version.hpp"

namespace ctrlsweep {
namespace {

// Both FNV-1a 64 streams in one pass: each is a chain of dependent multiplies (~4 cycles
// a byte), and two independent chains in one loop overlap.
struct TwoStreams {
  std::uint64_t a, b;
};
TwoStreams fnv1a_two(std::string_view text, std::uint64_t basis_a, std::uint64_t basis_b) {
  constexpr std::uint64_t kPrime = 0x100000001b3ULL;
  std::uint64_t a = basis_a, b = basis_b;
  for (unsigned char c : text) {
    a = (a ^ c) * kPrime;
    b = (b ^ c) * kPrime;
  }
  return {a, b};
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
  const TwoStreams streams = fnv1a_two(text, 0xcbf29ce484222325ULL, 0x84222325cbf29ce4ULL);
  const std::uint64_t a = fmix64(streams.a);
  const std::uint64_t b = fmix64(streams.b ^ text.size());
  return fmt::format("{:016x}{:016x}", a, b);
}

std::string point_key(std::string_view scenario, const ParameterSet& values) {
  std::string text = fmt::format("point;engine={};scenario={};", kEngineVersion, scenario);
  text += values.canonical();
  return stable_hash(text);
}

}  // namespace ctrlsweep
