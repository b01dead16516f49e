// limit_cycle — the Γ̃ limit cycle across the gap, predicted by harmonic balance
// (adrc/describing_function.hpp) and measured in the nonlinear closed loop (CVODE, the
// reproduction's solver settings). docs/limit_cycle.md explains the tables.
//
// Simulated cases: the paper's controller with Γ̃ on from 20 s and Ψ̃ off, t ∈ [0, 40) s;
//   regulation  fig13's scenario with the pulse period set to 80 s, so r = 0.01 m is constant
//               over the whole run (the harmonic-balance assumption r = const);
//   tracking    fig09's scenario (r = 0.01·sin t).
// Measured in the window [25, 40) s (5 s after Γ̃ switches on):
//   f_sim   the peak of the Hann-windowed amplitude spectrum of e1 in [0.5, 20] Hz, on a
//           0.002 Hz grid (direct DFT), refined by a parabola through the three top bins;
//   A1_sim  the first-harmonic amplitude of Δx = x3 − x1 at f_sim [m] — what the describing
//           function calls A;
//   A_pp    half the peak-to-peak of Δx [m];  band  max|e1| in the window [m].
// A case with A1_sim < 0.1·d is reported as "no cycle" (its spectral peak is slow drift).
// Predicted: the dominant crossing (largest Re L > 1) of phase_crossings() for the nominal
// plant and gains, and A from N(A) = 1/L with the describing function of the model's own
// smooth sat (ρ = 10/d).
//
// Usage: limit_cycle [--out DIR]   writes DIR/limit_cycle.md, .json and .csv.
#include <adrc/describing_function.hpp>
#include <adrc/sim/paper_runs.hpp>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "parallel.hpp"

namespace {

struct Case {
  Case(std::string tab, bool reg, double d_, double wc, double a)
      : table(std::move(tab)), regulation(reg), d(d_), omega_c(wc), alpha(a) {}
  std::string table;  // "main" or "alpha"
  bool regulation;
  double d, omega_c, alpha;
  // prediction
  bool cycle_pred = false;
  double f_pred = NAN, gain_pred = NAN, a_pred = NAN;
  // simulation
  double f_sim = NAN, a1_sim = NAN, a_pp = NAN, dx_mean = NAN, band = NAN;
  std::string error;
};

struct Prediction {
  bool cycle;
  double f_hz, gain, amplitude;
};

Prediction predict(const adrc::PlantParameters<double>& p, const adrc::ControllerGains<double>& g,
                   double omega_c, double alpha) {
  adrc::GammaLoop loop{p, g, omega_c, alpha};
  const auto c = adrc::phase_crossings(loop);
  if (c.empty()) return {false, NAN, NAN, NAN};
  const auto best = *std::max_element(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.gain < b.gain; });
  const adrc::SmoothBacklash<double> sat(p.d, p.rho);
  auto n = [&](double a) { return adrc::describing_function([&](double z) { return sat.sat(z); }, a); };
  const double target = 1.0 / best.gain;
  // N of the smooth sat is < tanh(ρd/2) < 1 at small A: no cycle if the gain cannot reach it.
  if (n(1e-3 * p.d) < target) return {false, best.omega / (2 * M_PI), best.gain, NAN};
  return {true, best.omega / (2 * M_PI), best.gain, adrc::amplitude_for_gain(n, target, 1e-3 * p.d, 1e3 * p.d)};
}

