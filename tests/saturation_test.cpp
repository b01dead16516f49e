// Tests of adrc/saturation.hpp against eq. (4) properties and the exact saturation.
#include "adrc/saturation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

template <typename T>
class SaturationTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(SaturationTest, Scalars);

TYPED_TEST(SaturationTest, BoundedByHalfBacklashAndOdd) {
  using S = TypeParam;
  for (S d : {S(0.001), S(0.01)}) {
    const adrc::SmoothBacklash<S> bl(d);
    for (int i = -400; i <= 400; ++i) {
      const S dx = S(i) * d / S(40);  // ±10 d
      const S v = bl.paper_sat(dx);
      EXPECT_LE(std::abs(v), d / 2 * S(1 + 1e-5)) << "dx=" << dx;
      EXPECT_NEAR(v, -bl.paper_sat(-dx), S(4) * std::numeric_limits<S>::epsilon() * d);
    }
  }
}

TYPED_TEST(SaturationTest, SignOfEq4IsNegativeSaturation) {
  using S = TypeParam;
  const S d = S(0.01);
  const adrc::SmoothBacklash<S> bl(d);
  // Far outside the gap eq. (4) equals −d/2·sign(Δx): Sat = −sat.
  EXPECT_NEAR(bl.paper_sat(S(10) * d), -d / 2, S(1e-6) * d);
  EXPECT_NEAR(bl.paper_sat(S(-10) * d), d / 2, S(1e-6) * d);
  EXPECT_NEAR(bl.sat(S(10) * d), d / 2, S(1e-6) * d);
}

TYPED_TEST(SaturationTest, SlopeAtZeroIsMinusTanh5) {
  using S = TypeParam;
  const S d = S(0.001);
  const adrc::SmoothBacklash<S> bl(d);
  const S h = d * S(1e-3);
  const S fd = (bl.paper_sat(h) - bl.paper_sat(-h)) / (S(2) * h);
  const S tol = std::is_same_v<S, float> ? S(2e-3) : S(1e-8);
  EXPECT_NEAR(fd, -std::tanh(S(5)), tol);
  EXPECT_NEAR(bl.paper_sat_derivative(S(0)), -std::tanh(S(5)), S(1e-6));
}

TYPED_TEST(SaturationTest, FiniteForExtremeInputs) {
  using S = TypeParam;
  const S d = S(0.001);
  const adrc::SmoothBacklash<S> bl(d);
  for (S dx : {S(1e6) * d, S(-1e6) * d, std::numeric_limits<S>::max(),
               -std::numeric_limits<S>::max(), std::numeric_limits<S>::denorm_min()}) {
    const S v = bl.paper_sat(dx);
    EXPECT_TRUE(std::isfinite(v)) << "dx=" << dx;
    EXPECT_LE(std::abs(v), d / 2 * S(1.0001)) << "dx=" << dx;
    EXPECT_TRUE(std::isfinite(bl.paper_sat_derivative(dx)));
    EXPECT_TRUE(std::isfinite(bl.dead_zone(dx)));
  }
  EXPECT_NEAR(bl.paper_sat(S(1e6) * d), -d / 2, S(1e-3) * d);
}

TYPED_TEST(SaturationTest, ConvergesToExactSaturationAsRhoGrows) {
  using S = TypeParam;
  const S d = S(0.01);
  S previous = std::numeric_limits<S>::max();
  for (S rho_d : {S(10), S(100), S(1000)}) {
    const adrc::SmoothBacklash<S> bl(d, rho_d / d);
    S worst = 0;
    for (int i = -300; i <= 300; ++i) {
      const S dx = S(i) * d / S(100);
      worst = std::max(worst, std::abs(bl.sat(dx) - adrc::exact_saturation(dx, d)));
    }
    // Worst error is at |Δx| = d/2: log(2)/(2ρ) = d·log 2/(2ρd).
    EXPECT_NEAR(worst, d * std::log(S(2)) / (S(2) * rho_d), S(0.05) * worst);
    EXPECT_LT(worst, previous);
    previous = worst;
  }
}

TEST(Saturation, DerivativesMatchFiniteDifferences) {
  const double d = 0.001;
  const adrc::SmoothBacklash<double> bl(d);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2 * d, 2 * d);
  for (int i = 0; i < 200; ++i) {
    const double x = U(rng), h = 1e-9;
    const double fd1 = (bl.paper_sat(x + h) - bl.paper_sat(x - h)) / (2 * h);
    const double fd2 = (bl.paper_sat_derivative(x + h) - bl.paper_sat_derivative(x - h)) / (2 * h);
    EXPECT_NEAR(bl.paper_sat_derivative(x), fd1, 1e-5) << "seed 7, x=" << x;
    EXPECT_NEAR(bl.paper_sat_second_derivative(x), fd2, 1e-4 * (1 + std::abs(fd2))) << "x=" << x;
  }
}

TEST(Saturation, ExactDeadZoneAndSaturation) {
  EXPECT_DOUBLE_EQ(adrc::exact_saturation(0.3, 1.0), 0.3);
  EXPECT_DOUBLE_EQ(adrc::exact_saturation(0.7, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(adrc::exact_saturation(-0.7, 1.0), -0.5);
  EXPECT_DOUBLE_EQ(adrc::exact_dead_zone(0.3, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(adrc::exact_dead_zone(0.7, 1.0), 0.2);
  EXPECT_DOUBLE_EQ(adrc::exact_dead_zone(-0.7, 1.0), -0.2);
}

TEST(Saturation, DefaultRhoIsTenOverD) {
  EXPECT_DOUBLE_EQ(adrc::SmoothBacklash<double>(0.01).rho(), 1000.0);
  EXPECT_DOUBLE_EQ(adrc::SmoothBacklash<double>(0.01, 50.0).rho(), 50.0);
}

}  // namespace
