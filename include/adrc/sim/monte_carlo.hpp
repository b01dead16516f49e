// adrc/sim/monte_carlo.hpp — seeded Monte Carlo robustness study: N closed-loop runs of one
// paper run with the true plant drawn around the nominal one, which the controller keeps.
//
// Draw of run i (0 ≤ i < N): a Xoshiro256** stream seeded with seed_for(seed, i)
// (adrc/sim/random.hpp) gives, in the fixed order m1, m2, k1, k2, b1, b2, ka, d, one uniform
// U ∈ [0, 1) per parameter and p_true = p_nominal·(1 + s·(2U − 1)), s the parameter's relative
// spread. Run i therefore depends only on (seed, i, spec): the same on any thread count, shard
// or machine. The noise seed of a sampled run (if noise is on) is seed_for(seed, i) as well.
// Models: Continuous — the CVODE closed loop of the reproduction (tanh, ε = 1e-5 m);
//         Sampled    — the experiment emulation (SampledOptions::experiment(): Ts = 1e-5 s,
//                      encoder, ±10 V, DAC, play backlash).
// Per run: each phase's error band (adrc/sim/metrics.hpp), max|u| [V], whether the run
// diverged (a solver_error: non-finite or exploding state, CVODE failure) and whether it hit
// the amplifier limit (Continuous: max|u| > u_limit; Sampled: the limit was active in a sample).
// band_at_limit: the last phase's max|u| over its band windows (max_abs_u_band, the applied u
// of a Sampled run) reaches u_limit. A run that converged but settles in a saturated
// oscillation is not `diverged`, and hit_limit also fires on a start transient that saturates
// briefly; this flag looks only at the band windows. It cannot separate such runs where the
// nominal plant already touches the limit there (the d = 0.01 emulations of the improved
// design, docs/improved.md); their band does.
//
// Sharding: shard k of n (0 ≤ k < n) owns the contiguous runs [b_k, b_{k+1}), b_k = k·q + min(k, r)
// with q = N / n, r = N % n (the first r shards get one run more). Every shard writes the
// same spec line and header, so merge_csv() of all shards is byte-identical to the unsharded
// file. Files are written atomically (adrc/sim/recorder.hpp): never a partial file.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "adrc/sim/json.hpp"
#include "adrc/sim/paper_runs.hpp"
#include "adrc/sim/random.hpp"

namespace adrc::sim {

/// Relative half-widths of the uniform spread of each true parameter, each in [0, 1).
struct ParameterSpread {
  double m1 = 0.1, m2 = 0.1, k1 = 0.1, k2 = 0.1, b1 = 0.1, b2 = 0.1, ka = 0.1, d = 0.1;

  static ParameterSpread all(double s) { return {s, s, s, s, s, s, s, s}; }
  static constexpr const char* kNames[8] = {"m1", "m2", "k1", "k2", "b1", "b2", "ka", "d"};
  double* data() { return &m1; }
  const double* data() const { return &m1; }

  void validate() const {
    for (int i = 0; i < 8; ++i) {
      const double s = data()[i];
      if (!(std::isfinite(s) && s >= 0.0 && s < 1.0))
        detail::fail("ParameterSpread", kNames[i], s, "relative spread", ">= 0 and < 1");
    }
  }
};

enum class MonteCarloModel { Continuous, Sampled };

inline const char* to_string(MonteCarloModel m) {
  return m == MonteCarloModel::Continuous ? "continuous" : "sampled";
}

struct MonteCarloSpec {
  std::string run = "fig08_tracking_d0.001";  ///< base paper run: reference and nominal d
  long n = 100;                               ///< number of runs, > 0
  std::uint64_t seed = 1;
  ParameterSpread spread{};
  MonteCarloModel model = MonteCarloModel::Continuous;
  double t_final = 60.0;  ///< [s], > 0
  double u_limit = 10.0;  ///< amplifier limit for "hit the limit" [V], > 0
  ControllerGains<double> gains{};  ///< the design under study (default: the paper's and ours)
  /// The controller (default: the paper's, with `gains`); a baseline uses its own parameters.
  ControllerSpec controller{};
  /// Super-twisting gains of observers (27), (28) [m^0.5/s], >= 0 (0: the paper's observers);
  /// for paper_adrc, backlash_inverse and play_inverse.
  double lambda_e = 0.0, lambda_x = 0.0;
  /// With the sampled model: the observers' switching as the boundary layer φ(e) = e/(|e| + ε) of
  /// one encoder count, ε = the emulation's encoder resolution [m] (the improved design,
  /// adrc/sim/improved.hpp) instead of the exact sign. No effect on the continuous model.
  bool encoder_layer = false;

