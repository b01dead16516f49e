// The improved design (docs/improved.md): the paper's cascade with the hysteresis-aware
// backlash inverse (adrc/play_inverse_adrc.hpp) and super-twisting observers at the one setting
// of all 8 runs (adrc::sim::kImprovedSetting), full 60 s runs at the reproduction's solver
// settings. Each run is simulated once and checked for both of the following.
//
// Regression: every phase's max|e1| against the values stored below, produced by this code
// (`adrc-sim` on the `<run>_improved` scenarios; the same values as the tuning round's best
// point's runs/). Tolerances from a measured sensitivity, not chosen to pass: perturbing kp1 by
// ±1e-9, ±2e-9 (relative) at the stored setting (measured 2026-12-22, fourteenth session, at the
// setting of "Issue 11's goals as one objective") moves the CVODE bands by ≤ 0.06 %, except
// fig11's uncompensated one (0.28 %), and the experiment emulations' uncompensated bands by
// ≤ 0.03 % and their compensated ones by up to 2.8 % (fig11_exp's last phase; at the goal-round
// setting before it 29 %, and 42 % at the spring-model setting before that; play-operator
// truth, 6e6 samples: the compensated loop is sensitive at the rounding level). Hence 1 % on
// the simulations (10 % on fig11, whose uncompensated band moved by 4 % over five equally valid
// solver variants at an earlier setting, tests/regression_test.cpp), 5 % on the emulations'
// uncompensated phase and 10 % on their compensated ones.
//
// Properties on the d = 0.01 m runs (independent of the values stored below): the inverse stage
// lowers the band from no compensation, at least 4× where the gap's hysteresis or the tracking
// motion matters (fig09, fig12_exp, fig13_exp; measured 6.1×, 8.0×, 8.0× at the stored setting;
// 7.4×, 7.3×, 8.0× at the goal-round setting before it), and lowers it on fig13 (asserted
// ratio < 0.9; measured 0.45, and 0.69 at the setting before); and on all four the improved design's
// compensated bands are below half the paper's controller's in the same phases — the Γ̃ stage
// that raised the error (docs/limit_cycle.md). The paper's bands are the reproduction's, as
// stored by tests/regression_test.cpp (simulations) and measured by the same code for the
// emulations (build/reproduce/summary/<run>.json); they are not recomputed here (CI time).
#include <gtest/gtest.h>

#include "run_param_name.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "adrc/sim/improved.hpp"
#include "adrc/sim/scenario.hpp"

