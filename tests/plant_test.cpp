// Tests of adrc/plant.hpp against hand-computed eq. (37) numbers, energy and equilibrium.
#include "adrc/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "eigen_gtest.hpp"

namespace {

using adrc::PlantParameters;
using adrc::TwoMassPlant;

template <typename T>
class PlantTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(PlantTest, Scalars);

TYPED_TEST(PlantTest, DerivativeMatchesEq37ByHand) {
  using S = TypeParam;
  TwoMassPlant<S> plant;  // nominal, d = 0.001
  // x3 − x1 = 0.005 = 5d: the backlash is engaged, Sat = −d/2 = −0.0005 to ~1e-40.
  typename TwoMassPlant<S>::State x(S(0.01), S(0.02), S(0.015), S(-0.03));
  const S u = S(1);
  const auto xd = plant.derivative(x, u);
  // Eq. (37), coefficients as printed (rounded to 0.01):
  //   ẋ2 = −406.98·0.01 − 3.53·0.02 + 158.8·0.015 + 158.8·(−0.0005) + 2.43·1 = 0.5922
  //   ẋ4 = 158.8·0.01 − 158.8·0.015 − 3.76·(−0.03) − 158.8·(−0.0005)       = −0.6018
  EXPECT_NEAR(xd(0), S(0.02), S(1e-7));
  EXPECT_NEAR(xd(1), S(0.5922), S(0.002));  // tolerance: the rounding of (37)'s coefficients
  EXPECT_NEAR(xd(2), S(-0.03), S(1e-7));
  EXPECT_NEAR(xd(3), S(-0.6018), S(0.001));
}

TEST(Plant, NominalCoefficientsMatchEq37) {
  const PlantParameters<double> p;
  EXPECT_NEAR((p.k1 + p.k2) / p.m1, 406.98, 0.005);
  EXPECT_NEAR(p.b1 / p.m1, 3.53, 0.005);
  EXPECT_NEAR(p.k2 / p.m1, 158.8, 0.005);
  EXPECT_NEAR(p.ka / p.m1, 2.43, 0.005);
  EXPECT_NEAR(p.b2 / p.m2, 3.76, 0.005);
}

TEST(Plant, EnergyDecaysWithDampingWhenEngaged) {
  // Outside the gap DZ(Δx) = Δx ∓ d/2 (smooth model equal to it within 1e-40), so the
  // mechanical energy E = ½m1x2² + ½m2x4² + ½k1x1² + ½k2·DZ(Δx)² has dE/dt = −b1x2² − b2x4².
  const PlantParameters<double> p;
  TwoMassPlant<double> plant(p);
  auto energy_rate = [&](const TwoMassPlant<double>::State& x) {
    const auto xd = plant.derivative(x, 0.0);
    const double dz = adrc::exact_dead_zone(x(2) - x(0), p.d);
    // ∇E · ẋ
    return p.k1 * x(0) * xd(0) + p.m1 * x(1) * xd(1) + p.m2 * x(3) * xd(3) +
           p.k2 * dz * (xd(2) - xd(0));
  };
  for (double x4 : {-0.2, 0.0, 0.1}) {
    const TwoMassPlant<double>::State x(0.003, 0.05, -0.004, x4);  // Δx = −7d
    EXPECT_NEAR(energy_rate(x), -p.b1 * x(1) * x(1) - p.b2 * x4 * x4, 1e-12);
    EXPECT_LE(energy_rate(x), 0.0);
  }
  // Along a free trajectory (RK4, 1e-4 s) that stays engaged, E never increases.
  TwoMassPlant<double>::State x(0.02, 0.0, -0.01, 0.0);
  auto E = [&](const TwoMassPlant<double>::State& s) {
    const double dz = adrc::exact_dead_zone(s(2) - s(0), p.d);
    return 0.5 * (p.m1 * s(1) * s(1) + p.m2 * s(3) * s(3) + p.k1 * s(0) * s(0) + p.k2 * dz * dz);
  };
  double e_prev = E(x);
  const double h = 1e-4;
  for (int k = 0; k < 500; ++k) {
    const auto k1 = plant.derivative(x, 0.0);
    const auto k2 = plant.derivative(x + h / 2 * k1, 0.0);
    const auto k3 = plant.derivative(x + h / 2 * k2, 0.0);
    const auto k4 = plant.derivative(x + h * k3, 0.0);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    ASSERT_GT(std::abs(x(2) - x(0)), p.d) << "left the engaged region at step " << k;
    const double e = E(x);
    EXPECT_LE(e, e_prev + 1e-15) << "step " << k;
    e_prev = e;
  }
}

TEST(Plant, EquilibriumUnderConstantInputAndForce) {
  const PlantParameters<double> p;
  const double u0 = 0.5, f2 = 0.2;
  TwoMassPlant<double> plant(p, std::nullopt, {0.0, f2});
  // ẋ4 = 0 ⇒ k2·DZ(Δx) = F2. F2/k2 = 2.57e-3 > 0 so the gap is closed:
  // DZ(Δx) = Δx − d/2 ⇒ Δx = F2/k2 + d/2. ẋ2 = 0 ⇒ k1·x1 = k2·DZ + ka·u0 = F2 + ka·u0.
  const double x1 = (f2 + p.ka * u0) / p.k1;
  const double x3 = x1 + f2 / p.k2 + p.d / 2;
  const TwoMassPlant<double>::State xe(x1, 0.0, x3, 0.0);
  EXPECT_EIGEN_NEAR(plant.derivative(xe, u0), TwoMassPlant<double>::State::Zero(), 1e-12);
  // Without force the equilibrium is Δx = 0 (the smooth dead zone vanishes only there).
  TwoMassPlant<double> free_plant(p);
  const double x1f = p.ka * u0 / p.k1;
  EXPECT_EIGEN_NEAR(free_plant.derivative(TwoMassPlant<double>::State(x1f, 0, x1f, 0), u0),
                    TwoMassPlant<double>::State::Zero(), 1e-12);
}

TEST(Plant, MismatchGivesGammaAndDisturbances) {
  PlantParameters<double> nominal, truth;
  truth.m2 = 0.55;
  truth.b1 = 2.0;
  TwoMassPlant<double> plant(nominal, truth);
  const TwoMassPlant<double>::State x(0.001, 0.01, 0.0, -0.02);
  const double u = 0.3;
  const auto g = plant.gamma(x, u);
  // γ1 = −(b1_true − b1_nom)/m1 · x2 (only b1 differs in row 2).
  EXPECT_NEAR(g(0), -(2.0 - 1.73) / 0.49 * 0.01, 1e-12);
  // Γ = ẋ4_true − (k2/m2·(x1 − x3) − b2/m2·x4)_nominal.
  const adrc::SmoothBacklash<double> bl(nominal.d);
  const double dz = bl.dead_zone(x(2) - x(0));
  const double x4dot_true = (-truth.k2 * dz - truth.b2 * x(3)) / truth.m2;
  EXPECT_NEAR(plant.Gamma(x, u), x4dot_true - (nominal.k2 / 0.49 * (x(0) - x(2)) - 1.84 / 0.49 * x(3)),
              1e-12);
  // Without mismatch Γ = −k2/m2·Sat(Δx) and the plant part of Ψ = +k2/m1·Sat(Δx).
  TwoMassPlant<double> same(nominal);
  const double sat = bl.paper_sat(x(2) - x(0));
  EXPECT_NEAR(same.Gamma(x, u), -77.81 / 0.49 * sat, 1e-12);
  EXPECT_NEAR(same.PsiPlant(x, u), 77.81 / 0.49 * sat, 1e-12);
  EXPECT_EIGEN_NEAR(same.gamma(x, u), Eigen::Vector2d::Zero(), 1e-15);
}

TEST(Plant, OutputsArePositions) {
  const TwoMassPlant<double>::State x(1, 2, 3, 4);
  EXPECT_EIGEN_NEAR(TwoMassPlant<double>::output(x), Eigen::Vector2d(1, 3), 0.0);
}

}  // namespace
