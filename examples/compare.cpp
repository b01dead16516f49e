// compare — every controller on the 8 runs (docs/comparison.md): the paper's ADRC, cascaded
// linear ADRC and the backlash inverse, each with the defaults of the tuning rule stated in its
// header before any run (no controller is tuned further here). The 4 simulations run on CVODE,
// the 4 experiment emulations on the sampled-data emulation, with the reproduction's metrics and
// windows. Writes DIR/table.md, DIR/table.json (a list of rows) and DIR/csv/<run>_<controller>.csv
// (for the overlay figures of scripts/compare_plot.py).
#include "run_paper.hpp"

#include <adrc/sim/scenario.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "parallel.hpp"

namespace {

struct Case {
  std::string run;
  adrc::sim::ControllerSpec controller;
  adrc::sim::RunResult res{};
  std::string error;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || std::string(argv[1]) != "--out") {
    std::fprintf(stderr, "usage: %s --out DIR\n", argv[0]);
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
      c.controller.kind = k;
      // The LADRC rule applied to this run's nominal plant (d does not enter it), with the ESO
      // fed the clamped u where the run has an actuator limit (the _exp runs: ±10 V).
      if (k == ControllerKind::Ladrc) {
        c.controller.ladrc = adrc::LadrcParameters<double>::from_rule(adrc::PlantParameters<double>{});
        if (run.experiment) c.controller.ladrc.u_limit = adrc::sim::SampledOptions::experiment().actuator.u_max;
      }
      // The PID's pole-placement rule, likewise on the nominal plant, with its anti-windup at
      // the _exp runs' limit.
      if (k == ControllerKind::Pid) {
        c.controller.pid = adrc::PidParameters<double>::from_rule(adrc::PlantParameters<double>{});
        if (run.experiment) c.controller.pid.u_limit = adrc::sim::SampledOptions::experiment().actuator.u_max;
      }
      cases.push_back(c);
    }
  examples::parallel_for(cases.size(), [&](std::size_t i) {
    Case& c = cases[i];
    try {
      const adrc::sim::PaperRun& run = adrc::sim::paper_run(c.run);
      const adrc::sim::SolverSettings s = adrc::sim::default_settings(run);
      adrc::sim::CsvWriter csv((dir / "csv" / (c.run + "_" + adrc::sim::to_string(c.controller.kind) + ".csv")).string(),
                               adrc::sim::row_layout(c.controller));
      adrc::sim::RunOutput out;
      out.keep_rows = false;
      out.on_row = [&csv](const adrc::sim::Row& r) { csv.write(r); };
      c.res = adrc::sim::run_config(run, adrc::sim::paper_config(run, s), c.controller, s, {}, out);
      csv.commit();
    } catch (const std::exception& e) {
      c.error = e.what();
    }
  });
  adrc::sim::JsonWriter w;
  std::string md =
      "| run | controller | band [m] | RMS e1 [m] | max abs u band [V] | TV(u) [V/s] | bands none / Gamma / Gamma+Psi [m] |\n"
      "|---|---|---|---|---|---|---|\n";
  w.begin_array();
  char line[512];
  int failed = 0;
  for (const Case& c : cases) {
    const char* name = adrc::sim::to_string(c.controller.kind);
    w.begin_object();
    w.field("controller", name).field("run", c.run);
    w.key("parameters").begin_object();
    if (c.controller.kind == ControllerKind::Ladrc) {
      const auto& l = c.controller.ladrc;
      w.field("omega_c", l.omega_c).field("omega_o", l.omega_o).field("omega_ci", l.omega_ci).field("omega_oi", l.omega_oi);
      w.field("u_limit", l.u_limit);
    } else if (c.controller.kind == ControllerKind::Pid) {
      const auto& p = c.controller.pid;
      const auto g = p.gains(adrc::PlantParameters<double>{});
      w.field("omega_c", p.omega_c).field("omega_ci", p.omega_ci).field("n_filter", p.n_filter);
      w.field("u_limit", p.u_limit);
      w.field("kp", g.kp).field("ki", g.ki).field("kd", g.kd).field("tau", g.tau);
      w.field("kp_i", g.kpi).field("kd_i", g.kdi).field("tau_i", g.taui);
    } else {
      const adrc::ControllerGains<double> g;
      const adrc::ObserverGains<double> o;
      w.field("kp1", g.kp1).field("kd1", g.kd1).field("kp2", g.kp2).field("kd2", g.kd2);
      w.field("c1", o.c1).field("c2", o.c2).field("c3", o.c3).field("c4", o.c4).field("c5", o.c5).field("c6", o.c6);
      w.field("omega_c", adrc::ButterworthParameters<double>{}.omega_c);
      if (c.controller.kind == ControllerKind::BacklashInverse)
        w.field("inverse_width", adrc::sim::paper_run(c.run).d / 10.0).field("gamma_compensation", false);
    }
    w.end_object();
    if (!c.error.empty()) {
      ++failed;
      w.key("band_m").null().key("rms_e1_m").null().key("max_abs_u_band_V").null().key("tv_u_per_s").null();
      w.field("error", c.error);
      std::snprintf(line, sizeof line, "| %s | %s | failed: %.120s | | | | |\n", c.run.c_str(), name, c.error.c_str());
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
      std::snprintf(line, sizeof line, "| %s | %s | %.3g | %.3g | %.3g | %.4g | %.3g / %.3g / %.3g |\n", c.run.c_str(),
                    name, last.max_abs_e1, last.rms_e1_band, last.max_abs_u_band, last.tv_u_band, ph[0].max_abs_e1,
                    ph[1].max_abs_e1, ph[2].max_abs_e1);
      md += line;
    }
    // The ±10 % Monte Carlo of the issue is not computed by this tool yet: null, not a number.
    w.key("mc_p50_m").null().key("mc_p95_m").null();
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
