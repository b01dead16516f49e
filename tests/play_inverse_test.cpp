// Tests of adrc/play_inverse_adrc.hpp on the asymmetric plant: the hysteresis-aware inverse
// undoes the play operator (checked with adrc/play_operator.hpp, tested on its own), reduces to
// the dead-zone baseline with p̂ = 0, follows its schedule, and its two forms update p̂ as stated;
// the optional online gap estimate follows its hand-computed rate, window and bounds, scales the
// inverse and the play model by d̂/d, is off by default, and converges on a known contact signal.
#include "adrc/play_inverse_adrc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "adrc/play_operator.hpp"
#include "asymmetric.hpp"

namespace {

adrc::PlayInverseAdrc<double> make(double width_ratio = 0.1, double kappa = 700.0, adrc::CompensationSchedule sched = {},
                                   double gap_rate = 0.0, double gap_bound = 0.2) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  return adrc::PlayInverseAdrc<double>(c.nominal, c.gains, c.observer, c.filter, c.phi, sched,
                                       adrc::PlayInverseParameters{width_ratio, kappa, gap_rate, gap_bound});
}

adrc::PlayInverseAdrc<double>::State state(double p, double gap_state = 0.0) {
  adrc::PlayInverseAdrc<double>::State z;
  z << 1e-4, -2e-3, 3e-4, 5e-3, 0.07, -0.4, 0.3, 2.0, p, gap_state;  // Γ̃ = 0.3 m/s²: must not enter x1r
  return z;
}

const adrc::ReferenceSample<double> kRef{0.006, 0.004, -0.002};

// x1r0: the outer law (35) without Γ̃ at (z, y); the inverse's input.
double unshifted(const adrc::PlayInverseAdrc<double>& c, const adrc::PlayInverseAdrc<double>::State& z,
                 const adrc::Measurement<double>& y) {
  const auto& casc = c.paper().cascade();
  const double e1 = y.y2 - kRef.r, e2 = z(adrc::PaperAdrc<double>::kX4Hat) - kRef.rd;
  return casc.virtual_reference(kRef, e1, e2, 0.0);
}

TEST(PlayInverse, UndoesThePlayOperatorInBothDirectionsAndHoldsInsideTheBand) {
  const auto c = make();
  const double d = adrc_test::asymmetric_nominal().d, h = d / 2, w = d / 10;
  for (double p0 : {-0.4 * d, 0.0, 0.7 * d}) {
    for (double gap_to_target : {-3.0 * d, -0.8 * d, 0.0, 0.5 * d, 2.5 * d}) {
      // Choose x3 so that δ* = x3 − x1r0 = p0 + gap_to_target (x1r0 depends on x3 through e1).
      const auto z = state(p0);
      const double y1 = 0.001;
      // δ*(x3) is affine in x3: solve by two evaluations.
      auto delta_star = [&](double x3) { return x3 - unshifted(c, z, {y1, x3}); };
      const double a = delta_star(0.0), b = delta_star(0.01) - a;
      const double x3 = (p0 + gap_to_target - a) / b * 0.01;
      const double target = delta_star(x3);
      ASSERT_NEAR(target, p0 + gap_to_target, 1e-12);
      const auto s = c.signals(30.0, z, {y1, x3}, kRef);  // inverse on (t ≥ gamma_on)
      // m1 at the shifted x1r: the play operator, from p0, gives the new held deflection.
      adrc::PlayOperatord play(d, p0);
      const double p1 = play.update(x3 - s.x1r);
      // Exact beyond the smoothing: |δ* − p0| ≫ w moves p to δ* up to h·(1 − tanh(|δ*−p0|/w)).
      const double miss = h * (1.0 - std::tanh(std::abs(gap_to_target) / w));
      EXPECT_NEAR(p1, target, miss + 1e-12) << "p0 " << p0 << " δ*−p0 " << gap_to_target;
      if (gap_to_target == 0.0) {
        EXPECT_NEAR(s.x1r, unshifted(c, z, {y1, x3}), 1e-15);  // holds: no crossing
      }
    }
  }
}

TEST(PlayInverse, WithZeroHeldDeflectionItIsTheDeadZoneBaseline) {
  const auto c = make(2e-4 / adrc_test::asymmetric_nominal().d);
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::CompensationSchedule base = cfg.schedule;
  base.gamma_on = std::numeric_limits<double>::infinity();  // the baseline: inverse always, no Γ̃
  const adrc::PaperAdrc<double> baseline(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, base,
                                         adrc::BacklashInverse{2e-4}, 1.0);
  const auto z = state(0.0);
  for (double x3 : {-0.004, 0.0003, 0.002}) {
    const adrc::Measurement<double> y{0.0011, x3};
    const auto a = c.evaluate(45.0, z, y, kRef);
    const auto b = baseline.evaluate(45.0, z.head<8>(), y, kRef);
    EXPECT_DOUBLE_EQ(a.u, b.u) << x3;
    for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(a.zdot(i), b.zdot(i)) << i;
  }
}

TEST(PlayInverse, ScheduleInverseAtGammaTimeNeverGammaHat) {
  adrc::CompensationSchedule sched;
  sched.gamma_on = 12.0;
  sched.psi_on = 31.0;
  const auto c = make(0.1, 700.0, sched);
  const auto z = state(0.0012);
  const adrc::Measurement<double> y{0.0009, 0.0031};
  const double x1r0 = unshifted(c, z, y);
  EXPECT_DOUBLE_EQ(c.signals(11.9, z, y, kRef).x1r, x1r0);  // before: the cascade alone, no Γ̃
  const double d = adrc_test::asymmetric_nominal().d;
  const double shifted = x1r0 + d / 2 * std::tanh((x1r0 - y.y2 + z(8)) / (d / 10));
  EXPECT_NEAR(c.signals(12.0, z, y, kRef).x1r, shifted, 1e-15);  // rule width d/10
  EXPECT_NEAR(c.signals(50.0, z, y, kRef).x1r, shifted, 1e-15);  // Ψ̃ does not move x1r
  const auto ev = c.events(0.0, 100.0);
  EXPECT_EQ(ev.size(), 2u);
  EXPECT_NE(std::find(ev.begin(), ev.end(), 12.0), ev.end());
  EXPECT_NE(std::find(ev.begin(), ev.end(), 31.0), ev.end());
}

TEST(PlayInverse, ContinuousPlayModelRelaxesOnlyOutsideTheBand) {
  const double kappa = 700.0;
  const auto c = make(0.1, kappa);
  const double h = adrc_test::asymmetric_nominal().d / 2, p = 0.0004, y1 = 0.0002;
  for (double v : {-2.5, -1.0, -0.3, 0.0, 0.9, 1.7}) {  // (Δx − p)/h
    const double x3 = y1 + p + v * h;
    const auto e = c.evaluate(5.0, state(p), {y1, x3}, kRef);
    const double expect = std::abs(v) <= 1.0 ? 0.0 : kappa * (v * h - std::copysign(h, v));
    EXPECT_NEAR(e.zdot(8), expect, 1e-12 * kappa * h) << v;
  }
}

TEST(PlayInverse, SampledFormAppliesTheExactOperatorThenEuler) {
  const auto c = make();
  const double ts = 1e-4, h = adrc_test::asymmetric_nominal().d / 2;
  const auto disc = c.discretize(ts);
  const auto z = state(0.0003);
  for (double x3 : {0.0003 + 0.9 * h, 0.0003 + 3 * h, -0.01}) {
    const adrc::Measurement<double> y{0.0, x3};
    const auto s = disc.step(25.0, z, y, kRef);
    adrc::PlayOperatord play(2 * h, z(8));
    const double p = play.update(x3);
    EXPECT_DOUBLE_EQ(s.next(8), p);
    adrc::PlayInverseAdrc<double>::State zp = z;
    zp(8) = p;
    const auto e = c.evaluate(25.0, zp, y, kRef);  // the continuous form at the updated p̂
    EXPECT_DOUBLE_EQ(s.u, e.u);
    for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(s.next(i), z(i) + ts * e.zdot(i)) << i;
    EXPECT_DOUBLE_EQ(disc.signals(25.0, z, y, kRef).values[6], p);
    EXPECT_DOUBLE_EQ(s.next(9), 0.0);  // the gap estimate is off by default
  }
}

TEST(PlayInverse, ImplicitSampledFormIsConsistentWithEulerAndKeepsTheOperator) {
  // The implicit observers (the paper's, adrc/sampled_controller.hpp) with the exact sign: u_k and
  // p̂ do not depend on the scheme (both come from z_k and y_k), and away from the sliding
  // surfaces one implicit step differs from one Euler step by O(ts²) — a consistency check
  // that does not re-derive the scheme.
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Sign, 0.0});
  const adrc::PlayInverseAdrc<double> c(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, {},
                                        adrc::PlayInverseParameters{0.1, 700.0});
  const auto z = state(0.0003);
  const adrc::Measurement<double> y{0.0, 0.0003 + 3 * adrc_test::asymmetric_nominal().d / 2};
  double previous = 0;
  for (double ts : {1e-5, 1e-6}) {
    const auto ex = c.discretize(ts, adrc::SampledDiscretization::Euler).step(25.0, z, y, kRef);
    const auto im = c.discretize(ts, adrc::SampledDiscretization::Implicit).step(25.0, z, y, kRef);
    EXPECT_DOUBLE_EQ(im.u, ex.u);
    EXPECT_DOUBLE_EQ(im.next(8), ex.next(8));
    const double gap = (im.next - ex.next).cwiseAbs().maxCoeff();
    EXPECT_GT(gap, 0.0);  // the schemes differ
    if (previous > 0) {
      EXPECT_NEAR(gap / previous, 0.01, 0.003) << "not O(ts^2)";  // ts / 10 → gap / 100
    }
    previous = gap;
  }
  // The smoothed sign has no implicit form: named, not ignored.
  try {
    make().discretize(1e-3, adrc::SampledDiscretization::Implicit);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("phi.kind"), std::string::npos) << e.what();
  }
}