namespace {

using adrc::sim::paper_run;

struct Stored {
  const char* run;
  double e1[3];     ///< improved design, phases none / inverse / inverse+Ψ̃ [m]
  double paper[3];  ///< the paper's controller, phases none / Γ̃ / Γ̃+Ψ̃ [m]; 0 = not used (d = 0.001)
};

const Stored kStored[] = {
    {"fig08_tracking_d0.001", {2.00821e-04, 8.21758e-05, 8.25540e-05}, {0, 0, 0}},
    {"fig09_tracking_d0.01", {1.60607e-03, 2.63568e-04, 2.65840e-04}, {2.54027e-3, 3.48720e-3, 2.90695e-3}},
    {"fig11_regulation_d0.001", {2.62598e-05, 2.71588e-05, 2.87591e-05}, {0, 0, 0}},
    {"fig13_regulation_d0.01", {5.86366e-04, 2.63734e-04, 2.72578e-04}, {1.02826e-3, 3.45353e-3, 2.86897e-3}},
    {"fig10_tracking_d0.001_exp", {3.74895e-04, 7.09058e-05, 6.95456e-05}, {0, 0, 0}},
    {"fig11_regulation_d0.001_exp", {3.49430e-04, 4.99550e-05, 5.05165e-05}, {0, 0, 0}},
    {"fig12_tracking_d0.01_exp", {3.55947e-03, 4.44900e-04, 4.53654e-04}, {5.44243e-3, 2.90665e-3, 2.51150e-3}},
    {"fig13_regulation_d0.01_exp", {3.54776e-03, 4.41988e-04, 4.42402e-04}, {5.42271e-3, 2.90929e-3, 2.50946e-3}},
};

class Improved : public ::testing::TestWithParam<Stored> {};

TEST_P(Improved, PhaseBandsAndTheCompensationStage) {
  const Stored& s = GetParam();
  const auto& meta = paper_run(s.run);
  adrc::sim::RunOutput out;
  out.keep_rows = false;
  const auto res = adrc::sim::run_improved(meta, out);
  EXPECT_EQ(res.run.name, std::string(s.run) + "_improved");
  EXPECT_EQ(res.controller.kind, adrc::sim::ControllerKind::PlayInverse);
  EXPECT_GT(res.config.observer.lambda_x, 0.0);  // super-twisting observers
  ASSERT_EQ(res.phases.size(), 3u);
  const std::string name = s.run;
  for (int k = 0; k < 3; ++k) {
    double tol = 0.01;
    if (meta.experiment) tol = k > 0 ? 0.10 : 0.05;
    // fig11's uncompensated band is the least converged CVODE band (at an earlier setting it
    // moved by 4 % over five equally valid solver variants, tests/regression_test.cpp, and its
    // compensated phases by up to 4.3 % with kp1 at the goal-round setting).
    if (name == "fig11_regulation_d0.001") tol = 0.10;
    EXPECT_NEAR(res.phases[k].max_abs_e1, s.e1[k], tol * s.e1[k]) << s.run << " " << res.phases[k].name;
  }
  if (meta.d != 0.01) return;
  // The paper's Γ̃ stage raised the band in the simulations (the limit cycle across the gap) ...
  if (!meta.experiment) {
    EXPECT_GT(s.paper[1], s.paper[0]) << name;
  }
  // ... the improved design's compensated phases are below half the paper's.
  for (int k = 1; k < 3; ++k)
    EXPECT_LT(res.phases[k].max_abs_e1, 0.5 * s.paper[k]) << name << " phase " << res.phases[k].name;
  // The stage lowers the band; 4× where the gap's hysteresis or the tracking motion matters
  // (fig13's smooth-model regulation: ratio < 0.9; measured 0.45 at the stored setting and
  // 0.69 at the one before; the two before those lowered it 2.3× and 5.3×).
  EXPECT_LT(res.phases[1].max_abs_e1, (name == "fig13_regulation_d0.01" ? 0.9 : 0.25) * res.phases[0].max_abs_e1) << name;
}

INSTANTIATE_TEST_SUITE_P(PaperRuns, Improved, ::testing::ValuesIn(kStored), adrc_test::RunParamName{});

// The slow Γ residual (play_inverse.gamma_residual with residual_filter_ratio 0.1; docs/improved.md,
// "Model-based estimation"), an option outside the stored setting, on fig13's smooth-model
// regulation: its last stage lowers the band far below the inverse phase's (measured 6.7e-6
// against 2.4e-4 m at the spring-model setting stored until 2026-12-18, fifth session, at which
// this test runs; 7.7e-7 against 8.2e-5 m at the earlier one, whose Ψ̃ stage raised the band
// 4.6×; 4.0e-5 against 2.5e-4 m, 6.2×, at the goal-round setting stored since). A property of
// the phases at a fixed setting, not a stored value: 10× is asserted.
TEST(ImprovedOptions, SlowGammaResidualMakesFig13sLastStageLowerTheBand) {
  adrc::sim::Scenario s = adrc::sim::named_scenario("fig13_regulation_d0.01_improved");
  s.gains.kp1 = 397.8725991;
  s.gains.kd1 = 13.30749804;
  s.controller.play_inverse.width_ratio = 0.01270592727;
  s.controller.play_inverse.gamma_residual = true;
  s.controller.play_inverse.residual_filter_ratio = 0.1;
  adrc::sim::RunOutput out;
  out.keep_rows = false;
  const auto r = adrc::sim::run_scenario(s, out);
  ASSERT_EQ(r.phases.size(), 3u);
  EXPECT_LT(r.phases[2].max_abs_e1, 0.1 * r.phases[1].max_abs_e1);
  EXPECT_LT(r.phases[2].max_abs_e1, 0.1 * r.phases[0].max_abs_e1);
}

// play_inverse.residual_at_rest through the scenario layer (design 11, docs/improved.md): on a
// pulse reference (ṙ = r̈ = 0 throughout) it changes nothing, sample for sample; on a sine it
// changes nothing before the residual's switch-on (the Ψ̃ time) and changes u after it. 1 s of
// the sampled emulations with the switches moved to 0.2 s and 0.4 s (the plumbing, not a band).
TEST(ImprovedOptions, ResidualAtRestActsOnlyWhereTheReferenceMoves) {
  auto run = [](const char* name, bool at_rest) {
    adrc::sim::Scenario s = adrc::sim::named_scenario(name);
    s.schedule.gamma_on = 0.2;
    s.schedule.psi_on = 0.4;
    s.simulation.t_final = 1.0;
    s.controller.play_inverse.gamma_residual = true;
    s.controller.play_inverse.residual_filter_ratio = 0.1;
    s.controller.play_inverse.residual_at_rest = at_rest;
    adrc::sim::RunOutput out;
    return adrc::sim::run_scenario(s, out).rows;
  };
  const auto pulse_on = run("fig13_regulation_d0.01_exp_improved", true),
             pulse_off = run("fig13_regulation_d0.01_exp_improved", false);
  ASSERT_EQ(pulse_on.size(), pulse_off.size());
  ASSERT_GT(pulse_on.size(), 100u);
  for (std::size_t k = 0; k < pulse_on.size(); ++k) ASSERT_EQ(pulse_on[k].u, pulse_off[k].u) << pulse_on[k].t;
  const auto sine_on = run("fig12_tracking_d0.01_exp_improved", true),
             sine_off = run("fig12_tracking_d0.01_exp_improved", false);
  ASSERT_EQ(sine_on.size(), sine_off.size());
  double before = 0.0, after = 0.0;
  for (std::size_t k = 0; k < sine_on.size(); ++k) {
    double& largest = sine_on[k].t < 0.4 ? before : after;
    largest = std::max(largest, std::abs(sine_on[k].u - sine_off[k].u));
  }
  EXPECT_EQ(before, 0.0);
  EXPECT_GT(after, 1e-6);
}

// Design 16's options through the scenario layer (docs/improved.md): outer_gap_ref = 1 mm on a
// d = 10 mm run is the same loop as the gains kp1/10, kd1/√10 given directly (CVODE, 1 s with the
// switches moved to 0.2 s and 0.4 s); a deflection bound far above any demand changes nothing,
// and a bound of 0.1 mm changes u.
TEST(ImprovedOptions, Design16ScalesTheOuterGainsByTheRunsGapAndBoundsTheDemand) {
  auto run = [](double kp1, double kd1, double gap_ref, double limit) {
    adrc::sim::Scenario s = adrc::sim::named_scenario("fig09_tracking_d0.01_improved");
    s.schedule.gamma_on = 0.2;
    s.schedule.psi_on = 0.4;
    s.simulation.t_final = 1.0;
    s.gains.kp1 = kp1;
    s.gains.kd1 = kd1;
    s.controller.play_inverse.outer_gap_ref = gap_ref;
    s.controller.play_inverse.deflection_limit = limit;
    adrc::sim::RunOutput out;
    return adrc::sim::run_scenario(s, out).rows;
  };
  auto largest_difference = [](const auto& a, const auto& b) {
    EXPECT_EQ(a.size(), b.size());
    double m = 0.0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) m = std::max(m, std::abs(a[k].u - b[k].u));
    return m;
  };
  const auto scaled = run(344.78, 26.0, 0.001, 0.0);
  const auto direct = run(34.478, 26.0 / std::sqrt(10.0), 0.0, 0.0);
  const auto unscaled = run(344.78, 26.0, 0.0, 0.0);
  ASSERT_GT(scaled.size(), 100u);
  EXPECT_LT(largest_difference(scaled, direct), 1e-6);
  EXPECT_GT(largest_difference(scaled, unscaled), 1e-2);
  EXPECT_EQ(largest_difference(run(344.78, 26.0, 0.0, 1.0), unscaled), 0.0);
  EXPECT_GT(largest_difference(run(344.78, 26.0, 0.0, 1e-4), unscaled), 1e-2);
}

