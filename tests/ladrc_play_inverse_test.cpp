// Tests of adrc/ladrc_play_inverse.hpp: before its switch-on time the controller is the LADRC
// baseline exactly; after it, u and dz/dt against the header's equations computed here by hand
// (an independent transcription, asymmetric plant and bandwidths); the inverse leaves a held
// deflection alone; the sampled form's exact play operator and its ESO input; the named errors.
#include "adrc/ladrc_play_inverse.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "asymmetric.hpp"

namespace {

using adrc::CascadedLadrc;
using adrc::LadrcParameters;
using adrc::PlayInverseLadrc;
using adrc::PlayInverseParameters;

static_assert(adrc::is_controller<PlayInverseLadrc<double>>);

// Bandwidths that are not the rule's ratios (a swapped ωo/ωc or outer/inner would show).
LadrcParameters<double> asymmetric_ladrc() { return {14.5, 61.0, 83.0, 397.0, 0.0}; }

PlayInverseParameters inverse(double width_ratio = 0.23, double kappa = 830.0, double gap_scale = 1.17) {
  PlayInverseParameters p;
  p.width_ratio = width_ratio;
  p.kappa = kappa;
  p.gap_scale = gap_scale;
  return p;
}

struct Point {
  PlayInverseLadrc<double>::State z;
  adrc::Measurement<double> y;
  adrc::ReferenceSample<double> ref;
};

Point random_point(std::mt19937& g) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Point p;
  p.z << 3e-3 * u(g), 0.02 * u(g), 0.4 * u(g), 4e-3 * u(g), 0.03 * u(g), 0.5 * u(g), 1.5e-3 * u(g);
  p.y = {4e-3 * u(g), 3e-3 * u(g)};
  p.ref.r = 5e-3 * u(g);
  p.ref.rd = 0.01 * u(g);
  p.ref.rdd = 0.05 * u(g);
  return p;
}

TEST(PlayInverseLadrc, BeforeItsSwitchItIsTheLadrcBaselineExactly) {
  const auto nominal = adrc_test::asymmetric_nominal();
  const PlayInverseLadrc<double> c(nominal, asymmetric_ladrc(), inverse(), 20.0);
  const CascadedLadrc<double> l(nominal, asymmetric_ladrc());
  std::mt19937 g(7);
  for (int i = 0; i < 50; ++i) {
    const Point p = random_point(g);
    const auto e = c.evaluate(19.9, p.z, p.y, p.ref);
    const auto b = l.evaluate(19.9, p.z.head<6>(), p.y, p.ref);
    EXPECT_EQ(e.u, b.u);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(e.zdot(k), b.zdot(k)) << k;
    const auto ds = c.discretize(1e-3).step(19.9, p.z, p.y, p.ref);
    const auto bs = l.discretize(1e-3).step(19.9, p.z.head<6>(), p.y, p.ref);
    EXPECT_EQ(ds.u, bs.u);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(ds.next(k), bs.next(k)) << k;
  }
  EXPECT_EQ(c.events(0.0, 60.0), std::vector<double>{20.0});
  EXPECT_TRUE(c.events(20.0, 60.0).empty());
}

// The header's equations, transcribed here on their own.
TEST(PlayInverseLadrc, AfterItsSwitchUAndTheDerivativesAreTheHeadersEquations) {
  const auto n = adrc_test::asymmetric_nominal();  // m1 0.55, m2 0.42, k2 69.5, ka 1.31, d 2 mm
  const LadrcParameters<double> lp = asymmetric_ladrc();
  const PlayInverseParameters ip = inverse();
  const PlayInverseLadrc<double> c(n, lp, ip, 20.0);
  std::mt19937 g(11);
  for (int i = 0; i < 50; ++i) {
    const Point p = random_point(g);
    const double t = 20.0;  // on at its switch time
    const double b0 = n.k2 / n.m2, b0i = n.ka / n.m1;
    const double h = 1.17 * n.d / 2, w = 0.23 * 1.17 * n.d;
    const double x1r0 = (lp.omega_c * lp.omega_c * (p.ref.r - p.z(0)) + 2 * lp.omega_c * (p.ref.rd - p.z(1)) +
                         p.ref.rdd - p.z(2)) / b0;
    const double x1r = x1r0 + h * std::tanh((x1r0 - p.y.y2 + p.z(6)) / w);
    const double u = (lp.omega_ci * lp.omega_ci * (x1r - p.z(3)) - 2 * lp.omega_ci * p.z(4) - p.z(5)) / b0i;
    const double wo = lp.omega_o, woi = lp.omega_oi;
    const double eo = p.y.y2 - p.z(0), ei = p.y.y1 - p.z(3);
    const double v = p.y.y2 - p.z(6);  // the spring end the play model says spring 2 sees
    const double dx = p.y.y2 - p.y.y1, s = dx - p.z(6);
    const double dz = s - std::clamp(s, -h, h);
    const double want[7] = {p.z(1) + 3 * wo * eo,  p.z(2) + b0 * v + 3 * wo * wo * eo,    wo * wo * wo * eo,
                            p.z(4) + 3 * woi * ei, p.z(5) + b0i * u + 3 * woi * woi * ei, woi * woi * woi * ei,
                            830.0 * dz};
    const auto e = c.evaluate(t, p.z, p.y, p.ref);
    EXPECT_NEAR(e.u, u, 1e-9 * std::max(1.0, std::abs(u)));
    for (int k = 0; k < 7; ++k) EXPECT_NEAR(e.zdot(k), want[k], 1e-9 * std::max(1.0, std::abs(want[k]))) << k;
    EXPECT_NEAR(c.signals(t, p.z, p.y, p.ref).x1r, x1r, 1e-12);
  }
}