void simulate_case(Case& c) {
  const auto& run = adrc::sim::paper_run(c.regulation ? "fig13_regulation_d0.01" : "fig09_tracking_d0.01");
  const adrc::sim::SolverSettings s = adrc::sim::default_settings(run);
  adrc::ClosedLoopConfig<double> cfg = adrc::sim::paper_config(run, s);
  cfg.nominal.d = c.d;
  cfg.filter.omega_c = c.omega_c;
  cfg.gamma_scale = c.alpha;
  cfg.schedule.psi_on = 1e9;  // Ψ̃ off: the Γ̃ loop alone
  if (c.regulation) cfg.reference = adrc::PulseReference<double>(0.01, 80.0);
  adrc::sim::SimulationOptions opt;
  opt.t_final = 40.0;
  const auto res = adrc::sim::run_config(run, cfg, s, opt);
  std::vector<double> t, e1, dx;
  for (const auto& r : res.rows)
    if (r.t >= 25.0 && r.t < 40.0) {
      t.push_back(r.t);
      e1.push_back(r.e1);
      dx.push_back(r.x3 - r.x1);
    }
  const std::size_t n = t.size();
  std::vector<double> w(n);
  double wsum = 0, mean_e = 0, mean_dx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2 * M_PI * static_cast<double>(i) / static_cast<double>(n - 1));
    wsum += w[i];
    mean_e += e1[i];
    mean_dx += dx[i];
  }
  mean_e /= static_cast<double>(n);
  mean_dx /= static_cast<double>(n);
  auto amp = [&](const std::vector<double>& x, double mean, double f) {
    std::complex<double> acc = 0;
    for (std::size_t i = 0; i < n; ++i)
      acc += w[i] * (x[i] - mean) * std::exp(std::complex<double>(0, -2 * M_PI * f * (t[i] - t[0])));
    return 2.0 * std::abs(acc) / wsum;
  };
  const double df = 0.002;
  std::vector<double> spec;
  for (double f = 0.5; f <= 20.0 + 1e-12; f += df) spec.push_back(amp(e1, mean_e, f));
  const std::size_t k = static_cast<std::size_t>(std::max_element(spec.begin(), spec.end()) - spec.begin());
  double f = 0.5 + df * static_cast<double>(k);
  if (k > 0 && k + 1 < spec.size()) {
    const double a = spec[k - 1], b = spec[k], cc = spec[k + 1];
    const double den = a - 2 * b + cc;
    if (den != 0) f += 0.5 * df * (a - cc) / den;
  }
  c.f_sim = f;
  c.a1_sim = amp(dx, mean_dx, f);
  c.a_pp = 0.5 * (*std::max_element(dx.begin(), dx.end()) - *std::min_element(dx.begin(), dx.end()));
  c.dx_mean = mean_dx;
  c.band = 0;
  for (double e : e1) c.band = std::max(c.band, std::abs(e));
}