// Design 18's slew-limited crossing through the scenario layer (docs/improved.md): on the sampled
// fig12_exp (1 s, the switches moved to 0.2 s and 0.4 s) crossing_accel > 0 runs the 11-state form,
// which moves u, and a sample time above crossing_time is refused with the key named.
TEST(ImprovedOptions, Design18SlewLimitsTheCrossingAndRefusesASampleTimeAboveItsTimeConstant) {
  auto scenario = [](double accel) {
    adrc::sim::Scenario s = adrc::sim::named_scenario("fig12_tracking_d0.01_exp_improved");
    s.schedule.gamma_on = 0.2;
    s.schedule.psi_on = 0.4;
    s.simulation.t_final = 1.0;
    s.controller.play_inverse.crossing_accel = accel;
    return s;
  };
  adrc::sim::RunOutput out;
  const auto off = adrc::sim::run_scenario(scenario(0.0), out).rows;
  const auto on = adrc::sim::run_scenario(scenario(3.6), out).rows;
  ASSERT_EQ(off.size(), on.size());
  ASSERT_GT(on.size(), 100u);
  double du = 0.0;
  for (std::size_t k = 0; k < on.size(); ++k) du = std::max(du, std::abs(on[k].u - off[k].u));
  EXPECT_GT(du, 1e-2);
  adrc::sim::Scenario s = scenario(3.6);
  s.controller.play_inverse.crossing_time = 0.5 * s.solver.euler_ts;
  try {
    adrc::sim::run_scenario(s, out);
    ADD_FAILURE() << "a sample time above crossing_time was accepted";
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("crossing_time"), std::string::npos) << e.what();
  }
}

