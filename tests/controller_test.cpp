// Tests of adrc/controller.hpp (eqs. (35)–(36) by hand) and adrc/ideal_controller.hpp
// (the error dynamics (18)/(25) and (23), checked by finite differences along a trajectory).
#include "adrc/controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "adrc/cascade_analysis.hpp"
#include "adrc/ideal_controller.hpp"
#include "adrc/paper_adrc.hpp"
#include "asymmetric.hpp"
#include "eigenvalues.hpp"

namespace {

using adrc::CascadedController;
using adrc::ControllerGains;
using adrc::PlantParameters;

TEST(CascadedController, LawsMatchEq35And36ByHand) {
  // Asymmetric nominal plant and gains (tests/asymmetric.hpp); the expected values below are
  // written with the literal numbers, so that an m1<->m2, k1<->k2 or b1<->b2 swap in (35)/(36)
  // changes the library's result but not the expectation.
  const CascadedController<double> c(adrc_test::asymmetric_nominal(), adrc_test::asymmetric_gains());
  adrc::ControllerInput<double> in;
  in.ref = {0.004, 0.009, -0.004, 0, 0};
  in.y1 = 0.006;
  in.y2 = 0.0035;
  in.x4_hat = 0.011;
  in.e4_hat = -0.02;
  in.gamma_hat = 0.07;
  in.psi_hat = -0.3;
  const auto o = c.compute(in, {true, true});
  const double e1 = 0.0035 - 0.004, e2 = 0.011 - 0.009;
  // (35): m2 = 0.42, k2 = 69.5, b2 = 2.13, kp1 = 140, kd1 = 4.3.
  const double k2m2 = 69.5 / 0.42, b2m2 = 2.13 / 0.42;
  const double x1r = (k2m2 * 0.004 + b2m2 * 0.009 - 0.004 - 0.07 - 140.0 * e1 - 4.3 * e2) / k2m2;
  EXPECT_NEAR(o.e1, e1, 1e-15);
  EXPECT_NEAR(o.e2_hat, e2, 1e-15);
  EXPECT_NEAR(o.x1r, x1r, 1e-14);
  const double e3 = 0.006 - x1r;
  EXPECT_NEAR(o.e3, e3, 1e-14);
  // (36): m1 = 0.55, ka = 1.31, k1 + k2 = 200.5, kp2 = 6900, kd2 = 163.
  const double u = 0.55 / 1.31 *
                   (-69.5 / 0.55 * 0.0035 + 200.5 / 0.55 * x1r + 0.3 - 6900.0 * e3 - 163.0 * -0.02);
  EXPECT_NEAR(o.u, u, 1e-12);
  // Switches: without compensation Γ̃ and Ψ̃ have no effect.
  const auto off = c.compute(in, {false, false});
  EXPECT_NEAR(off.x1r, x1r + 0.07 / k2m2, 1e-14);
  in.gamma_hat = in.psi_hat = 123.0;
  EXPECT_DOUBLE_EQ(c.compute(in, {false, false}).u, off.u);
}

// The commanded-voltage limit (adrc/controller.hpp): u of (36) clamped to ±u_limit, and the
// paper's error observer (27) driven by the clamped u; a limit above |u| changes nothing.
TEST(CascadedController, VoltageLimitClampsUAndTheErrorObserverSeesTheClampedU) {
  const auto p = adrc_test::asymmetric_nominal();
  ControllerGains<double> g = adrc_test::asymmetric_gains();
  adrc::ControllerInput<double> in;
  in.ref = {0.004, 0.009, -0.004, 0, 0};
  in.y1 = 0.008;  // e3 ≈ 4 mm: u of (36) ≈ −11 V
  in.y2 = 0.0035;
  const double u_free = CascadedController<double>(p, g).compute(in, {false, false}).u;
  ASSERT_LT(u_free, -5.0);
  g.u_limit = 2.5;
  EXPECT_EQ(CascadedController<double>(p, g).compute(in, {false, false}).u, -2.5);
  in.y1 = -0.006;  // the other side: u ≫ +2.5 V
  EXPECT_EQ(CascadedController<double>(p, g).compute(in, {false, false}).u, 2.5);
  in.y1 = 0.008;
  g.u_limit = 2.0 * std::abs(u_free);
  EXPECT_EQ(CascadedController<double>(p, g).compute(in, {false, false}).u, u_free);

  // (27)'s drift −(k1+k2)/m1·e3 + k2/m1·x3 − (k1+k2)/m1·x1r + ka/m1·u with u = −2.5 V
  // (m1 = 0.55, ka = 1.31, k1 + k2 = 200.5, k2 = 69.5).
  g.u_limit = 2.5;
  const adrc::PaperAdrc<double> a(p, g, adrc_test::asymmetric_observer(), {}, {adrc::Switching::Sign, 0.0},
                                  adrc::CompensationSchedule{});
  adrc::PaperAdrc<double>::State z = adrc::PaperAdrc<double>::State::Zero();
  const auto l = a.law(0.0, z, {in.y1, in.y2}, in.ref);
  EXPECT_EQ(l.ctrl.u, -2.5);
  const double drift = -200.5 / 0.55 * l.ctrl.e3 + 69.5 / 0.55 * 0.0035 - 200.5 / 0.55 * l.ctrl.x1r + 1.31 / 0.55 * -2.5;
  EXPECT_NEAR(l.drift_e, drift, 1e-9);

  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    g.u_limit = bad;
    try {
      g.validate();
      ADD_FAILURE() << bad << " accepted";
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("ControllerGains.u_limit"), std::string::npos) << e.what();
    }
  }
}

