// Tests of adrc/emulated_plant.hpp: the three backlash models, RK4 against the exact solution of
// the linear regime, and the play operator's memory inside the gap.
#include "adrc/emulated_plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>

#include "adrc/play_operator.hpp"
#include "eigen_gtest.hpp"

namespace {

using adrc::BacklashModel;
using Plant = adrc::EmulatedPlant<double>;
using State = Plant::State;

adrc::PlantParameters<double> truth() {
  adrc::PlantParameters<double> p;
  p.m1 = 0.52;
  p.k2 = 80.0;
  p.b1 = 2.0;
  p.d = 0.002;
  return p;
}

TEST(EmulatedPlant, SmoothModelIsTheTwoMassPlant) {
  const auto p = truth();
  const Plant e(p, BacklashModel::Smooth);
  const adrc::TwoMassPlant<double> ref(p);
  for (double dx : {-0.01, -0.0011, -0.0004, 0.0, 0.0003, 0.0009, 0.004}) {
    const State x(0.002, -0.03, 0.002 + dx, 0.05);
    EXPECT_EIGEN_NEAR(e.derivative(x, 1.3), ref.derivative(x, 1.3), 1e-12) << "dx=" << dx;
  }
}

TEST(EmulatedPlant, DeadZoneTransmitsNoForceInsideTheGap) {
  const auto p = truth();
  const Plant e(p, BacklashModel::DeadZone);
  const State x(0.001, 0.0, 0.001 + 0.0009, 0.0);  // |Δx| < d/2 = 0.001
  const State xd = e.derivative(x, 0.0);
  EXPECT_DOUBLE_EQ(xd(3), 0.0);                    // m2 feels nothing
  EXPECT_DOUBLE_EQ(xd(1), -p.k1 / p.m1 * 0.001);   // m1 only its own spring
  // Outside the gap the deflection is Δx ∓ d/2.
  const State y(0.0, 0.0, 0.004, 0.0);
  EXPECT_NEAR(e.derivative(y, 0.0)(3), -p.k2 / p.m2 * (0.004 - 0.001), 1e-12);
  EXPECT_NEAR(e.deflection(-0.004), -0.003, 1e-15);
}

TEST(EmulatedPlant, PlayHoldsItsDeflectionInsideTheBand) {
  const auto p = truth();  // d = 0.002: band ±0.001
  Plant e(p, BacklashModel::Play);
  State x(0.0, 0.0, 0.005, 0.0);
  e.commit(x);
  EXPECT_NEAR(e.play_deflection(), 0.004, 1e-15);  // pushed: lags by d/2
  x(2) = 0.0035;                                   // reversal, inside the band
  e.commit(x);
  EXPECT_NEAR(e.play_deflection(), 0.004, 1e-15);  // held: m2 still feels k2·0.004
  EXPECT_NEAR(e.derivative(x, 0.0)(3), -p.k2 / p.m2 * 0.004, 1e-12);
  // The dead zone at the same Δx transmits only Δx − d/2.
  const Plant dz(p, BacklashModel::DeadZone);
  EXPECT_NEAR(dz.deflection(0.0035), 0.0025, 1e-15);
}

TEST(EmulatedPlant, PlayMatchesThePlayOperatorAlongAMotion) {
  const auto p = truth();
  Plant e(p, BacklashModel::Play);
  adrc::PlayOperator<double> op(p.d);
  for (int k = 0; k < 3000; ++k) {
    const double dx = 0.006 * std::sin(0.004 * k) + 0.0015 * std::sin(0.05 * k);
    e.commit(State(0.0, 0.0, dx, 0.0));
    ASSERT_DOUBLE_EQ(e.play_deflection(), op.update(dx)) << "k=" << k;
  }
}

// In contact (Δx > d/2 throughout) the dead-zone plant is linear, ẋ = A x + b, with the exact
// solution x(t) = e^{At} x0 + ∫ e^{As} ds b. RK4 at 1e-4 s must match it to its O(h⁴) error.
TEST(EmulatedPlant, Rk4MatchesTheExactLinearSolutionInContact) {
  auto p = truth();
  const adrc::ExternalForces<double> f{0.0, 3.0};  // pushes m2 away: Δx stays > d/2
  Plant e(p, BacklashModel::DeadZone, f);
  const double u = 0.5, h = p.d / 2;
  Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();  // augmented (x, 1)
  M(0, 1) = 1;
  M(1, 0) = -(p.k1 + p.k2) / p.m1;
  M(1, 1) = -p.b1 / p.m1;
  M(1, 2) = p.k2 / p.m1;
  M(1, 4) = (-p.k2 * h + p.ka * u) / p.m1;
  M(2, 3) = 1;
  M(3, 0) = p.k2 / p.m2;
  M(3, 2) = -p.k2 / p.m2;
  M(3, 3) = -p.b2 / p.m2;
  M(3, 4) = (p.k2 * h + f.f2) / p.m2;
  Eigen::Matrix<double, 5, 1> z0;
  z0 << 0.0, 0.0, 0.03, 0.0, 1.0;
  State x = z0.head<4>();
  const double t = 0.5;
  for (int k = 0; k < 5000; ++k) {
    e.advance(x, u, 1e-4);
    ASSERT_GT(x(2) - x(0), h);  // stayed in contact
  }
  const Eigen::Matrix<double, 5, 1> exact = (M * t).exp() * z0;
  EXPECT_EIGEN_NEAR(x, exact.head<4>(), 1e-12);
  EXPECT_GT((x - z0.head<4>()).norm(), 1e-3);  // it moved
}

TEST(EmulatedPlant, RejectsBadParameters) {
  auto p = truth();
  p.d = -1;
  EXPECT_THROW(Plant(p, BacklashModel::Play), adrc::invalid_argument);
  EXPECT_THROW(Plant(truth(), BacklashModel::Play, {}, std::nan("")), adrc::invalid_argument);
}

}  // namespace
