// Tests of adrc/linear_eso.hpp, adrc/ladrc_controller.hpp and adrc/control_loop.hpp: the ESO's
// error against its analytic steady state, the discrete ESO's poles, the stage's promised poles
// on a double integrator, the whole cascade on the engaged (linear) plant against a hand-built
// state matrix, the sampled form converging to the continuous one, and the named errors.
#include "adrc/ladrc_controller.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/AutoDiff>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "adrc/control_loop.hpp"
#include "asymmetric.hpp"
#include "controller_checks.hpp"
#include "eigenvalues.hpp"

namespace {

using adrc::CascadedLadrc;
using adrc::LadrcParameters;
using adrc::LinearEso;

static_assert(adrc::is_controller<CascadedLadrc<double>>);
static_assert(!adrc::is_controller<adrc::LinearEso<double>>);

// ÿ = f(t) + b0·v with v = 0.3 sin 5t and f = 0.7 (constant) or 0.7 + a·t (ramp), RK4 at 1e-5 s
// over 2 s; returns the errors (y − ẑ1, ẏ − ẑ2, f − ẑ3) at the end.
Eigen::Vector3d eso_errors(double a, double wo) {
  const double b0 = 2.5, h = 1e-5;
  const LinearEso<double> eso(wo, b0);
  Eigen::Vector3d x(0.01, 0.0, 0.0), z = Eigen::Vector3d::Zero();  // plant (y, ẏ, t)
  auto f = [&](double t) { return 0.7 + a * t; };
  auto rhs = [&](const Eigen::Vector3d& xs, const Eigen::Vector3d& zs, Eigen::Vector3d& dx, Eigen::Vector3d& dz) {
    const double t = xs(2), v = 0.3 * std::sin(5 * t);
    dx << xs(1), f(t) + b0 * v, 1.0;
    dz = eso.derivative(zs, xs(0), v);
  };
  for (int k = 0; k < 200000; ++k) {
    Eigen::Vector3d k1x, k1z, k2x, k2z, k3x, k3z, k4x, k4z;
    rhs(x, z, k1x, k1z);
    rhs(x + h / 2 * k1x, z + h / 2 * k1z, k2x, k2z);
    rhs(x + h / 2 * k2x, z + h / 2 * k2z, k3x, k3z);
    rhs(x + h * k3x, z + h * k3z, k4x, k4z);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    z += h / 6 * (k1z + 2 * k2z + 2 * k3z + k4z);
  }
  return Eigen::Vector3d(x(0) - z(0), x(1) - z(1), f(x(2)) - z(2));
}

TEST(LinearEso, ConstantDisturbanceIsEstimatedWithoutError) {
  const Eigen::Vector3d e = eso_errors(0.0, 60.0);  // 2 s = 120 time constants
  EXPECT_LT(e.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LinearEso, RampDisturbanceLeavesTheErrorsItsBandwidthPredicts) {
  for (double wo : {40.0, 90.0}) {
    const double a = 3.0;  // ḟ [m/s³]
    const Eigen::Vector3d e = eso_errors(a, wo);
    EXPECT_NEAR(e(0), a / (wo * wo * wo), 1e-3 * a / (wo * wo * wo)) << wo;
    EXPECT_NEAR(e(1), 3 * a / (wo * wo), 1e-3 * 3 * a / (wo * wo)) << wo;
    EXPECT_NEAR(e(2), 3 * a / wo, 1e-3 * 3 * a / wo) << wo;
  }
}

using adrc_test::poly_of_roots;

TEST(DiscreteLinearEso, ErrorMatrixHasTheTripleEigenvalueExpOfMinusOmegaTs) {
  for (double ts : {1e-4, 8.84e-4, 4.42e-3}) {
    const double wo = 89.1, beta = std::exp(-wo * ts);
    const adrc::DiscreteLinearEso<double> d(wo, 3.0, ts);
    const Eigen::RowVector3d C(1, 0, 0);
    const Eigen::Matrix3d E = (Eigen::Matrix3d::Identity() - d.gain() * C) * d.phi();
    const Eigen::VectorXd got = poly_of_roots(adrc_test::eigenvalues(E));
    const Eigen::Vector4d want(1.0, -3 * beta, 3 * beta * beta, -beta * beta * beta);  // (z − β)³
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(got(i), want(i), 1e-12) << "ts=" << ts << " i=" << i;
    // Φ, Γ are the exact ZOH of the chain: Φ = e^{A·Ts}, Γ = ∫ e^{A·s} ds · B.
    EXPECT_NEAR(d.phi()(0, 2), ts * ts / 2, 1e-18);
    EXPECT_NEAR(d.gamma()(0), 3.0 * ts * ts / 2, 1e-18);
  }
}

// One stage on a pure double integrator ẍ = b0·u: the rule promises the closed-loop
// characteristic polynomial (s + ωc)²·(s + ωo)³ (separation; f = 0 is then exact).
TEST(CascadedLadrc, InnerStageOnADoubleIntegratorHasThePromisedPoles) {
  adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  LadrcParameters<double> lp;
  lp.omega_ci = 70.0;
  lp.omega_oi = 260.0;
  const CascadedLadrc<double> c(p, lp);
  const double b0 = p.ka / p.m1;
  const LinearEso<double> eso(lp.omega_oi, b0);
  // State (x, ẋ, ŵ1, ŵ2, ŵ3); x1r = 0. The map is linear: columns from unit vectors.
  auto f = [&](const Eigen::Matrix<double, 5, 1>& X) {
    const Eigen::Vector3d w = X.tail<3>();
    const double u = c.control(0.0, w);
    Eigen::Matrix<double, 5, 1> d;
    d(0) = X(1);
    d(1) = b0 * u;
    d.tail<3>() = eso.derivative(w, X(0), u);
    return d;
  };
  Eigen::Matrix<double, 5, 5> A;
  for (int j = 0; j < 5; ++j) A.col(j) = f(Eigen::Matrix<double, 5, 1>::Unit(j));
  const Eigen::VectorXd got = poly_of_roots(adrc_test::eigenvalues(A));
  Eigen::VectorXcd roots(5);
  roots << -70.0, -70.0, -260.0, -260.0, -260.0;
  const Eigen::VectorXd want = poly_of_roots(roots);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(got(i), want(i), 1e-9 * std::abs(want(i))) << i;
}

// The whole cascade on the plant with the spring engaged (d → 0 and |x3 − x1| ≫ d: the dead
// zone's slope is 1, the loop is affine): the Jacobian of ControlLoop (AutoDiff) against a
// state matrix written here from the header's equations, on the asymmetric plant.
TEST(CascadedLadrc, EngagedLoopMatchesTheHandBuiltStateMatrix) {
  adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  p.d = 1e-7;
  const LadrcParameters<double> lp = LadrcParameters<double>::from_rule(p, 140.0);
  const CascadedLadrc<double> c(p, lp);
  const adrc::ControlLoop<CascadedLadrc<double>> loop(adrc::TwoMassPlant<double>(p), c,
                                                       adrc::SineReference<double>(0.0, 1.0));
  // 12 directions, the first 10 seeded: autodiff_test.cpp's type, whose instantiations a unity
  // batch of both files shares.
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
  const auto ad = loop.cast<AD>();
  Eigen::Matrix<double, 10, 1> X0 = Eigen::Matrix<double, 10, 1>::Zero();
  X0(0) = 0.002;  // x3 − x1 = −2 mm = −20000 d: engaged
  Eigen::Matrix<AD, 10, 1> Xa;
  for (int i = 0; i < 10; ++i) Xa(i) = AD(X0(i), 12, i);
  const auto fa = ad.derivative(AD(0.3), Xa);
  Eigen::Matrix<double, 10, 10> J;
  for (int i = 0; i < 10; ++i) J.row(i) = fa(i).derivatives().head<10>().transpose();

  // By hand: states (x1 x2 x3 x4 z1 z2 z3 w1 w2 w3), r ≡ 0.
  const double m1 = 0.55, m2 = 0.42, k1 = 131.0, k2 = 69.5, b1 = 1.52, b2 = 2.13, ka = 1.31;
  const double bo = k2 / m2, bi = ka / m1, wc = lp.omega_c, wo = lp.omega_o, wci = lp.omega_ci, woi = lp.omega_oi;
  using Row10 = Eigen::Matrix<double, 1, 10>;
  auto e = [](int i) { return Row10::Unit(i); };
  const Row10 x1r = (-wc * wc * e(4) - 2 * wc * e(5) - e(6)) / bo;
  const Row10 u = (wci * wci * (x1r - e(7)) - 2 * wci * e(8) - e(9)) / bi;
  Eigen::Matrix<double, 10, 10> A;
  A.row(0) = e(1);
  A.row(1) = (-k1 * e(0) - b1 * e(1) + k2 * (e(2) - e(0)) + ka * u) / m1;
  A.row(2) = e(3);
  A.row(3) = (-k2 * (e(2) - e(0)) - b2 * e(3)) / m2;
  A.row(4) = e(5) + 3 * wo * (e(2) - e(4));
  A.row(5) = e(6) + bo * e(0) + 3 * wo * wo * (e(2) - e(4));
  A.row(6) = wo * wo * wo * (e(2) - e(4));
  A.row(7) = e(8) + 3 * woi * (e(0) - e(7));
  A.row(8) = e(9) + bi * u + 3 * woi * woi * (e(0) - e(7));
  A.row(9) = woi * woi * woi * (e(0) - e(7));
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      EXPECT_NEAR(J(i, j), A(i, j), 1e-9 * (1 + std::abs(A(i, j)))) << i << "," << j;
  // And the rule gives a stable loop on this plant.
  const Eigen::VectorXcd ev = adrc_test::eigenvalues(A);
  EXPECT_LT(ev.real().maxCoeff(), 0.0);
}

// The sampled form converges to the continuous one as Ts → 0 (first order; tests/controller_checks.hpp).
TEST(CascadedLadrc, SampledFormConvergesToTheContinuousOne) {
  const auto p = adrc_test::asymmetric_nominal();
  const CascadedLadrc<double> c(p, LadrcParameters<double>::from_rule(p, 140.0));
  const double a = adrc_test::sampled_vs_continuous(c, 1e-3), b = adrc_test::sampled_vs_continuous(c, 1e-4);
  EXPECT_LT(b, 0.2 * a);
  EXPECT_LT(b, 1e-4);  // against a 5 mm reference
}

// Anti-windup: with u_limit the control is clamped and the inner ESO integrates the clamped u.
TEST(CascadedLadrc, ActuatorLimitClampsUAndFeedsTheClampedUToTheEso) {
  const auto p = adrc_test::asymmetric_nominal();
  LadrcParameters<double> lp = LadrcParameters<double>::from_rule(p, 140.0);
  const CascadedLadrc<double> free_(p, lp);
  lp.u_limit = 1.5;
  const CascadedLadrc<double> limited(p, lp);
  CascadedLadrc<double>::State z = CascadedLadrc<double>::State::Zero();
  const adrc::ReferenceSample<double> ref{0.01, 0, 0, 0, 0};  // 1 cm step: u far beyond 1.5 V
  const auto a = free_.evaluate(0.0, z, {0.0, 0.0}, ref), b = limited.evaluate(0.0, z, {0.0, 0.0}, ref);
  ASSERT_GT(a.u, 10.0);
  EXPECT_EQ(b.u, 1.5);
  // dŵ2/dt = ŵ3 + b0,i·u + β2·(x1 − ŵ1) with u the clamped value (ŵ = 0, x1 = 0 here).
  EXPECT_DOUBLE_EQ(b.zdot(CascadedLadrc<double>::kW2), 1.31 / 0.55 * 1.5);
  EXPECT_DOUBLE_EQ(a.zdot(CascadedLadrc<double>::kW2), 1.31 / 0.55 * a.u);
  lp.u_limit = -1.0;
  EXPECT_THROW(lp.validate(), adrc::invalid_argument);
}

TEST(LadrcParameters, BadBandwidthsAreNamed) {
  auto expect_error = [](LadrcParameters<double> p, const char* field) {
    try {
      p.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("LadrcParameters.") + field), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -5.0, nan}) {
    LadrcParameters<double> p;
    p.omega_c = bad;
    expect_error(p, "omega_c");
    p = {};
    p.omega_oi = bad;
    expect_error(p, "omega_oi");
  }
  LadrcParameters<double> p;
  p.omega_o = 0.5 * p.omega_c;
  expect_error(p, "omega_o");
  EXPECT_THROW(CascadedLadrc<double>(adrc::PlantParameters<double>{}, p), adrc::invalid_argument);
  EXPECT_THROW(adrc::DiscreteLinearEso<double>(50.0, 1.0, 0.0), adrc::invalid_argument);
  // The rule's defaults are the rule applied to the paper's plant.
  const LadrcParameters<double> r = LadrcParameters<double>::from_rule(adrc::PlantParameters<double>{});
  const LadrcParameters<double> d;
  EXPECT_DOUBLE_EQ(r.omega_c, d.omega_c);
  EXPECT_DOUBLE_EQ(r.omega_oi, d.omega_oi);
}

}  // namespace