// The backlash inverse (adrc/controller.hpp) by hand: x1r ← x1r0 + d/2·tanh((x1r0 − x3)/w), on
// the asymmetric set (d = 2 mm); off (width 0) it is the paper's law bit for bit.
TEST(CascadedController, BacklashInverseShiftsX1rByHalfTheGap) {
  const auto p = adrc_test::asymmetric_nominal();
  const auto g = adrc_test::asymmetric_gains();
  const CascadedController<double> plain(p, g), off(p, g, adrc::BacklashInverse{0.0}),
      inv(p, g, adrc::BacklashInverse{2e-4});
  adrc::ControllerInput<double> in;
  in.ref = {0.004, 0.009, -0.004, 0, 0};
  in.y1 = 0.006;
  in.x4_hat = 0.011;
  in.e4_hat = -0.02;
  for (double y2 : {0.0035, 0.0052, 0.0070}) {
    in.y2 = y2;
    const auto a = plain.compute(in, {false, true}), b = off.compute(in, {false, true}),
               c = inv.compute(in, {false, true});
    EXPECT_EQ(a.u, b.u);
    EXPECT_EQ(a.x1r, b.x1r);
    const double shift = 0.002 / 2 * std::tanh((a.x1r - y2) / 2e-4);
    EXPECT_NEAR(c.x1r, a.x1r + shift, 1e-15);
    EXPECT_NEAR(c.e3, in.y1 - c.x1r, 1e-15);
    // k = ∂shift/∂(x1r0 − x3), against a central difference.
    const double h = 1e-9;
    const double fd = (0.001 * std::tanh((a.x1r + h - y2) / 2e-4) - 0.001 * std::tanh((a.x1r - h - y2) / 2e-4)) / (2 * h);
    EXPECT_NEAR(inv.inverse_slope(a.x1r, y2), fd, 1e-6 * std::abs(fd) + 1e-9);
  }
  EXPECT_THROW(CascadedController<double>(p, g, adrc::BacklashInverse{-1e-4}), adrc::invalid_argument);
}