// The deflection-filter gap estimate through the scenario layer (adrc/play_inverse_adrc.hpp,
// docs/improved.md): on the hysteretic emulation with a true gap 6 % wider than the nominal one,
// the recorded d̂ rises from its start 0.9·d to the true gap (within 1 %, what the encoder's
// 4.4 µm steps and the parameter error leave; a property of the estimate, not a stored value).
// The harness builds it in design 18's form only, and says so by name otherwise.
TEST(ImprovedOptions, DeflectionFilterGapEstimateFindsAWiderTrueGapOnTheEmulation) {
  adrc::sim::Scenario s = adrc::sim::named_scenario("fig12_tracking_d0.01_exp_improved");
  s.schedule.gamma_on = 1.0;
  s.schedule.psi_on = 50.0;
  s.simulation.t_final = 20.0;
  // Round D18's loop (docs/improved.md, design 18) with the sharp inverse of its hand points.
  s.gains.kp1 = 337.32;
  s.gains.kd1 = 25.78;
  s.gains.u_limit = 3.0;
  s.controller.play_inverse.outer_gap_ref = 0.001;
  s.controller.play_inverse.deflection_limit = 0.005;
  s.controller.play_inverse.gamma_residual = true;
  s.controller.play_inverse.residual_filter_ratio = 0.3;
  s.controller.play_inverse.width_ratio = 0.01;
  s.controller.play_inverse.crossing_accel = 2.5;
  s.controller.play_inverse.gap_rate = 1.0;
  s.controller.play_inverse.gap_bound = 0.1;
  s.controller.play_inverse.gap_filter = 50.0;
  const double d = s.plant.d;
  s.truth["d"] = 1.06 * d;
  adrc::sim::RunOutput out;
  const adrc::sim::RunResult res = adrc::sim::run_scenario(s, out);
  const auto& rows = res.rows;
  ASSERT_GT(rows.size(), 100u);
  // The CSV's columns are the run's: the form's 10 signals, the estimate's inputs q_f and p_f last.
  ASSERT_EQ(adrc::sim::row_layout(s.controller).signals, res.layout.signals);
  ASSERT_EQ(res.layout.signals.size(), 10u);
  EXPECT_EQ(res.layout.signals[8], "gap_offset_filtered [m]");
  EXPECT_NEAR(rows.front().s[7], 0.9 * d, 1e-12);  // gap_hat [m] starts at (1 − β)·d
  EXPECT_NEAR(rows.back().s[7], 1.06 * d, 0.01 * 1.06 * d);
  s.controller.play_inverse.crossing_accel = 0.0;
  try {
    adrc::sim::run_scenario(s, out);
    ADD_FAILURE() << "the deflection-filter estimate was accepted outside design 18's form";
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gap_filter"), std::string::npos) << e.what();
  }
}

// The CSV layout adrc-sim writes before a run (row_layout, from the controller spec) is the layout
// of the form the run builds, for every controller kind and play_inverse form: a mismatch would
// misname or drop columns (it did for the gap-filter form before the twenty-second session).
TEST(RowLayout, IsTheLayoutOfTheFormTheRunBuilds) {
  using adrc::sim::ControllerKind;
  struct Case {
    const char* name;
    ControllerKind kind;
    double crossing_accel, gap_filter;
    std::size_t signals;
  };
  const Case cases[] = {{"paper_adrc", ControllerKind::PaperAdrc, 0, 0, 9},
                        {"backlash_inverse", ControllerKind::BacklashInverse, 0, 0, 9},
                        {"ladrc", ControllerKind::Ladrc, 0, 0, 0},
                        {"pid", ControllerKind::Pid, 0, 0, 0},
                        {"ladrc_play_inverse", ControllerKind::LadrcPlayInverse, 0, 0, 0},
                        {"play_inverse", ControllerKind::PlayInverse, 0, 0, 8},
                        {"play_inverse slew", ControllerKind::PlayInverse, 3.6, 0, 8},
                        {"play_inverse gap filter", ControllerKind::PlayInverse, 3.6, 50, 10}};
  for (const Case& c : cases) {
    adrc::sim::Scenario s = adrc::sim::paper_scenario("fig12_tracking_d0.01_exp");
    s.controller = adrc::sim::rule_controller(c.kind, s.plant, 10.0);
    s.controller.play_inverse.crossing_accel = c.crossing_accel;
    if (c.gap_filter > 0) {
      s.controller.play_inverse.gap_rate = 100.0;
      s.controller.play_inverse.gap_filter = c.gap_filter;
    }
    s.simulation.t_final = 0.02;
    adrc::sim::RunOutput out;
    const adrc::sim::RunResult res = adrc::sim::run_scenario(s, out);
    EXPECT_EQ(adrc::sim::row_layout(s.controller).signals, res.layout.signals) << c.name;
    if (c.signals > 0) {
      EXPECT_EQ(res.layout.signals.size(), c.signals) << c.name;
    }
    ASSERT_FALSE(res.rows.empty()) << c.name;
  }
}

}  // namespace
