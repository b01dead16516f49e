// Tests of adrc/pid_controller.hpp: each stage of the pole-placement rule against the
// characteristic polynomial it promises (stage models written here from the plant equations),
// the whole cascade on the engaged (linear) plant against a hand-built state matrix, the sampled
// form (its filtered difference by hand, and convergence to the continuous form as Ts → 0), the
// anti-windup, and the named errors. Asymmetric plant (tests/asymmetric.hpp) throughout.
#include "adrc/pid_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "adrc/control_loop.hpp"
#include "asymmetric.hpp"
#include "controller_checks.hpp"
#include "eigenvalues.hpp"

namespace pid_test {

using adrc::CascadedPid;
using adrc::PidParameters;
using Pid = CascadedPid<double>;

static_assert(adrc::is_controller<Pid>);

using adrc_test::poly_of_roots;

template <int N>
void expect_poles(const Eigen::Matrix<double, N, N>& A, const Eigen::VectorXcd& want_roots) {
  const Eigen::VectorXd got = poly_of_roots(adrc_test::eigenvalues(A));
  const Eigen::VectorXd want = poly_of_roots(want_roots);
  for (int i = 0; i <= N; ++i) EXPECT_NEAR(got(i), want(i), 1e-8 * std::abs(want(i))) << "coefficient " << i;
}

PidParameters<double> some_parameters() {
  PidParameters<double> p;
  p.omega_c = 21.0;
  p.omega_ci = 83.0;
  p.n_filter = 7.5;
  return p;
}

// Outer stage: m2·ẍ3 + b2·ẋ3 + k2·x3 = k2·x1 with x1 = x1r; states (x3, x4, I, ξ3), r ≡ 0.
TEST(CascadedPid, OuterStageHasThePromisedPoles) {
  const auto p = adrc_test::asymmetric_nominal();
  const auto pp = some_parameters();
  const Pid c(p, pp);
  const adrc::ReferenceSample<double> ref{};
  auto f = [&](const Eigen::Vector4d& X) {
    const Pid::State z(X(2), X(3), 0.0);
    const double v3 = (X(0) - X(3)) / c.gains().tau;
    const double x1r = c.law(z, {0.0, X(0)}, ref, v3, 0.0).x1r;
    const auto ev = c.evaluate(0.0, z, {x1r, X(0)}, ref);  // ξ̇3 and İ from the controller itself
    Eigen::Vector4d d;
    d << X(1), (p.k2 * x1r - p.k2 * X(0) - p.b2 * X(1)) / p.m2, ev.zdot(Pid::kI), ev.zdot(Pid::kXi3);
    return d;
  };
  Eigen::Matrix4d A;
  for (int j = 0; j < 4; ++j) A.col(j) = f(Eigen::Vector4d::Unit(j));
  Eigen::VectorXcd roots(4);
  roots << -21.0, -21.0, -21.0, -7.5 * 21.0;
  expect_poles<4>(A, roots);
}

// Inner stage: m1·ẍ1 + b1·ẋ1 + (k1 + k2)·x1 = ka·u with x3 = 0 held and x1r = 0; states (x1, x2, ξ1).
TEST(CascadedPid, InnerStageHasThePromisedPoles) {
  const auto p = adrc_test::asymmetric_nominal();
  const auto pp = some_parameters();
  const Pid c(p, pp);
  auto f = [&](const Eigen::Vector3d& X) {
    const Pid::State z(0.0, 0.0, X(2));  // I = 0, ξ3 = x3 = 0: x1r = 0
    const auto ev = c.evaluate(0.0, z, {X(0), 0.0}, {});
    Eigen::Vector3d d;
    d << X(1), (-(p.k1 + p.k2) * X(0) - p.b1 * X(1) + p.ka * ev.u) / p.m1, ev.zdot(Pid::kXi1);
    return d;
  };
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) A.col(j) = f(Eigen::Vector3d::Unit(j));
  Eigen::VectorXcd roots(3);
  roots << -83.0, -83.0, -7.5 * 83.0;
  expect_poles<3>(A, roots);
}

