// convergence_study — evidence that the reproduction's numbers are converged.
//
// Runs fig08 and fig09 (60 s) with CVODE as the boundary layer ε shrinks over three decades and
// as the tolerances tighten, and with the paper's fixed-step exact-sign Euler (Ts = 1e-5 s and
// 1e-6 s). Writes a markdown table (--out FILE, default stdout only) with every phase's
// max|e1| and the relative difference of the reproduction settings from Euler at 1e-5 s.
// Uses two threads; the runs are independent.
#include "run_paper.hpp"
#include <cstdio>
#include <string>
#include <vector>

#include "parallel.hpp"

namespace {

struct Case {
  std::string run, label;
  adrc::sim::SolverSettings solver;
  bool reproduction = false;
  adrc::sim::RunResult result{};
};

}  // namespace

int main(int argc, char** argv) {
  std::string out_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out_path = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--out FILE]\n", argv[0]);
      return 2;
    }
  }
  const adrc::sim::SolverSettings repro;  // the reproduction's defaults
  std::vector<Case> cases;
  for (const char* run : {"fig08_tracking_d0.001", "fig09_tracking_d0.01"}) {
    for (double eps : {1e-5, 1e-6, 1e-7, 1e-8}) {
      Case c{run, "", repro};
      c.solver.phi.epsilon = eps;
      char buf[96];
      std::snprintf(buf, sizeof buf, "CVODE rtol=%g, tanh eps=%g m", c.solver.cvode.rtol, eps);
      c.label = buf;
      c.reproduction = eps == repro.phi.epsilon;
      cases.push_back(c);
    }
    for (double rtol : {1e-6, 1e-10}) {
      Case c{run, "", repro};
      c.solver.cvode.rtol = rtol;
      char buf[96];
      std::snprintf(buf, sizeof buf, "CVODE rtol=%g, tanh eps=%g m", rtol, repro.phi.epsilon);
      c.label = buf;
      cases.push_back(c);
    }
    for (double scale : {0.1, 0.01}) {
      Case c{run, "", repro};
      c.solver.cvode.atol_scale = scale;
      char buf[96];
      std::snprintf(buf, sizeof buf, "CVODE rtol=%g, atol x%g, tanh eps=%g m", repro.cvode.rtol,
                    scale, repro.phi.epsilon);
      c.label = buf;
      cases.push_back(c);
    }
    {
      Case c{run, "", repro};
      c.solver.cvode.max_order = 5;
      char buf[96];
      std::snprintf(buf, sizeof buf, "CVODE BDF order <= 5, rtol=%g, tanh eps=%g m",
                    repro.cvode.rtol, repro.phi.epsilon);
      c.label = buf;
      cases.push_back(c);
    }
    for (double ts : {1e-5, 1e-6}) {
      Case c{run, "", adrc::sim::euler_settings(ts)};
      char buf[96];
      std::snprintf(buf, sizeof buf, "Euler Ts=%g s, exact sign", ts);
      c.label = buf;
      cases.push_back(c);
    }
  }
  std::vector<std::string> errors(cases.size());
  examples::parallel_for(cases.size(), [&](std::size_t i) {
    try {
      cases[i].result = examples::run_paper(adrc::sim::paper_run(cases[i].run), cases[i].solver);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (!errors[i].empty()) {
      std::fprintf(stderr, "convergence_study: %s / %s failed: %s\n", cases[i].run.c_str(),
                   cases[i].label.c_str(), errors[i].c_str());
      return 3;
    }

  std::string md =
      "| run | solver | max abs e1 none [m] | Gamma [m] | Gamma+Psi [m] | steps | wall [s] |\n"
      "|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const Case& c : cases) {
    const auto& p = c.result.phases;
    std::snprintf(line, sizeof line, "| %s | %s%s | %.5g | %.5g | %.5g | %ld | %.2f |\n",
                  c.run.c_str(), c.label.c_str(), c.reproduction ? " **(reproduction)**" : "",
                  p[0].max_abs_e1, p[1].max_abs_e1, p[2].max_abs_e1,
                  c.solver.kind == adrc::sim::SolverKind::Cvode
                      ? c.result.stats.steps
                      : std::lround(60.0 / c.solver.euler_ts),
                  c.result.wall_s);
    md += line;
  }
  md +=
      "\nRelative difference of the reproduction settings from Euler (Ts = 1e-5 s, exact sign):\n\n"
      "| run | none | Gamma | Gamma+Psi |\n|---|---|---|---|\n";
  for (const char* run : {"fig08_tracking_d0.001", "fig09_tracking_d0.01"}) {
    const Case *cv = nullptr, *eu = nullptr;
    for (const Case& c : cases) {
      if (c.run != run) continue;
      if (c.reproduction) cv = &c;
      if (c.solver.kind == adrc::sim::SolverKind::Euler && c.solver.euler_ts == 1e-5) eu = &c;
    }
    std::string row = std::string("| ") + run;
    for (int k = 0; k < 3; ++k) {
      const double a = cv->result.phases[k].max_abs_e1, b = eu->result.phases[k].max_abs_e1;
      std::snprintf(line, sizeof line, " | %+.2f %%", 100.0 * (a - b) / b);
      row += line;
    }
    md += row + " |\n";
  }
  std::fputs(md.c_str(), stdout);
  if (!out_path.empty()) {
    try {
      adrc::sim::write_file_atomically(out_path, md);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "convergence_study: %s\n", e.what());
      return 1;
    }
  }
  return 0;
}