  void validate() const {
    gains.validate();
    controller.validate();
    paper_run(run);  // throws for an unknown run
    if (n <= 0) detail::fail("MonteCarloSpec", "n", double(n), "number of runs", "> 0");
    spread.validate();
    detail::require_positive("MonteCarloSpec", "t_final", t_final, "horizon [s]");
    detail::require_positive("MonteCarloSpec", "u_limit", u_limit, "amplifier limit [V]");
    detail::require_nonnegative("MonteCarloSpec", "lambda_e", lambda_e, "super-twisting gain of (27) [m^0.5/s]");
    detail::require_nonnegative("MonteCarloSpec", "lambda_x", lambda_x, "super-twisting gain of (28) [m^0.5/s]");
    if ((lambda_e != 0.0 || lambda_x != 0.0) &&
        !has_paper_cascade(controller.kind))
      detail::fail("MonteCarloSpec", lambda_e != 0.0 ? "lambda_e" : "lambda_x", lambda_e != 0.0 ? lambda_e : lambda_x,
                   "super-twisting gain [m^0.5/s]",
                   (std::string("0 for ") + to_string(controller.kind) + " (it has no sliding-mode observers)").c_str());
  }

  /// The line that identifies the study in every output file.
  std::string spec_line() const {
    char buf[512];
    const ParameterSpread& s = spread;
    std::snprintf(buf, sizeof buf,
                  "# adrc monte carlo: run=%s model=%s n=%ld seed=%llu t_final=%.15g "
                  "u_limit=%.15g spread m1=%.15g m2=%.15g k1=%.15g k2=%.15g b1=%.15g b2=%.15g "
                  "ka=%.15g d=%.15g gains kp1=%.15g kd1=%.15g kp2=%.15g kd2=%.15g",
                  run.c_str(), to_string(model), n, static_cast<unsigned long long>(seed),
                  t_final, u_limit, s.m1, s.m2, s.k1, s.k2, s.b1, s.b2, s.ka, s.d, gains.kp1,
                  gains.kd1, gains.kp2, gains.kd2);
    std::string line = buf;
    if (gains.u_limit > 0.0) {  // the cascade's commanded-voltage limit (adrc/controller.hpp), when set
      std::snprintf(buf, sizeof buf, " command_u_limit=%.15g", gains.u_limit);
      line += buf;
    }
    if (controller.kind != ControllerKind::PaperAdrc) line += std::string(" controller=") + to_string(controller.kind);
    if (encoder_layer && model == MonteCarloModel::Sampled) line += " encoder_layer=1";  // only when on
    if (controller.kind == ControllerKind::PlayInverse || controller.kind == ControllerKind::LadrcPlayInverse) {
      std::snprintf(buf, sizeof buf, " width_ratio=%.15g kappa=%.15g", controller.play_inverse.width_ratio,
                    controller.play_inverse.kappa);
      line += buf;
      // The model-based estimation options, only when on (earlier studies' lines still match).
      const PlayInverseParameters& pi = controller.play_inverse;
      if (pi.spring_model) line += " spring_model=1";
      if (pi.gamma_residual) {
        std::snprintf(buf, sizeof buf, " gamma_residual=1 residual_filter_ratio=%.15g", pi.residual_filter_ratio);
        line += buf;
        if (pi.residual_at_rest) line += " residual_at_rest=1";
        if (pi.residual_with_inverse) line += " residual_with_inverse=1";
      }
      if (pi.outer_gap_ref > 0.0) {
        std::snprintf(buf, sizeof buf, " outer_gap_ref=%.15g", pi.outer_gap_ref);
        line += buf;
      }
      if (pi.deflection_limit > 0.0) {
        std::snprintf(buf, sizeof buf, " deflection_limit=%.15g", pi.deflection_limit);
        line += buf;
      }
      if (pi.crossing_accel > 0.0) {
        std::snprintf(buf, sizeof buf, " crossing_accel=%.15g crossing_time=%.15g", pi.crossing_accel, pi.crossing_time);
        line += buf;
      }
      if (pi.rest_hold > 0.0) {
        std::snprintf(buf, sizeof buf, " rest_hold=%.15g", pi.rest_hold);
        line += buf;
      }
      if (pi.rest_point) line += " rest_point=1";
      if (pi.side_hysteresis > 0.0) {
        std::snprintf(buf, sizeof buf, " side_hysteresis=%.15g", pi.side_hysteresis);
        line += buf;
      }
      if (pi.gap_rate > 0.0) {  // the online gap estimate, and which signal it reads
        std::snprintf(buf, sizeof buf, " gap_rate=%.15g gap_bound=%.15g gap_until=%.15g gap_filter=%.15g gap_gate=%.15g",
                      pi.gap_rate, pi.gap_bound, pi.gap_until, pi.gap_filter, pi.gap_gate);
        line += buf;
        if (pi.gap_bound_nominal) line += " gap_bound_nominal=1";
        if (pi.gap_gate_split) line += " gap_gate_split=1";
      }
    }
    if (controller.kind == ControllerKind::BacklashInverse &&
        controller.inverse_width_ratio != ControllerSpec{}.inverse_width_ratio) {  // not the rule's
      std::snprintf(buf, sizeof buf, " width_ratio=%.17g", controller.inverse_width_ratio);
      line += buf;
    }
    if (lambda_e != 0.0 || lambda_x != 0.0) {  // absent otherwise: earlier shards' lines still match
      std::snprintf(buf, sizeof buf, " lambda_e=%.17g lambda_x=%.17g", lambda_e, lambda_x);
      line += buf;
    }
    return line;
  }
};

/// Shard k of n, parsed from "k/n" with 0 <= k < n.
struct Shard {
  long k = 0, n = 1;

