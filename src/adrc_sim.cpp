// adrc-sim — run any closed-loop scenario from a JSON scenario file (src/scenario_file.hpp).
//
//   adrc-sim SCENARIO.json [--set key=value ...] --out DIR
//   adrc-sim --print-scenario NAME         a built-in paper scenario as an editable file
//                                          (with --controller KIND and --set KEY=VALUE edits)
//   adrc-sim --list-keys [--markdown]      every key with type, unit, default and constraint
// Writes DIR/<name>.csv and DIR/<name>.json (the examples' CSV and summary JSON) atomically and
// prints a one-screen summary. DIR must exist and be writable; it is checked before the run.
// Exit codes: 0 success; 2 bad usage or input (file, key, value, constraint named; an output
// that would not fit the output directory's free space); 3 solver failure (t, flag name, last
// good state); 4 stopped by --max-wall (the simulated time reached is printed, no files
// written); 1 anything else (I/O: unwritable, disk full).
// Memory does not grow with the horizon: rows stream to the CSV file as they are produced.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "adrc/cascade_analysis.hpp"
#include "scenario_file.hpp"

namespace {

std::string run_names() {
  std::string s;
  for (const auto& r : adrc::sim::paper_runs()) s += "\n  " + r.name;
  return s;
}

/// sc with the --set overrides applied, validated; errors name `what` (the file or run name).
void apply_overrides(adrc::sim::Scenario& sc, const std::vector<std::string>& sets, const std::string& what) {
  for (const auto& a : sets) adrc_cli::apply_override(sc, a);
  try {
    sc.validate();
  } catch (const adrc::invalid_argument& e) {
    throw adrc::invalid_argument(what + " with --set: " + e.what());
  }
}

int run(const std::string& file, const std::vector<std::string>& sets, const std::string& out,
        double max_wall) {
  adrc::sim::Scenario sc = adrc_cli::load_scenario_file(file);
  apply_overrides(sc, sets, file);
  adrc::sim::require_writable_directory(out);
  adrc::sim::require_space_for_csv(out, sc.simulation.num_outputs() + 1);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  bool shown = false;
  const double horizon = sc.simulation.t_final;
  auto progress = [&](double t) {
    if (!tty) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(200)) return;
    const double el = std::chrono::duration<double>(now - start).count();
    if (el < 2.0) return;  // short runs stay quiet
    last = now;
    shown = true;
    const double frac = t / horizon;
    std::fprintf(stderr, "\r  t = %.1f / %.1f s  (%.0f %%)  ETA %.0f s   ", t, horizon, 100 * frac,
                 frac > 0 ? el * (1 - frac) / frac : 0.0);
  };
  const std::filesystem::path dir(out);
  // Rows stream into the CSV file (constant memory); it appears only when the run completes.
  const adrc::sim::RowLayout layout = adrc::sim::row_layout(sc.controller);
  adrc::sim::CsvWriter csv((dir / (sc.name + ".csv")).string(), layout);
  adrc::sim::RunOutput output;
  output.keep_rows = false;
  output.on_row = [&csv](const adrc::sim::Row& r) { csv.write(r); };
  output.progress = progress;
  output.max_wall_s = max_wall;
  const adrc::sim::RunResult res = adrc::sim::run_scenario(sc, output);
  if (shown) std::fprintf(stderr, "\n");
  if (res.layout.signals != layout.signals)  // a CSV whose header misnames the run's columns is never written
    throw std::logic_error("adrc-sim: the CSV layout of controller '" + std::string(adrc::sim::to_string(sc.controller.kind)) +
                           "' is not the layout of the form the run built");
  csv.commit();
  adrc::sim::write_file_atomically((dir / (sc.name + ".json")).string(), adrc::sim::summary_json(res));
  const char* kind = sc.solver.kind == adrc::sim::SolverKind::Cvode   ? "CVODE BDF"
                     : sc.solver.kind == adrc::sim::SolverKind::Euler ? "explicit Euler"
                                                                      : "sampled-data emulation";
  std::printf("%s: %s, d = %g m, %s reference, %.1f s simulated in %.2f s wall\n", sc.name.c_str(),
              kind, sc.plant.d, adrc::sim::to_string(sc.reference.kind), sc.simulation.t_final,
              res.wall_s);
  for (const auto& p : res.phases)
    std::printf("  %-10s [%5.1f, %5.1f] s  max|e1| = %.4e m  max|u| = %.3f V\n", p.name.c_str(),
                p.t0, p.t1, p.max_abs_e1, p.max_abs_u);
  if (sc.paper_error > 0)
    std::printf("  paper (%s): %s\n", sc.figure.c_str(), sc.paper_claim.c_str());
  std::printf("wrote %s/%s.csv (%zu rows) and %s/%s.json\n", out.c_str(), sc.name.c_str(),
              csv.rows(), out.c_str(), sc.name.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit shows up as a write error, not a kill
  CLI::App app{"adrc-sim: run a closed-loop scenario of the 2DOF mass-spring-damper with backlash "
               "under ADRC.\nKeys, units and defaults: adrc-sim --list-keys (docs/cli.md)."};
  std::string file, out, print_name, print_controller;
  std::vector<std::string> sets;
  double max_wall = 0, inner_ts = 0;
  bool list_keys = false, markdown = false;
  app.add_option("scenario", file, "scenario file (JSON); see --print-scenario for an example");
  app.add_option("--set", sets, "override one key, e.g. --set plant.d=0.005 (repeatable)")
      ->type_name("KEY=VALUE");
  app.add_option("--out", out, "output directory (must exist): DIR/<name>.csv and DIR/<name>.json")
      ->type_name("DIR");
  app.add_option("--print-scenario", print_name,
                 "print a built-in paper scenario as an editable file; one of the names below, or one "
                 "of them with the suffix _improved (the improved design, docs/improved.md):" + run_names())
      ->type_name("NAME");
  app.add_option("--controller", print_controller,
                 "with --print-scenario: the controller of the printed scenario (paper_adrc, ladrc, pid, backlash_inverse "
                 "or play_inverse; its parameters at their tuning-rule defaults)")
      ->type_name("KIND");
  app.add_option("--inner-gains-for-ts", inner_ts,
                 "with --print-scenario: replace gains.kp2, gains.kd2 by the inner-loop rule for this controller "
                 "sample time (adrc::inner_gains_for_sample_time, docs/sample_rate.md), from the scenario's "
                 "nominal plant, before any --set; paper cascade controllers only")
      ->type_name("TS")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-wall", max_wall,
                 "stop the run after this many seconds of wall time (exit 4, no output files)")
      ->type_name("SECONDS")
      ->check(CLI::PositiveNumber);
  app.add_flag("--list-keys", list_keys, "list every scenario key with type, unit, default, constraint");
  app.add_flag("--markdown", markdown, "with --list-keys: as the markdown table of docs/cli.md");
  app.footer(
      "Exit codes: 0 success; 2 bad usage or input; 3 solver failure (t, flag, last good state);\n"
      "4 stopped by --max-wall (simulated time reached); 1 other errors (I/O).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (list_keys) {
      if (markdown) {
        std::fputs(adrc_cli::keys_markdown().c_str(), stdout);
      } else {
        for (const auto& k : adrc::sim::scenario_keys())
          std::printf("%-28s %-22s %-8s default %-14s %s%s%s%s%s\n", k.key.c_str(), k.type_name().c_str(),
                      k.unit.c_str(), adrc_cli::default_text(k).c_str(), k.help.c_str(),
                      k.constraint_text().empty() ? "" : "; ", k.constraint_text().c_str(),
                      k.applies_to.empty() ? "" : "; only with ", k.applies_to.c_str());
      }
      return 0;
    }
    if (inner_ts > 0 && print_name.empty())
      throw adrc::invalid_argument("--inner-gains-for-ts applies only with --print-scenario");
    if (!print_controller.empty() && print_name.empty())
      throw adrc::invalid_argument("--controller applies only with --print-scenario (in a scenario file, set controller.kind)");
    if (!print_name.empty()) {
      adrc::sim::Scenario sc = adrc::sim::named_scenario(print_name);
      if (!print_controller.empty()) {
        const adrc::sim::ScenarioKey* k = adrc::sim::find_scenario_key("controller.kind");
        if (std::find(k->choices.begin(), k->choices.end(), print_controller) == k->choices.end())
          throw adrc::invalid_argument("--controller " + print_controller + ": must be one of " + k->type_name());
        k->set(sc, adrc::sim::ScenarioValue(print_controller));
        // The controller's rule for this scenario's plant, told the actuator limit of a sampled run.
        const double u_limit = sc.solver.kind == adrc::sim::SolverKind::Sampled ? sc.solver.sampled.actuator.u_max : 0.0;
        sc.controller = adrc::sim::rule_controller(sc.controller.kind, sc.plant, u_limit);
      }
      // --set edits the printed file (applied after the controller's rule, so they win);
      // the options of a run have nothing to act on here.
      if (!file.empty()) throw adrc::invalid_argument("--print-scenario takes no scenario file (got " + file + ")");
      if (!out.empty()) throw adrc::invalid_argument("--out applies only when running a scenario, not with --print-scenario");
      if (max_wall > 0)
        throw adrc::invalid_argument("--max-wall applies only when running a scenario, not with --print-scenario");
      if (inner_ts > 0) {
        if (!adrc::sim::has_paper_cascade(sc.controller.kind))
          throw adrc::invalid_argument(std::string("--inner-gains-for-ts: controller ") +
                                       adrc::sim::to_string(sc.controller.kind) +
                                       " has no gains.kp2/kd2 (paper cascade controllers only)");
        sc.gains = adrc::inner_gains_for_sample_time(sc.plant, sc.gains, inner_ts).gains;
      }
      apply_overrides(sc, sets, print_name);
      std::fputs(adrc_cli::scenario_json(sc).c_str(), stdout);
      return 0;
    }
    if (file.empty()) throw adrc::invalid_argument("no scenario file given (see --help)");
    if (out.empty()) throw adrc::invalid_argument("--out DIR is required");
    return run(file, sets, out, max_wall);
  } catch (const adrc::invalid_argument& e) {
    std::fprintf(stderr, "adrc-sim: error: %s\n", e.what());
    return 2;
  } catch (const adrc::solver_error& e) {
    std::fprintf(stderr, "adrc-sim: solver failure: %s\n", e.what());
    return 3;
  } catch (const adrc::run_stopped& e) {
    std::fprintf(stderr, "adrc-sim: %s; no output written\n", e.what());
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adrc-sim: error: %s\n", e.what());
    return 1;
  }
}