std::string fmt(const char* f, double v) {
  if (std::isnan(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir;
  if (argc == 3 && std::string(argv[1]) == "--out") {
    out_dir = argv[2];
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: %s [--out DIR]\n", argv[0]);
    return 2;
  }
  std::vector<Case> cases;
  for (bool reg : {true, false})
    for (double wc : {50.0, 100.0})
      for (double d : {0.001, 0.003, 0.01}) cases.push_back({"main", reg, d, wc, 1.0});
  for (double wc : {50.0, 100.0})
    for (double a : {0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95}) cases.push_back({"alpha", true, 0.01, wc, a});

  const adrc::ControllerGains<double> gains{};
  try {
    examples::parallel_for(cases.size(), [&](std::size_t i) {
      Case& c = cases[i];
      adrc::PlantParameters<double> p;
      p.d = c.d;
      const Prediction pr = predict(p, gains, c.omega_c, c.alpha);
      c.cycle_pred = pr.cycle;
      c.f_pred = pr.f_hz;
      c.gain_pred = pr.gain;
      c.a_pred = pr.amplitude;
      try {
        simulate_case(c);
      } catch (const adrc::solver_error& e) {
        c.error = e.what();
      }
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "limit_cycle: %s\n", e.what());
    return 1;
  }

  // Prediction-only grid: what moves the cycle (kp1 and ωc at the paper's other values).
  std::string grid = "| kp1 [1/s²] \\ ωc [rad/s] |";
  const std::vector<double> wcs = {25.0, 50.0, 100.0, 200.0};
  for (double wc : wcs) grid += " " + fmt("%.0f", wc) + " |";
  grid += "\n|---|";
  for (std::size_t i = 0; i < wcs.size(); ++i) grid += "---|";
  grid += "\n";
  for (double kp1 : {50.0, 100.0, 158.8, 260.0}) {
    grid += "| " + fmt("%.1f", kp1) + " |";
    for (double wc : wcs) {
      adrc::ControllerGains<double> g = gains;
      g.kp1 = kp1;
      adrc::PlantParameters<double> p;
      p.d = 0.01;
      const Prediction pr = predict(p, g, wc, 1.0);
      grid += pr.cycle ? " " + fmt("%.2f Hz", pr.f_hz) + ", A/d = " + fmt("%.2f", pr.amplitude / p.d) + " |" : " none |";
    }
    grid += "\n";
  }
  // The smallest α with a predicted cycle, per ωc (bisection on α ∈ [0, 1]).
  std::string alpha_crit = "| ωc [rad/s] | α* (smallest α with a predicted cycle) |\n|---|---|\n";
  for (double wc : {25.0, 50.0, 100.0, 200.0}) {
    adrc::PlantParameters<double> p;
    p.d = 0.01;
    double lo = 0.0, hi = 1.0;
    if (!predict(p, gains, wc, 1.0).cycle) {
      alpha_crit += "| " + fmt("%.0f", wc) + " | none up to 1 |\n";
      continue;
    }
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      (predict(p, gains, wc, mid).cycle ? hi : lo) = mid;
    }
    alpha_crit += "| " + fmt("%.0f", wc) + " | " + fmt("%.3f", hi) + " |\n";
  }

  std::string md =
      "Harmonic balance of the Γ̃ loop against the nonlinear loop (CVODE), Γ̃ on from 20 s, Ψ̃ off,\n"
      "window [25, 40) s. f in Hz; A = first-harmonic amplitude of Δx = x3 − x1; A_pp = half its\n"
      "peak-to-peak; band = max|e1| in the window.\n\n";
  auto table = [&](const std::string& which) {
    md += "| reference | d [m] | ωc [rad/s] | α | L at the crossing | f predicted [Hz] | f simulated [Hz] | A/d predicted | A/d simulated | A_pp/d simulated | mean Δx/d | band [m] |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Case& c : cases) {
      if (c.table != which) continue;
      md += std::string("| ") + (c.regulation ? "regulation" : "tracking") + " | " + fmt("%g", c.d) + " | " +
            fmt("%g", c.omega_c) + " | " + fmt("%g", c.alpha) + " | " + fmt("%.3f", c.gain_pred) + " | " +
            (c.cycle_pred ? fmt("%.2f", c.f_pred) : std::string("none")) + " | ";
      if (!c.error.empty()) {
        md += "failed: " + c.error + " | | | | |\n";
        continue;
      }
      const bool sustained = c.a1_sim >= 0.1 * c.d;  // below: no cycle, the spectrum's peak is drift
      md += (sustained ? fmt("%.2f", c.f_sim) : std::string("no cycle")) + " | " + (c.cycle_pred ? fmt("%.2f", c.a_pred / c.d) : std::string("0")) + " | " +
            fmt("%.2f", c.a1_sim / c.d) + " | " + fmt("%.2f", c.a_pp / c.d) + " | " + fmt("%.2f", c.dx_mean / c.d) +
            " | " + fmt("%.3g", c.band) + " |\n";
    }
  };
  md += "## Paper's controller (α = 1), three gaps, two filter bandwidths\n\n";
  table("main");
  md += "\n## The Γ̃ scale α, regulation at d = 0.01 m\n\n";
  table("alpha");
  md += "\n## Predicted smallest α with a cycle (d-independent)\n\n" + alpha_crit;
  md += "\n## Predicted cycle vs kp1 and ωc (α = 1, kd1, kp2, kd2 the paper's/ours)\n\n" + grid;
  std::fputs(md.c_str(), stdout);

  if (!out_dir.empty()) {
    adrc::sim::JsonWriter j;
    j.begin_object().key("cases").begin_array();
    std::string csv =
        "table,reference,d_m,omega_c_rad_s,alpha,loop_gain,cycle_predicted,f_pred_hz,f_sim_hz,a_pred_m,a1_sim_m,a_pp_m,"
        "dx_mean_m,band_m,error\n";
    for (const Case& c : cases) {
      j.begin_object().field("table", c.table).field("reference", c.regulation ? "regulation" : "tracking");
      auto num = [&](const char* k, double v) {
        if (std::isfinite(v)) j.field(k, v); else j.key(k).null();
      };
      num("d_m", c.d);
      num("omega_c_rad_s", c.omega_c);
      num("alpha", c.alpha);
      num("loop_gain", c.gain_pred);
      j.field("cycle_predicted", c.cycle_pred);
      num("f_pred_hz", c.f_pred);
      num("f_sim_hz", c.f_sim);
      num("a_pred_m", c.a_pred);
      num("a1_sim_m", c.a1_sim);
      num("a_pp_m", c.a_pp);
      num("dx_mean_m", c.dx_mean);
      num("band_m", c.band);
      j.field("error", c.error).end_object();
      char b[512];
      std::snprintf(b, sizeof b, "%s,%s,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,\"%s\"\n",
                    c.table.c_str(), c.regulation ? "regulation" : "tracking", c.d, c.omega_c, c.alpha, c.gain_pred,
                    c.cycle_pred ? 1 : 0, c.f_pred, c.f_sim, c.a_pred, c.a1_sim, c.a_pp, c.dx_mean, c.band,
                    c.error.c_str());
      csv += b;
    }
    j.end_array().end_object();
    try {
      adrc::sim::write_file_atomically(out_dir + "/limit_cycle.md", md);
      adrc::sim::write_file_atomically(out_dir + "/limit_cycle.json", j.str() + "\n");
      adrc::sim::write_file_atomically(out_dir + "/limit_cycle.csv", csv);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "limit_cycle: %s\n", e.what());
      return 1;
    }
  }
  return 0;
}
