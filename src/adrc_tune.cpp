// adrc-tune — tune scenario keys with NLopt (include/adrc/sim/tuner.hpp).
//
//   adrc-tune SCENARIO.json [SCENARIO.json ...] --param KEY=LO:HI [--param ...] --out DIR
//             [--u-max V] [--algorithm cobyla|bobyqa|neldermead|sbplx|direct] [--budget N]
//             [--xtol X] [--robust N [--spread S]] [--seed S] [--threads K] [--set KEY=VALUE ...]
//             [--goal NAME=BAND ...] [--stages] [--mc-ratio R] [--recheck J] [--copies J] [--digit-step D]
//             [--progress]
//
// Objective (stated in every output): the worst, over the given scenarios, of the last phase's
// band max|e1| [m] (the reproduction's metric and window); with --u-max, subject to the worst
// max|u| over the last phase's band windows ≤ u_max [V]. --robust N: each scenario is run on N
// seeded true plants drawn within ±spread (default 10 %) of its nominal values in all 8
// parameters (adrc/sim/monte_carlo.hpp's draws), and the objective and constraint are the p90
// over the N draws of those worst values (a diverged draw counts as a band of 10 m).
// --goal NAME=BAND (one for every scenario, by its name, or none): each scenario's band is divided
// by its goal [m] before the worst is taken, so the objective is the worst band/goal ratio [1]
// (≤ 1: every goal met) and a run with a tight goal weighs as much as one with a loose goal.
// --stages adds the constraint that every compensation stage lowers the band: over the scenarios
// and their phases k ≥ 1 (none → Γ̃ or inverse → + Ψ̃), the worst relative change
// band_k/band_{k−1} − 1 ≤ 0 [1] (p90 over the draws with --robust; a diverged draw counts as +10).
// --mc-ratio R (with --robust N and --goal): the objective of issue 11's goals as a whole. Each
// scenario also runs on its nominal plant, and the objective is the worst over the scenarios of
// max(b0/goal, p95/(R·b0)) [1], where b0 is the nominal last-phase band and p95 the 95th
// percentile (rank ⌈0.95·N⌉) of the N draws' bands, so ≤ 1 means every band goal is met on the
// nominal plant and every band's p95 over the draws is within R times its nominal band (capped
// at the failure value, so a failed candidate is never better). The constraint is then the larger
// of the nominal runs' worst max|u| and the p90 over the draws of the worst max|u|; --stages
// applies to the nominal runs. summary.json adds each scenario's b0, p95 and p95/b0 at the best.
// Each tuned key must be a number key of the scenario table (adrc-sim --list-keys) that takes
// effect in every scenario; the search starts from the first scenario's value of each key.
// --recheck J re-evaluates the best at J copies with every tuned value perturbed in its last
// digits, p·(1 + s·D), s = +1, −1, +2, −2, … (D = --digit-step, 1e-9): an objective that jumps
// at that scale (issue 11's goals on the backlash runs) has a best that is partly the luck of
// its digits, and the copies' spread says how much. summary.json's "recheck" lists each copy
// (with --mc-ratio, its p95/b0 per scenario). --copies J makes every candidate's objective and
// constraints the worst over it and its J copies (J + 1 times the runs; with --mc-ratio the
// per-scenario detail is the worst point's), so that a search cannot rest on lucky digits;
// summary.json records "copies". With both, --recheck rechecks that worst-of-copies objective.
// --progress prints one line per evaluation on stderr (number, objective, max|u|, seconds so far),
// flushed, also when stderr is not a terminal (a terminal otherwise gets one rewritten line).
// Runs on all cores (--threads). The same scenarios, keys, bounds, budget and seed give the same
// result.
//
// Writes DIR/summary.json (the objective, the search, the best values), DIR/history.csv (one
// row per evaluation) and DIR/best/<scenario name>.json (each scenario with the best values: a
// file adrc-sim runs); scripts/tune_plot.py DIR draws DIR/history.png. DIR must exist.
// Exit codes: 0 success; 2 bad usage or input (named); 3 no candidate met the constraints (the
// outputs are still written, and say so); 1 other errors (I/O).
#include <CLI/CLI.hpp>

#include <adrc/sim/monte_carlo.hpp>
#include <adrc/sim/parallel.hpp>
#include <adrc/sim/tuner.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "scenario_file.hpp"

