// Tests of adrc/sim/scenario.hpp and the adrc-sim scenario file (src/scenario_file.hpp): the paper
// runs as scenarios equal the paper runs, files round-trip, every key reads back what it set,
// and docs/cli.md carries the generated key table.
#include "adrc/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "scenario_file.hpp"

namespace {

using namespace adrc::sim;

TEST(Scenario, PaperScenariosAreThePaperRuns) {
  for (const PaperRun& run : paper_runs()) {
    const Scenario s = paper_scenario(run);
    SimulationOptions opt;
    opt.t_final = 0.3;
    Scenario short_s = s;
    short_s.simulation = opt;
    const RunResult a = run_scenario(short_s);
    const RunResult b = run_paper(run, default_settings(run), opt);
    ASSERT_EQ(a.rows.size(), b.rows.size()) << run.name;
    for (std::size_t k = 0; k < a.rows.size(); ++k) ASSERT_EQ(a.rows[k].x3, b.rows[k].x3) << run.name;
    EXPECT_EQ(summary_json(a).substr(0, 200), summary_json(b).substr(0, 200)) << run.name;
  }
}

// The scenario path of the improved runs (examples --improved, adrc-sim <run>_improved) runs
// what tests/improved_test.cpp's run_improved() runs: the same rows.
TEST(Scenario, ImprovedScenariosAreTheImprovedRuns) {
  for (const char* name : {"fig09_tracking_d0.01", "fig13_regulation_d0.01_exp"}) {
    const PaperRun& run = paper_run(name);
    Scenario s = named_scenario(std::string(name) + "_improved");
    EXPECT_EQ(s.name, std::string(name) + "_improved");
    EXPECT_EQ(s.controller.kind, ControllerKind::PlayInverse);
    EXPECT_EQ(s.gains.kp1, kImprovedSetting.kp1);
    EXPECT_EQ(s.gains.kd1, kImprovedSetting.kd1);
    EXPECT_EQ(s.gains.u_limit, kImprovedSetting.u_limit);
    {  // every play-inverse option is the setting's: the scenario unchanged by setting them all
      Scenario t = s;
      t.controller.play_inverse = kImprovedSetting.play_inverse;
      EXPECT_EQ(adrc_cli::scenario_json(t), adrc_cli::scenario_json(s)) << name;
    }
    EXPECT_EQ(s.observer.lambda_e, kImprovedSetting.lambda_e);
    EXPECT_EQ(s.observer.lambda_x, kImprovedSetting.lambda_x);
    // The observers' switching: one encoder count on the emulation, the CVODE run's tanh otherwise.
    SolverSettings st = default_settings(run);
    if (run.experiment) {
      ASSERT_TRUE(kImprovedSetting.encoder_layer);
      ASSERT_GT(st.sampled.sensors.encoder_resolution, 0.0);
      st.phi = {adrc::Switching::BoundaryLayer, st.sampled.sensors.encoder_resolution};
    }
    EXPECT_EQ(s.solver.phi.kind, st.phi.kind) << name;
    EXPECT_EQ(s.solver.phi.epsilon, st.phi.epsilon) << name;
    s.simulation.t_final = 0.3;
    const RunResult a = run_scenario(s);
    adrc::ClosedLoopConfig<double> cfg = paper_config(run, st);
    ControllerSpec c;
    apply_improved(c, cfg.gains, cfg.observer);
    SimulationOptions opt;
    opt.t_final = 0.3;
    const RunResult b = run_config(run, cfg, c, st, opt, RunOutput{});
    ASSERT_EQ(a.rows.size(), b.rows.size()) << name;
    for (std::size_t k = 0; k < a.rows.size(); ++k) ASSERT_EQ(a.rows[k].x3, b.rows[k].x3) << name;
  }
  EXPECT_THROW(named_scenario("fig99_improved"), adrc::invalid_argument);
}

// A summary names every play-inverse option that changes the run: the stored setting's spring
// model, and the Γ residual and its filter ratio when set (they were absent from summaries
// before 2026-12-18, so two runs differing only in them had the same controller block).
TEST(Scenario, SummaryNamesThePlayInverseModelOptions) {
  Scenario s = named_scenario("fig13_regulation_d0.01_improved");
  s.simulation.t_final = 0.05;
  const std::string on = summary_json(run_scenario(s));
  EXPECT_NE(on.find(std::string("\"spring_model\": ") + (kImprovedSetting.play_inverse.spring_model ? "true" : "false")), std::string::npos) << on;
  EXPECT_NE(on.find("\"gamma_residual\": false"), std::string::npos) << on;
  s.controller.play_inverse.spring_model = false;
  s.controller.play_inverse.gamma_residual = true;
  s.controller.play_inverse.residual_filter_ratio = 0.25;
  const std::string res = summary_json(run_scenario(s));
  EXPECT_NE(res.find("\"spring_model\": false"), std::string::npos) << res;
  EXPECT_NE(res.find("\"gamma_residual\": true"), std::string::npos) << res;
  EXPECT_NE(res.find("\"residual_filter_ratio\": 0.25"), std::string::npos) << res;
}

TEST(Scenario, PrintedScenarioReadsBackUnchanged) {
  for (const PaperRun& run : paper_runs()) {
    const Scenario s = paper_scenario(run);
    const std::string text = adrc_cli::scenario_json(s);
    const Scenario r = adrc_cli::parse_scenario(text, run.name);
    EXPECT_EQ(adrc_cli::scenario_json(r), text) << run.name;
    EXPECT_EQ(r.true_plant().b1, s.true_plant().b1);
    EXPECT_EQ(r.solver.kind, s.solver.kind);
  }
}

TEST(Scenario, EveryKeyReadsBackWhatItSet) {
  // All keys are set first, each to a value no other key gets, and only then read back: two
  // keys bound to one field would make the earlier one read the later one's value.
  Scenario s;
  s.solver.kind = SolverKind::Sampled;  // solver.ts reads the sampled sample time
  std::vector<ScenarioValue> set;
  long n = 0;
  for (const ScenarioKey& k : scenario_keys()) {
    ++n;
    ScenarioValue v;
    switch (k.type) {
      case ScenarioKey::Type::Number: v = 0.125 + 0.001 * static_cast<double>(n); break;
      case ScenarioKey::Type::Integer: v = std::min(k.int_max, k.int_min + n); break;
      case ScenarioKey::Type::Boolean: v = true; break;
      case ScenarioKey::Type::Choice: v = k.choices.back(); break;
    }
    if (k.key == "solver.kind") v = std::string("sampled");
    k.set(s, v);
    set.push_back(v);
  }
  for (std::size_t i = 0; i < scenario_keys().size(); ++i) {
    const ScenarioKey& k = scenario_keys()[i];
    const auto got = k.get(s);
    ASSERT_TRUE(got.has_value()) << k.key;
    EXPECT_EQ(*got, set[i]) << k.key;
  }
  // Keys are unique and grouped.
  for (std::size_t i = 0; i < scenario_keys().size(); ++i) {
    EXPECT_NE(scenario_keys()[i].key.find('.'), std::string::npos);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(scenario_keys()[i].key, scenario_keys()[j].key);
  }
}

// A printed paper run (adrc-sim --print-scenario) read back keeps the paper's figure and claim,
// so adrc-sim's summary of it is not left with an empty figure and a claimed error of 0.
TEST(Scenario, PrintedPaperRunsKeepTheirFigureAndClaim) {
  for (const char* name : {"fig09_tracking_d0.01", "fig13_regulation_d0.01_exp_improved"}) {
    const Scenario s = named_scenario(name);
    const Scenario r = adrc_cli::parse_scenario(adrc_cli::scenario_json(s), "test");
    EXPECT_EQ(r.name, name);
    EXPECT_FALSE(r.figure.empty()) << name;
    EXPECT_EQ(r.figure, s.figure) << name;
    EXPECT_GT(r.paper_error, 0.0) << name;
    EXPECT_EQ(r.paper_error, s.paper_error) << name;
    EXPECT_EQ(r.paper_claim, s.paper_claim) << name;
    EXPECT_EQ(adrc_cli::scenario_json(r), adrc_cli::scenario_json(s)) << name;
  }
  EXPECT_EQ(paper_run("fig09_tracking_d0.01").figure, "Fig. 9");  // the table the claim comes from
  const Scenario custom;
  EXPECT_EQ(adrc_cli::scenario_json(custom).find("\"base\""), std::string::npos);  // no base, none printed
}

TEST(Scenario, BaseAndOverridesCompose) {
  const Scenario s = adrc_cli::parse_scenario(
      R"({"base": "fig09_tracking_d0.01", "name": "mine", "gains": {"kp2": 5000}, "truth": {"b2": 2.5}})",
      "test");
  EXPECT_EQ(s.name, "mine");
  EXPECT_EQ(s.plant.d, 0.01);
  EXPECT_EQ(s.gains.kp2, 5000.0);
  EXPECT_EQ(s.true_plant().b2, 2.5);
  EXPECT_EQ(s.true_plant().b1, s.plant.b1);  // unset truth keys follow the nominal plant
  Scenario o = s;
  adrc_cli::apply_override(o, "solver.kind=euler");
  adrc_cli::apply_override(o, "solver.switching=sign");
  adrc_cli::apply_override(o, "sampled.delay=true");
  adrc_cli::apply_override(o, "solver.max_order=3");
  EXPECT_EQ(o.solver.kind, SolverKind::Euler);
  EXPECT_TRUE(o.solver.sampled.actuator.one_sample_delay);
  EXPECT_EQ(o.solver.cvode.max_order, 3);
  EXPECT_THROW(adrc_cli::apply_override(o, "sampled.delay=maybe"), adrc::invalid_argument);
  EXPECT_THROW(adrc_cli::apply_override(o, "noequals"), adrc::invalid_argument);
}

TEST(Scenario, KeysThatDoNotApplyAreRefusedAndNotPrinted) {
  // Each solver-specific key, set for a solver that ignores it, fails validate() naming the key;
  // for the solver it applies to, it passes and is printed.
  struct Case {
    const char* assignment;
    const char* base_ignoring;  // a paper run whose default solver ignores the key
    const char* base_using;     // one whose default solver uses it
  };
  const Case cases[] = {
      {"truth.backlash=dead_zone", "fig09_tracking_d0.01", "fig12_tracking_d0.01_exp"},
      {"sampled.u_max=3", "fig09_tracking_d0.01", "fig12_tracking_d0.01_exp"},
      {"sampled.delay=true", "fig08_tracking_d0.001", "fig10_tracking_d0.001_exp"},
      {"solver.ts=2e-5", "fig08_tracking_d0.001", "fig10_tracking_d0.001_exp"},
      {"solver.rtol=1e-7", "fig12_tracking_d0.01_exp", "fig09_tracking_d0.01"},
      {"solver.max_order=3", "fig12_tracking_d0.01_exp", "fig09_tracking_d0.01"},
      {"solver.epsilon=1e-4", "fig12_tracking_d0.01_exp", "fig09_tracking_d0.01"},
  };
  for (const Case& c : cases) {
    const std::string key = std::string(c.assignment).substr(0, std::string(c.assignment).find('='));
    Scenario bad = paper_scenario(c.base_ignoring);
    adrc_cli::apply_override(bad, c.assignment);
    try {
      bad.validate();
      ADD_FAILURE() << c.assignment << " accepted for " << c.base_ignoring;
    } catch (const adrc::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(key + " is set but has no effect with solver.kind = ", 0), 0u)
          << e.what();
    }
    EXPECT_EQ(adrc_cli::scenario_json(paper_scenario(c.base_ignoring)).find("\"" + key.substr(key.find('.') + 1) + "\""),
              std::string::npos)
        << key << " printed for " << c.base_ignoring;
    Scenario good = paper_scenario(c.base_using);
    adrc_cli::apply_override(good, c.assignment);
    EXPECT_NO_THROW(good.validate()) << c.assignment << " for " << c.base_using;
    EXPECT_NE(adrc_cli::scenario_json(good).find("\"" + key.substr(key.find('.') + 1) + "\""), std::string::npos)
        << key << " not printed for " << c.base_using;
  }
}