// The whole cascade on the plant with the spring engaged (d → 0, |x3 − x1| ≫ d: the loop is
// affine): central differences of ControlLoop against a state matrix written here from the
// header's equations. The rule's stage separation is approximate, so the full loop's poles are
// only required to be stable.
TEST(CascadedPid, EngagedLoopMatchesTheHandBuiltStateMatrix) {
  adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  p.d = 1e-7;
  const Pid c(p, PidParameters<double>::from_rule(p, 140.0));
  const adrc::ControlLoop<Pid> loop(adrc::TwoMassPlant<double>(p), c, adrc::SineReference<double>(0.0, 1.0));
  using X7 = Eigen::Matrix<double, 7, 1>;
  X7 X0 = X7::Zero();
  X0(0) = 0.002;  // x3 − x1 = −2 mm = −20000 d: engaged
  Eigen::Matrix<double, 7, 7> J;
  for (int j = 0; j < 7; ++j) {
    const double h = 1e-6;
    const X7 dp = loop.derivative(0.3, X0 + h * X7::Unit(j)), dm = loop.derivative(0.3, X0 - h * X7::Unit(j));
    J.col(j) = (dp - dm) / (2 * h);
  }
  // By hand: states (x1 x2 x3 x4 I ξ3 ξ1), r ≡ 0.
  const double m1 = 0.55, m2 = 0.42, k1 = 131.0, k2 = 69.5, b1 = 1.52, b2 = 2.13, ka = 1.31;
  const auto& g = c.gains();
  using Row7 = Eigen::Matrix<double, 1, 7>;
  auto e = [](int i) { return Row7::Unit(i); };
  const Row7 v3 = (e(2) - e(5)) / g.tau, v1 = (e(0) - e(6)) / g.taui;
  const Row7 x1r = -g.kp * e(2) + g.ki * e(4) - g.kd * v3;
  const Row7 u = g.kpi * (x1r - e(0)) - g.kdi * v1;
  Eigen::Matrix<double, 7, 7> A;
  A.row(0) = e(1);
  A.row(1) = (-k1 * e(0) - b1 * e(1) + k2 * (e(2) - e(0)) + ka * u) / m1;
  A.row(2) = e(3);
  A.row(3) = (-k2 * (e(2) - e(0)) - b2 * e(3)) / m2;
  A.row(4) = -e(2);
  A.row(5) = v3;
  A.row(6) = v1;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) EXPECT_NEAR(J(i, j), A(i, j), 1e-6 * (1 + std::abs(A(i, j)))) << i << "," << j;
  const Eigen::VectorXcd ev = adrc_test::eigenvalues(A);
  EXPECT_LT(ev.real().maxCoeff(), 0.0);
}

// The sampled form by hand at one sample: v_k = (y_k − ξ_k)(1 − e^{−Ts/τ})/Ts, ξ and I updated.
TEST(CascadedPid, SampledStepIsTheFilteredDifferenceByHand) {
  const auto p = adrc_test::asymmetric_nominal();
  const Pid c(p, some_parameters());
  const auto& g = c.gains();
  const double ts = 1e-3;
  const auto disc = c.discretize(ts);
  const Pid::State z(2e-4, 1e-3, -5e-4);
  const adrc::Measurement<double> y{-3e-4, 1.7e-3};
  const adrc::ReferenceSample<double> ref{2.5e-3, 0.01, 0, 0, 0};
  const auto s = disc.step(0.0, z, y, ref);
  const double a3 = 1 - std::exp(-ts / g.tau), a1 = 1 - std::exp(-ts / g.taui);
  const double v3 = (1.7e-3 - 1e-3) * a3 / ts, v1 = (-3e-4 + 5e-4) * a1 / ts;
  const double e = 2.5e-3 - 1.7e-3;
  const double x1r = g.kp * e + g.ki * 2e-4 + g.kd * (0.01 - v3);
  EXPECT_NEAR(s.u, g.kpi * (x1r + 3e-4) - g.kdi * v1, 1e-12);
  EXPECT_NEAR(s.next(Pid::kI), 2e-4 + ts * e, 1e-15);
  EXPECT_NEAR(s.next(Pid::kXi3), 1e-3 + a3 * (1.7e-3 - 1e-3), 1e-15);
  EXPECT_NEAR(s.next(Pid::kXi1), -5e-4 + a1 * (-3e-4 + 5e-4), 1e-15);
  // τ ≪ Ts: the plain backward difference (ξ_k is then y_{k−1}).
  PidParameters<double> fast = some_parameters();
  fast.n_filter = 1e4;
  const Pid cf(p, fast);
  const auto df = cf.discretize(0.01);
  const double vb = (1.7e-3 - 1e-3) / 0.01;
  const auto sf = df.step(0.0, z, y, {});
  const auto& gf = cf.gains();
  const double x1rf = gf.kp * (-1.7e-3) + gf.ki * 2e-4 - gf.kd * vb;
  EXPECT_NEAR(sf.u, gf.kpi * (x1rf + 3e-4) - gf.kdi * (-3e-4 + 5e-4) / 0.01, 1e-9 * std::abs(sf.u));
}

