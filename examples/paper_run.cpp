// examples/paper_run.cpp — the shared main() of the paper-run examples (see paper_run.hpp).
// Compiled once into the adrc_example_runs library, so that the closed loop, its AutoDiff
// Jacobian and the CVODE and sampled-data drivers are instantiated once for all examples.
#include "paper_run.hpp"
#include "run_paper.hpp"

#include <adrc/sim/scenario.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace examples {

namespace {
double parse_number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0')
    throw adrc::invalid_argument(flag + " expects a number, got '" + text + "'");
  return v;
}

}  // namespace

int paper_run_main(const char* name, int argc, char** argv) {
  try {
    const adrc::sim::PaperRun& run = adrc::sim::paper_run(name);
    std::string out = "build/reproduce";
    // The same scenario definition as `adrc-sim --print-scenario <run>`.
    adrc::sim::Scenario scenario = adrc::sim::paper_scenario(run);
    for (int i = 1; i < argc; ++i)
      if (std::string(argv[i]) == "--improved") scenario = adrc::sim::improved_scenario(run);
    adrc::sim::SolverSettings& solver = scenario.solver;
    adrc::sim::SimulationOptions& opt = scenario.simulation;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> const char* {
        if (i + 1 >= argc) throw adrc::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--out") {
        out = next();
      } else if (a == "--solver") {
        const std::string s = next();
        if (s == "euler")
          solver = adrc::sim::euler_settings(solver.euler_ts);
        else if (s == "sampled")
          solver = adrc::sim::experiment_settings(solver.sampled);
        else if (s == "cvode")
          solver = adrc::sim::SolverSettings{};
        else
          throw adrc::invalid_argument("--solver must be cvode, euler or sampled, got '" + s + "'");
      } else if (a == "--epsilon") {
        solver.phi.epsilon = parse_number(a, next());
      } else if (a == "--rtol") {
        solver.cvode.rtol = parse_number(a, next());
      } else if (a == "--ts") {
        solver.euler_ts = solver.sampled.ts = parse_number(a, next());
      } else if (a == "--t-final") {
        opt.t_final = parse_number(a, next());
      } else if (a == "--improved") {
        // handled above: the improved design (docs/improved.md), written as <run>_improved
      } else if (a == "--help" || a == "-h") {
        std::printf("usage: %s [--out DIR] [--improved] [--solver cvode|euler|sampled] [--epsilon E] [--rtol R] "
                    "[--ts TS] [--t-final T]\n", argv[0]);
        return 0;
      } else {
        throw adrc::invalid_argument("unknown option '" + a + "' (see --help)");
      }
    }
    const std::filesystem::path dir(out);
    std::error_code ec;
    for (const char* sub : {"csv", "summary"}) {
      std::filesystem::create_directories(dir / sub, ec);
      if (ec) throw adrc::io_error("cannot create '" + (dir / sub).string() + "': " + ec.message());
    }
    // The rows stream into the CSV file as they are produced (constant memory); the file
    // appears when the run has finished.
    const std::string name = scenario.name;
    adrc::sim::CsvWriter csv((dir / "csv" / (name + ".csv")).string(), adrc::sim::row_layout(scenario.controller));
    adrc::sim::RunOutput output;
    output.keep_rows = false;
    output.on_row = [&csv](const adrc::sim::Row& r) { csv.write(r); };
    const auto res = adrc::sim::run_scenario(scenario, output);
    csv.commit();
    adrc::sim::write_file_atomically((dir / "summary" / (name + ".json")).string(),
                                     adrc::sim::summary_json(res));
    const char* kind = solver.kind == adrc::sim::SolverKind::Cvode   ? "CVODE"
                       : solver.kind == adrc::sim::SolverKind::Euler ? "Euler"
                                                                     : "sampled-data emulation";
    std::printf("%s (%s, d = %g m, %s): %.2f s wall", name.c_str(), run.figure.c_str(), run.d,
                kind, res.wall_s);
    if (solver.kind == adrc::sim::SolverKind::Cvode)
      std::printf(", %ld steps, %ld rhs, %ld jac", res.stats.steps, res.stats.rhs_evals,
                  res.stats.jac_evals);
    if (solver.kind == adrc::sim::SolverKind::Sampled)
      std::printf(", %ld samples, limit active in %.3f %%, max|u command| = %.2f V",
                  res.sampled.samples,
                  100.0 * double(res.sampled.saturated_samples) / double(res.sampled.samples),
                  res.sampled.max_abs_u_command);
    std::printf("\n");
    for (const auto& p : res.phases)
      std::printf("  %-10s [%4.0f, %4.0f] s  max|e1| = %.4e m  max|u| = %.3f V\n", p.name.c_str(),
                  p.t0, p.t1, p.max_abs_e1, p.max_abs_u);
    return 0;
  } catch (const adrc::invalid_argument& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 2;
  } catch (const adrc::solver_error& e) {
    std::fprintf(stderr, "%s: solver failure: %s\n", name, e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 1;
  }
}

adrc::sim::RunResult run_paper(const adrc::sim::PaperRun& run, const adrc::sim::SolverSettings& s,
                               const adrc::sim::SimulationOptions& opt) {
  adrc::sim::RunOutput out;
  out.keep_rows = false;  // the studies read the metrics only; memory independent of the rows
  return adrc::sim::run_config(run, adrc::sim::paper_config(run, s), s, opt, out);
}

}  // namespace examples
