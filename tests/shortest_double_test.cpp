// Tests of adrc/sim/shortest_double.hpp against an independent oracle: libstdc++'s
// std::to_chars(first, last, double), which the C++ standard specifies as the shortest
// round-trip form. Every case must give the same characters, and each must parse back (strtod)
// to the same bits.
#include <adrc/sim/shortest_double.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace {

struct Tally {
  long checked = 0, differ = 0;
  std::string first;  ///< the first difference, for the failure message
};

void check(double v, Tally& t) {
  char a[64], b[64];
  const std::string lib(a, std::to_chars(a, a + sizeof a, v).ptr);
  const auto res = adrc::sim::to_chars_shortest(b, b + sizeof b, v);
  const std::string ours(b, res.ptr);
  ++t.checked;
  if (lib != ours || res.ec != std::errc{}) {
    if (t.differ++ == 0) t.first = "to_chars '" + lib + "' vs ours '" + ours + "'";
    return;
  }
  if (std::isfinite(v)) {
    const double back = std::strtod(ours.c_str(), nullptr);
    if (std::memcmp(&back, &v, sizeof v) != 0 && t.differ++ == 0) t.first = "'" + ours + "' does not round-trip";
  }
}

double from_bits(std::uint64_t bits) {
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace

TEST(ShortestDouble, MatchesStdToCharsOnRandomBitPatterns) {
  std::mt19937_64 gen(20261215);
  Tally t;
  for (int i = 0; i < 1'000'000; ++i) check(from_bits(gen()), t);  // every exponent, both signs
  EXPECT_EQ(t.differ, 0) << t.first;
  EXPECT_EQ(t.checked, 1'000'000);
}

TEST(ShortestDouble, MatchesStdToCharsOnTheRecordedSignalRanges) {
  // Values as a run records them: t on a 1 ms grid, positions of 1e-6…1e-1 m, gains to 1e4.
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Tally t;
  for (int i = 0; i <= 60000; ++i) check(i * 1e-3, t);
  for (int i = 0; i < 300000; ++i) {
    check(u(gen) * std::pow(10.0, std::floor(u(gen) * 7.0)), t);
    check(std::round(u(gen) * 1e6) / 1e3, t);  // short decimals: the interval ends matter
  }
  EXPECT_EQ(t.differ, 0) << t.first;
}

TEST(ShortestDouble, MatchesStdToCharsOnTheHardCases) {
  Tally t;
  // Powers of two (the asymmetric interval below them) and their neighbours, subnormals included.
  for (int e = -1074; e <= 1023; ++e) {
    const double v = std::ldexp(1.0, e);
    for (double w : {v, std::nextafter(v, 0.0), std::nextafter(v, INFINITY), -v}) check(w, t);
  }
  // Powers of ten and their multiples: decimals whose digits must come out exactly.
  for (int e = -323; e <= 308; ++e) {
    const double v = std::strtod(("1e" + std::to_string(e)).c_str(), nullptr);
    for (int k = 1; k <= 9; ++k) check(k * v, t);
    check(std::nextafter(v, 0.0), t);
    check(std::nextafter(v, INFINITY), t);
  }
  // The smallest subnormals, integers to 2^64, and the special values.
  for (std::uint64_t b = 0; b < 20000; ++b) check(from_bits(b), t);
  for (int s = 0; s < 64; ++s) {
    check(static_cast<double>(std::uint64_t(1) << s), t);
    check(static_cast<double>((std::uint64_t(1) << s) - 1), t);
    check(std::ldexp(1.0, s) * 10.0 + 0.5, t);
  }
  for (double v : {0.0, -0.0, 0.5, 0.25, 0.125, 1.5, 123456789012345.0, 1234567890123456.0, 1e15, 1e16,
                   9007199254740993.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::epsilon(), double(INFINITY),
                   -double(INFINITY), double(NAN)})
    check(v, t);
  EXPECT_EQ(t.differ, 0) << t.first;
}

TEST(ShortestDouble, ShortBufferIsHandedToTheLibrary) {
  char buf[4];
  const auto r = adrc::sim::to_chars_shortest(buf, buf + sizeof buf, 0.1234567);
  EXPECT_EQ(r.ec, std::errc::value_too_large);  // std::to_chars' own answer, not an overflow
}