// What the inverse promises (Tao & Kokotović): with m1 at the shifted x1r, the dead zone of the
// deflection is the deflection the backlash-free design asked for, x3 − x1r0, once the request
// is outside the smoothing region (|x3 − x1r0| ≥ 5w, w = d/10 as the rule). Against the exact
// dead zone the remaining error is d/2·(1 − tanh(|δ|/w)) (≤ 4.6e-5·d), by hand; against the
// model's smooth DZ = Δx + Sat (4) it adds the log-cosh rounding of the corner.
TEST(CascadedController, BacklashInverseUndoesTheDeadZoneOutsideItsSmoothingWidth) {
  const auto p = adrc_test::asymmetric_nominal();  // d = 2 mm
  const auto g = adrc_test::asymmetric_gains();
  const double w = p.d / 10;
  const CascadedController<double> plain(p, g), inv(p, g, adrc::BacklashInverse{w});
  const adrc::SmoothBacklash<double> sat = p.backlash();
  adrc::ControllerInput<double> in;
  in.ref = {0.004, 0.009, -0.004, 0, 0};
  in.y1 = 0.006;
  int checked = 0;
  for (double x4 : {-0.03, -0.011, 0.0, 0.013, 0.04})
    for (double y2 : {-0.006, 0.0, 0.0035, 0.0052, 0.009}) {
      in.y2 = y2;
      in.x4_hat = x4;
      const double x1r0 = plain.compute(in, {}).x1r, x1r = inv.compute(in, {}).x1r;
      const double delta = y2 - x1r0;  // the deflection x3 − x1 the linear design asks for
      if (std::abs(delta) < 5 * w) continue;
      ++checked;
      const double dz_exact = adrc::exact_dead_zone(y2 - x1r, p.d);
      EXPECT_NEAR(dz_exact, delta - std::copysign(p.d / 2 * (1 - std::tanh(std::abs(delta) / w)), delta), 1e-15);
      EXPECT_LT(std::abs(dz_exact - delta), 4.6e-5 * p.d);
      const double dz_smooth = (y2 - x1r) + sat.paper_sat(y2 - x1r);
      EXPECT_LT(std::abs(dz_smooth - delta), 1e-4 * p.d) << y2 << " " << x4;
      // Without the inverse the dead zone eats d/2 of the request.
      EXPECT_NEAR(std::abs(adrc::exact_dead_zone(y2 - x1r0, p.d) - delta), p.d / 2, 1e-15);
    }
  EXPECT_GE(checked, 15);
}