// The play model's two optional force terms, by hand on the asymmetric nominal plant (m1 = 0.55,
// m2 = 0.42, k2 = 69.5, ka = 1.31, d = 0.002): q = clamp(Δx − p̂, −d/2, d/2),
// ψm = −k2/m1·q into observer (27)'s drift always and into (36) with Ψ̃; Γm = k2/m2·q into
// observer (28)'s drift always, and Γ̃ (then the rest Γ − Γm) into (35) from the Ψ̃ time.
adrc::PlayInverseAdrc<double> make_model(bool spring, bool residual, adrc::CompensationSchedule sched = {}) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.spring_model = spring;
  p.gamma_residual = residual;
  return adrc::PlayInverseAdrc<double>(c.nominal, c.gains, c.observer, c.filter, c.phi, sched, p);
}

TEST(PlayInverseModel, SpringForceEntersObserver27AlwaysAndTheInnerLawWithPsi) {
  const auto off = make_model(false, false), on = make_model(true, false);  // Ψ̃ at 40 s
  const double h = 0.002 / 2, p = 0.0004, y1 = 0.0002;
  const auto z = state(p);
  for (double v : {-1.7, -0.4, 0.0, 0.8, 2.5}) {  // (Δx − p̂)/h; beyond ±1 the exact operator clamps
    const adrc::Measurement<double> y{y1, y1 + p + v * h};
    const double psi_m = -69.5 / 0.55 * std::clamp(v, -1.0, 1.0) * h;
    for (double t : {5.0, 30.0, 45.0}) {  // no compensation, the inverse, the inverse + Ψ̃
      const auto a = off.evaluate(t, z, y, kRef), b = on.evaluate(t, z, y, kRef);
      const double du = t >= 40.0 ? -0.55 / 1.31 * psi_m : 0.0;  // (36): −m1/ka·ψm
      EXPECT_NEAR(b.u - a.u, du, 1e-11) << v << " t " << t;
      // ẽ4's rate: the drift gains ψm and ka/m1·Δu (which cancels it once Ψ̃ is on).
      EXPECT_NEAR(b.zdot(1) - a.zdot(1), psi_m + 1.31 / 0.55 * du, 1e-9) << v << " t " << t;
      for (int i : {0, 2, 3, 4, 5, 6, 7, 8, 9}) EXPECT_DOUBLE_EQ(b.zdot(i), a.zdot(i)) << i;
      EXPECT_DOUBLE_EQ(on.signals(t, z, y, kRef).x1r, off.signals(t, z, y, kRef).x1r);
    }
    // The sampled form computes the same u from the updated p̂ (here p̂ is already inside the band
    // for |v| ≤ 1; outside it the operator moves p̂ to the edge and q = ±h again).
    const auto s_on = on.discretize(1e-4).step(45.0, z, y, kRef), s_off = off.discretize(1e-4).step(45.0, z, y, kRef);
    EXPECT_NEAR(s_on.u - s_off.u, -0.55 / 1.31 * psi_m, 1e-11) << v;
  }
}

TEST(PlayInverseModel, GammaResidualEntersObserver28AlwaysAndTheOuterLawFromPsiTime) {
  adrc::CompensationSchedule sched;
  sched.gamma_on = 12.0;
  sched.psi_on = 31.0;
  const auto off = make_model(false, false, sched), on = make_model(false, true, sched);
  const double d = 0.002, h = d / 2, p = 0.0004, y1 = 0.0002;
  const auto z = state(p);  // Γ̃ = z6 = 0.3 m/s²
  const auto& casc = on.paper().cascade();
  for (double v : {-2.5, -0.6, 0.3, 1.4}) {
    const adrc::Measurement<double> y{y1, y1 + p + v * h};
    const double gamma_m = 69.5 / 0.42 * std::clamp(v, -1.0, 1.0) * h;
    for (double t : {5.0, 20.0, 35.0}) {
      const auto a = off.evaluate(t, z, y, kRef), b = on.evaluate(t, z, y, kRef);
      EXPECT_NEAR(b.zdot(3) - a.zdot(3), gamma_m, 1e-9) << v << " t " << t;  // x̃4's rate (28)
      const double x1r = on.signals(t, z, y, kRef).x1r;
      if (t < 31.0) {
        EXPECT_DOUBLE_EQ(b.u, a.u);
        EXPECT_DOUBLE_EQ(x1r, off.signals(t, z, y, kRef).x1r);
      } else {  // (35) with Γ̃, then the inverse (width d/10) on it
        const double x1r0 = casc.virtual_reference(kRef, y.y2 - kRef.r, z(3) - kRef.rd, z(6));
        EXPECT_NEAR(x1r, x1r0 + d / 2 * std::tanh((x1r0 - y.y2 + p) / (d / 10)), 1e-15) << v;
        EXPECT_NE(x1r, off.signals(t, z, y, kRef).x1r);
      }
    }
  }
  const auto ev = on.events(0.0, 100.0);  // the inverse's and Γ̃ + Ψ̃'s switch times
  EXPECT_NE(std::find(ev.begin(), ev.end(), 12.0), ev.end());
  EXPECT_NE(std::find(ev.begin(), ev.end(), 31.0), ev.end());
}

// residual_with_inverse: the rest enters (35) from the inverse's time (12 s) instead of the Ψ̃
// time (31 s), by hand as above; before 12 s the law is the one without the residual, and the
// observers' rates are those of the residual from the Ψ̃ time at every t (only (35) moves). The
// sampled form alike.
TEST(PlayInverseModel, ResidualWithInverseEntersTheOuterLawFromTheInversesTime) {
  adrc::CompensationSchedule sched;
  sched.gamma_on = 12.0;
  sched.psi_on = 31.0;
  const auto off = make_model(false, false, sched), late = make_model(false, true, sched);
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.gamma_residual = true;
  p.residual_with_inverse = true;
  const adrc::PlayInverseAdrc<double> early(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, sched, p);
  const double d = 0.002, dp = 0.0004, y1 = 0.0002;
  const auto z = state(dp);  // Γ̃ = z6 = 0.3 m/s²
  const auto& casc = early.paper().cascade();
  for (double v : {-2.5, -0.6, 0.3, 1.4}) {
    const adrc::Measurement<double> y{y1, y1 + dp + v * d / 2};
    for (double t : {5.0, 20.0, 35.0}) {
      const auto a = late.evaluate(t, z, y, kRef), b = early.evaluate(t, z, y, kRef);
      for (int i : {2, 3, 6, 7, 8, 9}) EXPECT_DOUBLE_EQ(b.zdot(i), a.zdot(i)) << i << " t " << t;
      const double x1r = early.signals(t, z, y, kRef).x1r;
      if (t < 12.0) {
        EXPECT_DOUBLE_EQ(b.u, off.evaluate(t, z, y, kRef).u) << v;
        EXPECT_DOUBLE_EQ(x1r, off.signals(t, z, y, kRef).x1r) << v;
      } else {  // (35) with Γ̃, then the inverse (width d/10) on it
        const double x1r0 = casc.virtual_reference(kRef, y.y2 - kRef.r, z(3) - kRef.rd, z(6));
        EXPECT_NEAR(x1r, x1r0 + d / 2 * std::tanh((x1r0 - y.y2 + dp) / (d / 10)), 1e-15) << v << " t " << t;
        if (t < 31.0) {  // late: not yet
          EXPECT_NE(x1r, late.signals(t, z, y, kRef).x1r) << v;
        }
        if (t > 31.0) {  // both on
          EXPECT_DOUBLE_EQ(b.u, a.u) << v;
        }
      }
      const double ue = early.discretize(1e-4).step(t, z, y, kRef).u, ul = late.discretize(1e-4).step(t, z, y, kRef).u;
      if (t < 12.0) {
        EXPECT_EQ(ue, off.discretize(1e-4).step(t, z, y, kRef).u) << v;
      }
      if (t > 12.0 && t < 31.0) {
        EXPECT_NE(ue, ul) << v;
      }
      if (t > 31.0) {
        EXPECT_EQ(ue, ul) << v;
      }
    }
    if (std::abs(v) <= 1.0) {  // p̂ inside the band: the sampled x1r is the continuous one
      EXPECT_NEAR(early.discretize(1e-4).signals(20.0, z, y, kRef).x1r, early.signals(20.0, z, y, kRef).x1r, 1e-15) << v;
    }
  }
}