  static Shard parse(const std::string& text) {
    const auto bad = [&] {
      return adrc::invalid_argument("bad shard '" + text +
                                    "': expected k/n with integers 0 <= k < n, e.g. 0/4");
    };
    const auto slash = text.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
    auto integer = [&](const std::string& s) {
      if (s.find_first_not_of("0123456789") != std::string::npos || s.size() > 12) throw bad();
      return std::stol(s);
    };
    Shard sh{integer(text.substr(0, slash)), integer(text.substr(slash + 1))};
    if (sh.n < 1 || sh.k >= sh.n) throw bad();
    return sh;
  }
  /// First run of the shard: k·q + min(k, r) with q = total / n, r = total % n.
  long begin(long total) const { return k * (total / n) + std::min(k, total % n); }
  long end(long total) const { return Shard{k + 1, n}.begin(total); }
};

/// One run's drawn parameters and outcome.
struct MonteCarloResult {
  long index = 0;
  PlantParameters<double> truth{};
  bool diverged = false;
  bool hit_limit = false;
  double max_abs_u = 0.0;      ///< [V] (Sampled: the commanded u)
  std::vector<double> bands;  ///< max|e1| per phase [m]; empty when diverged
  std::string failure;        ///< the solver_error message when diverged
  double max_abs_u_band = 0.0;  ///< last phase: max|u| over its band windows [V] (Sampled: applied)
  bool band_at_limit = false;   ///< max_abs_u_band >= u_limit
};

inline PlantParameters<double> draw_parameters(const MonteCarloSpec& spec,
                                               const PlantParameters<double>& nominal, long i) {
  Xoshiro256ss rng(seed_for(spec.seed, static_cast<std::uint64_t>(i)));
  PlantParameters<double> t = nominal;
  double* p[8] = {&t.m1, &t.m2, &t.k1, &t.k2, &t.b1, &t.b2, &t.ka, &t.d};
  for (int j = 0; j < 8; ++j) *p[j] *= 1.0 + spec.spread.data()[j] * (2.0 * rng.uniform() - 1.0);
  return t;
}

/// Runs study run i through the run driver (run_config, any controller of spec.controller).
/// Throws only for bad input; a diverging run is reported, not thrown.
template <int = 0>  // instantiated only where called
MonteCarloResult run_monte_carlo_one(const MonteCarloSpec& spec, long i) {
  const PaperRun& run = paper_run(spec.run);
  SolverSettings settings = spec.model == MonteCarloModel::Continuous ? SolverSettings{} : experiment_settings();
  if (spec.encoder_layer) use_encoder_layer(settings);  // the sampled model only
  PaperRun base = run;
  base.experiment = false;  // the truth is drawn here, not the fixed _exp mismatch
  ClosedLoopConfig<double> cfg = paper_config(base, settings);
  cfg.gains = spec.gains;
  cfg.observer.lambda_e = spec.lambda_e;
  cfg.observer.lambda_x = spec.lambda_x;
  MonteCarloResult res;
  res.index = i;
  res.truth = draw_parameters(spec, cfg.nominal, i);
  cfg.truth = res.truth;
  SimulationOptions opt;
  opt.t_final = spec.t_final;
  if (opt.output_dt > opt.t_final) opt.output_dt = opt.t_final;
  if (spec.model == MonteCarloModel::Sampled) {
    settings.sampled.sensors.noise_seed = seed_for(spec.seed, static_cast<std::uint64_t>(i));
    settings.sampled.actuator.u_max = spec.u_limit;
  }
  RunOutput out;
  out.keep_rows = false;  // the bands online: memory does not grow with the horizon
  try {
    const RunResult r = run_config(base, cfg, spec.controller, settings, opt, out);
    double max_abs_u = 0;
    for (const PhaseMetrics& p : r.phases) {
      res.bands.push_back(p.max_abs_e1);
      max_abs_u = std::max(max_abs_u, p.max_abs_u);
    }
    res.max_abs_u_band = r.phases.back().max_abs_u_band;
    res.band_at_limit = res.max_abs_u_band >= spec.u_limit;
    if (spec.model == MonteCarloModel::Continuous) {
      res.max_abs_u = max_abs_u;
      res.hit_limit = res.max_abs_u > spec.u_limit;
    } else {
      res.max_abs_u = r.sampled.max_abs_u_command;
      res.hit_limit = r.sampled.saturated_samples > 0;
    }
  } catch (const solver_error& e) {
    res.diverged = true;
    res.bands.clear();
    res.failure = e.what();
  }
  return res;
}

/// Progress report: runs completed and total of this shard.
using MonteCarloProgress = std::function<void(long done, long total)>;

/// Runs the shard's runs on `threads` threads (0 = all hardware threads), results in index
/// order. progress (optional) is called from the calling thread about every 0.2 s and at the end.
template <int = 0>  // instantiated only where called
std::vector<MonteCarloResult> run_monte_carlo(const MonteCarloSpec& spec, const Shard& shard = {},
                                              unsigned threads = 0, const MonteCarloProgress& progress = {}) {
  spec.validate();
  if (shard.n < 1 || shard.k < 0 || shard.k >= shard.n)
    throw adrc::invalid_argument("bad shard " + std::to_string(shard.k) + "/" + std::to_string(shard.n));
  const long b = shard.begin(spec.n), e = shard.end(spec.n), count = e - b;
  std::vector<MonteCarloResult> out(static_cast<std::size_t>(count));
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<long>(threads, std::max<long>(count, 1)));
  std::atomic<long> next{0}, done{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (long j; (j = next++) < count;) {
      try {
        out[static_cast<std::size_t>(j)] = run_monte_carlo_one(spec, b + j);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;  // stop handing out work
      }
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  if (progress) {
    while (done.load() < count) {
      {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error) break;
      }
      progress(done.load(), count);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress(count, count);
  return out;
}

inline std::vector<std::string> monte_carlo_columns() {
  std::vector<std::string> c = {"index"};
  for (const char* n : ParameterSpread::kNames) c.push_back(n);
  for (const char* n : {"diverged", "hit_limit", "max_abs_u"}) c.push_back(n);
  for (const char* ph : {"max_abs_e1_none", "max_abs_e1_gamma", "max_abs_e1_gamma+psi"}) c.push_back(ph);
  for (const char* n : {"band_at_limit", "max_abs_u_band"}) c.push_back(n);
  c.push_back("failure");
  return c;
}

/// The CSV text: spec line, column header, one row per run (%.17g, so that it round-trips).
inline std::string monte_carlo_csv(const MonteCarloSpec& spec, const std::vector<MonteCarloResult>& rs) {
  std::string out = spec.spec_line() + "\n";
  const auto cols = monte_carlo_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) out += cols[i] + (i + 1 < cols.size() ? "," : "\n");
  char buf[40];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out += buf;
    out += ',';
  };
  for (const auto& r : rs) {
    out += std::to_string(r.index) + ",";
    const auto& t = r.truth;
    for (double v : {t.m1, t.m2, t.k1, t.k2, t.b1, t.b2, t.ka, t.d}) num(v);
    out += r.diverged ? "1," : "0,";
    out += r.hit_limit ? "1," : "0,";
    num(r.max_abs_u);
    for (std::size_t p = 0; p < 3; ++p) {
      if (p < r.bands.size()) {
        std::snprintf(buf, sizeof buf, "%.17g", r.bands[p]);
        out += buf;
      }
      out += ',';
    }
    out += r.band_at_limit ? "1," : "0,";
    if (r.diverged)
      out += ',';
    else
      num(r.max_abs_u_band);
    std::string f = r.failure;  // one CSV field: no separators, no quotes, no newlines
    std::replace_if(f.begin(), f.end(), [](char c) { return c == ',' || c == '"' || c == '\n'; }, ';');
    out += f + "\n";
  }
  return out;
}

/// One parsed CSV row (what the summary needs).
struct MonteCarloRecord {
  long index = 0;
  bool diverged = false, hit_limit = false;
  double max_abs_u = 0;
  std::vector<double> bands;  ///< per phase; empty when diverged
  bool band_at_limit = false;
};

struct MonteCarloTable {
  std::string spec_line, header;
  std::map<long, std::string> lines;  ///< row text by run index
  long n = 0;                         ///< from the spec line
};

namespace detail_mc {
inline std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}
inline double number(const std::string& s, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw adrc::invalid_argument(where + ": '" + s + "' is not a number");
  return v;
}
}  // namespace detail_mc