namespace {

using adrc::sim::Scenario;
using adrc::sim::ScenarioKey;

struct Param {
  const ScenarioKey* key;
  adrc::sim::TuneParameter box;
};

Param parse_param(const std::string& text, const std::vector<Scenario>& scenarios,
                  const std::vector<std::string>& files) {
  const auto eq = text.find('='), colon = text.rfind(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq)
    throw adrc::invalid_argument("--param " + text + ": expected KEY=LO:HI, e.g. gains.kp1=100:300");
  const std::string name = text.substr(0, eq);
  const ScenarioKey& k = adrc_cli::lookup(name, "--param");
  if (k.type != ScenarioKey::Type::Number)
    throw adrc::invalid_argument("--param " + name + ": only number keys can be tuned (it is " + k.type_name() + ")");
  auto number = [&](const std::string& s, const char* which) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0')
      throw adrc::invalid_argument("--param " + text + ": the " + which + " bound '" + s + "' is not a number");
    return v;
  };
  Param p{&k, {name, number(text.substr(eq + 1, colon - eq - 1), "lower"), number(text.substr(colon + 1), "upper"), 0}};
  if (!std::isfinite(p.box.lower) || !std::isfinite(p.box.upper) || !(p.box.lower < p.box.upper))
    throw adrc::invalid_argument("--param " + text + ": empty or inverted bounds (need finite LO < HI)");
  for (double b : {p.box.lower, p.box.upper}) {
    try {
      k.check(adrc::sim::ScenarioValue(b));
    } catch (const adrc::invalid_argument& e) {
      throw adrc::invalid_argument("--param " + text + ": a bound is outside the key's range: " + e.what());
    }
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    if (!adrc::sim::key_applies(k, scenarios[i]))
      throw adrc::invalid_argument("--param " + name + ": the key has no effect in " + files[i] + " (it applies only with " +
                                   k.applies_to + ")");
  const auto v = k.get(scenarios[0]);
  const double start = v ? std::get<double>(*v) : 0.5 * (p.box.lower + p.box.upper);
  if (!(start >= p.box.lower && start <= p.box.upper))
    throw adrc::invalid_argument("--param " + text + ": the search starts from " + files[0] + "'s value " + name + " = " +
                                 adrc::detail::format_value(start) + ", which is outside the bounds");
  p.box.start = start;
  return p;
}

/// The per-scenario goals of --goal NAME=BAND, in the order of the scenarios; empty without
/// --goal. Every scenario needs one, named by its scenario name; each BAND finite and > 0 [m].
std::vector<double> parse_goals(const std::vector<std::string>& args, const std::vector<Scenario>& scenarios,
                                const std::vector<std::string>& files) {
  if (args.empty()) return {};
  std::vector<double> goals(scenarios.size(), 0.0);
  for (const auto& text : args) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw adrc::invalid_argument("--goal " + text + ": expected NAME=BAND, e.g. fig09_tracking_d0.01=3e-4");
    const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
    char* end = nullptr;
    const double g = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(g) || !(g > 0))
      throw adrc::invalid_argument("--goal " + text + ": the band goal '" + value + "' is not a finite number > 0 [m]");
    std::size_t hits = 0;
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      if (scenarios[i].name != name) continue;
      if (goals[i] > 0) throw adrc::invalid_argument("--goal " + name + " is given twice");
      goals[i] = g;
      ++hits;
    }
    if (hits == 0) {
      std::string names;
      for (const auto& s : scenarios) names += (names.empty() ? "" : ", ") + (s.name.empty() ? "(unnamed)" : s.name);
      throw adrc::invalid_argument("--goal " + text + ": no scenario is named '" + name + "' (the scenarios: " + names + ")");
    }
    if (hits > 1) throw adrc::invalid_argument("--goal " + name + ": " + std::to_string(hits) + " scenarios have that name");
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    if (!(goals[i] > 0))
      throw adrc::invalid_argument("--goal: " + files[i] + " (scenario '" + scenarios[i].name +
                                   "') has no goal; with --goal every scenario needs one");
  return goals;
}

double percentile90(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return adrc::sim::percentile_sorted(v, 0.9);
}

/// Bad usage found during the search (not a bad candidate): exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The worst relative change of the band from one phase to the next, band_k/band_{k−1} − 1 [1],
/// over the phases of one run; −∞ with a single phase (no stage).
double worst_stage_change(const std::vector<adrc::sim::PhaseMetrics>& phases, double failed) {
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < phases.size(); ++k) {
    const double before = phases[k - 1].max_abs_e1, after = phases[k].max_abs_e1;
    worst = std::max(worst, before > 0 ? after / before - 1.0 : (after > 0 ? failed : 0.0));
  }
  return worst;
}