// residual_at_rest: while the reference moves (kRef: ṙ = 0.004, r̈ = −0.002; and either alone
// nonzero) the outer law is (35) without Γ̃, by hand, as before the Ψ̃ time; at rest (ṙ = r̈ = 0) it
// is the residual's law bit for bit. The observers and filters run on unchanged either way.
TEST(PlayInverseModel, ResidualAtRestEntersTheOuterLawOnlyWhileTheReferenceIsAtRest) {
  adrc::CompensationSchedule sched;
  sched.gamma_on = 12.0;
  sched.psi_on = 31.0;
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.gamma_residual = true;
  p.residual_filter_ratio = 0.1;
  const adrc::PlayInverseAdrc<double> always(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, sched, p);
  p.residual_at_rest = true;
  const adrc::PlayInverseAdrc<double> rest(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, sched, p);
  const double d = 0.002, h = d / 2, dp = 0.0004, y1 = 0.0002;
  const auto z = state(dp);  // Γ̃ = z6 = 0.3 m/s²
  const auto& casc = rest.paper().cascade();
  const adrc::ReferenceSample<double> at_rest{0.006, 0.0, 0.0}, speed_only{0.006, 0.004, 0.0},
      accel_only{0.006, 0.0, -0.002};
  for (double v : {-2.5, -0.6, 0.3, 1.4}) {
    const adrc::Measurement<double> y{y1, y1 + dp + v * h};
    for (double t : {20.0, 35.0}) {
      for (const auto& ref : {kRef, speed_only, accel_only}) {  // moving: Γ̃ left out of (35)
        // The same as the residual's law with Γ̃ = 0 in the state, except the Γ̃ filter's own
        // rates, which run on from the true Γ̃ (and observer (28), which does not read x1r).
        auto z0 = z;
        z0(6) = 0.0;
        const auto a = always.evaluate(t, z, y, ref), a0 = always.evaluate(t, z0, y, ref), b = rest.evaluate(t, z, y, ref);
        EXPECT_DOUBLE_EQ(b.u, a0.u) << v << " t " << t;
        for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(b.zdot(i), (i == 6 || i == 7 ? a : a0).zdot(i)) << i;
        for (int i : {2, 3, 6, 7, 8, 9}) EXPECT_DOUBLE_EQ(b.zdot(i), a.zdot(i)) << i;
        const double x1r0 = casc.virtual_reference(ref, y.y2 - ref.r, z(3) - ref.rd, 0.0);
        EXPECT_NEAR(rest.signals(t, z, y, ref).x1r, x1r0 + d / 2 * std::tanh((x1r0 - y.y2 + dp) / (d / 10)), 1e-15)
            << v << " t " << t;
        if (t > 31.0) {
          EXPECT_NE(b.u, a.u) << v;  // the residual's Γ̃ = 0.3 m/s² would have entered
        }
        // The sampled form alike (p̂ is inside the band for |v| ≤ 1, so x1r0's inverse is as above).
        EXPECT_EQ(rest.discretize(1e-4).step(t, z, y, ref).u, always.discretize(1e-4).step(t, z0, y, ref).u) << v;
        if (std::abs(v) <= 1.0) {
          EXPECT_NEAR(rest.discretize(1e-4).signals(t, z, y, ref).x1r,
                      x1r0 + d / 2 * std::tanh((x1r0 - y.y2 + dp) / (d / 10)), 1e-15) << v;
        }
      }
      const auto a = always.evaluate(t, z, y, at_rest), b = rest.evaluate(t, z, y, at_rest);  // at rest: the same
      EXPECT_EQ(b.u, a.u) << v << " t " << t;
      for (int i = 0; i < 10; ++i) EXPECT_EQ(b.zdot(i), a.zdot(i)) << i;
      EXPECT_EQ(rest.discretize(1e-4).step(t, z, y, at_rest).u, always.discretize(1e-4).step(t, z, y, at_rest).u);
    }
  }
}

TEST(PlayInverseModel, SlowResidualFilterRunsTheGammaFilterAtItsRatioAndLeavesPsi) {
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.gamma_residual = true;
  p.residual_filter_ratio = 0.1;
  const adrc::PlayInverseAdrc<double> slow(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, {}, p);
  p.residual_filter_ratio = 1.0;
  const adrc::PlayInverseAdrc<double> fast(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, {}, p);
  const double wc = cfg.filter.omega_c, wr = 0.1 * wc;
  const auto z = state(0.0004);
  const adrc::Measurement<double> y{0.0002, 0.0011};
  const auto a = slow.evaluate(45.0, z, y, kRef), b = fast.evaluate(45.0, z, y, kRef);
  // Both see the same injection w into the Γ̃ filter: recover it from the fast one (ωc), then
  // the slow one's rates by hand, q̈ = ωr²·(w − q) − √2·ωr·q̇.
  const double w = z(6) + (b.zdot(7) + std::sqrt(2.0) * wc * z(7)) / (wc * wc);
  EXPECT_DOUBLE_EQ(a.zdot(6), z(7));
  EXPECT_NEAR(a.zdot(7), wr * wr * (w - z(6)) - std::sqrt(2.0) * wr * z(7), 1e-9);
  for (int i : {0, 1, 2, 3, 4, 5, 8, 9}) EXPECT_DOUBLE_EQ(a.zdot(i), b.zdot(i)) << i;  // Ψ̃ filter at ωc
  // The sampled form's ZOH step of the Γ̃ filter at ωr, the Ψ̃ filter's at ωc.
  const double ts = 1e-3;
  const auto sa = slow.discretize(ts, adrc::SampledDiscretization::ZohFilters).step(45.0, z, y, kRef);
  const auto sb = fast.discretize(ts, adrc::SampledDiscretization::ZohFilters).step(45.0, z, y, kRef);
  const adrc::DiscreteButterworthLowPass2<double> zoh_r(adrc::ButterworthParameters<double>{wr}, ts);
  const Eigen::Vector2d g = zoh_r.next(z.segment<2>(6), w);
  EXPECT_NEAR(sa.next(6), g(0), 1e-12);
  EXPECT_NEAR(sa.next(7), g(1), 1e-10);
  EXPECT_DOUBLE_EQ(sa.next(4), sb.next(4));
  EXPECT_DOUBLE_EQ(sa.next(5), sb.next(5));
}

