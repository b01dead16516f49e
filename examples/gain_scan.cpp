// gain_scan — the nonlinear closed loop (backlash, sliding observers, compensation schedule)
// for a range of inner-loop gains kp2, kd2, simulated with the paper's exact-sign Euler at
// Ts = 1e-5 s over 60 s. Prints (and with --out FILE writes) a markdown table of every
// phase's max|e1| per run, or the time and state at which the loop diverged.
// Complements the linear analysis of examples/gain_analysis (docs/model.md).
#include <adrc/sim/paper_runs.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "parallel.hpp"

namespace {
struct Case {
  std::string label;
  double kp2, kd2;
  std::string run;
  std::string cell;
};
}  // namespace

int main(int argc, char** argv) {
  std::string out_path;
  if (argc == 3 && std::string(argv[1]) == "--out") {
    out_path = argv[2];
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: %s [--out FILE]\n", argv[0]);
    return 2;
  }
  const adrc::PlantParameters<double> p;
  const double K0 = (p.k1 + p.k2) / p.m1, b1 = p.b1 / p.m1;
  std::vector<std::pair<std::string, std::pair<double, double>>> gains;
  for (double wn : {22.0, 30.0, 50.0, 70.0, 89.106, 150.0, 300.0}) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "wn2 = %.1f, zeta2 = 1", wn);
    gains.push_back({buf, {std::round(wn * wn - K0), std::round((2 * wn - b1) * 100) / 100}});
  }
  for (double kp2 : {300.0, 528.0, 800.0}) gains.push_back({"kd2 = 5", {kp2, 5.0}});
  gains.push_back({"kd2 = 0", {0.0, 0.0}});
  const std::vector<std::string> runs = {"fig08_tracking_d0.001", "fig09_tracking_d0.01",
                                         "fig13_regulation_d0.01"};
  std::vector<Case> cases;
  for (const auto& g : gains)
    for (const auto& r : runs) cases.push_back({g.first, g.second.first, g.second.second, r, ""});
  examples::parallel_for(cases.size(), [&](std::size_t i) {
    Case& c = cases[i];
    const auto& run = adrc::sim::paper_run(c.run);
    const auto solver = adrc::sim::euler_settings(1e-5);
    adrc::ClosedLoopConfig<double> cfg = adrc::sim::paper_config(run, solver);
    cfg.gains.kp2 = c.kp2;
    cfg.gains.kd2 = c.kd2;
    const adrc::ClosedLoop<double> loop(cfg);
    adrc::sim::SimulationOptions opt;
    std::vector<adrc::sim::Row> rows;
    rows.reserve(60001);
    try {
      adrc::sim::simulate_euler(loop, adrc::sim::State12::Zero(), opt, 1e-5,
                                [&](double t, const adrc::sim::State12& x) {
                                  const auto s = loop.evaluate(t, x);
                                  adrc::sim::Row r{};
                                  r.t = t;
                                  r.e1 = s.ctrl.e1;
                                  r.u = s.ctrl.u;
                                  rows.push_back(r);
                                });
      const auto ph =
          adrc::sim::phase_metrics(rows, run.kind, cfg.schedule, 60.0, loop.events(0.0, 60.0));
      char buf[128];
      std::snprintf(buf, sizeof buf, "%.3g / %.3g / %.3g", ph[0].max_abs_e1, ph[1].max_abs_e1,
                    ph[2].max_abs_e1);
      c.cell = buf;
    } catch (const adrc::solver_error& e) {
      char buf[96];
      std::snprintf(
          buf, sizeof buf, "%s at t = %.3f s",
          e.flag_name() == "DIVERGED" ? "diverged (state beyond 10)" : e.flag_name().c_str(),
          e.t());
      c.cell = buf;
    }
  });
  std::string md = "| gains | kp2 [1/s^2] | kd2 [1/s] |";
  for (const auto& r : runs) md += " " + r + ": max abs e1 none / Gamma / Gamma+Psi [m] |";
  md += "\n|---|---|---|";
  for (std::size_t i = 0; i < runs.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t i = 0; i < cases.size(); i += runs.size()) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "| %s | %.0f | %.2f |", cases[i].label.c_str(), cases[i].kp2,
                  cases[i].kd2);
    md += buf;
    for (std::size_t j = 0; j < runs.size(); ++j) md += " " + cases[i + j].cell + " |";
    md += "\n";
  }
  std::fputs(md.c_str(), stdout);
  if (!out_path.empty()) {
    try {
      adrc::sim::write_file_atomically(out_path, md);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gain_scan: %s\n", e.what());
      return 1;
    }
  }
  return 0;
}
