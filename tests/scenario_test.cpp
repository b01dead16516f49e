// Tests of adrc/sim/scenario.hpp and the adrc-sim scenario file (src/scenario_file.hpp): the paper
// runs as scenarios equal the paper runs, files round-trip, every key reads back what it set,
// and docs/cli.md carries the generated key table.
#include "adrc/sim/scenario.hpp"

#include <gtest/gtest.h>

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
  Scenario s;
  for (const ScenarioKey& k : scenario_keys()) {
    ScenarioValue v;
    switch (k.type) {
      case ScenarioKey::Type::Number: v = 0.123; break;
      case ScenarioKey::Type::Integer: v = k.int_max; break;
      case ScenarioKey::Type::Boolean: v = true; break;
      case ScenarioKey::Type::Choice: v = k.choices.back(); break;
    }
    if (k.key == "solver.ts") s.solver.kind = SolverKind::Euler;
    k.set(s, v);
    const auto got = k.get(s);
    ASSERT_TRUE(got.has_value()) << k.key;
    EXPECT_EQ(*got, v) << k.key;
  }
  // Keys are unique and grouped.
  for (std::size_t i = 0; i < scenario_keys().size(); ++i) {
    EXPECT_NE(scenario_keys()[i].key.find('.'), std::string::npos);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(scenario_keys()[i].key, scenario_keys()[j].key);
  }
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

TEST(Scenario, DocsCarryTheGeneratedKeyTable) {
  std::ifstream in(ADRC_SOURCE_DIR "/docs/cli.md");
  ASSERT_TRUE(in) << "docs/cli.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(adrc_cli::keys_markdown()), std::string::npos)
      << "docs/cli.md is out of date: regenerate the table with adrc-sim --list-keys --markdown";
}

}  // namespace