std::string csv_escape(std::string s) {
  for (char& c : s)
    if (c == '"' || c == '\n' || c == '\r') c = '\'';
  return "\"" + s + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adrc-tune: tune scenario keys of the 2DOF mass-spring-damper loop with NLopt.\n"
               "Objective: the worst last-phase band max|e1| over the scenarios (p90 over seeded plant draws with "
               "--robust; with --goal each band over its goal first), with --u-max subject to max|u| in the band windows <= u_max."};
  std::vector<std::string> files, params, sets, goal_args;
  std::string out, algorithm = "cobyla";
  double u_max = 0, xtol = 1e-4, spread = 0.1;
  long budget = 100, robust = 0, seed = 1;
  unsigned threads = 0;
  bool stages = false, progress = false;
  double mc_ratio = 0;
  long recheck_copies = 0, copies = 0;
  double digit_step = 1e-9;
  app.add_option("scenario", files, "scenario files (JSON; adrc-sim --print-scenario NAME writes one)")->required();
  app.add_option("--param", params, "a number key to tune and its bounds, KEY=LO:HI (repeatable)")->required()->type_name("KEY=LO:HI");
  app.add_option("--out", out, "output directory (must exist)")->required()->type_name("DIR");
  app.add_option("--u-max", u_max, "constraint: max|u| in the last phase's band windows <= this [V] (0 = none)")->check(CLI::NonNegativeNumber);
  app.add_option("--algorithm", algorithm, "cobyla (default; the constraint natively), bobyqa, neldermead, sbplx or direct (box only; "
                                           "a constraint through NLopt's augmented Lagrangian; direct = DIRECT-L, a global "
                                           "search that starts at the box's centre)");
  app.add_option("--budget", budget, "number of evaluations [100]");
  app.add_option("--xtol", xtol, "stop when a step changes every normalized parameter by less [1e-4]");
  app.add_option("--robust", robust, "N > 0: the p90 over N seeded plant draws per scenario [0 = the nominal plant]");
  app.add_option("--spread", spread, "with --robust: relative half-width of the draws of all 8 plant parameters [0.1]");
  app.add_option("--seed", seed, "seed of the draws and of NLopt [1]");
  app.add_option("--threads", threads, "worker threads, 0 = all cores [0]");
  app.add_option("--set", sets, "override a key in every scenario, e.g. --set simulation.t_final=20 (repeatable)")->type_name("KEY=VALUE");
  app.add_option("--goal", goal_args, "NAME=BAND: divide scenario NAME's band by its goal BAND [m]; one for every scenario or "
                                      "none; the objective becomes the worst band/goal ratio [1] (repeatable)")
      ->type_name("NAME=BAND");
  app.add_flag("--stages", stages, "constraint: every compensation stage lowers the band, i.e. the worst band_k/band_(k-1) - 1 "
                                   "over the scenarios' phases <= 0 (p90 over the draws with --robust)");
  app.add_option("--mc-ratio", mc_ratio, "R > 0, with --robust and --goal: the objective is the worst over the scenarios of "
                                       "max(nominal band/goal, p95 of the draws' bands/(R * nominal band)) [1], issue 11's goals as one number")
      ->check(CLI::PositiveNumber);
  app.add_option("--recheck", recheck_copies, "J > 0: after the search, evaluate J copies of the best with every tuned parameter "
                                             "perturbed in its last digits, p*(1 + s*step), s = +1, -1, +2, -2, ... (the "
                                             "spread of their objectives is how much of the best is the luck of its digits; "
                                             "J evaluations beyond the budget) [0]");
  app.add_option("--copies", copies, "J > 0: every candidate's objective and constraints are the worst over it and J copies "
                                   "perturbed in their last digits as --recheck's (J + 1 times the runs), so that the "
                                   "search does not follow the luck of a candidate's digits [0]");
  app.add_option("--digit-step", digit_step, "the relative step of --recheck's and --copies' copies, in (0, 1e-3] [1e-9]");
  app.add_flag("--progress", progress, "one line per evaluation on stderr (its number, objective, max|u| and the seconds since the "
                                       "search began), also when stderr is not a terminal, e.g. a long round's log");
  app.footer("Exit codes: 0 success; 2 bad usage or input; 3 no candidate met the constraints; 1 other errors (I/O).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    std::vector<Scenario> scenarios;
    for (const auto& f : files) {
      Scenario s = adrc_cli::load_scenario_file(f);
      for (const auto& a : sets) adrc_cli::apply_override(s, a);
      try {
        s.validate();
      } catch (const adrc::invalid_argument& e) {
        throw adrc::invalid_argument(f + (sets.empty() ? ": " : " with --set: ") + e.what());
      }
      scenarios.push_back(s);
    }
    std::vector<Param> ps;
    for (const auto& t : params) {
      ps.push_back(parse_param(t, scenarios, files));
      for (std::size_t j = 0; j + 1 < ps.size(); ++j)
        if (ps[j].box.name == ps.back().box.name) throw adrc::invalid_argument("--param " + ps.back().box.name + " is given twice");
    }
    const std::vector<double> goals = parse_goals(goal_args, scenarios, files);
    // What each scenario's band is divided by: its goal, or 1 (the band itself, [m]).
    const std::vector<double> scale = goals.empty() ? std::vector<double>(scenarios.size(), 1.0) : goals;
    const char* const unit = goals.empty() ? "m" : "band/goal";
    if (budget <= 0) throw adrc::invalid_argument("--budget must be > 0, got " + std::to_string(budget));
    if (robust < 0) throw adrc::invalid_argument("--robust must be >= 0, got " + std::to_string(robust));
    if (seed < 0) throw adrc::invalid_argument("--seed must be >= 0, got " + std::to_string(seed));
    if (recheck_copies < 0) throw adrc::invalid_argument("--recheck must be >= 0, got " + std::to_string(recheck_copies));
    if (copies < 0) throw adrc::invalid_argument("--copies must be >= 0, got " + std::to_string(copies));
    if (!(digit_step > 0 && digit_step <= 1e-3))
      throw adrc::invalid_argument("--digit-step must be in (0, 1e-3], got " + adrc::detail::format_value(digit_step));
    if (mc_ratio > 0 && robust == 0)
      throw adrc::invalid_argument("--mc-ratio needs --robust N (the draws whose p95 it compares with the nominal band)");
    if (mc_ratio > 0 && goals.empty())
      throw adrc::invalid_argument("--mc-ratio needs --goal for every scenario (its objective compares each nominal band with its goal)");
    adrc::sim::MonteCarloSpec draws;  // only its seed and spread are used
    draws.seed = static_cast<std::uint64_t>(seed);
    draws.spread = adrc::sim::ParameterSpread::all(spread);
    draws.spread.validate();
    adrc::sim::TuneOptions opt;
    opt.algorithm = adrc::sim::tune_algorithm(algorithm);
    opt.budget = budget;
    opt.xtol_rel = xtol;
    opt.seed = static_cast<std::uint64_t>(seed);
    // Constraint 0: max|u| (with --u-max); then the stage constraint (with --stages).
    const int u_index = u_max > 0 ? 0 : -1;
    const int stage_index = stages ? u_index + 1 : -1;
    opt.constraints = std::max(u_index, stage_index) + 1;
    // A diverged draw counts as a 10 m band (and 10 V); with goals that is 10 m over the tightest
    // goal, so a failed candidate stays worse than every valid one.
    constexpr double kFailedBand = 10.0;
    opt.failure_objective = kFailedBand / *std::min_element(scale.begin(), scale.end());
    opt.validate();
    adrc::sim::require_writable_directory(out);
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());

    const long n_draws = robust > 0 ? robust : 1;
    const bool ratio_mode = mc_ratio > 0;
    // With --mc-ratio, draw index n_draws is the nominal plant.
    // The runs of one point (the candidate or one of its --copies): every scenario on each draw
    // and, with --mc-ratio, on the nominal plant.
    const std::size_t per_point = scenarios.size() * static_cast<std::size_t>(n_draws + (ratio_mode ? 1 : 0));
    auto with = [&](Scenario s, const std::vector<double>& p) {
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const adrc::sim::ScenarioValue v(p[i]);
        ps[i].key->check(v);
        adrc::sim::assign(s, *ps[i].key, v);
      }
      return s;
    };
    // On a terminal without --progress: one line rewritten per evaluation. With --progress: one
    // full line each, flushed, so that a redirected long round shows how far it is.
    const bool tty = !progress && ::isatty(STDERR_FILENO) != 0;
    const auto search_start = std::chrono::steady_clock::now();
    const std::string printed_unit = goals.empty() ? "m" : std::string("(") + unit + ")";
    long count = 0;
    // g_u of every evaluation in order, also without --u-max (then it is max|u| itself); a failed
    // candidate's stays at the failure value. The tuner evaluates one candidate at a time.
    std::vector<double> u_values;
    // With --mc-ratio: per evaluation, each scenario's nominal band and p95 over the draws [m].
    struct RatioDetail {
      std::vector<double> nominal, p95;
    };
    std::vector<RatioDetail> ratio_details;
    std::vector<adrc::sim::TuneParameter> boxes;
    for (const auto& p : ps) boxes.push_back(p.box);
    // The candidate and its --copies digit copies, each (N [+ 1]) × scenarios runs.
    const long n_points = copies + 1;
    // One point's runs summarized: the objective, the worst max|u| [V], the stage value, and
    // with --mc-ratio each scenario's nominal band and p95.
    struct PointValue {
      double objective = 0, u_worst = 0, stage_value = 0;
      RatioDetail detail;
    };
    auto summarize = [&](const std::vector<double>& band, const std::vector<double>& umax, const std::vector<double>& stage,
                         std::size_t offset) {
      PointValue pv;
      const double none = -std::numeric_limits<double>::infinity();
      std::vector<double> wb(static_cast<std::size_t>(n_draws), 0.0), wu(static_cast<std::size_t>(n_draws), 0.0),
          ws(static_cast<std::size_t>(n_draws), none);
      const std::size_t n_drawn = scenarios.size() * static_cast<std::size_t>(n_draws);
      for (std::size_t j = 0; j < n_drawn; ++j) {
        const std::size_t d = j / scenarios.size();
        wb[d] = std::max(wb[d], band[offset + j]);
        wu[d] = std::max(wu[d], umax[offset + j]);
        ws[d] = std::max(ws[d], stage[offset + j]);
      }
      if (stages && *std::max_element(ws.begin(), ws.end()) == none)
        throw UsageError("--stages: no scenario has a compensation stage (each run ends in its first phase: see "
                         "schedule.gamma_on, schedule.psi_on and simulation.t_final)");
      pv.objective = robust > 0 ? percentile90(wb) : wb[0];
      pv.u_worst = robust > 0 ? percentile90(wu) : wu[0];  // [V]
      pv.stage_value = robust > 0 ? percentile90(ws) : ws[0];
      if (ratio_mode) {
        pv.objective = 0;
        pv.stage_value = none;
        for (std::size_t si = 0; si < scenarios.size(); ++si) {
          const std::size_t j0 = offset + n_drawn + si;  // the nominal run
          std::vector<double> drawn;
          for (long d = 0; d < n_draws; ++d) drawn.push_back(band[offset + static_cast<std::size_t>(d) * scenarios.size() + si]);
          std::sort(drawn.begin(), drawn.end());
          const double p95 = adrc::sim::percentile_sorted(drawn, 0.95);
          const double ratio = band[j0] > 0 ? p95 / (mc_ratio * band[j0]) : (p95 > 0 ? opt.failure_objective : 0.0);
          pv.objective = std::max({pv.objective, band[j0], std::min(ratio, opt.failure_objective)});
          pv.u_worst = std::max(pv.u_worst, umax[j0]);  // the nominal runs' max|u| too
          pv.stage_value = std::max(pv.stage_value, stage[j0]);
          pv.detail.nominal.push_back(band[j0] * scale[si]);
          pv.detail.p95.push_back(p95 * scale[si]);
        }
      }
      return pv;
    };
    auto evaluate = [&](const std::vector<double>& p) {
      u_values.push_back(opt.failure_objective);
      if (ratio_mode) ratio_details.emplace_back();
      std::vector<std::vector<double>> points{p};
      for (long c = 1; c <= copies; ++c) points.push_back(adrc::sim::digit_copy(boxes, p, c, digit_step));
      const std::size_t all = per_point * static_cast<std::size_t>(n_points);
      std::vector<double> band(all), umax(all), stage(all);
      adrc::sim::parallel_for(all, threads, [&](std::size_t j) {
        const std::size_t c = j / per_point, jj = j % per_point;
        const std::size_t si = jj % scenarios.size();
        const long d = static_cast<long>(jj / scenarios.size());
        Scenario s = with(scenarios[si], points[c]);
        if (robust > 0 && d < n_draws) {
          const adrc::PlantParameters<double> t = adrc::sim::draw_parameters(draws, s.plant, d);
          const double v[8] = {t.m1, t.m2, t.k1, t.k2, t.b1, t.b2, t.ka, t.d};
          for (int i = 0; i < 8; ++i) s.truth[adrc::sim::ParameterSpread::kNames[i]] = v[i];
        }
        s.validate();
        adrc::sim::RunOutput o;
        o.keep_rows = false;
        try {
          const adrc::sim::RunResult r = adrc::sim::run_scenario(s, o);
          band[j] = r.phases.back().max_abs_e1 / scale[si];
          umax[j] = r.phases.back().max_abs_u_band;
          stage[j] = worst_stage_change(r.phases, kFailedBand);
        } catch (const adrc::solver_error&) {
          if (robust == 0 || d == n_draws) throw;  // a nominal run diverged: a bad candidate
          band[j] = kFailedBand / scale[si];
          umax[j] = kFailedBand;
          stage[j] = kFailedBand;
        }
      });
      // With --copies: the worst point's objective and detail, the worst max|u| and stage value.
      PointValue worst = summarize(band, umax, stage, 0);
      for (long c = 1; c < n_points; ++c) {
        PointValue pv = summarize(band, umax, stage, static_cast<std::size_t>(c) * per_point);
        worst.u_worst = std::max(worst.u_worst, pv.u_worst);
        worst.stage_value = std::max(worst.stage_value, pv.stage_value);
        if (pv.objective > worst.objective) {
          worst.objective = pv.objective;
          worst.detail = std::move(pv.detail);
        }
      }
      adrc::sim::TuneValue v;
      v.objective = worst.objective;
      if (ratio_mode) ratio_details.back() = worst.detail;
      const double u_value = worst.u_worst - u_max;
      u_values.back() = u_value;
      v.constraints.assign(static_cast<std::size_t>(opt.constraints), 0.0);
      if (u_index >= 0) v.constraints[static_cast<std::size_t>(u_index)] = u_value;
      if (stage_index >= 0) v.constraints[static_cast<std::size_t>(stage_index)] = worst.stage_value;
      ++count;
      if (tty) std::fprintf(stderr, "\r  evaluation %ld: objective %.4g %s   ", count, v.objective, printed_unit.c_str());
      if (progress) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - search_start).count();
        std::fprintf(stderr, "adrc-tune: evaluation %ld of %ld: objective %.6g %s, max|u| %.4g V, %.1f s\n", count, budget,
                     v.objective, printed_unit.c_str(), worst.u_worst, elapsed);
        std::fflush(stderr);
      }
      return v;
    };
    const adrc::sim::TuneResult res = adrc::sim::tune(boxes, evaluate, opt);
    if (tty) std::fprintf(stderr, "\n");
    // The recheck's evaluations follow the search's in u_values and ratio_details.
    const std::optional<adrc::sim::TuneRecheck> recheck =
        recheck_copies > 0 ? std::optional(adrc::sim::recheck(boxes, evaluate, res, opt, recheck_copies, digit_step)) : std::nullopt;
    if (tty && recheck) std::fprintf(stderr, "\n");

    // Outputs (DIR/best only now: a search stopped by an error leaves nothing behind).
    std::filesystem::create_directories(std::filesystem::path(out) / "best");
    std::string goal_text;
    for (std::size_t i = 0; i < goals.size(); ++i)
      goal_text += (i ? ", " : "") + scenarios[i].name + " " + adrc::detail::format_value(goals[i]) + " m";
    const std::string objective = ratio_mode
        ? "the worst over the scenarios of max(b0/goal, p95/(" + adrc::detail::format_value(mc_ratio) +
              "·b0)) [1]: b0 the nominal plant's last-phase band max|e1| [m], goal its goal (" + goal_text +
              "), p95 the 95th percentile of that band over " + std::to_string(robust) + " plant draws (±" +
              adrc::detail::format_value(100 * spread) + " % in m1 m2 k1 k2 b1 b2 ka d, seed " + std::to_string(seed) +
              "); <= 1: every band goal met nominally and every p95 within " + adrc::detail::format_value(mc_ratio) +
              "x its nominal band"
        : std::string(robust > 0 ? "p90 over " + std::to_string(robust) + " plant draws (±" +
                                                               adrc::detail::format_value(100 * spread) + " % in m1 m2 k1 k2 b1 b2 ka d, seed " +
                                                               std::to_string(seed) + ") of " : "") +
                                  (goals.empty() ? "the worst over the scenarios of the last phase's band max|e1| [m]"
                                                 : "the worst over the scenarios of the last phase's band max|e1| divided by its goal (" +
                                                       goal_text + ") [1]");
    const std::string objective_text =
        objective + (copies > 0 ? "; each candidate's objective and constraints the worst over it and " + std::to_string(copies) +
                                      " copies perturbed by ±k·" + adrc::detail::format_value(digit_step) + " relative (--copies)"
                                : std::string());
    std::string constraint;
    const std::string p90 = robust > 0 ? "p90 of " : "";
    if (u_max > 0)
      constraint = (ratio_mode ? "the larger of the nominal runs' and the p90 over the draws of " : p90) +
                   "the worst max|u| over the last phase's band windows <= " + adrc::detail::format_value(u_max) + " V";
    if (stages)
      constraint += (constraint.empty() ? "" : "; ") + (ratio_mode ? std::string("on the nominal runs, ") : p90) +
                    "the worst band_k/band_(k-1) - 1 over the scenarios' compensation stages <= 0 [1] "
                    "(every stage lowers the band)";
    if (constraint.empty()) constraint = "none";
    // The history's evaluation i (1-based): its g_u, and its stage value (with --stages).
    auto u_of = [&](long i) { return u_values.at(static_cast<std::size_t>(i - 1)); };
    auto stage_of = [&](const adrc::sim::TuneValue& v) { return v.constraints.at(static_cast<std::size_t>(stage_index)); };
    adrc::sim::JsonWriter w;
    w.begin_object();
    w.field("objective", objective_text).field("objective_unit", unit).field("constraint", constraint);
    if (!goals.empty()) {
      w.key("goals").begin_object();
      for (std::size_t i = 0; i < goals.size(); ++i) w.field(scenarios[i].name, goals[i]);
      w.end_object();
    }
    w.field("algorithm", adrc::sim::to_string(opt.algorithm)).field("budget", budget).field("xtol_rel", xtol);
    w.field("seed", seed).field("robust_draws", robust);
    if (ratio_mode) w.field("mc_ratio", mc_ratio);
    w.field("copies", copies).field("digit_step", digit_step);
    w.field("threads", static_cast<long>(threads));
    w.key("scenarios").begin_array();
    for (const auto& f : files) w.value(f);
    w.end_array();
    w.key("parameters").begin_array();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      w.begin_object();
      w.field("key", ps[i].box.name).field("unit", ps[i].key->unit).field("lower", ps[i].box.lower);
      w.field("upper", ps[i].box.upper).field("start", ps[i].box.start).field("best", res.best_p[i]);
      w.end_object();
    }
    w.end_array();
    const auto& first = res.history.front();
    w.key("start").begin_object().field("objective", first.value.objective).field("constraint", u_of(first.index));
    if (stages) w.field("stage_constraint", stage_of(first.value));
    w.field("feasible", first.feasible).end_object();
    w.key("best").begin_object().field("objective", res.best.objective).field("constraint", u_of(res.best_index));
    if (stages) w.field("stage_constraint", stage_of(res.best));
    w.field("feasible", res.best_feasible).field("evaluation", res.best_index);
    if (ratio_mode) {  // the two terms of the objective, per scenario, at the best candidate
      const RatioDetail& detail = ratio_details.at(static_cast<std::size_t>(res.best_index - 1));
      w.key("per_scenario").begin_array();
      for (std::size_t i = 0; i < detail.nominal.size(); ++i) {
        w.begin_object().field("name", scenarios[i].name).field("nominal_band", detail.nominal[i]);
        w.field("band_over_goal", detail.nominal[i] / goals[i]).field("p95_band", detail.p95[i]);
        if (detail.nominal[i] > 0) w.field("p95_over_nominal", detail.p95[i] / detail.nominal[i]);
        w.end_object();
      }
      w.end_array();
    }
    w.end_object();
    if (recheck) {  // the best in its last digits: each copy's multiplier, objective, constraint
      w.key("recheck").begin_object().field("relative_step", recheck->relative_step);
      w.field("copies", static_cast<long>(recheck->copies.size())).field("feasible", recheck->feasible);
      w.field("min_objective", recheck->min_objective).field("max_objective", recheck->max_objective);
      w.key("evaluations").begin_array();
      for (std::size_t k = 0; k < recheck->copies.size(); ++k) {
        const auto& e = recheck->copies[k];
        const std::size_t at = res.history.size() + k;  // this copy's entry in u_values, ratio_details
        w.begin_object().field("multiplier", recheck->multipliers[k]).field("objective", e.value.objective);
        w.field("constraint", u_values.at(at)).field("feasible", e.feasible);
        if (!e.failure.empty()) w.field("failure", e.failure);
        if (ratio_mode && e.failure.empty()) {
          const RatioDetail& detail = ratio_details.at(at);
          w.key("p95_over_nominal").begin_object();
          for (std::size_t i = 0; i < detail.nominal.size(); ++i)
            if (detail.nominal[i] > 0) w.field(scenarios[i].name, detail.p95[i] / detail.nominal[i]);
          w.end_object();
        }
        w.end_object();
      }
      w.end_array().end_object();
    }
    long failed = 0;
    for (const auto& e : res.history) failed += !e.failure.empty();
    w.field("evaluations", res.evaluations).field("failed_candidates", failed);
    w.field("stop_reason", res.stop_reason).field("wall_s", res.wall_s);
    w.end_object();
    std::string csv = "evaluation";
    for (const auto& p : ps) {  // a unit such as "m, m/s" has a comma: quote that column's name
      const std::string name = p.box.name + (p.key->unit.empty() ? "" : " [" + p.key->unit + "]");
      csv += "," + (name.find_first_of(",\"") == std::string::npos ? name : csv_escape(name));
    }
    csv += std::string(",objective [") + unit + "],constraint [V]" + (stages ? ",stage constraint [1]" : "") + ",feasible,failure\n";
    char buf[64];
    for (const auto& e : res.history) {
      csv += std::to_string(e.index);
      for (double x : e.p) {
        std::snprintf(buf, sizeof buf, ",%.17g", x);
        csv += buf;
      }
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g", e.value.objective, u_of(e.index));
      csv += buf;
      if (stages) {
        std::snprintf(buf, sizeof buf, ",%.17g", stage_of(e.value));
        csv += buf;
      }
      csv += std::string(",") + (e.feasible ? "true" : "false") + "," + csv_escape(e.failure) + "\n";
    }
    adrc::sim::write_file_atomically((std::filesystem::path(out) / "summary.json").string(), w.str() + "\n");
    adrc::sim::write_file_atomically((std::filesystem::path(out) / "history.csv").string(), csv);
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      Scenario b = with(scenarios[i], res.best_p);
      const std::string name = b.name.empty() ? "scenario_" + std::to_string(i) : b.name;
      adrc::sim::write_file_atomically((std::filesystem::path(out) / "best" / (name + ".json")).string(),
                                       adrc_cli::scenario_json(b));
    }
    std::printf("objective: %s\nconstraint: %s\n", objective_text.c_str(), constraint.c_str());
    std::printf("%s, %ld evaluations (%ld failed candidates) in %.1f s, stop: %s\n", adrc::sim::to_string(opt.algorithm),
                res.evaluations, failed, res.wall_s, res.stop_reason.c_str());
    std::printf("start: objective %.6g %s%s\n", first.value.objective, printed_unit.c_str(), first.feasible ? "" : " (infeasible)");
    const std::string stage_text = stages ? ", stage constraint " + adrc::detail::format_value(stage_of(res.best)) : "";
    std::printf("best (evaluation %ld): objective %.6g %s, constraint %.6g%s%s\n", res.best_index, res.best.objective,
                printed_unit.c_str(), u_of(res.best_index), stage_text.c_str(), res.best_feasible ? "" : " — NOT FEASIBLE");
    for (std::size_t i = 0; i < ps.size(); ++i)
      std::printf("  %s = %.9g %s\n", ps[i].box.name.c_str(), res.best_p[i], ps[i].key->unit.c_str());
    if (recheck)
      std::printf("recheck: %zu copies of the best perturbed by ±k·%s relative: objective %.6g to %.6g %s, %ld feasible\n",
                  recheck->copies.size(), adrc::detail::format_value(recheck->relative_step).c_str(), recheck->min_objective,
                  recheck->max_objective, printed_unit.c_str(), recheck->feasible);
    std::printf("wrote %s/summary.json, history.csv, best/\n", out.c_str());
    if (!res.best_feasible) {
      std::fprintf(stderr, "adrc-tune: no candidate met the constraints (or every candidate failed); the best shown is not feasible\n");
      return 3;
    }
    return 0;
  } catch (const adrc::invalid_argument& e) {
    std::fprintf(stderr, "adrc-tune: error: %s\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "adrc-tune: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adrc-tune: error: %s\n", e.what());
    return 1;
  }
}
