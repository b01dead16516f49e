// experiment_ablation — which part of the experiment emulation makes the _exp runs differ from
// the simulations. Runs fig10_tracking_d0.001_exp, fig12_tracking_d0.01_exp and
// fig11_regulation_d0.001_exp with one realistic effect at a time on top of the ideal sampled
// loop (Ts = 1e-5 s, Euler, exact sign, nominal plant, smooth backlash), then with all of them.
// Prints (and with --out FILE writes) a markdown table of each phase's max|e1| and max|u|.
#include "run_paper.hpp"
#include <cstdio>
#include <string>
#include <vector>

#include "parallel.hpp"

namespace {
struct Variant {
  std::string label;
  bool mismatch;
  adrc::sim::SampledOptions so;
};
struct Case {
  const Variant* v;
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
  using adrc::sim::SampledOptions;
  const SampledOptions ideal = SampledOptions::ideal(1e-5), full = SampledOptions::experiment();
  std::vector<Variant> variants;
  variants.push_back({"ideal sampled loop (nominal plant, smooth backlash)", false, ideal});
  variants.push_back({"+ parameter mismatch only", true, ideal});
  SampledOptions o = ideal;
  o.backlash = adrc::BacklashModel::DeadZone;
  variants.push_back({"+ exact dead-zone backlash only", false, o});
  o.backlash = adrc::BacklashModel::Play;
  variants.push_back({"+ play-operator backlash only", false, o});
  o = ideal;
  o.sensors = full.sensors;
  variants.push_back({"+ encoder quantization only", false, o});
  o = ideal;
  o.actuator = full.actuator;
  variants.push_back({"+ +-10 V limit and 16-bit DAC only", false, o});
  o = ideal;
  o.actuator.one_sample_delay = true;
  variants.push_back({"+ one-sample delay only (not in the _exp runs)", false, o});
  variants.push_back({"all of the _exp runs (mismatch, play, encoder, +-10 V, DAC)", true, full});
  const std::vector<std::string> runs = {"fig10_tracking_d0.001_exp", "fig12_tracking_d0.01_exp",
                                         "fig11_regulation_d0.001_exp"};
  std::vector<Case> cases;
  for (const auto& v : variants)
    for (const auto& r : runs) cases.push_back({&v, r, ""});
  examples::parallel_for(cases.size(), [&](std::size_t i) {
    Case& c = cases[i];
    const auto& run = adrc::sim::paper_run(c.run);
    auto solver = adrc::sim::experiment_settings(c.v->so);
    try {
      adrc::sim::RunResult res;
      if (c.v->mismatch) {
        res = examples::run_paper(run, solver);
      } else {
        adrc::sim::PaperRun nominal = run;
        nominal.experiment = false;  // no mismatch; the solver stays the sampled emulation
        res = examples::run_paper(nominal, solver);
      }
      char buf[160];
      const auto& ph = res.phases;
      std::snprintf(buf, sizeof buf, "%.3g / %.3g / %.3g (%.2g V)", ph[0].max_abs_e1,
                    ph[1].max_abs_e1, ph[2].max_abs_e1, res.sampled.max_abs_u_command);
      c.cell = buf;
    } catch (const adrc::solver_error& e) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s at t = %.3f s", e.flag_name().c_str(), e.t());
      c.cell = buf;
    }
  });
  std::string md = "| emulation |";
  for (const auto& r : runs) md += " " + r + ": max abs e1 none / Gamma / Gamma+Psi [m] (max abs u command) |";
  md += "\n|---|";
  for (std::size_t i = 0; i < runs.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t i = 0; i < cases.size(); i += runs.size()) {
    md += "| " + cases[i].v->label + " |";
    for (std::size_t j = 0; j < runs.size(); ++j) md += " " + cases[i + j].cell + " |";
    md += "\n";
  }
  std::fputs(md.c_str(), stdout);
  if (!out_path.empty()) {
    try {
      adrc::sim::write_file_atomically(out_path, md);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "experiment_ablation: %s\n", e.what());
      return 1;
    }
  }
  return 0;
}
