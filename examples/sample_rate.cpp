// sample_rate — the paper's controller at the ECP model 210's own sample rates
// (docs/sample_rate.md). For Ts in {1e-5, 1e-4, 4.42e-4, 8.84e-4, 1.768e-3, 4.42e-3} s and the
// two observer discretizations (adrc/sampled_controller.hpp):
//   explicit  SampledDiscretization::Euler — the paper's dSPACE solver, exact sign;
//   implicit  SampledDiscretization::Implicit — backward Euler with the set-valued sign in closed
//             form, filters by ZOH;
// runs fig10_tracking_d0.001_exp and fig12_tracking_d0.01_exp (the full experiment emulation:
// ZOH plant, encoder, ±10 V behind a 16-bit DAC, play backlash, parameter mismatch) and the
// nominal fig08 loop (ideal sampled loop: nominal plant, smooth backlash, no sensor or actuator
// effects). The gains are the same at every Ts and for both schemes (no Ts-dependent rule).
// Every sample is recorded (output_dt = Ts), so tv_u_per_s is the exact total variation of the
// applied, held voltage. Each row also carries the spectral radius of the sampled inner loop
// (adrc/cascade_analysis.hpp, sampled_inner_loop: nominal plant, the run's gains) — the linear
// prediction of where the loop stops working. The baselines of docs/comparison.md (cascaded
// LADRC and PID at their rules' defaults, told the ±10 V limit on the _exp runs) run the same
// cases with their own sampled forms (scheme "zoh": the ZOH current-estimator ESO, the exact-ZOH
// derivative filters), also with the same parameters at every Ts. Writes DIR/sweep.json (a list
// of rows), DIR/sweep.csv and DIR/table.md.
#include "run_paper.hpp"

#include <adrc/cascade_analysis.hpp>
#include <adrc/sim/scenario.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "parallel.hpp"