// The poles the backlash-inverse baseline's rule promises: on the linear plant (gap d → 0,
// spring engaged) and away from the inverse's switching region (|x1r0 − x3| ≫ w, where its
// slope vanishes), the cascade with the inverse and exact velocity estimates (x̃4 = x4,
// ẽ4 = x2 − ẋ1r) is the linear cascade of (35)/(36) without Γ̃: the eigenvalues of its
// Jacobian (central differences) are those of adrc/cascade_analysis.hpp's state matrix.
TEST(CascadedController, BacklashInverseLoopHasTheCascadePolesOnTheLinearPlant) {
  adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  p.d = 1e-7;
  const auto g = adrc_test::asymmetric_gains();
  const CascadedController<double> inv(p, g, adrc::BacklashInverse::from_rule(p.d));
  const adrc::TwoMassPlant<double> plant(p);
  auto x1r_of = [&](double x3, double x4) {
    adrc::ControllerInput<double> in;  // r ≡ 0
    in.y2 = x3;
    in.x4_hat = x4;
    return inv.compute(in, {}).x1r;
  };
  auto f = [&](const Eigen::Vector4d& X) {
    const double x4dot = plant.derivative(X, 0.0)(3);  // ẋ4 does not depend on u
    const double h = 1e-7;
    const double x1r_dot = (x1r_of(X(2) + h * X(3), X(3) + h * x4dot) - x1r_of(X(2) - h * X(3), X(3) - h * x4dot)) / (2 * h);
    adrc::ControllerInput<double> in;
    in.y1 = X(0);
    in.y2 = X(2);
    in.x4_hat = X(3);
    in.e4_hat = X(1) - x1r_dot;
    return plant.derivative(X, inv.compute(in, {}).u);
  };
  const Eigen::Vector4d X0(0.0, 0.0, 0.002, 0.0);  // x3 − x1 = 2 mm = 2e4·d: engaged
  ASSERT_GT(std::abs(x1r_of(X0(2), X0(3)) - X0(2)), 1e3 * p.d / 10);  // far from the switching region
  Eigen::Matrix4d J;
  for (int j = 0; j < 4; ++j) {
    const double h = 1e-6;
    J.col(j) = (f(X0 + h * Eigen::Vector4d::Unit(j)) - f(X0 - h * Eigen::Vector4d::Unit(j))) / (2 * h);
  }
  const Eigen::Matrix4d A = adrc::cascade_matrix(p, g);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(J(i, j), A(i, j), 1e-4 * (1 + std::abs(A(i, j)))) << i << "," << j;
  auto sorted = [](Eigen::Vector4cd v) {
    std::vector<std::complex<double>> r(v.data(), v.data() + 4);
    std::sort(r.begin(), r.end(), [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
    return r;
  };
  const auto got = sorted(adrc_test::eigenvalues(J));
  const auto want = sorted(adrc::cascade_poles(p, g).closed_loop);
  for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(got[i] - want[i]), 1e-3 * std::abs(want[i])) << i;
  EXPECT_LT(want[3].real(), 0.0);
}

TEST(CascadedController, MatchesEq39NumbersForX1r) {
  // (39) with the sign of (35): x1r = (158.8 r + 3.76 ṙ + r̈ − Γ̃ − 158.8 e1 − 3.76 ẽ2)/158.8.
  const CascadedController<double> c;
  const adrc::ReferenceSample<double> r{0.01, 0.0, -0.01, 0, 0};
  const double v = c.virtual_reference(r, 0.001, 0.002, 0.05);
  EXPECT_NEAR(v, (158.8 * 0.01 + 3.76 * 0.0 - 0.01 - 0.05 - 158.8 * 0.001 - 3.76 * 0.002) / 158.8,
              2e-5 * std::abs(v));
}

// Ideal closed loop: true plant + IdealController, RK4 with step h. Returns samples of
// (t, e1, e3) and checks the error dynamics by central second differences.
void check_ideal_error_dynamics(const PlantParameters<double>& nominal,
                                const PlantParameters<double>& truth,
                                const adrc::TwoMassPlant<double>::State& x0,
                                const ControllerGains<double>& g = adrc_test::asymmetric_gains()) {
  const adrc::TwoMassPlant<double> plant(nominal, truth);
  const adrc::IdealController<double> ideal(plant, g);
  const adrc::SineReference<double> ref;
  auto f = [&](double t, const adrc::TwoMassPlant<double>::State& x) {
    return plant.derivative(x, ideal.compute(x, ref(t)).u);
  };
  const double h = 1e-5;
  const int stride = 2;  // finite-difference step H = 2e-5 s
  const double H = h * stride;
  std::vector<double> e1, e3, de1, de3, x1, x3;
  adrc::TwoMassPlant<double>::State x = x0;
  double t = 0;
  for (int k = 0; k <= 3000; ++k) {
    if (k % stride == 0) {
      const auto o = ideal.compute(x, ref(t));
      e1.push_back(o.e1);
      e3.push_back(o.e3);
      de1.push_back(o.e2);  // ė1 = x4 − ṙ
      de3.push_back(o.e4);  // ė3 = x2 − ẋ1r
      x1.push_back(x(0));
      x3.push_back(x(2));
    }
    const auto k1 = f(t, x);
    const auto k2 = f(t + h / 2, x + h / 2 * k1);
    const auto k3 = f(t + h / 2, x + h / 2 * k2);
    const auto k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
  }
  const double a1 = nominal.k2 / nominal.m2 + g.kp1, b1 = nominal.b2 / nominal.m2 + g.kd1;
  const double a3 = (nominal.k1 + nominal.k2) / nominal.m1 + g.kp2, b3 = nominal.b1 / nominal.m1 + g.kd2;
  // Fourth-order central differences (truncation O(H⁴), negligible here).
  auto d1 = [&](const std::vector<double>& e, size_t i) {
    return (-e[i + 2] + 8 * e[i + 1] - 8 * e[i - 1] + e[i - 2]) / (12 * H);
  };
  auto d2 = [&](const std::vector<double>& e, size_t i) {
    return (-e[i + 2] + 16 * e[i + 1] - 30 * e[i] + 16 * e[i - 1] - e[i - 2]) / (12 * H * H);
  };
  for (size_t i = 2; i + 2 < e1.size(); ++i) {
    ASSERT_GT(std::abs(x3[i] - x1[i]), truth.d) << "left the engaged region";
    // ė from the controller's closed form agrees with the trajectory:
    EXPECT_NEAR(de3[i], d1(e3, i), 1e-7 + 1e-6 * std::abs(de3[i]));
    EXPECT_NEAR(de1[i], d1(e1, i), 1e-7 + 1e-6 * std::abs(de1[i]));
    const double dd1 = d2(e1, i);
    const double dd3 = d2(e3, i);
    // (25): ë1 = −(k2/m2 + kp1) e1 − (b2/m2 + kd1) ė1 + k2/m2 e3   [(18) when e3 = 0]
    const double rhs1 = -a1 * e1[i] - b1 * de1[i] + nominal.k2 / nominal.m2 * e3[i];
    // (23): ë3 = −((k1+k2)/m1 + kp2) e3 − (b1/m1 + kd2) ė3
    const double rhs3 = -a3 * e3[i] - b3 * de3[i];
    EXPECT_NEAR(dd1, rhs1, 1e-4 + 1e-4 * std::abs(rhs1)) << "i=" << i;
    EXPECT_NEAR(dd3, rhs3, 1e-4 + 1e-4 * std::abs(rhs3)) << "i=" << i;
  }
  // The check is not vacuous: e3 starts far from 0 and decays.
  EXPECT_GT(std::abs(e3.front()), 1e-3);
}

TEST(IdealController, ErrorDynamicsAreEq25And23) {
  const PlantParameters<double> p = adrc_test::asymmetric_nominal();
  // x3 − x1 = −0.02 = −10 d: the spring is engaged throughout the 30 ms window.
  check_ideal_error_dynamics(p, p, {0.02, 0.0, 0.0, 0.0});
}

TEST(IdealController, ErrorDynamicsHoldUnderParameterMismatch) {
  check_ideal_error_dynamics(adrc_test::asymmetric_nominal(), adrc_test::asymmetric_truth(),
                             {0.02, 0.0, 0.0, 0.0});
}

TEST(IdealController, NeedsLargeControlInsideTheGap) {
  // Inside the gap the coupling x1 → x3 is DZ'(0) = 1 − tanh 5 ≈ 9.1e-5 (see header).
  const PlantParameters<double> p = adrc_test::asymmetric_nominal();  // d = 2 mm, ρ = 10/d
  const adrc::TwoMassPlant<double> plant(p);
  const adrc::IdealController<double> ideal(plant, adrc_test::asymmetric_gains());
  const auto in_gap = ideal.compute({0.0, 0.0, 0.0, 0.001}, {});
  const auto engaged = ideal.compute({0.0, 0.0, 0.01, 0.001}, {});
  EXPECT_NEAR(in_gap.solvability, 1 - std::tanh(5.0), 1e-12);  // 9.08e-5
  EXPECT_NEAR(engaged.solvability, 1.0, 1e-12);
}

}  // namespace