/// Parses one study CSV (a shard or a whole study). Throws adrc::io_error / invalid_argument
/// naming the file and line.
inline MonteCarloTable read_monte_carlo_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io_error("cannot read '" + path + "'");
  MonteCarloTable t;
  if (!std::getline(in, t.spec_line) || t.spec_line.rfind("# adrc monte carlo:", 0) != 0)
    throw adrc::invalid_argument(path + ":1: not an adrc Monte Carlo CSV (no spec line)");
  const auto npos = t.spec_line.find(" n=");
  t.n = npos == std::string::npos ? 0 : std::atol(t.spec_line.c_str() + npos + 3);
  if (t.n <= 0) throw adrc::invalid_argument(path + ":1: spec line has no n");
  if (!std::getline(in, t.header) || t.header.rfind("index,", 0) != 0)
    throw adrc::invalid_argument(path + ":2: missing column header");
  const std::size_t ncols = detail_mc::split(t.header).size();
  std::string line;
  for (long ln = 3; std::getline(in, line); ++ln) {
    const std::string where = path + ":" + std::to_string(ln);
    const auto f = detail_mc::split(line);
    if (f.size() != ncols)
      throw adrc::invalid_argument(where + ": " + std::to_string(f.size()) + " fields, expected " +
                                   std::to_string(ncols));
    const double idx = detail_mc::number(f[0], where);
    const long i = static_cast<long>(idx);
    if (idx != double(i) || i < 0 || i >= t.n)
      throw adrc::invalid_argument(where + ": run index " + f[0] + " outside 0.." + std::to_string(t.n - 1));
    if (!t.lines.emplace(i, line).second)
      throw adrc::invalid_argument(where + ": run " + f[0] + " appears twice");
  }
  return t;
}