namespace {

struct Case {
  std::string run;
  adrc::sim::ControllerSpec controller{};
  bool nominal_loop = false;  ///< the ideal sampled fig08 loop instead of the experiment emulation
  bool improved = false;      ///< the improved design at its one setting (docs/improved.md)
  adrc::SampledDiscretization scheme = adrc::SampledDiscretization::Euler;
  double ts = 0;
  bool diverged = false;
  std::string error;
  adrc::sim::RunResult res{};
};

const char* scheme_name(const Case& c) {
  if (c.controller.kind != adrc::sim::ControllerKind::PaperAdrc && !c.improved) return "zoh";
  return c.scheme == adrc::SampledDiscretization::Implicit ? "implicit" : "explicit";
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  double t_final = 60.0;  // --t-final: a shorter horizon for the smoke test
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--t-final" && i + 1 < argc) {
      char* end = nullptr;
      t_final = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(t_final > 0) || !std::isfinite(t_final)) {
        std::fprintf(stderr, "sample_rate: --t-final must be a positive number of seconds, not '%s'\n", argv[i]);
        return 2;
      }
    } else {
      dir.clear();
      break;
    }
  }
  if (dir.empty()) {
    std::fprintf(stderr, "usage: %s --out DIR [--t-final SECONDS]\n", argv[0]);
    return 2;
  }
  try {
    adrc::sim::require_writable_directory(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sample_rate: %s\n", e.what());
    return 1;
  }
  const std::vector<double> rates = {1e-5, 1e-4, 4.42e-4, 8.84e-4, 1.768e-3, 4.42e-3};
  std::vector<Case> cases;
  // The paper's controller, then the improved design (play inverse and super-twisting observers
  // at adrc::sim::kImprovedSetting), each with the two observer schemes: the improved design's
  // observers are the paper's plus the super-twisting term, which both schemes discretize.
  for (bool improved : {false, true})
    for (const char* run : {"fig10_tracking_d0.001_exp", "fig12_tracking_d0.01_exp", "fig08_tracking_d0.001"})
      for (auto scheme : {adrc::SampledDiscretization::Euler, adrc::SampledDiscretization::Implicit})
        for (double ts : rates) {
          Case c;
          c.run = run;
          c.nominal_loop = std::string(run).find("_exp") == std::string::npos;
          c.improved = improved;
          if (improved) c.controller = adrc::sim::improved_scenario(adrc::sim::paper_run(run)).controller;
          c.scheme = scheme;
          c.ts = ts;
          cases.push_back(c);
        }
  using adrc::sim::ControllerKind;
  for (const char* run : {"fig10_tracking_d0.001_exp", "fig12_tracking_d0.01_exp", "fig08_tracking_d0.001"})
    for (ControllerKind k : {ControllerKind::Ladrc, ControllerKind::Pid})
      for (double ts : rates) {
        Case c;
        c.run = run;
        c.nominal_loop = std::string(run).find("_exp") == std::string::npos;
        c.controller = adrc::sim::rule_controller(
            k, adrc::PlantParameters<double>{},
            c.nominal_loop ? 0.0 : adrc::sim::SampledOptions::experiment().actuator.u_max);
        c.ts = ts;
        cases.push_back(c);
      }
  // Longest first: the 1e-5 s runs record 6e6 samples each.
  examples::parallel_for(cases.size(), [&](std::size_t i) {
    Case& c = cases[i];
    adrc::sim::SampledOptions so =
        c.nominal_loop ? adrc::sim::SampledOptions::ideal(c.ts) : adrc::sim::SampledOptions::experiment();
    so.ts = c.ts;
    so.discretization = c.scheme;
    adrc::sim::SimulationOptions opt;
    opt.output_dt = c.ts;
    opt.t_final = t_final;
    try {
      const adrc::sim::PaperRun& run = adrc::sim::paper_run(c.run);
      const adrc::sim::SolverSettings s = adrc::sim::experiment_settings(so);
      adrc::sim::RunOutput out;
      out.keep_rows = false;
      if (c.improved) {
        adrc::sim::Scenario sc = adrc::sim::improved_scenario(run);
        sc.solver = s;
        sc.simulation = opt;
        c.res = adrc::sim::run_scenario(sc, out);
      } else {
        c.res = adrc::sim::run_config(run, adrc::sim::paper_config(run, s), c.controller, s, opt, out);
      }
    } catch (const adrc::solver_error& e) {
      c.diverged = true;
      c.error = e.what();
    } catch (const std::exception& e) {
      c.error = e.what();
    }
  });
  for (const Case& c : cases)
    if (!c.error.empty() && !c.diverged) {
      std::fprintf(stderr, "sample_rate: %s %s %s Ts=%g failed: %s\n", c.run.c_str(),
                   adrc::sim::to_string(c.controller.kind), scheme_name(c),
                   c.ts, c.error.c_str());
      return 3;
    }
  adrc::sim::JsonWriter w;
  std::string csv = "run,controller,scheme,ts_s,band_m,max_abs_u_band_V,tv_u_per_s,diverged,band_none_m,band_gamma_m\n";
  std::string md =
      "| run | controller | scheme | Ts [s] | inner-loop spectral radius | band none [m] | band Gamma [m] | band Gamma+Psi [m] | max abs u band [V] | TV(u) [V/s] |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  w.begin_array();
  char line[512];
  for (const Case& c : cases) {
    const std::string run = c.nominal_loop ? c.run + "_sampled" : c.run;
    w.begin_object();
    const char* ctrl = c.improved ? "improved" : adrc::sim::to_string(c.controller.kind);
    const bool paper = c.controller.kind == adrc::sim::ControllerKind::PaperAdrc;
    w.field("run", run).field("controller", ctrl).field("scheme", scheme_name(c));
    w.field("ts_s", c.ts);
    // The paper cascade's sampled inner loop; not defined for the baselines.
    const double rho = adrc::sampled_inner_loop(adrc::PlantParameters<double>{}, adrc::ControllerGains<double>{}, c.ts)
                           .spectral_radius;
    char rho_text[32] = "–";
    if (paper) {
      w.field("inner_loop_spectral_radius", rho);
      std::snprintf(rho_text, sizeof rho_text, "%.3f", rho);
    } else {
      w.key("inner_loop_spectral_radius").null();
    }
    if (c.diverged) {
      w.key("band_m").null().key("max_abs_u_band_V").null().key("tv_u_per_s").null();
      w.field("diverged", true).field("error", c.error);
      std::snprintf(line, sizeof line, "%s,%s,%s,%.6g,,,,true,,\n", run.c_str(), ctrl, scheme_name(c), c.ts);
      csv += line;
      std::snprintf(line, sizeof line, "| %s | %s | %s | %.4g | %s | diverged | | | | |\n", run.c_str(), ctrl,
                    scheme_name(c), c.ts, rho_text);
      md += line;
    } else {
      const auto& ph = c.res.phases;
      const auto& last = ph.back();
      w.field("band_m", last.max_abs_e1).field("max_abs_u_band_V", last.max_abs_u_band);
      w.field("tv_u_per_s", last.tv_u_band).field("diverged", false);
      w.key("phases").begin_array();
      for (const auto& p : ph) {
        w.begin_object();
        w.field("name", p.name).field("band_m", p.max_abs_e1).field("max_abs_u_band_V", p.max_abs_u_band);
        w.field("tv_u_per_s", p.tv_u_band);
        w.end_object();
      }
      w.end_array();
      w.field("saturated_fraction", c.res.sampled.samples
                                        ? double(c.res.sampled.saturated_samples) / double(c.res.sampled.samples)
                                        : 0.0);
      w.field("wall_s", c.res.wall_s);
      std::snprintf(line, sizeof line, "%s,%s,%s,%.6g,%.9g,%.9g,%.9g,false,%.9g,%.9g\n", run.c_str(), ctrl,
                    scheme_name(c), c.ts, last.max_abs_e1, last.max_abs_u_band, last.tv_u_band,
                    ph[0].max_abs_e1, ph[1].max_abs_e1);
      csv += line;
      std::snprintf(line, sizeof line, "| %s | %s | %s | %.4g | %s | %.3g | %.3g | %.3g | %.3g | %.4g |\n",
                    run.c_str(), ctrl, scheme_name(c), c.ts, rho_text, ph[0].max_abs_e1, ph[1].max_abs_e1, last.max_abs_e1,
                    last.max_abs_u_band, last.tv_u_band);
      md += line;
    }
    w.end_object();
  }
  w.end_array();
  std::fputs(md.c_str(), stdout);
  try {
    adrc::sim::write_file_atomically(dir + "/sweep.json", w.str() + "\n");
    adrc::sim::write_file_atomically(dir + "/sweep.csv", csv);
    adrc::sim::write_file_atomically(dir + "/table.md", md);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sample_rate: %s\n", e.what());
    return 1;
  }
  return 0;
}