TEST(PlayInverseLadrc, AHeldDeflectionIsNotRecrossed) {
  const auto n = adrc_test::asymmetric_nominal();
  const PlayInverseLadrc<double> c(n, asymmetric_ladrc(), inverse(), 0.0);
  const adrc::Measurement<double> y{1.0e-3, 2.5e-3};
  // The wanted deflection x3 − x1r0 equals the held p̂ = 0.8 mm: m1 stays at x1r0.
  const double p = 0.8e-3, x1r0 = y.y2 - p;
  EXPECT_DOUBLE_EQ(c.shape(true, x1r0, y, p), x1r0);
  // Far from it the shift is the model's half gap σ·d/2, towards the side that has to close.
  EXPECT_NEAR(c.shape(true, x1r0 + 0.02, y, p) - (x1r0 + 0.02), 1.17 * n.d / 2, 1e-12);
  EXPECT_NEAR(c.shape(true, x1r0 - 0.02, y, p) - (x1r0 - 0.02), -1.17 * n.d / 2, 1e-12);
  EXPECT_DOUBLE_EQ(c.shape(false, x1r0 + 0.02, y, p), x1r0 + 0.02);
}

TEST(PlayInverseLadrc, TheSampledFormRunsTheExactPlayOperatorAndFeedsTheEsoItsSpringEnd) {
  const auto n = adrc_test::asymmetric_nominal();
  const LadrcParameters<double> lp = asymmetric_ladrc();
  const PlayInverseLadrc<double> c(n, lp, inverse(), 0.0);
  const double ts = 1e-3, h = 1.17 * n.d / 2;
  const auto disc = c.discretize(ts);
  const adrc::DiscreteLinearEso<double> outer(lp.omega_o, n.k2 / n.m2, ts);
  std::mt19937 g(3);
  for (int i = 0; i < 50; ++i) {
    const Point p = random_point(g);
    const double dx = p.y.y2 - p.y.y1;
    const double held = std::min(dx + h, std::max(dx - h, p.z(6)));  // the play operator, by hand
    const auto s = disc.step(0.5, p.z, p.y, p.ref);
    EXPECT_DOUBLE_EQ(s.next(6), held);
    const Eigen::Vector3d zo = outer.correct(p.z.head<3>(), p.y.y2);
    const Eigen::Vector3d want = outer.predict(zo, p.y.y2 - held);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.next(k), want(k), 1e-12 * std::max(1.0, std::abs(want(k)))) << k;
  }
}

TEST(PlayInverseLadrc, OptionsItDoesNotReadAndABadSwitchTimeAreRefusedByName) {
  const auto n = adrc_test::asymmetric_nominal();
  auto expect_error = [&](const PlayInverseParameters& p, double on, const std::string& key) {
    try {
      PlayInverseLadrc<double>(n, asymmetric_ladrc(), p, on);
      ADD_FAILURE() << key << " accepted";
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  PlayInverseParameters p;
  p.spring_model = true;
  expect_error(p, 0.0, "spring_model");
  p = {};
  p.gap_rate = 1.0;
  expect_error(p, 0.0, "gap_rate");
  p = {};
  p.outer_gap_ref = 0.001;  // design 16's options act on the cascade's (35), which LADRC has not
  expect_error(p, 0.0, "outer_gap_ref");
  p = {};
  p.deflection_limit = 0.005;
  expect_error(p, 0.0, "deflection_limit");
  p = {};
  p.crossing_accel = 3.6;  // design 18's slew-limited crossing: the cascade's inverse shift
  expect_error(p, 0.0, "crossing_accel");
  p = {};
  p.crossing_time = 0.02;
  expect_error(p, 0.0, "crossing_time");
  p = {};
  p.width_ratio = -0.1;
  expect_error(p, 0.0, "width_ratio");
  expect_error({}, std::numeric_limits<double>::quiet_NaN(), "inverse_on");
  expect_error({}, -1.0, "inverse_on");
  EXPECT_NO_THROW(PlayInverseLadrc<double>(n, asymmetric_ladrc(), {}, std::numeric_limits<double>::infinity()));
}

}  // namespace
