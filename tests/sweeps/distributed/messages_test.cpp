// The messages between ranks: every field of a point survives the trip bit for bit
// (NaN, infinities and the smallest subnormal included), and a message cut short, padded,
// mislabelled or from another build is refused instead of misread.
#include "sweeps/distributed/messages.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

namespace ctrlsweep::distributed {
namespace {

storage::StoredPoint sample_point() {
  storage::StoredPoint p;
  p.index = 4'294'967'295;
  p.key = "k\xc3\xa9y";
  p.method = "didf";
  p.params_json = R"({"w_d":50})";
  p.wall_seconds = 1.25e-4;
  p.outcome.status = "unstable";
  p.outcome.message = std::string("with a NUL \0 inside", 19);
  p.outcome.steps = 123456789012;
  p.outcome.rhs_evaluations = -1;
  p.outcome.cells = {std::monostate{}, 0.1 + 0.2, std::numeric_limits<double>::quiet_NaN(),
                     -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min(),
                     static_cast<long long>(-42), std::string("text")};
  p.outcome.trace.signals = {"e", "u"};
  p.outcome.trace.samples = {{0.0, 1.0, -1.0}, {1e-3, std::nan(""), 2.0}};
  return p;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Messages, ResultsRoundTripBitForBit) {
  Results sent;
  sent.final = true;
  sent.points = {sample_point(), storage::StoredPoint{}};
  const Results got = decode_results(encode(sent));
  ASSERT_EQ(got.points.size(), 2u);
  EXPECT_TRUE(got.final);
  const storage::StoredPoint &a = sent.points[0], &b = got.points[0];
  EXPECT_EQ(b.index, a.index);
  EXPECT_EQ(b.key, a.key);
  EXPECT_EQ(b.method, a.method);
  EXPECT_EQ(b.params_json, a.params_json);
  EXPECT_TRUE(same_bits(b.wall_seconds, a.wall_seconds));
  EXPECT_EQ(b.outcome.status, a.outcome.status);
  EXPECT_EQ(b.outcome.message, a.outcome.message);
  EXPECT_EQ(b.outcome.steps, a.outcome.steps);
  EXPECT_EQ(b.outcome.rhs_evaluations, a.outcome.rhs_evaluations);
  ASSERT_EQ(b.outcome.cells.size(), a.outcome.cells.size());
  for (std::size_t i = 0; i < a.outcome.cells.size(); ++i) {
    ASSERT_EQ(b.outcome.cells[i].index(), a.outcome.cells[i].index()) << i;
    if (const double* x = std::get_if<double>(&a.outcome.cells[i])) {
      EXPECT_TRUE(same_bits(*x, std::get<double>(b.outcome.cells[i]))) << i;
    } else {
      EXPECT_EQ(b.outcome.cells[i], a.outcome.cells[i]) << i;
    }
  }
  EXPECT_EQ(b.outcome.trace.signals, a.outcome.trace.signals);
  ASSERT_EQ(b.outcome.trace.samples.size(), 2u);
  EXPECT_TRUE(same_bits(b.outcome.trace.samples[1][1], a.outcome.trace.samples[1][1]));
  EXPECT_EQ(got.points[1].outcome.status, "ok");

  const Hello hello = decode_hello(encode(Hello{"node-7", 16, "abc", "2"}));
  EXPECT_EQ(hello.host, "node-7");
  EXPECT_EQ(hello.threads, 16);
  EXPECT_EQ(decode_work(encode(Work{{3, 5, 1ll << 40}})).indices, (std::vector<std::int64_t>{3, 5, 1ll << 40}));
  EXPECT_EQ(decode_stop(encode(Stop{130})).exit_code, 130);
}

TEST(Messages, DamagedMessagesAreRefused) {
  const std::vector<std::byte> good = encode(Results{false, {sample_point()}});
  // Every proper prefix is truncated; one byte more is trailing garbage.
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_THROW(decode_results(std::span(good.data(), n)), MessageError) << n;
  }
  std::vector<std::byte> longer = good;
  longer.push_back(std::byte{0});
  EXPECT_THROW(decode_results(longer), MessageError);
  // Another tag, another format version, a point count far beyond the bytes.
  EXPECT_THROW(decode_work(good), MessageError);
  std::vector<std::byte> other_build = good;
  other_build[0] = std::byte{99};
  EXPECT_THROW(decode_results(other_build), MessageError);
  std::vector<std::byte> huge = encode(Results{});
  const std::uint64_t count = std::uint64_t{1} << 60;
  std::memcpy(huge.data() + 13, &count, sizeof count);
  EXPECT_THROW(decode_results(huge), MessageError);
  EXPECT_THROW(decode_hello(encode(Hello{"h", 0, "x", "2"})), MessageError);
}

}  // namespace
}  // namespace ctrlsweep::distributed
