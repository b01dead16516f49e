// compare — every controller on the 8 runs (docs/comparison.md): the paper's ADRC, cascaded
// linear ADRC, cascaded PID and the backlash inverse, each with the defaults of the tuning rule
// stated in its header before any run (no controller is tuned further here), and the improved
// design (play_inverse) at its tuned setting (docs/improved.md). The 4 simulations run on CVODE,
// the 4 experiment emulations on the sampled-data emulation, with the reproduction's metrics and
// windows. Writes DIR/table.md, DIR/table.json (a list of rows) and DIR/csv/<run>_<controller>.csv
// (for the overlay figures of scripts/compare_plot.py).
//   compare --out DIR [--mc N]
// With --mc N (N > 0), every controller on each d = 0.01 run also gets the ±10 % Monte Carlo of
// adrc/sim/monte_carlo.hpp (all 8 true parameters, d included; seed 1, so every controller
// meets the same N plants): p50 and p95 of the last-phase band, a diverged run counted as an
// infinite band (p95 is then null when more than 5 % diverge).
#include "run_paper.hpp"

#include <adrc/sim/improved.hpp>

#include <adrc/sim/monte_carlo.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "parallel.hpp"

namespace {

struct Case {
  std::string run;
  adrc::sim::ControllerSpec controller;
  adrc::ControllerGains<double> gains{};  ///< of (35)/(36), for the paper's and the inverses' cascades
  adrc::ObserverGains<double> observer{};  ///< of (27), (28) (the improved design's λ > 0)
  bool improved = false;                   ///< the improved design (its observer switching too)
  adrc::sim::RunResult res{};
  std::string error;
  long mc_n = 0, mc_diverged = 0;  ///< Monte Carlo runs and how many diverged (0: not computed)
  double mc_p50 = 0, mc_p95 = 0;   ///< [m]; +inf when a diverged run sits at the rank
};


}  // namespace