inline MonteCarloRecord parse_record(const std::string& line, const std::string& where) {
  const auto f = detail_mc::split(line);
  MonteCarloRecord r;
  r.index = static_cast<long>(detail_mc::number(f.at(0), where));
  r.diverged = f.at(9) == "1";
  r.hit_limit = f.at(10) == "1";
  r.max_abs_u = detail_mc::number(f.at(11), where);
  if (!r.diverged)
    for (std::size_t p = 12; p < 15; ++p)
      if (!f.at(p).empty()) r.bands.push_back(detail_mc::number(f[p], where));
  r.band_at_limit = f.at(15) == "1";
  return r;
}

/// Merges shard files into one table. Throws if the spec lines or headers differ, a run
/// appears twice, or (complete = true) a run is missing.
inline MonteCarloTable merge_monte_carlo(const std::vector<std::string>& paths, bool complete = true) {
  if (paths.empty()) throw adrc::invalid_argument("merge: no shard files given");
  MonteCarloTable all = read_monte_carlo_csv(paths[0]);
  for (std::size_t i = 1; i < paths.size(); ++i) {
    MonteCarloTable t = read_monte_carlo_csv(paths[i]);
    if (t.spec_line != all.spec_line)
      throw adrc::invalid_argument("merge: '" + paths[i] + "' is from a different study than '" +
                                   paths[0] + "':\n  " + t.spec_line + "\n  " + all.spec_line);
    if (t.header != all.header)
      throw adrc::invalid_argument("merge: '" + paths[i] + "' has different columns");
    for (auto& [k, v] : t.lines)
      if (!all.lines.emplace(k, v).second)
        throw adrc::invalid_argument("merge: run " + std::to_string(k) + " is in more than one shard ('" +
                                     paths[i] + "')");
  }
  if (complete && static_cast<long>(all.lines.size()) != all.n) {
    long missing = 0;
    while (all.lines.count(missing)) ++missing;
    throw adrc::invalid_argument("merge: " + std::to_string(all.n - static_cast<long>(all.lines.size())) +
                                 " of " + std::to_string(all.n) + " runs missing (first: run " +
                                 std::to_string(missing) + "); pass every shard");
  }
  return all;
}