// LADRC with the play inverse reads LADRC's keys and the inverse's three (width, kappa, model
// gap); the improved design's other options and the paper cascade's gains are refused by name.
TEST(Scenario, LadrcPlayInverseTakesLadrcsAndTheInversesKeysOnly) {
  Scenario s = paper_scenario("fig12_tracking_d0.01_exp");
  for (const char* a : {"controller.kind=ladrc_play_inverse", "ladrc.omega_c=21", "play_inverse.width_ratio=0.2",
                        "play_inverse.kappa=900", "play_inverse.gap_scale=1.1"})
    adrc_cli::apply_override(s, a);
  EXPECT_NO_THROW(s.validate());
  for (const char* a : {"play_inverse.spring_model=true", "play_inverse.gap_rate=1", "gains.kp1=300",
                        "observer.lambda_e=1", "filter.omega_c=60"}) {
    Scenario bad = s;
    adrc_cli::apply_override(bad, a);
    const std::string key = std::string(a).substr(0, std::string(a).find('='));
    try {
      bad.validate();
      ADD_FAILURE() << a << " accepted for ladrc_play_inverse";
    } catch (const adrc::invalid_argument& e) {
      // The paper cascade's keys as keys that do not apply; the improved design's options by the
      // controller, which refuses each by its name (the controller is checked first).
      const std::string what = e.what();
      if (key.rfind("play_inverse.", 0) == 0)
        EXPECT_NE(what.find(key.substr(13) + " = 1: "), std::string::npos) << what;
      else
        EXPECT_EQ(what.rfind(key + " is set but has no effect", 0), 0u) << what;
    }
  }
  s.simulation.t_final = 0.05;
  const std::string j = summary_json(run_scenario(s));
  EXPECT_NE(j.find("\"kind\": \"ladrc_play_inverse\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"omega_c\": 21"), std::string::npos) << j;
  EXPECT_NE(j.find("\"inverse_width_ratio\": 0.2"), std::string::npos) << j;
  EXPECT_NE(j.find("\"play_kappa\": 900"), std::string::npos) << j;
  EXPECT_EQ(j.find("\"kp1\""), std::string::npos) << j;  // no paper-cascade gains
}

TEST(Scenario, DocsCarryTheGeneratedKeyTable) {
  std::ifstream in(ADRC_SOURCE_DIR "/docs/cli.md");
  ASSERT_TRUE(in) << "docs/cli.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(adrc_cli::keys_markdown()), std::string::npos)
      << "docs/cli.md is out of date: regenerate the table with adrc-sim --list-keys --markdown";
}

}  // namespace