int main(int argc, char** argv) {
  long mc = 0;
  if (argc == 5 && std::string(argv[3]) == "--mc") {
    char* end = nullptr;
    mc = std::strtol(argv[4], &end, 10);
    if (*end != '\0' || mc <= 0) {
      std::fprintf(stderr, "compare: --mc expects a number of runs > 0, got '%s'\n", argv[4]);
      return 2;
    }
  }
  if ((argc != 3 && !(argc == 5 && mc > 0)) || std::string(argv[1]) != "--out") {
    std::fprintf(stderr, "usage: %s --out DIR [--mc N]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir(argv[2]);
  try {
    adrc::sim::require_writable_directory(dir.string());
    std::filesystem::create_directories(dir / "csv");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare: %s\n", e.what());
    return 1;
  }
  using adrc::sim::ControllerKind;
  std::vector<Case> cases;
  for (const auto& run : adrc::sim::paper_runs())
    for (ControllerKind k : {ControllerKind::PaperAdrc, ControllerKind::Ladrc, ControllerKind::Pid,
                             ControllerKind::BacklashInverse}) {
      Case c;
      c.run = run.name;
      // Each rule applied to the nominal plant (d does not enter them), with the anti-windup
      // at the actuator limit where the run has one (the _exp runs: ±10 V).
      c.controller = adrc::sim::rule_controller(
          k, adrc::PlantParameters<double>{}, run.experiment ? adrc::sim::SampledOptions::experiment().actuator.u_max : 0.0);
      cases.push_back(c);
    }
  // The improved design (docs/improved.md) at its one setting, beside the rule defaults: it was
  // tuned (all-runs round), the baselines here are not; docs/improved.md compares it with every
  // controller tuned by the same round as well.
  {
    std::vector<Case> improved;
    for (const auto& run : adrc::sim::paper_runs()) {
      Case c;
      c.run = run.name;
      adrc::sim::apply_improved(c.controller, c.gains, c.observer);
      c.improved = true;
      improved.push_back(c);
    }
    cases.insert(cases.end(), improved.begin(), improved.end());
  }
  examples::parallel_for(cases.size(), [&](std::size_t i) {
    Case& c = cases[i];
    try {
      const adrc::sim::PaperRun& run = adrc::sim::paper_run(c.run);
      adrc::sim::SolverSettings s = adrc::sim::default_settings(run);
      if (c.improved) adrc::sim::apply_improved_switching(s);
      adrc::sim::CsvWriter csv((dir / "csv" / (c.run + "_" + adrc::sim::to_string(c.controller.kind) + ".csv")).string(),
                               adrc::sim::row_layout(c.controller));
      adrc::sim::RunOutput out;
      out.keep_rows = false;
      out.on_row = [&csv](const adrc::sim::Row& r) { csv.write(r); };
      adrc::ClosedLoopConfig<double> cfg = adrc::sim::paper_config(run, s);
      cfg.gains = c.gains;
      cfg.observer = c.observer;
      c.res = adrc::sim::run_config(run, cfg, c.controller, s, {}, out);
      csv.commit();
    } catch (const std::exception& e) {
      c.error = e.what();
    }
  });
  if (mc > 0)
    for (Case& c : cases) {
      const adrc::sim::PaperRun& run = adrc::sim::paper_run(c.run);
      if (run.d != 0.01) continue;
      adrc::sim::MonteCarloSpec spec;
      spec.run = c.run;
      spec.n = mc;
      spec.model = run.experiment ? adrc::sim::MonteCarloModel::Sampled : adrc::sim::MonteCarloModel::Continuous;
      spec.controller = c.controller;
      spec.gains = c.gains;
      spec.lambda_e = c.observer.lambda_e;
      spec.lambda_x = c.observer.lambda_x;
      spec.encoder_layer = c.improved && adrc::sim::kImprovedSetting.encoder_layer;
      std::fprintf(stderr, "compare: Monte Carlo %s %s (%ld runs)\n", c.run.c_str(),
                   adrc::sim::to_string(c.controller.kind), mc);
      std::vector<double> bands;
      for (const auto& r : adrc::sim::run_monte_carlo(spec)) {
        c.mc_diverged += r.diverged;
        bands.push_back(r.diverged ? std::numeric_limits<double>::infinity() : r.bands.back());
      }
      std::sort(bands.begin(), bands.end());
      c.mc_n = mc;
      c.mc_p50 = adrc::sim::percentile_sorted(bands, 0.5);
      c.mc_p95 = adrc::sim::percentile_sorted(bands, 0.95);
    }
  adrc::sim::JsonWriter w;
  std::string md =
      "| run | controller | band [m] | RMS e1 [m] | max abs u band [V] | TV(u) [V/s] | bands none / Gamma / Gamma+Psi [m] | MC p50 / p95 [m] |\n"
      "|---|---|---|---|---|---|---|---|\n";
  w.begin_array();
  char line[512];
  int failed = 0;
  for (const Case& c : cases) {
    const char* name = adrc::sim::to_string(c.controller.kind);
    w.begin_object();
    w.field("controller", name).field("run", c.run);
    w.key("parameters").begin_object();
    if (c.controller.kind != ControllerKind::Ladrc && c.controller.kind != ControllerKind::Pid) {
      const adrc::ControllerGains<double>& g = c.gains;
      const adrc::ObserverGains<double>& o = c.observer;
      w.field("kp1", g.kp1).field("kd1", g.kd1).field("kp2", g.kp2).field("kd2", g.kd2);
      w.field("c1", o.c1).field("c2", o.c2).field("c3", o.c3).field("c4", o.c4).field("c5", o.c5).field("c6", o.c6);
      w.field("lambda_e", o.lambda_e).field("lambda_x", o.lambda_x);
      w.field("omega_c", adrc::ButterworthParameters<double>{}.omega_c);
    }
    // The nominal plant of the run (the rules of LADRC and the PID do not use d; the inverses' w does).
    adrc::PlantParameters<double> nominal;
    nominal.d = adrc::sim::paper_run(c.run).d;
    adrc::sim::baseline_parameter_fields(w, c.controller, nominal);
    w.end_object();
    if (!c.error.empty()) {
      ++failed;
      w.key("band_m").null().key("rms_e1_m").null().key("max_abs_u_band_V").null().key("tv_u_per_s").null();
      w.field("error", c.error);
      std::snprintf(line, sizeof line, "| %s | %s | failed: %.120s | | | | | |\n", c.run.c_str(), name, c.error.c_str());
      md += line;
    } else {
      const auto& ph = c.res.phases;
      const auto& last = ph.back();
      w.field("band_m", last.max_abs_e1).field("rms_e1_m", last.rms_e1_band);
      w.field("max_abs_u_band_V", last.max_abs_u_band).field("tv_u_per_s", last.tv_u_band);
      w.key("phases").begin_array();
      for (const auto& p : ph) {
        w.begin_object();
        w.field("name", p.name).field("band_m", p.max_abs_e1).field("rms_e1_m", p.rms_e1_band);
        w.field("max_abs_u_band_V", p.max_abs_u_band).field("tv_u_per_s", p.tv_u_band);
        w.end_object();
      }
      w.end_array();
      char mcs[96] = "";
      if (c.mc_n > 0)
        std::snprintf(mcs, sizeof mcs, "%.3g / %.3g%s", c.mc_p50, c.mc_p95,
                      c.mc_diverged ? (" (" + std::to_string(c.mc_diverged) + " of " + std::to_string(c.mc_n) + " diverged)").c_str() : "");
      std::snprintf(line, sizeof line, "| %s | %s | %.3g | %.3g | %.3g | %.4g | %.3g / %.3g / %.3g | %s |\n", c.run.c_str(),
                    name, last.max_abs_e1, last.rms_e1_band, last.max_abs_u_band, last.tv_u_band, ph[0].max_abs_e1,
                    ph[1].max_abs_e1, ph[2].max_abs_e1, mcs);
      md += line;
    }
    // The ±10 % Monte Carlo (--mc): null where not computed, or where the percentile is a
    // diverged run.
    auto finite_or_null = [&w](const char* key, double v, bool have) {
      w.key(key);
      if (have && std::isfinite(v))
        w.value(v);
      else
        w.null();
    };
    finite_or_null("mc_p50_m", c.mc_p50, c.mc_n > 0);
    finite_or_null("mc_p95_m", c.mc_p95, c.mc_n > 0);
    w.field("mc_n", c.mc_n).field("mc_diverged", c.mc_diverged);
    w.end_object();
  }
  w.end_array();
  std::fputs(md.c_str(), stdout);
  try {
    adrc::sim::write_file_atomically((dir / "table.json").string(), w.str() + "\n");
    adrc::sim::write_file_atomically((dir / "table.md").string(), md);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare: %s\n", e.what());
    return 1;
  }
  if (failed) {
    std::fprintf(stderr, "compare: %d runs failed (see table.md)\n", failed);
    return 3;
  }
  return 0;
}