// The sampled form converges to the continuous one as Ts → 0 (first order; tests/controller_checks.hpp).
TEST(CascadedPid, SampledFormConvergesToTheContinuousOne) {
  const auto p = adrc_test::asymmetric_nominal();
  const Pid c(p, PidParameters<double>::from_rule(p, 140.0));
  const double a = adrc_test::sampled_vs_continuous(c, 1e-3), b = adrc_test::sampled_vs_continuous(c, 1e-4);
  EXPECT_LT(b, 0.2 * a);
  EXPECT_LT(b, 1e-4);  // against a 5 mm reference
}

// Anti-windup: with u_limit the control is clamped, and İ gains (u − u_raw)·ωc/(Kp,i·Ki).
TEST(CascadedPid, ActuatorLimitClampsUAndBacksOffTheIntegral) {
  const auto p = adrc_test::asymmetric_nominal();
  PidParameters<double> pp = some_parameters();
  const Pid free_(p, pp);
  pp.u_limit = 1.5;
  const Pid limited(p, pp);
  const Pid::State z = Pid::State::Zero();
  const adrc::ReferenceSample<double> ref{0.01, 0, 0, 0, 0};  // 1 cm step: u far beyond 1.5 V
  const auto a = free_.evaluate(0.0, z, {0.0, 0.0}, ref), b = limited.evaluate(0.0, z, {0.0, 0.0}, ref);
  ASSERT_GT(a.u, 10.0);
  EXPECT_EQ(b.u, 1.5);
  EXPECT_DOUBLE_EQ(a.zdot(Pid::kI), 0.01);
  const auto& g = limited.gains();
  EXPECT_NEAR(b.zdot(Pid::kI), 0.01 + (1.5 - a.u) * 21.0 / (g.kpi * g.ki), 1e-12);
  EXPECT_LT(b.zdot(Pid::kI), 0.0);  // far in saturation the integral unwinds
  // Inside the limit the term is zero.
  const adrc::ReferenceSample<double> small{1e-6, 0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(limited.evaluate(0.0, z, {0.0, 0.0}, small).zdot(Pid::kI), 1e-6);
}

TEST(PidParameters, BadParametersAreNamed) {
  auto expect_error = [](const PidParameters<double>& p, const char* field) {
    try {
      (void)p.gains(adrc::PlantParameters<double>{});
      ADD_FAILURE() << field << " accepted";
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("PidParameters.") + field), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -5.0, nan}) {
    PidParameters<double> p;
    p.omega_c = bad;
    expect_error(p, "omega_c");
    p = {};
    p.omega_ci = bad;
    expect_error(p, "omega_ci");
    p = {};
    p.n_filter = bad;
    expect_error(p, "n_filter");
  }
  PidParameters<double> p;
  p.n_filter = 0.5;
  expect_error(p, "n_filter");
  p = {};
  p.u_limit = -1.0;
  expect_error(p, "u_limit");
  // Too slow for the plant: the outer rule's Kp = ωc²(ωc + 3Nωc)·m2·τ/k2 − 1 − Ki·τ < 0.
  p = {};
  p.omega_c = 0.5;
  expect_error(p, "omega_c");
  EXPECT_THROW(Pid(adrc::PlantParameters<double>{}, p), adrc::invalid_argument);
  EXPECT_THROW((void)Pid().discretize(0.0), adrc::invalid_argument);
  // The defaults are the rule applied to the paper's plant.
  const PidParameters<double> r = PidParameters<double>::from_rule(adrc::PlantParameters<double>{});
  const PidParameters<double> d;
  EXPECT_DOUBLE_EQ(r.omega_c, d.omega_c);
  EXPECT_DOUBLE_EQ(r.omega_ci, d.omega_ci);
  EXPECT_DOUBLE_EQ(r.n_filter, d.n_filter);
}

}  // namespace pid_test