TEST(PlayInverseModel, OptionsThatCannotWorkTogetherAreNamed) {
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  auto build = [&](adrc::PlayInverseParameters p) {
    return adrc::PlayInverseAdrc<double>(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, {}, p);
  };
  auto expect_named = [&](adrc::PlayInverseParameters p, const std::string& key) {
    try {
      build(p);
      FAIL() << key;
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.residual_filter_ratio = 0.1;  // without gamma_residual it would do nothing
  expect_named(p, "residual_filter_ratio");
  p.gamma_residual = true;
  EXPECT_NO_THROW(build(p));
  p.residual_filter_ratio = 0.0;
  expect_named(p, "residual_filter_ratio");
  p.residual_filter_ratio = 1.0;
  p.gap_rate = 1.0;  // the gap estimate reads the full Γ̃, which the residual replaces
  expect_named(p, "gap_rate");
  p.gap_rate = 0.0;
  p.residual_at_rest = true;
  EXPECT_NO_THROW(build(p));
  p.gamma_residual = false;  // a schedule of a residual that is not there
  expect_named(p, "residual_at_rest");
  p.residual_at_rest = false;
  p.residual_with_inverse = true;  // likewise
  expect_named(p, "residual_with_inverse");
  p.gamma_residual = true;
  EXPECT_NO_THROW(build(p));
}

// Design 16 (docs/improved.md): the outer gains scaled by the crossing time, kp1·d_ref/d and
// kd1·√(d_ref/d), by hand on the asymmetric plant (d = 2 mm, d_ref = 0.5 mm: kp1 140 → 35,
// kd1 4.3 → 2.15, the inner gains untouched), in both forms and through cast().
TEST(PlayInverseDesign16, OuterGainsScaleByTheCrossingTimeByHand) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.outer_gap_ref = 0.0005;
  const adrc::PlayInverseAdrc<double> scaled(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  EXPECT_NEAR(scaled.paper().cascade().gains().kp1, 35.0, 1e-12);
  EXPECT_NEAR(scaled.paper().cascade().gains().kd1, 2.15, 1e-12);
  EXPECT_DOUBLE_EQ(scaled.paper().cascade().gains().kp2, 6900.0);
  EXPECT_DOUBLE_EQ(scaled.paper().cascade().gains().kd2, 163.0);
  const auto z = state(0.0004);
  const adrc::Measurement<double> y{0.0011, 0.0052};
  const double e1 = y.y2 - kRef.r, e2 = z(adrc::PaperAdrc<double>::kX4Hat) - kRef.rd;
  const double x1r0 =
      0.42 / 69.5 * (69.5 / 0.42 * kRef.r + 2.13 / 0.42 * kRef.rd + kRef.rdd - 35.0 * e1 - 2.15 * e2);  // (35)
  EXPECT_NEAR(scaled.signals(5.0, z, y, kRef).x1r, x1r0, 1e-15);  // before the inverse's time
  // The same controller built with the scaled gains and no scaling gives the same u and rates.
  adrc::ControllerGains<double> g = c.gains;
  g.kp1 = 35.0;
  g.kd1 = 2.15;
  const adrc::PlayInverseAdrc<double> direct(c.nominal, g, c.observer, c.filter, c.phi, {},
                                             adrc::PlayInverseParameters{0.1, 700.0});
  const adrc::PlayInverseAdrc<double> unscaled = make();
  for (double t : {5.0, 30.0, 45.0}) {
    const auto a = scaled.evaluate(t, z, y, kRef), b = direct.evaluate(t, z, y, kRef);
    EXPECT_NEAR(a.u, b.u, 1e-11) << t;
    for (int i = 0; i < 10; ++i) EXPECT_NEAR(a.zdot(i), b.zdot(i), 1e-9) << i << " t " << t;
    EXPECT_NEAR(scaled.discretize(1e-4).step(t, z, y, kRef).u, direct.discretize(1e-4).step(t, z, y, kRef).u, 1e-11);
    EXPECT_GT(std::abs(a.u - unscaled.evaluate(t, z, y, kRef).u), 1e-3) << t;  // the scaling does act
  }
  // cast() rebuilds from the gains as given: scaled once, not twice.
  EXPECT_NEAR(scaled.cast<double>().paper().cascade().gains().kp1, 35.0, 1e-12);
  EXPECT_NEAR(scaled.cast<double>().evaluate(30.0, z, y, kRef).u, scaled.evaluate(30.0, z, y, kRef).u, 1e-12);
  // At d_ref = d the gains are the given ones.
  p.outer_gap_ref = c.nominal.d;
  const adrc::PlayInverseAdrc<double> same(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  EXPECT_NEAR(same.paper().cascade().gains().kp1, 140.0, 1e-12);
  EXPECT_NEAR(same.paper().cascade().gains().kd1, 4.3, 1e-12);
}

// Design 16's deflection bound: x1r0 is clamped to x3 ± L before the inverse, by hand, with the
// demand beyond +L, inside and beyond −L, before and after the inverse's time and in the sampled
// form; the inner law (36) then sees the bounded x1r.
TEST(PlayInverseDesign16, DeflectionDemandIsBoundedBeforeTheInverseByHand) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.deflection_limit = 0.003;
  const adrc::PlayInverseAdrc<double> bounded(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  const adrc::PlayInverseAdrc<double> free = make();
  const double d = 0.002, w = d / 10, L = 0.003, p_hat = 0.0004;
  const auto z = state(p_hat);
  int clamped = 0;
  for (double x3 : {-0.02, 0.0052, 0.03}) {
    const adrc::Measurement<double> y{0.0011, x3};
    const double x1r0 = unshifted(free, z, y);
    const double lim = std::clamp(x1r0, x3 - L, x3 + L);
    if (std::abs(lim - x1r0) > 1e-3) ++clamped;
    EXPECT_NEAR(bounded.signals(5.0, z, y, kRef).x1r, lim, 1e-15) << x3;
    EXPECT_NEAR(bounded.signals(30.0, z, y, kRef).x1r, lim + d / 2 * std::tanh((lim - x3 + p_hat) / w), 1e-15) << x3;
    EXPECT_NEAR(bounded.discretize(1e-4).signals(5.0, z, y, kRef).x1r, lim, 1e-15) << x3;
    if (std::abs(lim - x1r0) < 1e-15) {  // inside the bound: the same controller
      EXPECT_DOUBLE_EQ(bounded.evaluate(30.0, z, y, kRef).u, free.evaluate(30.0, z, y, kRef).u);
    } else {  // (36) with the bounded x1r: u moves by m1/ka·((k1 + k2)/m1 + kp2)·Δx1r
      const double dx = lim - x1r0;
      const double du = 0.55 / 1.31 * ((c.nominal.k1 + 69.5) / 0.55 + 6900.0) * dx;
      EXPECT_NEAR(bounded.evaluate(5.0, z, y, kRef).u - free.evaluate(5.0, z, y, kRef).u, du, 1e-9) << x3;
    }
  }
  EXPECT_EQ(clamped, 2);  // the two outer cases bind, the middle one does not
}

TEST(PlayInverseDesign16, BadOptionsAreNamed) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  auto expect_named = [&](adrc::PlayInverseParameters p, const std::string& key) {
    try {
      adrc::PlayInverseAdrc<double>(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
      FAIL() << key;
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  for (double bad : {-1e-3, std::nan("")}) {
    adrc::PlayInverseParameters p{0.1, 700.0};
    p.outer_gap_ref = bad;
    expect_named(p, "outer_gap_ref");
    p = adrc::PlayInverseParameters{0.1, 700.0};
    p.deflection_limit = bad;
    expect_named(p, "deflection_limit");
  }
}

// Design 18's slew-limited crossing (adrc/play_inverse_adrc.hpp): the shift that enters x1r is
// the state s̄ = z10, and ds̄/dt = v·tanh((s − s̄)/(v·Tf)) with v = √(a·d)/2 toward the inverse's
// shift s, by hand from the 10-state form's x1r (s = its x1r − x1r0); with s̄ = s the two forms give
// the same u and the same rates.
adrc::PlayInverseAdrc<double, true> make_slew(double accel, double tf) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.crossing_accel = accel;
  p.crossing_time = tf;
  return adrc::PlayInverseAdrc<double, true>(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
}

adrc::PlayInverseAdrc<double, true>::State slew_state(double p_hat, double sbar) {
  adrc::PlayInverseAdrc<double, true>::State z;
  z << state(p_hat), sbar;
  return z;
}

TEST(PlayInverseDesign18, ShiftFollowsTheInverseNoFasterThanTheCrossingSpeedByHand) {
  const double a = 3.6, tf = 0.01, d = 0.002;
  const auto slew = make_slew(a, tf);
  const auto free = make();
  const double v = std::sqrt(a * d) / 2;  // 0.0424 m/s: d in 2·√(d/a) = 47 ms
  EXPECT_NEAR(slew.crossing_speed(), v, 1e-15);
  const double p_hat = 0.0034;  // inside the band Δx ± d/2 = 4.1 ± 1 mm: the sampled play update keeps it
  const adrc::Measurement<double> y{0.0011, 0.0052};
  const auto z10 = state(p_hat);
  const double x1r0 = unshifted(free, z10, y);
  const double s = free.signals(30.0, z10, y, kRef).x1r - x1r0;  // the inverse's shift (t ≥ gamma_on)
  ASSERT_GT(std::abs(s), 1e-4);
  const double far = s > 0 ? -d / 2 : d / 2;  // the other side: |s − s̄| > d/2 > v·Tf = 0.42 mm
  for (double sbar : {far, s - 1e-5, s, 0.0, -far}) {
    const auto z = slew_state(p_hat, sbar);
    EXPECT_NEAR(slew.signals(30.0, z, y, kRef).x1r, x1r0 + sbar, 1e-15) << sbar;
    const auto e = slew.evaluate(30.0, z, y, kRef);
    const double rate = v * std::tanh((s - sbar) / (v * tf));
    EXPECT_NEAR(e.zdot(10), rate, 1e-12) << sbar;
    EXPECT_LE(std::abs(e.zdot(10)), v);
    if (sbar == far) {
      EXPECT_GT(std::abs(e.zdot(10)), 0.99 * v);  // rate-limited
    }
    // The sampled form: one explicit Euler step of the same rate, the same x1r.
    const auto step = slew.discretize(1e-3).step(30.0, z, y, kRef);
    EXPECT_NEAR(step.next(10), sbar + 1e-3 * rate, 1e-15) << sbar;
    EXPECT_NEAR(slew.discretize(1e-3).signals(30.0, z, y, kRef).x1r, x1r0 + sbar, 1e-15) << sbar;
  }
  // Small differences: a first-order lag of Tf.
  EXPECT_NEAR(slew.evaluate(30.0, slew_state(p_hat, s - 1e-6), y, kRef).zdot(10), 1e-6 / tf, 1e-9);
  // s̄ = s: the 10-state form's u and rates.
  const auto same = slew.evaluate(30.0, slew_state(p_hat, s), y, kRef);
  const auto ref = free.evaluate(30.0, z10, y, kRef);
  EXPECT_NEAR(same.u, ref.u, 1e-12);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(same.zdot(i), ref.zdot(i), 1e-9) << i;
  EXPECT_NEAR(same.zdot(10), 0.0, 1e-12);
  // Before the inverse's time the shift's target is 0: s̄ decays toward it, and it still enters x1r.
  const auto before = slew.evaluate(5.0, slew_state(p_hat, 3e-4), y, kRef);
  EXPECT_NEAR(before.zdot(10), v * std::tanh(-3e-4 / (v * tf)), 1e-12);
  EXPECT_NEAR(slew.signals(5.0, slew_state(p_hat, 3e-4), y, kRef).x1r, x1r0 + 3e-4, 1e-15);
  // cast() keeps the form.
  EXPECT_NEAR(slew.cast<double>().evaluate(30.0, slew_state(p_hat, 0.0), y, kRef).zdot(10),
              slew.evaluate(30.0, slew_state(p_hat, 0.0), y, kRef).zdot(10), 1e-15);
}

// build() must throw adrc::invalid_argument naming `key`.
template <typename Build>
void named(Build&& build, const std::string& key) {
  try {
    build();
    ADD_FAILURE() << key << " accepted";
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(PlayInverseDesign18, EachFormRefusesTheOtherOneAndBadValuesAreNamed) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters on{0.1, 700.0};
  on.crossing_accel = 3.6;
  named([&] { adrc::PlayInverseAdrc<double>(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, on); }, "crossing_accel");
  named([&] { adrc::PlayInverseAdrc<double, true>(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, {0.1, 700.0}); },
        "crossing_accel");
  for (double bad : {-1.0, std::nan("")}) named([&] { make_slew(bad, 0.01); }, "crossing_accel");
  for (double bad : {0.0, -0.01, std::nan("")}) named([&] { make_slew(3.6, bad); }, "crossing_time");
  named([&] { make_slew(3.6, 0.01).discretize(0.02); }, "crossing_time");  // the Euler step would overshoot
  EXPECT_NO_THROW(make_slew(3.6, 0.01).discretize(0.01));
}

TEST(PlayInverse, BadParametersAreNamed) {
  EXPECT_THROW(make(-0.1), adrc::invalid_argument);
  EXPECT_THROW(make(0.0), adrc::invalid_argument);
  EXPECT_THROW(make(0.1, 0.0), adrc::invalid_argument);
  EXPECT_THROW(make(0.1, std::nan("")), adrc::invalid_argument);
  try {
    make(0.1, -3.0);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kappa"), std::string::npos);
  }
  EXPECT_THROW(make().discretize(0.0), adrc::invalid_argument);
  EXPECT_THROW(make(0.1, 700.0, {}, -1.0), adrc::invalid_argument);
  EXPECT_THROW(make(0.1, 700.0, {}, std::nan("")), adrc::invalid_argument);
  EXPECT_THROW(make(0.1, 700.0, {}, 1.0, 0.0), adrc::invalid_argument);
  try {
    make(0.1, 700.0, {}, 1.0, 1.0);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gap_bound"), std::string::npos) << e.what();
  }
}

// The estimate's input q = m2/k2·Γ̂ + b2/k2·x̂4 of the asymmetric nominal plant (m2 = 0.42,
// k2 = 69.5, b2 = 2.13), written out by hand: Γ̂ = z6, x̂4 = z3 in the paper's layout.
double q_of(const adrc::PlayInverseAdrc<double>::State& z) { return 0.42 / 69.5 * z(6) + 2.13 / 69.5 * z(3); }

// A state whose q is `target` [m]: Γ̂ chosen for the fixed x̂4 of state().
adrc::PlayInverseAdrc<double>::State with_q(double target, double gap_state = 0.0) {
  auto z = state(0.0004, gap_state);
  z(6) = (target - 2.13 / 69.5 * z(3)) * 69.5 / 0.42;
  return z;
}

TEST(PlayInverseGap, RateIsTheHandComputedWindowedErrorAndZeroOutsideTheWindow) {
  const double gamma = 2.5, h = adrc_test::asymmetric_nominal().d / 2;
  const auto c = make(0.1, 700.0, {}, gamma);
  const adrc::Measurement<double> y{0.0002, 0.0009};
  for (double ratio : {1.05, 0.97, -1.02, 1.0}) {  // |q|/ĥ inside the ±10 % window (sign of q does not matter)
    const auto z = with_q(ratio * h);
    ASSERT_NEAR(q_of(z), ratio * h, 1e-15);
    const double dev = (std::abs(ratio) - 1.0) * h, s = dev / (0.1 * h);
    EXPECT_NEAR(c.evaluate(5.0, z, y, kRef).zdot(9), gamma * (1.0 - s * s) * dev, 1e-12 * h) << ratio;
  }
  for (double ratio : {1.12, 0.85, 0.0, -1.3})  // outside: no contact, no update
    EXPECT_EQ(c.evaluate(5.0, with_q(ratio * h), y, kRef).zdot(9), 0.0) << ratio;
  // Around a moved estimate ĥ = 1.1·d/2 the window moves with it.
  const double h1 = 1.1 * h, dev = 0.04 * h1, s = 0.4;
  EXPECT_NEAR(c.evaluate(5.0, with_q(1.04 * h1, 0.1 * h), y, kRef).zdot(9), gamma * (1 - s * s) * dev, 1e-12 * h);
  // Off by default: zero rate even in contact.
  EXPECT_EQ(make().evaluate(5.0, with_q(1.05 * h), y, kRef).zdot(9), 0.0);
}

TEST(PlayInverseGap, HeldFromGapUntilInBothFormsAndAnEventForTheIntegrator) {
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0, 1.0, 0.2};
  p.gap_until = 7.5;
  const adrc::PlayInverseAdrc<double> c(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, {}, p);
  const double h = adrc_test::asymmetric_nominal().d / 2;
  const auto z = with_q(1.05 * h, 0.01 * h);
  const adrc::Measurement<double> y{0.0002, 0.0009};
  EXPECT_GT(c.evaluate(7.4, z, y, kRef).zdot(9), 0.0);
  EXPECT_EQ(c.evaluate(7.5, z, y, kRef).zdot(9), 0.0);
  EXPECT_EQ(c.discretize(1e-3).step(9.0, z, y, kRef).next(9), 0.01 * h);  // held
  const auto ev = c.events(0.0, 100.0);
  EXPECT_NE(std::find(ev.begin(), ev.end(), 7.5), ev.end());
  p.gap_until = -1.0;
  EXPECT_THROW(p.validate(), adrc::invalid_argument);
}

TEST(PlayInverseGap, BoundsProjectTheRateAndClampTheSampledStep) {
  const double h = adrc_test::asymmetric_nominal().d / 2, beta = 0.15;
  const auto c = make(0.1, 700.0, {}, 1.0, beta);
  const adrc::Measurement<double> y{0.0002, 0.0009};
  // At the upper bound, a q that asks for more is ignored, one that asks for less is not.
  const double top = beta * h;
  EXPECT_EQ(c.evaluate(5.0, with_q(1.05 * (1 + beta) * h, top), y, kRef).zdot(9), 0.0);
  EXPECT_LT(c.evaluate(5.0, with_q(0.95 * (1 + beta) * h, top), y, kRef).zdot(9), 0.0);
  EXPECT_EQ(c.evaluate(5.0, with_q(0.95 * (1 - beta) * h, -top), y, kRef).zdot(9), 0.0);
  // A state beyond the bound is read as the bound.
  EXPECT_DOUBLE_EQ(c.half_gap_hat(state(0.0, 5 * h)), (1 + beta) * h);
  // Sampled: one Euler step of the rate, then the clamp.
  const double ts = 1e-3;
  const auto z = with_q(1.05 * h, 0.02 * h);
  const double rate = c.evaluate(5.0, z, y, kRef).zdot(9);
  ASSERT_GT(rate, 0.0);
  EXPECT_NEAR(c.discretize(ts).step(5.0, z, y, kRef).next(9), 0.02 * h + ts * rate, 1e-18);
  EXPECT_DOUBLE_EQ(c.discretize(1e6).step(5.0, z, y, kRef).next(9), top);  // a huge step is clamped
}

TEST(PlayInverseGap, EstimateScalesTheInverseAndThePlayModel) {
  const double d = adrc_test::asymmetric_nominal().d, h = d / 2, w = d / 10, scale = 1.13;
  const auto c = make(0.1, 700.0, {}, 1.0);
  const auto z = state(0.0003, (scale - 1.0) * h);
  const adrc::Measurement<double> y{0.0009, 0.0031};
  const double x1r0 = unshifted(c, z, y);
  EXPECT_NEAR(c.signals(30.0, z, y, kRef).x1r, x1r0 + scale * h * std::tanh((x1r0 - y.y2 + z(8)) / w), 1e-15);
  EXPECT_NEAR(c.signals(30.0, z, y, kRef).values[7], scale * d, 1e-18);  // recorded d̂
  // The sampled play operator has width 2·ĥ: Δx = p + 1.1·h is inside it, so p̂ holds.
  const adrc::Measurement<double> y2{0.0, 0.0003 + 1.1 * h};
  EXPECT_DOUBLE_EQ(c.discretize(1e-4).step(30.0, z, y2, kRef).next(8), 0.0003);
  // With the nominal width it would have moved.
  EXPECT_NE(make().discretize(1e-4).step(30.0, state(0.0003), y2, kRef).next(8), 0.0003);
  // Continuous: the relaxation uses the estimated band.
  EXPECT_EQ(c.evaluate(30.0, z, y2, kRef).zdot(8), 0.0);
}

TEST(PlayInverseGap, ModelGapScaleIsTheSameControllerToldAWiderGap) {
  // σ·d in the controller's model must be what a controller whose nominal d is σ·d does: the
  // inverse, the play model (both forms) and the estimate's centre; the rest of the model alike.
  const double sigma = 1.13;
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0, 1.0};
  p.gap_scale = sigma;
  const adrc::PlayInverseAdrc<double> scaled(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, {}, p);
  adrc::PlantParameters<double> wide = cfg.nominal;
  wide.d = sigma * cfg.nominal.d;
  const adrc::PlayInverseAdrc<double> told(wide, cfg.gains, cfg.observer, cfg.filter, cfg.phi, {},
                                           adrc::PlayInverseParameters{0.1, 700.0, 1.0});
  const double h = sigma * cfg.nominal.d / 2;
  for (double x3 : {-0.004, 0.0003, 0.0003 + 1.05 * h, 0.002}) {
    const auto z = with_q(1.04 * h, 0.01 * h);
    const adrc::Measurement<double> y{0.0011, x3};
    const auto a = scaled.evaluate(30.0, z, y, kRef), b = told.evaluate(30.0, z, y, kRef);
    EXPECT_NEAR(a.u, b.u, 1e-9 * std::abs(b.u)) << x3;
    for (int i = 0; i < 10; ++i) EXPECT_NEAR(a.zdot(i), b.zdot(i), 1e-9 * std::abs(b.zdot(i)) + 1e-15) << i;
    const auto sa = scaled.discretize(1e-4).step(30.0, z, y, kRef), sb = told.discretize(1e-4).step(30.0, z, y, kRef);
    for (int i = 0; i < 10; ++i) EXPECT_NEAR(sa.next(i), sb.next(i), 1e-9 * std::abs(sb.next(i)) + 1e-18) << i;
  }
  EXPECT_DOUBLE_EQ(scaled.half_gap_hat(state(0.0)), h);  // the estimate starts at σ·d/2
  p.gap_scale = 0.0;
  EXPECT_THROW(p.validate(), adrc::invalid_argument);
}

TEST(PlayInverseGap, SampledEstimateConvergesToAConstantContactSignal) {
  // A contact cluster at |q| = 1.08·d/2 (inside the window of the start): the Euler iteration
  // of dĥ/dt = γ·ω·(|q| − ĥ) must converge to it, and the recorded d̂ to 1.08·d.
  const double d = adrc_test::asymmetric_nominal().d, h = d / 2, ts = 1e-3;
  const auto c = make(0.1, 700.0, {}, 4.0);
  const auto disc = c.discretize(ts);
  const adrc::Measurement<double> y{0.0002, 0.0009};
  auto z = with_q(1.08 * h);
  for (int k = 0; k < 20000; ++k) {  // 20 s at γ = 4 1/s
    const double g = disc.step(5.0, z, y, kRef).next(9);
    z = with_q(1.08 * h, g);  // hold q fixed, keep the estimate
  }
  EXPECT_NEAR(c.half_gap_hat(z), 1.08 * h, 1e-6 * h);
}

// The deflection-filter gap estimate (adrc/play_inverse_adrc.hpp, GapFilter form, 15 states after
// design 18's 11): q_f = ψ + m2/k2·χ̈ + b2/k2·χ̇ with χ̈ = a²·(x3 − χ) − 2a·χ̇, the rise-only
// envelope dĥ/dt = γ·max(0, |q_f| − ĥ) from ĥ(0) = (1 − β)·σ·d/2 to the cap (1 + β)·σ·d/2, and the
// filters' exact step, all by hand on the asymmetric nominal plant (m2 = 0.42, k2 = 69.5,
// b2 = 2.13, d = 2 mm); then a synthetic play contact whose gap the estimate must find from below.
using GapFilterForm = adrc::PlayInverseAdrc<double, true, true>;

adrc::PlayInverseParameters gap_filter_parameters(double a = 37.0, double gamma = 1.7, double beta = 0.1) {
  adrc::PlayInverseParameters p{0.1, 700.0, gamma, beta};
  p.crossing_accel = 3.6;
  p.gap_filter = a;
  return p;
}

GapFilterForm make_gap_filter(const adrc::PlayInverseParameters& p = gap_filter_parameters()) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  return GapFilterForm(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
}

GapFilterForm::State gap_filter_state(double gap_state, double chi, double chi_dot, double psi, double psi_dot) {
  GapFilterForm::State z;
  z << state(0.0004, gap_state), 1e-4, chi, chi_dot, psi, psi_dot;
  return z;
}

TEST(PlayInverseGapFilter, RatesAndTheFilteredOffsetAreTheHandComputedOnes) {
  const double a = 37.0, gamma = 1.7, h = adrc_test::asymmetric_nominal().d / 2;
  const auto c = make_gap_filter();
  static_assert(GapFilterForm::kStates == 15 && GapFilterForm::kFilter == 11);
  EXPECT_DOUBLE_EQ(c.half_gap_hat(gap_filter_state(0.0, 0, 0, 0, 0)), 0.9 * h);  // starts at (1 − β)·d/2
  const adrc::Measurement<double> y{0.0011, 0.0047};
  const double chi = 0.0046, chi_dot = 0.012, psi = 0.00317, psi_dot = -0.003;  // q_f ≈ −d/2
  const double chi_dd = a * a * (y.y2 - chi) - 2 * a * chi_dot;
  const double qf = psi + 0.42 / 69.5 * chi_dd + 2.13 / 69.5 * chi_dot;
  for (double gap_state : {0.0, 0.05 * h}) {
    const auto z = gap_filter_state(gap_state, chi, chi_dot, psi, psi_dot);
    EXPECT_NEAR(c.filtered_offset(z, y), qf, 1e-15);
    const auto e = c.evaluate(5.0, z, y, kRef);
    EXPECT_NEAR(e.zdot(11), chi_dot, 1e-15);
    EXPECT_NEAR(e.zdot(12), chi_dd, 1e-12);
    EXPECT_NEAR(e.zdot(13), psi_dot, 1e-15);
    EXPECT_NEAR(e.zdot(14), a * a * (y.y2 - y.y1 - psi) - 2 * a * psi_dot, 1e-12);
    const double hh = 0.9 * h + gap_state;
    EXPECT_NEAR(e.zdot(9), gamma * std::max(0.0, std::abs(qf) - hh), 1e-15) << gap_state;
    // The log records what the envelope reads: q_f and p_f = ψ − q_f, after the 8 common signals,
    // in the continuous form and in the sampled one (its signals at z_k, y_k).
    const auto names = GapFilterForm::signal_names();
    ASSERT_EQ(names.size(), 10u);
    EXPECT_EQ(names[8], "gap_offset_filtered [m]");
    EXPECT_EQ(names[9], "gap_force_deflection_filtered [m]");
    for (const auto& sig : {c.signals(5.0, z, y, kRef), c.discretize(1e-4).signals(5.0, z, y, kRef)}) {
      EXPECT_NEAR(sig.values[7], 2 * hh, 1e-15);
      EXPECT_NEAR(sig.values[8], qf, 1e-15);
      EXPECT_NEAR(sig.values[9], psi - qf, 1e-15);
    }
  }
  static_assert(adrc::PlayInverseAdrc<double, true>::kSignals == 8);  // the other forms' logs are unchanged
  ASSERT_GT(std::abs(qf), 0.95 * h);  // the state above asks for a rise ...
  ASSERT_LT(std::abs(qf), 1.1 * h);
  EXPECT_GT(c.evaluate(5.0, gap_filter_state(0.0, chi, chi_dot, psi, psi_dot), y, kRef).zdot(9), 0.0);
  // ... which it never does below |q_f| (rise only), nor at the cap 2β·d/2 above the start.
  EXPECT_EQ(c.evaluate(5.0, gap_filter_state(std::abs(qf) - 0.9 * h + 1e-6, chi, chi_dot, psi, psi_dot), y, kRef).zdot(9), 0.0);
  EXPECT_EQ(c.evaluate(5.0, gap_filter_state(0.2 * h, chi, chi_dot, psi, psi_dot), y, kRef).zdot(9), 0.0);
  // The first 11 rates and u are the slew form's at the same ĥ: the filter only feeds the estimate.
  adrc::PlayInverseParameters slew_p = gap_filter_parameters();
  slew_p.gap_filter = 0.0;
  slew_p.gap_rate = 0.0;
  slew_p.gap_bound = 0.2;
  const adrc::ClosedLoopConfig<double> cfg = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  const adrc::PlayInverseAdrc<double, true> slew(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, {}, slew_p);
  adrc::PlayInverseAdrc<double, true>::State z11 = gap_filter_state(0.0, chi, chi_dot, psi, psi_dot).head<11>();
  z11(9) = -0.1 * h;  // the same half gap 0.9·d/2 in the slew form's centred estimate
  const auto e = c.evaluate(30.0, gap_filter_state(0.0, chi, chi_dot, psi, psi_dot), y, kRef);
  const auto es = slew.evaluate(30.0, z11, y, kRef);
  EXPECT_NEAR(e.u, es.u, 1e-12);
  for (int i = 0; i < 11; ++i) {
    if (i != 9) {
      EXPECT_NEAR(e.zdot(i), es.zdot(i), 1e-9) << i;
    }
  }
}

TEST(PlayInverseGapFilter, TheForceGateWeightsTheRiseByTheFilteredForceDeflection) {
  // gap_gate κg: dĥ/dt = γ·max(0, |q_f| − ĥ)·max(0, 1 − (p_f/(κg·ĥ))²), p_f = ψ − q_f, by hand.
  const double a = 37.0, gamma = 1.7, h = adrc_test::asymmetric_nominal().d / 2;
  const adrc::Measurement<double> y{0.0011, 0.0047};
  const double chi = 0.0046, chi_dot = 0.012, psi = 0.00317, psi_dot = -0.003;
  const double qf = psi + 0.42 / 69.5 * (a * a * (y.y2 - chi) - 2 * a * chi_dot) + 2.13 / 69.5 * chi_dot;
  const double hh = 0.9 * h, pf = psi - qf, ungated = gamma * (std::abs(qf) - hh);
  ASSERT_GT(ungated, 0.0);
  ASSERT_GT(std::abs(pf) / hh, 3.0);  // so that κg = 9 weights it and κg = 3 shuts it
  const auto z = gap_filter_state(0.0, chi, chi_dot, psi, psi_dot);
  for (double gate : {9.0, 20.0, 3.0}) {
    adrc::PlayInverseParameters p = gap_filter_parameters();
    p.gap_gate = gate;
    const double g = pf / (gate * hh);
    EXPECT_NEAR(make_gap_filter(p).evaluate(5.0, z, y, kRef).zdot(9), ungated * std::max(0.0, 1.0 - g * g), 1e-15) << gate;
  }
  adrc::PlayInverseParameters p = gap_filter_parameters();
  p.gap_gate = 3.0;
  EXPECT_EQ(make_gap_filter(p).evaluate(5.0, z, y, kRef).zdot(9), 0.0);  // |p_f| > κg·ĥ: no rise
  p.gap_gate = 0.0;
  EXPECT_NEAR(make_gap_filter(p).evaluate(5.0, z, y, kRef).zdot(9), ungated, 1e-15);  // 0 = off
  // gap_gate_split: the inertial and damping parts of p_f, m2/k2·χ̈ and b2/k2·χ̇, in quadrature.
  const double inertial = 0.42 / 69.5 * (a * a * (y.y2 - chi) - 2 * a * chi_dot), damping = 2.13 / 69.5 * chi_dot;
  ASSERT_NEAR(pf, -(inertial + damping), 1e-15);
  for (double gate : {9.0, 20.0, 3.0}) {
    adrc::PlayInverseParameters sp = gap_filter_parameters();
    sp.gap_gate = gate;
    sp.gap_gate_split = true;
    const double g2 = (inertial * inertial + damping * damping) / (gate * hh * gate * hh);
    const auto c = make_gap_filter(sp);
    EXPECT_NEAR(c.evaluate(5.0, z, y, kRef).zdot(9), ungated * std::max(0.0, 1.0 - g2), 1e-15) << gate;
    const double next = c.discretize(1e-4).step(5.0, z, y, kRef).next(9);  // the same weight, one Euler step
    EXPECT_NEAR(next, 1e-4 * ungated * std::max(0.0, 1.0 - g2), 1e-18) << gate;
  }
  // The parts differ from their sum here, so the two gates weigh the same sample differently.
  ASSERT_GT(std::abs(std::hypot(inertial, damping) - std::abs(pf)), 0.05 * std::abs(pf));
}

TEST(PlayInverseGapFilter, SampledFilterStepIsTheExactSolutionForAHeldInput) {
  // χ̈ = a²·(u − χ) − 2a·χ̇ with u held: χ(t) = u + (χ0 − u + (χ̇0 + a·(χ0 − u))·t)·e^(−a·t).
  const double a = 37.0, ts = 2.5e-3;  // a·ts = 0.09: an Euler step would be 0.4 % off here
  const auto c = make_gap_filter();
  const adrc::Measurement<double> y{0.0011, 0.0047};
  const double chi0 = 0.0031, v0 = 0.02, psi0 = 0.0041, w0 = -0.01;
  const auto n = c.discretize(ts).step(5.0, gap_filter_state(0.0, chi0, v0, psi0, w0), y, kRef).next;
  auto exact = [&](double x0, double v, double u) {
    const double E = std::exp(-a * ts), c1 = x0 - u, c2 = v + a * c1;
    return std::pair<double, double>{u + (c1 + c2 * ts) * E, (c2 - a * (c1 + c2 * ts)) * E};
  };
  const auto [x3f, v3f] = exact(chi0, v0, y.y2);
  const auto [dxf, vdf] = exact(psi0, w0, y.y2 - y.y1);
  EXPECT_NEAR(n(11), x3f, 1e-15);
  EXPECT_NEAR(n(12), v3f, 1e-13);
  EXPECT_NEAR(n(13), dxf, 1e-15);
  EXPECT_NEAR(n(14), vdf, 1e-13);
}

TEST(PlayInverseGapFilter, FindsASyntheticPlayContactsGapFromBelowAndStopsAtItsCap) {
  // m2's motion x3 = A·sin(ωt) driven through spring 2 in contact, switching side every half
  // period: Δx − p = ±h_true with p = −(m2·ẍ3 + b2·ẋ3)/k2 (the nominal plant, so q is exact).
  // F's impulse response a²·t·e^(−a·t) is positive, so |F[q]| ≤ h_true: the estimate rises to
  // h_true and not above it, up to what sampling adds. The sampled form filters the staircase of
  // x3, which s²·F passes with gain a², so q_f is off by at most m2/k2·a²·max|ẋ3|·ts/2 (3.9e-6 m
  // here, 0.4 % of h_true).
  const double h = adrc_test::asymmetric_nominal().d / 2, ts = 1e-4, A = 0.004, w = 1.3;
  auto run = [&](double ratio, const adrc::PlayInverseParameters& p = gap_filter_parameters(50.0, 1.0, 0.1)) {
    const auto c = make_gap_filter(p);
    const auto disc = c.discretize(ts);
    auto z = gap_filter_state(0.0, 0, 0, 0, 0);
    double highest = 0.0;
    for (int k = 0; k < 150000; ++k) {  // 15 s
      const double t = k * ts, x3 = A * std::sin(w * t), v3 = A * w * std::cos(w * t), a3 = -w * w * x3;
      const double p = -(0.42 * a3 + 2.13 * v3) / 69.5, side = std::cos(w * t) >= 0 ? 1.0 : -1.0;
      const adrc::Measurement<double> y{x3 - (p + side * ratio * h), x3};
      z = disc.step(5.0, z, y, kRef).next;
      highest = std::max(highest, c.half_gap_hat(z));
    }
    return std::pair<double, double>{c.half_gap_hat(z), highest};
  };
  const double staircase = 0.42 / 69.5 * 50.0 * 50.0 * A * w * ts / 2;
  const auto [wide, wide_max] = run(1.06);
  EXPECT_NEAR(wide, 1.06 * h, staircase);
  EXPECT_LE(wide_max, 1.06 * h + staircase);
  EXPECT_GT(wide, 1.05 * h);                       // from 0.9·h: it did rise
  EXPECT_NEAR(run(1.3).first, 1.1 * h, 1e-12);     // the cap (1 + β)·d/2
  EXPECT_NEAR(run(0.8).first, 0.9 * h, staircase);  // rise only: it stays at its start
  // A model gap σ·d below the nominal one moves start and cap to (1 ∓ β)·σ·d/2, so the 6 % wider
  // gap is out of reach (0.99·h); gap_bound_nominal puts them back at (1 ∓ β)·d/2.
  adrc::PlayInverseParameters scaled = gap_filter_parameters(50.0, 1.0, 0.1);
  scaled.gap_scale = 0.9;
  EXPECT_NEAR(run(1.06, scaled).first, 1.1 * 0.9 * h, 1e-12);
  EXPECT_NEAR(run(0.5, scaled).first, 0.9 * 0.9 * h, 1e-12);
  scaled.gap_bound_nominal = true;
  EXPECT_NEAR(run(1.06, scaled).first, 1.06 * h, staircase);
  EXPECT_NEAR(run(0.5, scaled).first, 0.9 * h, 1e-12);
  EXPECT_NEAR(run(1.3, scaled).first, 1.1 * h, 1e-12);
}

TEST(PlayInverseGapFilter, FormsAndOptionsRefuseEachOtherByName) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  const adrc::PlayInverseParameters on = gap_filter_parameters();
  named([&] { adrc::PlayInverseAdrc<double, true>(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, on); }, "gap_filter");
  adrc::PlayInverseParameters off = on;
  off.gap_filter = 0.0;
  named([&] { make_gap_filter(off); }, "gap_filter");
  adrc::PlayInverseParameters no_rate = on;
  no_rate.gap_rate = 0.0;
  named([&] { make_gap_filter(no_rate); }, "gap_filter");
  for (double bad : {-1.0, std::nan("")}) {
    adrc::PlayInverseParameters b = on;
    b.gap_filter = bad;
    named([&] { make_gap_filter(b); }, "gap_filter");
  }
  adrc::PlayInverseParameters residual = on;  // it does not read Γ̂, so the Γ residual may run with it
  residual.gamma_residual = true;
  residual.residual_filter_ratio = 0.3;
  EXPECT_NO_THROW(make_gap_filter(residual));
  residual.gap_filter = 0.0;
  named([&] { residual.validate(); }, "gap_rate");
  for (double bad : {-0.1, std::nan("")}) {  // the force gate: >= 0, and only with the filter
    adrc::PlayInverseParameters b = on;
    b.gap_gate = bad;
    named([&] { make_gap_filter(b); }, "gap_gate");
  }
  adrc::PlayInverseParameters gate_alone = off;
  gate_alone.gap_gate = 0.1;
  named([&] { gate_alone.validate(); }, "gap_gate");
  adrc::PlayInverseParameters split_alone = on;  // the split needs the gate
  split_alone.gap_gate_split = true;
  named([&] { split_alone.validate(); }, "gap_gate_split");
  adrc::PlayInverseParameters nominal_alone = off;
  nominal_alone.gap_bound_nominal = true;
  named([&] { nominal_alone.validate(); }, "gap_bound_nominal");
}

}  // namespace

// An option that acts only at a reference at rest with the inverse on: `with` equals `without`
// while the reference moves (kRef) and before the inverse's time (t = 5 s), in both forms.
template <typename Controller>
void expect_off_while_moving_and_before_the_inverse(const Controller& with, const Controller& without,
                                                    const typename Controller::State& z, const adrc::Measurement<double>& y,
                                                    const adrc::ReferenceSample<double>& at_rest) {
  EXPECT_EQ(with.evaluate(30.0, z, y, kRef).u, without.evaluate(30.0, z, y, kRef).u);
  EXPECT_EQ(with.evaluate(5.0, z, y, at_rest).u, without.evaluate(5.0, z, y, at_rest).u);
  EXPECT_EQ(with.discretize(1e-4).step(5.0, z, y, at_rest).u, without.discretize(1e-4).step(5.0, z, y, at_rest).u);
}

// Design 25's hold at rest (adrc/play_inverse_adrc.hpp, rest_hold): while ṙ = r̈ = 0 and the
// inverse is on, the demand beyond p̂ is scaled by g(E), E = y2 + m2/b2·x̂4 − r, g = 0 within h,
// 1 beyond 2h, 3s² − 2s³ between; written out by hand on the asymmetric nominal plant
// (m2 = 0.42, b2 = 2.13; x̂4 = z3 = 5e-3 m/s in state()).
TEST(PlayInverseDesign25, HoldGatesTheDemandByTheHandComputedSmoothstepOfThePredictedRestError) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  const adrc::PlayInverseAdrc<double> free(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  const double h = 3e-5;
  p.rest_hold = h;
  const adrc::PlayInverseAdrc<double> hold(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  const double d = 0.002, w = d / 10, p_hat = 0.0004, y1 = 0.0011;
  const auto z = state(p_hat);
  const adrc::ReferenceSample<double> at_rest{0.006, 0.0, 0.0};
  const double coast = 0.42 / 2.13 * 5e-3;  // m2/b2·x̂4 [m]
  // E over h → the gate by hand: 0 inside h, 0.5 at 1.5h (s = 0.5), 0.84375 at 1.75h, 1 beyond 2h.
  const std::pair<double, double> cases[] = {{0.0, 0.0}, {0.6, 0.0}, {-1.0, 0.0}, {1.5, 0.5}, {-1.5, 0.5},
                                             {1.75, 0.84375}, {2.0, 1.0}, {-3.0, 1.0}};
  for (const auto& [e_over_h, g] : cases) {
    const double y2 = at_rest.r + e_over_h * h - coast;
    const adrc::Measurement<double> y{y1, y2};
    const double x1r0 = free.paper().cascade().virtual_reference(at_rest, y2 - at_rest.r, z(3), 0.0);
    // The continuous form reads p̂ = z8; the sampled one first applies the exact operator to
    // this sample's Δx (SampledFormAppliesTheExactOperatorThenEuler).
    const double p_sampled = std::clamp(p_hat, y2 - y1 - d / 2, y2 - y1 + d / 2);
    const auto expected = [&](double ph) {
      const double centre = y2 - ph;
      const double gated = centre + g * (x1r0 - centre);
      return gated + d / 2 * std::tanh((gated - y2 + ph) / w);
    };
    EXPECT_NEAR(hold.signals(30.0, z, y, at_rest).x1r, expected(p_hat), 1e-15) << e_over_h;
    EXPECT_NEAR(hold.discretize(1e-4).signals(30.0, z, y, at_rest).x1r, expected(p_sampled), 1e-15) << e_over_h;
    if (g == 0.0) {  // m1 to the middle of the play model's gap
      EXPECT_NEAR(hold.signals(30.0, z, y, at_rest).x1r, y2 - p_hat, 1e-15);
      EXPECT_NEAR(hold.discretize(1e-4).signals(30.0, z, y, at_rest).x1r, y2 - p_sampled, 1e-15);
    }
    if (g == 1.0) {
      EXPECT_EQ(hold.evaluate(30.0, z, y, at_rest).u, free.evaluate(30.0, z, y, at_rest).u);
    } else {
      EXPECT_NE(hold.evaluate(30.0, z, y, at_rest).u, free.evaluate(30.0, z, y, at_rest).u);
    }
    expect_off_while_moving_and_before_the_inverse(hold, free, z, y, at_rest);
  }
  // Continuous in E: at the band edges the gate is continuous (C¹ smoothstep).
  const auto x1r_at = [&](double e) {
    return hold.signals(30.0, z, {y1, at_rest.r + e - coast}, at_rest).x1r;
  };
  for (double edge : {h, 2 * h}) EXPECT_NEAR(x1r_at(edge - 1e-12), x1r_at(edge + 1e-12), 1e-9) << edge;
  for (double bad : {-1e-5, std::nan("")}) {
    adrc::PlayInverseParameters q{0.1, 700.0};
    q.rest_hold = bad;
    try {
      adrc::PlayInverseAdrc<double>(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, q);
      FAIL() << bad;
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("rest_hold"), std::string::npos) << e.what();
    }
  }
}

// Design 26's rest-point law (adrc/play_inverse_adrc.hpp, rest_point): at rest with the inverse
// on, (35)'s deflection demand is b2/k2·kd1·(e1 + m2/b2·ẽ2), written here without kp1 at all
// (asymmetric nominal m2 = 0.42, k2 = 69.5, b2 = 2.13; kd1 = 4.3), so kp1 = (b2·kd1 − k2)/m2.
TEST(PlayInverseDesign26, RestPointDemandIsProportionalToThePredictedRestError) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  adrc::PlayInverseParameters p{0.1, 700.0};
  const adrc::PlayInverseAdrc<double> free(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  p.rest_point = true;
  const adrc::PlayInverseAdrc<double> rest(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  EXPECT_NEAR(rest.paper().cascade().rest_point_kp1(), (2.13 * 4.3 - 69.5) / 0.42, 1e-12);
  const double d = 0.002, w = d / 10, p_hat = -0.0003, y1 = 0.0011;
  const auto z = state(p_hat);
  const adrc::ReferenceSample<double> at_rest{0.006, 0.0, 0.0};
  for (double y2 : {0.0052, 0.006, 0.0071}) {
    const adrc::Measurement<double> y{y1, y2};
    const double E = (y2 - at_rest.r) + 0.42 / 2.13 * z(3);  // predicted rest error [m]
    const double x1r0 = y2 - 2.13 / 69.5 * 4.3 * E;           // x3 − δ*, δ* = b2/k2·kd1·E
    const double p_sampled = std::clamp(p_hat, y2 - y1 - d / 2, y2 - y1 + d / 2);  // as above
    EXPECT_NEAR(rest.signals(30.0, z, y, at_rest).x1r, x1r0 + d / 2 * std::tanh((x1r0 - y2 + p_hat) / w), 1e-15) << y2;
    EXPECT_NEAR(rest.discretize(1e-4).signals(30.0, z, y, at_rest).x1r,
                x1r0 + d / 2 * std::tanh((x1r0 - y2 + p_sampled) / w), 1e-15) << y2;
    if (y2 != at_rest.r) {  // kp1 multiplies e1, so at e1 = 0 the two laws agree
      EXPECT_NE(rest.evaluate(30.0, z, y, at_rest).u, free.evaluate(30.0, z, y, at_rest).u);
    } else {
      EXPECT_DOUBLE_EQ(rest.evaluate(30.0, z, y, at_rest).u, free.evaluate(30.0, z, y, at_rest).u);
    }
    expect_off_while_moving_and_before_the_inverse(rest, free, z, y, at_rest);
  }
}

// Design 27's side hysteresis (adrc/play_inverse_adrc.hpp, side_hysteresis): at rest the shift's
// target is ĥ·tanh((x1r0 − x3 + p̂ + θ·s̄/ĥ)/w), θ = (θ/w)·w, by hand through the slew-limited
// shift's rate v·tanh((s − s̄)/(v·Tf)) (ĥ = d/2: no gap estimate, σ = 1).
TEST(PlayInverseDesign27, SideHysteresisFeedsTheShiftBackIntoTheInversesArgumentAtRest) {
  const adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  const double a = 3.6, tf = 0.01, d = 0.002, w = d / 10, ratio = 4.0;
  adrc::PlayInverseParameters p{0.1, 700.0};
  p.crossing_accel = a;
  p.crossing_time = tf;
  const adrc::PlayInverseAdrc<double, true> plain(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  p.side_hysteresis = ratio;
  const adrc::PlayInverseAdrc<double, true> held(c.nominal, c.gains, c.observer, c.filter, c.phi, {}, p);
  const double v = std::sqrt(a * d) / 2;
  const adrc::ReferenceSample<double> at_rest{0.006, 0.0, 0.0};
  // p̂ chosen so that the inverse's argument without the feedback is 0.3·w, where the feedback
  // decides the side (x1r0 reads x3 and x̂4, not p̂ or x1), and x1 so that Δx = p̂: the middle of
  // the band, which the sampled form's play update keeps.
  const double x3 = 0.0052;
  const double x1r0 = held.paper().cascade().virtual_reference(at_rest, x3 - at_rest.r, state(0.0)(3), 0.0);
  const double p_hat = x3 - x1r0 + 0.3 * w;
  const adrc::Measurement<double> y{x3 - p_hat, x3};
  for (double sbar : {-d / 2, -3e-4, 0.0, 6e-4, d / 2}) {
    const auto z = slew_state(p_hat, sbar);
    const double s = d / 2 * std::tanh((x1r0 - y.y2 + p_hat + ratio * w * sbar / (d / 2)) / w);
    const double rate = v * std::tanh((s - sbar) / (v * tf));
    EXPECT_NEAR(held.evaluate(30.0, z, y, at_rest).zdot(10), rate, 1e-12) << sbar;
    EXPECT_NEAR(held.discretize(1e-3).step(30.0, z, y, at_rest).next(10), sbar + 1e-3 * rate, 1e-15) << sbar;
    if (sbar == -d / 2) {
      EXPECT_LT(s, -0.9 * d / 2);  // the held side wins over the argument's +0.3·w
    }
    EXPECT_NEAR(held.signals(30.0, z, y, at_rest).x1r, x1r0 + sbar, 1e-15);  // x1r carries s̄, as before
    // While the reference moves the feedback is off: the slew-limited form without it.
    EXPECT_EQ(held.evaluate(30.0, z, y, kRef).zdot(10), plain.evaluate(30.0, z, y, kRef).zdot(10));
    expect_off_while_moving_and_before_the_inverse(held, plain, z, y, at_rest);
    if (sbar == 0.0) {
      EXPECT_EQ(held.evaluate(30.0, z, y, at_rest).zdot(10), plain.evaluate(30.0, z, y, at_rest).zdot(10));
    } else {
      EXPECT_NE(held.evaluate(30.0, z, y, at_rest).zdot(10), plain.evaluate(30.0, z, y, at_rest).zdot(10));
    }
  }
  // The Schmitt trigger: at a zero argument (x1r0 = x3 − p̂) and s̄ = ±d/2 the target stays on
  // s̄'s side, short of it by d/2·(1 − tanh(θ/w)).
  for (double side : {-1.0, 1.0}) {
    const double sbar = side * d / 2;
    const double target = side * d / 2 * std::tanh(ratio);
    EXPECT_NEAR(d / 2 * std::tanh(ratio * w * sbar / (d / 2) / w), target, 1e-18);
    EXPECT_GT(side * target, 0.99 * d / 2);
  }
  named([&] {
    adrc::PlayInverseParameters q{0.1, 700.0};
    q.side_hysteresis = 4.0;  // the 10-state form has no s̄ to feed back
    q.validate();
  }, "side_hysteresis");
  for (double bad : {-1.0, std::nan("")}) {
    named([&] {
      adrc::PlayInverseParameters q{0.1, 700.0};
      q.crossing_accel = a;
      q.side_hysteresis = bad;
      q.validate();
    }, "side_hysteresis");
  }
}