inline std::string table_csv(const MonteCarloTable& t) {
  std::string out = t.spec_line + "\n" + t.header + "\n";
  for (const auto& [k, v] : t.lines) out += v + "\n";
  return out;
}

struct PhaseStatistics {
  std::string phase;
  long runs = 0;  ///< non-diverged runs with this phase
  double median = 0, p95 = 0, max = 0;
};

struct MonteCarloSummary {
  long runs = 0, diverged = 0, hit_limit = 0;
  long band_at_limit = 0;  ///< converged runs whose last band window reaches u_limit
  std::vector<PhaseStatistics> phases;
  double max_abs_u_median = 0, max_abs_u_max = 0;
};

/// Nearest-rank percentile q ∈ (0, 1] of sorted values.
inline double percentile_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size(), std::max<std::size_t>(rank, 1)) - 1];
}

inline MonteCarloSummary summarize(const std::vector<MonteCarloRecord>& rs) {
  MonteCarloSummary s;
  s.runs = static_cast<long>(rs.size());
  const char* names[3] = {"none", "gamma", "gamma+psi"};
  std::vector<std::vector<double>> bands(3);
  std::vector<double> umax;
  for (const auto& r : rs) {
    s.diverged += r.diverged;
    s.hit_limit += r.hit_limit;
    if (r.diverged) continue;
    s.band_at_limit += r.band_at_limit;
    umax.push_back(r.max_abs_u);
    for (std::size_t p = 0; p < r.bands.size() && p < 3; ++p) bands[p].push_back(r.bands[p]);
  }
  for (int p = 0; p < 3; ++p) {
    auto& v = bands[static_cast<std::size_t>(p)];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    s.phases.push_back({names[p], static_cast<long>(v.size()), percentile_sorted(v, 0.5),
                        percentile_sorted(v, 0.95), v.back()});
  }
  std::sort(umax.begin(), umax.end());
  s.max_abs_u_median = percentile_sorted(umax, 0.5);
  s.max_abs_u_max = umax.empty() ? 0.0 : umax.back();
  return s;
}

inline MonteCarloSummary summarize(const MonteCarloTable& t) {
  std::vector<MonteCarloRecord> rs;
  for (const auto& [k, v] : t.lines) rs.push_back(parse_record(v, "run " + std::to_string(k)));
  return summarize(rs);
}

inline MonteCarloSummary summarize(const std::vector<MonteCarloResult>& rs) {
  std::vector<MonteCarloRecord> recs;
  for (const auto& r : rs) recs.push_back({r.index, r.diverged, r.hit_limit, r.max_abs_u, r.bands, r.band_at_limit});
  return summarize(recs);
}

inline std::string summary_json(const std::string& spec_line, const MonteCarloSummary& s) {
  JsonWriter w;
  w.begin_object();
  w.field("study", spec_line.substr(std::min<std::size_t>(spec_line.size(), 2)));
  w.field("runs", s.runs).field("diverged", s.diverged).field("hit_limit", s.hit_limit);
  w.field("diverged_fraction", s.runs ? double(s.diverged) / double(s.runs) : 0.0);
  w.field("hit_limit_fraction", s.runs ? double(s.hit_limit) / double(s.runs) : 0.0);
  w.field("band_at_limit", s.band_at_limit);
  w.field("band_at_limit_fraction", s.runs ? double(s.band_at_limit) / double(s.runs) : 0.0);
  w.field("max_abs_u_median", s.max_abs_u_median).field("max_abs_u_max", s.max_abs_u_max);
  w.key("phases").begin_array();
  for (const auto& p : s.phases) {
    w.begin_object();
    w.field("name", p.phase).field("runs", p.runs);
    w.field("max_abs_e1_median", p.median).field("max_abs_e1_p95", p.p95).field("max_abs_e1_max", p.max);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  return w.str();
}

}  // namespace adrc::sim
