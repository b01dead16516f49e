// Tests of adrc/play_operator.hpp: the band invariant and memory on reversal.
#include "adrc/play_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>

TEST(PlayOperator, OutputStaysInsideTheBand) {
  adrc::PlayOperator<double> p(0.002);
  for (int k = 0; k < 2000; ++k) {
    const double x = 0.01 * std::sin(0.01 * k) + 0.003 * std::sin(0.37 * k);
    const double y = p.update(x);
    EXPECT_LE(std::abs(x - y), 0.001 + 1e-15);
    EXPECT_LE(std::abs(p.stop(x)), 0.001 + 1e-15);
  }
}

TEST(PlayOperator, MemoryOnReversal) {
  adrc::PlayOperator<double> p(0.002);  // band ±0.001
  EXPECT_DOUBLE_EQ(p.update(0.0005), 0.0);     // inside the band: no motion
  EXPECT_DOUBLE_EQ(p.update(0.005), 0.004);    // pushed: lags by d/2
  EXPECT_DOUBLE_EQ(p.update(0.0045), 0.004);   // reversal: output held
  EXPECT_DOUBLE_EQ(p.update(0.0031), 0.004);   // still inside the band
  EXPECT_DOUBLE_EQ(p.update(0.002), 0.003);    // pushed from the other side
  EXPECT_DOUBLE_EQ(p.update(0.0025), 0.003);   // held again
}

TEST(PlayOperator, HysteresisLoopHasWidthD) {
  // A slow full cycle: output on the way up minus output on the way down, at the same input,
  // equals the play d (the loop of Fig. 4).
  const double d = 0.002;
  adrc::PlayOperator<double> p(d);
  for (double x = 0; x <= 0.01; x += 1e-5) p.update(x);
  double up = 0, down = 0;
  for (double x = 0.01; x >= -0.01; x -= 1e-5) {
    const double y = p.update(x);
    if (std::abs(x) < 5e-6) down = y;
  }
  for (double x = -0.01; x <= 0.01; x += 1e-5) {
    const double y = p.update(x);
    if (std::abs(x) < 5e-6) up = y;
  }
  EXPECT_NEAR(down - up, d, 1e-9);
}
