// The improved design (docs/improved.md): the paper's cascade with the hysteresis-aware
// backlash inverse (adrc/play_inverse_adrc.hpp) at the one setting of all 8 runs
// (adrc::sim::kImprovedSetting), full 60 s runs at the reproduction's solver settings.
//
// Regression: every phase's max|e1| against the values stored below, produced by this code
// (`build/examples/<run> --improved`). Tolerances from a measured sensitivity, not chosen to
// pass: perturbing kp1 by ±1e-9, ±2e-9 (relative) moves the CVODE bands by < 0.1 % (fig11's
// uncompensated 3.5e-6 m band by 2.6 %, fig13's Γ̃+Ψ̃ band by 0.6 %) but the compensated bands of
// the experiment emulations by up to ±18 % (exact sign, play-operator truth, 6e6 samples: the
// compensated loop is sensitive at the rounding level). Hence 1 % (3 % for those two) on the
// simulations, 1 % on the emulations' uncompensated phase and 35 % on their compensated ones.
//
// Properties (independent of the stored values): on the d = 0.01 m runs where the gap's
// hysteresis or the tracking motion matters (fig09, fig12_exp, fig13_exp) the inverse stage
// lowers the band at least 5× from no compensation; and on every d = 0.01 m run the improved
// design's compensated band is below the paper's Γ̃ stage band (the stage that raised the error,
// docs/limit_cycle.md), run here beside it.
#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "adrc/sim/scenario.hpp"

namespace {

using adrc::sim::paper_run;

struct Stored {
  const char* run;
  double e1[3];
};

const Stored kStored[] = {
    {"fig08_tracking_d0.001", {2.79514e-04, 6.76309e-05, 5.93864e-05}},
    {"fig09_tracking_d0.01", {2.18758e-03, 2.96166e-04, 2.99562e-04}},
    {"fig11_regulation_d0.001", {3.46194e-05, 3.77599e-06, 4.43792e-06}},
    {"fig13_regulation_d0.01", {2.64168e-04, 6.41120e-04, 5.36548e-04}},
    {"fig10_tracking_d0.001_exp", {5.27349e-04, 6.16976e-05, 6.69281e-05}},
    {"fig11_regulation_d0.001_exp", {5.14659e-04, 7.63892e-05, 8.37415e-05}},
    {"fig12_tracking_d0.01_exp", {5.12256e-03, 5.26155e-04, 4.79145e-04}},
    {"fig13_regulation_d0.01_exp", {5.10671e-03, 5.01057e-04, 4.11721e-04}},
};

adrc::sim::RunResult run(const adrc::sim::Scenario& s) {
  adrc::sim::RunOutput out;
  out.keep_rows = false;
  return adrc::sim::run_scenario(s, out);
}

class Improved : public ::testing::TestWithParam<Stored> {};

TEST_P(Improved, PhaseBands) {
  const Stored& s = GetParam();
  const auto& meta = paper_run(s.run);
  const auto res = run(adrc::sim::improved_scenario(meta));
  EXPECT_EQ(res.run.name, std::string(s.run) + "_improved");
  EXPECT_EQ(res.controller.kind, adrc::sim::ControllerKind::PlayInverse);
  ASSERT_EQ(res.phases.size(), 3u);
  const std::string name = s.run;
  for (int k = 0; k < 3; ++k) {
    double tol = 0.01;
    if (meta.experiment && k > 0) tol = 0.35;
    if ((name == "fig11_regulation_d0.001" && k == 0) || (name == "fig13_regulation_d0.01" && k == 2)) tol = 0.03;
    EXPECT_NEAR(res.phases[k].max_abs_e1, s.e1[k], tol * s.e1[k]) << s.run << " " << res.phases[k].name;
  }
}

INSTANTIATE_TEST_SUITE_P(PaperRuns, Improved, ::testing::ValuesIn(kStored),
                         [](const ::testing::TestParamInfo<Stored>& i) {
                           std::string n = i.param.run;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(ImprovedProperty, TheCompensationStageNoLongerRaisesTheBandAtD001) {
  for (const char* name : {"fig09_tracking_d0.01", "fig13_regulation_d0.01", "fig12_tracking_d0.01_exp",
                           "fig13_regulation_d0.01_exp"}) {
    const auto& meta = paper_run(name);
    const auto imp = run(adrc::sim::improved_scenario(meta));
    const auto paper = run(adrc::sim::paper_scenario(meta));
    // The paper's Γ̃ stage raises the band here (the limit cycle across the gap) ...
    if (!meta.experiment) {
      EXPECT_GT(paper.phases[1].max_abs_e1, paper.phases[0].max_abs_e1) << name;
    }
    // ... the improved stage is below it, in both compensated phases.
    for (int k = 1; k < 3; ++k)
      EXPECT_LT(imp.phases[k].max_abs_e1, 0.5 * paper.phases[k].max_abs_e1) << name << " phase " << k;
    // Where the gap's hysteresis or the tracking motion matters, the stage itself lowers the band 5×.
    if (std::string(name) != "fig13_regulation_d0.01") {
      EXPECT_LT(imp.phases[1].max_abs_e1, 0.2 * imp.phases[0].max_abs_e1) << name;
    }
  }
}

}  // namespace
