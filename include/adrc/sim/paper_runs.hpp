// adrc/sim/paper_runs.hpp — the paper's simulation runs as data, and one function that runs any
// of them. The examples (examples/fig*.cpp) and the tests share this single definition.
//
//   run                        reference     d [m]  paper
//   fig08_tracking_d0.001      0.01 sin t    0.001  Fig. 8  (numerical)
//   fig09_tracking_d0.01       0.01 sin t    0.01   Fig. 9  (numerical)
//   fig11_regulation_d0.001    pulse         0.001  Fig. 11 (experiment; here the continuous model)
//   fig13_regulation_d0.01     pulse         0.01   Fig. 13 (experiment; here the continuous model)
// All: nominal parameters, zero initial state, 60 s, Γ̃ on at 20 s, Ψ̃ on at 40 s, 1 ms output.
//
// The experiment emulations (adrc/sim/sampled_simulation.hpp, SampledOptions::experiment()):
//   fig10_tracking_d0.001_exp     0.01 sin t    0.001  Fig. 10 (experiment)
//   fig11_regulation_d0.001_exp   pulse         0.001  Fig. 11 (experiment)
//   fig12_tracking_d0.01_exp      0.01 sin t    0.01   Fig. 12 (experiment)
//   fig13_regulation_d0.01_exp    pulse         0.01   Fig. 13 (experiment)
// Sampled controller at Ts = 1e-5 s with explicit Euler and the exact sign, ECP encoder
// quantization, ±10 V behind a 16-bit DAC, the play-operator backlash, and the true plant
// experiment_mismatch() away from the nominal one — fixed before the first run, not fitted.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "adrc/closed_loop.hpp"
#include "adrc/control_loop.hpp"
#include "adrc/ladrc_controller.hpp"
#include "adrc/ladrc_play_inverse.hpp"
#include "adrc/pid_controller.hpp"
#include "adrc/play_inverse_adrc.hpp"
#include "adrc/sim/json.hpp"
#include "adrc/sim/metrics.hpp"
#include "adrc/sim/recorder.hpp"
#include "adrc/sim/sampled_simulation.hpp"
#include "adrc/sim/simulate.hpp"

namespace adrc::sim {

struct PaperRun {
  std::string name;
  ReferenceKind kind;
  double d;                 ///< backlash length [m]
  std::string figure;       ///< e.g. "Fig. 8"
  double paper_error;       ///< the paper's reported error after compensation [m]
  std::string paper_claim;  ///< the paper's words
  bool experiment = false;  ///< an experiment emulation (sampled data, realistic plant)
};

/// The true-to-nominal parameter ratios of the experiment emulations: a moderate mismatch of
/// the size an identification leaves (masses ±5 %, springs ±4 %, the amplifier constant −5 %)
/// and a larger one on the dampers (+20 %: viscous friction stands in for Coulomb friction).
/// Chosen before the first run and never adjusted to match a figure.
struct ParameterScale {
  double m1 = 1.05, m2 = 0.95, k1 = 0.97, k2 = 1.04, b1 = 1.20, b2 = 1.20, ka = 0.95, d = 1.0;

  PlantParameters<double> apply(const PlantParameters<double>& p) const {
    PlantParameters<double> t = p;
    t.m1 *= m1;
    t.m2 *= m2;
    t.k1 *= k1;
    t.k2 *= k2;
    t.b1 *= b1;
    t.b2 *= b2;
    t.ka *= ka;
    t.d *= d;
    return t;
  }
};

inline ParameterScale experiment_mismatch() { return {}; }

inline const std::vector<PaperRun>& paper_runs() {
  static const std::vector<PaperRun> runs = {
      {"fig08_tracking_d0.001", ReferenceKind::Tracking, 0.001, "Fig. 8", 1e-4,
       "about +-1e-4 m after compensation (numerical)"},
      {"fig09_tracking_d0.01", ReferenceKind::Tracking, 0.01, "Fig. 9", 5e-4,
       "about +-5e-4 m after compensation (numerical)"},
      {"fig11_regulation_d0.001", ReferenceKind::Regulation, 0.001, "Fig. 11", 2.5e-4,
       "about 2.5e-4 m after compensation (experiment)"},
      {"fig13_regulation_d0.01", ReferenceKind::Regulation, 0.01, "Fig. 13", 1.4e-4,
       "about 1.4e-4 m after compensation (experiment)"},
      {"fig10_tracking_d0.001_exp", ReferenceKind::Tracking, 0.001, "Fig. 10", 5e-4,
       "about +-5e-4 m after compensation (experiment)", true},
      {"fig11_regulation_d0.001_exp", ReferenceKind::Regulation, 0.001, "Fig. 11", 2.5e-4,
       "about 2.5e-4 m after compensation (experiment)", true},
      {"fig12_tracking_d0.01_exp", ReferenceKind::Tracking, 0.01, "Fig. 12", 2e-3,
       "about +-2e-3 m after compensation, u within +-3 V (experiment)", true},
      {"fig13_regulation_d0.01_exp", ReferenceKind::Regulation, 0.01, "Fig. 13", 1.4e-4,
       "about 1.4e-4 m after compensation (experiment)", true},
  };
  return runs;
}

inline const PaperRun& paper_run(const std::string& name) {
  for (const auto& r : paper_runs())
    if (r.name == name) return r;
  std::string known;
  for (const auto& r : paper_runs()) known += (known.empty() ? "" : ", ") + r.name;
  throw adrc::invalid_argument("unknown paper run '" + name + "'; known runs: " + known);
}

/// Which controller closes the loop (adrc/controller_concept.hpp).
///   PaperAdrc        the paper's (27)/(28), (34), (35)/(36) with its Γ̃/Ψ̃ schedule;
///   Ladrc            cascaded linear ADRC (adrc/ladrc_controller.hpp);
///   Pid              cascaded PID: PID on x3, PD on x1 (adrc/pid_controller.hpp);
///   BacklashInverse  the paper's cascade without Γ̃ (Ψ̃ on its schedule) plus the smooth
///                    backlash inverse on x1r (adrc/backlash_inverse.hpp), width by
///                    the rule width = d/10 of the nominal gap — the smoothness 1/ρ = d/10 of
///                    the model's own Sat (4) — unless given.
///   PlayInverse      the improved design (adrc/play_inverse_adrc.hpp);
///   LadrcPlayInverse LADRC with the improved design's play model and inverse, its outer ESO
///                    fed x3 − p̂ (adrc/ladrc_play_inverse.hpp), on from the run's Γ̃ time.
enum class ControllerKind { PaperAdrc, Ladrc, Pid, BacklashInverse, PlayInverse, LadrcPlayInverse };

/// Whether controller kind k is LADRC's (its ladrc.* parameters apply).
inline bool is_ladrc(ControllerKind k) { return k == ControllerKind::Ladrc || k == ControllerKind::LadrcPlayInverse; }
/// Whether kind k is the paper's cascade with its sliding-mode observers (the gains, observer and
/// filter parameters apply): not LADRC's, not the PID.
inline bool has_paper_cascade(ControllerKind k) { return !is_ladrc(k) && k != ControllerKind::Pid; }

inline const char* to_string(ControllerKind k) {
  switch (k) {
    case ControllerKind::Ladrc: return "ladrc";
    case ControllerKind::Pid: return "pid";
    case ControllerKind::BacklashInverse: return "backlash_inverse";
    case ControllerKind::PlayInverse: return "play_inverse";
    case ControllerKind::LadrcPlayInverse: return "ladrc_play_inverse";
    case ControllerKind::PaperAdrc: break;
  }
  return "paper_adrc";
}

/// The controller of a run and its parameters. PaperAdrc takes its gains, observer, filter,
/// switching function and schedule from the ClosedLoopConfig; the others from here (the
/// schedule then only defines the metric phases).
struct ControllerSpec {
  ControllerKind kind = ControllerKind::PaperAdrc;
  LadrcParameters<double> ladrc{};  ///< ControllerKind::Ladrc and LadrcPlayInverse
  PidParameters<double> pid{};      ///< ControllerKind::Pid
  double inverse_width_ratio = 0.1;  ///< ControllerKind::BacklashInverse: w/d [–], > 0 (rule 0.1)
  /// ControllerKind::PlayInverse; LadrcPlayInverse reads width_ratio, kappa and gap_scale only
  PlayInverseParameters play_inverse{};
  void validate() const {
    if (kind == ControllerKind::PlayInverse) play_inverse.validate();
    if (is_ladrc(kind)) ladrc.validate();
    if (kind == ControllerKind::LadrcPlayInverse) PlayInverseLadrc<double>::validate_parameters(play_inverse);
    if (kind == ControllerKind::Pid) pid.validate();
    detail::require_positive("ControllerSpec", "inverse_width_ratio", inverse_width_ratio,
                             "backlash-inverse smoothing width w/d [-]");
  }
};

/// The controller of kind k at its tuning rule's defaults for the nominal plant (the rules do
/// not use d), told the actuator limit u_limit [V] (0 = none) where it has an anti-windup
/// (LADRC, PID). The paper's controller and the backlash inverse take their parameters from
/// the ClosedLoopConfig.
inline ControllerSpec rule_controller(ControllerKind k, const PlantParameters<double>& nominal, double u_limit) {
  ControllerSpec c;
  c.kind = k;
  if (is_ladrc(k)) {
    c.ladrc = LadrcParameters<double>::from_rule(nominal);
    c.ladrc.u_limit = u_limit;
  }
  if (k == ControllerKind::Pid) {
    c.pid = PidParameters<double>::from_rule(nominal);
    c.pid.u_limit = u_limit;
  }
  return c;
}

/// A type carried as a value, to hand a chosen controller form to a generic lambda.
template <typename T>
struct FormTag {
  using type = T;
};

/// The one choice of the play_inverse form the harness builds for `pi`, handed to f as
/// FormTag<form>: the deflection-filter form (15 states) when gap_filter > 0, which the harness
/// builds in design 18's slew-limited form only (throws otherwise, naming the key); the
/// slew-limited form (11 states) when crossing_accel > 0; else the 10-state form. simulate() and
/// row_layout() both choose through it, so that a run's CSV columns are its form's.
template <typename F>
decltype(auto) with_play_inverse_form(const PlayInverseParameters& pi, F&& f) {
  if (pi.gap_filter > 0.0 && !(pi.crossing_accel > 0.0))
    detail::fail("simulate", "play_inverse.gap_filter", pi.gap_filter, "deflection-filter bandwidth of the gap estimate [1/s]",
                 "0 unless play_inverse.crossing_accel > 0 (the harness runs the deflection-filter estimate "
                 "in the slew-limited form only)");
  if (pi.gap_filter > 0.0) return f(FormTag<PlayInverseAdrc<double, true, true>>{});
  if (pi.crossing_accel > 0.0) return f(FormTag<PlayInverseAdrc<double, true>>{});
  return f(FormTag<PlayInverseAdrc<double>>{});
}

/// The CSV columns of a run with controller `c`: the layout of the form simulate() builds for it
/// (the deflection-filter form records two signals more).
inline RowLayout row_layout(const ControllerSpec& c) {
  if (c.kind == ControllerKind::Ladrc) return control_loop_layout<CascadedLadrc<double>>();
  if (c.kind == ControllerKind::Pid) return control_loop_layout<CascadedPid<double>>();
  if (c.kind == ControllerKind::PlayInverse)
    return with_play_inverse_form(c.play_inverse, [](auto form) { return control_loop_layout<typename decltype(form)::type>(); });
  if (c.kind == ControllerKind::LadrcPlayInverse) return control_loop_layout<PlayInverseLadrc<double>>();
  return paper_layout();
}

enum class SolverKind { Cvode, Euler, Sampled };

/// How a run is integrated. The defaults are the reproduction's settings (docs/reproduction.md,
/// "Evidence that the numbers are converged"): ε = 1e-5 m puts every band within 0.5 % of the
/// paper's Euler at 1e-5 s and of ε = 1e-8 m, with 1.2–1.7× fewer steps than ε = 1e-6 m.
struct SolverSettings {
  SolverKind kind = SolverKind::Cvode;
  CvodeOptions cvode{};
  SwitchingFunction<double> phi{Switching::Tanh, 1e-5};  ///< CVODE: regularized; Euler: Sign
  double euler_ts = 1e-5;                                 ///< [s]
  SampledOptions sampled = SampledOptions::experiment();  ///< SolverKind::Sampled only
};

inline SolverSettings euler_settings(double ts = 1e-5) {
  SolverSettings s;
  s.kind = SolverKind::Euler;
  s.phi = {Switching::Sign, 0.0};
  s.euler_ts = ts;
  return s;
}

/// The sampled-data experiment emulation (SampledOptions::experiment(), exact sign).
inline SolverSettings experiment_settings(const SampledOptions& so = SampledOptions::experiment()) {
  SolverSettings s;
  s.kind = SolverKind::Sampled;
  s.phi = {Switching::Sign, 0.0};
  s.sampled = so;
  return s;
}

/// The observers' switching regularized at the measurement's resolution: on a quantized sampled
/// measurement (an encoder of resolution ε > 0 [m]) the boundary layer φ(e) = e/(|e| + ε), one
/// count, instead of the exact sign, which switches the full c·sgn(e) and λ·|e|^{1/2}·sgn(e) on an
/// error of one count; otherwise `s` unchanged (docs/improved.md, design 9).
inline void use_encoder_layer(SolverSettings& s) {
  if (s.kind != SolverKind::Sampled) return;
  const double eps = s.sampled.sensors.encoder_resolution;
  if (eps > 0) s.phi = {Switching::BoundaryLayer, eps};
}

/// The settings a run uses by default: CVODE for the simulation runs, the experiment emulation
/// for the _exp runs.
inline SolverSettings default_settings(const PaperRun& run) {
  return run.experiment ? experiment_settings() : SolverSettings{};
}

inline ClosedLoopConfig<double> paper_config(const PaperRun& run, const SolverSettings& s) {
  ClosedLoopConfig<double> c;
  c.nominal.d = run.d;
  if (run.experiment) c.truth = experiment_mismatch().apply(c.nominal);
  c.phi = s.phi;
  if (run.kind == ReferenceKind::Regulation)
    c.reference = PulseReference<double>(0.01, 10.0);
  else
    c.reference = SineReference<double>(0.01, 1.0);
  return c;
}

struct RunResult {
  PaperRun run;
  SolverSettings solver;
  ClosedLoopConfig<double> config;
  ControllerSpec controller{};
  RowLayout layout = paper_layout();  ///< the CSV columns of the rows
  SimulationOptions options;
  std::vector<Row> rows;  ///< empty unless RunOutput::keep_rows
  std::vector<PhaseMetrics> phases;
  SolverStats stats;  ///< CVODE only
  SampledStats sampled{};  ///< SolverKind::Sampled only
  double wall_s = 0;
};

/// Called with the simulated time [s] of every recorded sample (for progress displays).
using RunProgress = std::function<void(double t)>;

/// What a run does with the rows it produces. The metrics are always computed online
/// (PhaseAccumulator), so a run that streams its rows (on_row, e.g. CsvWriter::write) and does
/// not keep them runs in memory independent of the horizon.
struct RunOutput {
  bool keep_rows = true;                   ///< store every row in RunResult::rows
  std::function<void(const Row&)> on_row;  ///< each row, in time order, as it is produced
  RunProgress progress;                    ///< the simulated time of each row
  double max_wall_s = 0;  ///< > 0: throw adrc::run_stopped once the run took longer [s]
};

/// Runs the closed loop cfg with solver s over opt; `meta` names the run and gives the
/// reference kind for the error bands and the paper's numbers for the summary. A solver
/// failure is rethrown as adrc::solver_error with the last recorded (good) state appended; a
/// wall-time stop throws adrc::run_stopped with the simulated time reached.
template <int = 0>  // instantiated only where called: a header-only cost otherwise paid by every includer
RunResult run_config(const PaperRun& meta, const ClosedLoopConfig<double>& cfg,
                            const ControllerSpec& controller, const SolverSettings& s,
                            const SimulationOptions& opt, const RunOutput& out) {
  controller.validate();
  RunResult res;
  res.run = meta;
  res.solver = s;
  res.config = cfg;
  res.controller = controller;
  res.options = opt;
  const ClosedLoop<double> loop(res.config);  // validates; its events() are the paper loop's
  opt.validate();
  const double t_final = static_cast<double>(opt.num_outputs()) * opt.output_dt;
  PhaseAccumulator metrics(meta.kind, res.config.schedule, t_final, loop.events(0.0, t_final));
  if (out.keep_rows) res.rows.reserve(static_cast<std::size_t>(opt.num_outputs() + 1));
  const auto start = std::chrono::steady_clock::now();
  std::optional<Row> last_good;
  long count = 0;
  auto take = [&](const Row& r) {
    metrics.add(r);
    if (out.keep_rows) res.rows.push_back(r);
    if (out.on_row) out.on_row(r);
    if (out.progress) out.progress(r.t);
    last_good = r;
    if (out.max_wall_s > 0 && ++count % 64 == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > out.max_wall_s) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "stopped after the wall-time limit of %g s at t = %.9g s of %g s",
                    out.max_wall_s, r.t, t_final);
      throw run_stopped(buf, r.t);
    }
  };
  // A controller of adrc/controller_concept.hpp in ControlLoop (continuous) or by its sampled form.
  auto run_control_loop = [&](const auto& c) {
    using C = std::decay_t<decltype(c)>;
    res.layout = control_loop_layout<C>();
    if (s.kind == SolverKind::Sampled) {
      res.sampled = simulate_sampled(res.config, c, s.sampled, opt, [&](const SampledRow& r) { take(r.row); });
    } else {
      const ControlLoop<C> cl(loop.plant(), c, res.config.reference);
      using X = typename ControlLoop<C>::State;
      auto on_sample = [&](double t, const X& x) { take(control_loop_row(cl, t, x)); };
      if (s.kind == SolverKind::Cvode)
        res.stats = simulate_cvode(cl, X::Zero(), opt, s.cvode, on_sample);
      else
        simulate_euler(cl, X::Zero(), opt, s.euler_ts, on_sample);
    }
  };
  // The paper's loop with configuration c (the paper's controller, or the inverse baseline).
  auto run_paper_loop = [&](const ClosedLoopConfig<double>& c) {
    if (s.kind == SolverKind::Sampled) {
      res.sampled = simulate_sampled(c, s.sampled, opt, [&](const SampledRow& r) { take(r.row); });
      return;
    }
    const ClosedLoop<double> pl(c);
    const Recorder rec(pl);
    auto sample = [&] { return SampleFn12([&](double t, const State12& X) { take(rec.row(t, X)); }); };
    if (s.kind == SolverKind::Cvode)
      res.stats = simulate_cvode(pl, State12::Zero(), opt, s.cvode, sample());
    else
      simulate_euler(pl, State12::Zero(), opt, s.euler_ts, sample());
  };
  try {
    if (controller.kind == ControllerKind::Ladrc) {
      run_control_loop(CascadedLadrc<double>(res.config.nominal, controller.ladrc));
    } else if (controller.kind == ControllerKind::LadrcPlayInverse) {
      run_control_loop(PlayInverseLadrc<double>(res.config.nominal, controller.ladrc, controller.play_inverse,
                                                res.config.schedule.gamma_on));
    } else if (controller.kind == ControllerKind::Pid) {
      run_control_loop(CascadedPid<double>(res.config.nominal, controller.pid));
    } else if (controller.kind == ControllerKind::PlayInverse) {
      const ClosedLoopConfig<double>& c = res.config;
      const PlayInverseParameters& pi = controller.play_inverse;
      with_play_inverse_form(pi, [&](auto form) {  // the harness builds three of the four forms
        using Form = typename decltype(form)::type;
        run_control_loop(Form(c.nominal, c.gains, c.observer, c.filter, c.phi, c.schedule, pi));
      });
    } else if (controller.kind == ControllerKind::BacklashInverse) {
      // The paper's loop with the inverse and without Γ̃; the metrics keep the run's phases.
      ClosedLoopConfig<double> c = res.config;
      c.inverse = BacklashInverse{controller.inverse_width_ratio * c.nominal.d};
      c.schedule.gamma_on = std::numeric_limits<double>::infinity();
      run_paper_loop(c);
    } else {
      run_paper_loop(res.config);
    }
  } catch (const solver_error& e) {
    if (!last_good) throw;
    const Row& g = *last_good;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "; last good state at t = %.9g s: x1 = %.6g m, x2 = %.6g m/s, x3 = %.6g m, "
                  "x4 = %.6g m/s, u = %.6g V",
                  g.t, g.x1, g.x2, g.x3, g.x4, g.u);
    throw solver_error(e.function(), e.flag_name(), e.t(), e.detail() + buf);
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  res.phases = metrics.result();
  return res;
}

template <int = 0>  // instantiated only where called: a header-only cost otherwise paid by every includer
RunResult run_config(const PaperRun& meta, const ClosedLoopConfig<double>& cfg,
                            const SolverSettings& s, const SimulationOptions& opt,
                            const RunOutput& out) {
  return run_config(meta, cfg, ControllerSpec{}, s, opt, out);
}

template <int = 0>  // instantiated only where called: a header-only cost otherwise paid by every includer
RunResult run_config(const PaperRun& meta, const ClosedLoopConfig<double>& cfg,
                            const SolverSettings& s, const SimulationOptions& opt = {},
                            const RunProgress& progress = {}) {
  RunOutput out;
  out.progress = progress;
  return run_config(meta, cfg, s, opt, out);
}

/// Runs `run` with solver `s` over `opt` (default: the paper's 60 s at 1 ms output).
template <int = 0>  // instantiated only where called: a header-only cost otherwise paid by every includer
RunResult run_paper(const PaperRun& run, const SolverSettings& s,
                           const SimulationOptions& opt = {}) {
  return run_config(run, paper_config(run, s), s, opt);
}

/// The parameters a ControllerSpec c holds, as fields of the open JSON object: LADRC's and the
/// PID's (the PID's also with the gains its rule gives for the nominal plant, as a "gains"
/// object), the two inverses' width (w/d and w for the nominal gap) and their Γ̃ switch (the
/// full Γ̃ of (35), never on), and the play inverse's gap estimate and model options;
/// nothing for the paper's controller, whose parameters live in the ClosedLoopConfig.
inline void baseline_parameter_fields(JsonWriter& w, const ControllerSpec& c, const PlantParameters<double>& nominal) {
  if (c.kind == ControllerKind::PlayInverse || c.kind == ControllerKind::LadrcPlayInverse) {
    // The play model's and the inverse's parameters, which LADRC with the inverse shares.
    w.field("inverse_width", c.play_inverse.width(nominal.d));
    w.field("gap_scale", c.play_inverse.gap_scale);
    w.field("inverse_width_ratio", c.play_inverse.width_ratio);
    w.field("play_kappa", c.play_inverse.kappa);
  }
  if (c.kind == ControllerKind::PlayInverse) {
    w.field("gamma_compensation", false);
    w.field("gap_rate", c.play_inverse.gap_rate).field("gap_bound", c.play_inverse.gap_bound);
    w.field("gap_until", c.play_inverse.gap_until);
    // The model-based estimation options (adrc/play_inverse_adrc.hpp): ψm in (27) and (36), the
    // Γ residual in (28) and (35), and its filter's ratio.
    w.field("spring_model", c.play_inverse.spring_model).field("gamma_residual", c.play_inverse.gamma_residual);
    w.field("residual_filter_ratio", c.play_inverse.residual_filter_ratio)
        .field("residual_at_rest", c.play_inverse.residual_at_rest)
        .field("residual_with_inverse", c.play_inverse.residual_with_inverse);
    // Design 16's options: the gap at which kp1, kd1 are given (the crossing-time scaling; the
    // gains it gives at this run's gap are summary_json's outer_kp1, outer_kd1) and the bound on
    // the deflection demand.
    w.field("outer_gap_ref", c.play_inverse.outer_gap_ref).field("deflection_limit", c.play_inverse.deflection_limit);
    // Design 18's slew-limited crossing (0 = off).
    w.field("crossing_accel", c.play_inverse.crossing_accel).field("crossing_time", c.play_inverse.crossing_time);
    // The deflection-filter gap estimate's bandwidth (0 = the estimate reads Γ̂, when gap_rate > 0).
    w.field("gap_filter", c.play_inverse.gap_filter);
    w.field("gap_gate", c.play_inverse.gap_gate);
    w.field("gap_bound_nominal", c.play_inverse.gap_bound_nominal);
    w.field("gap_gate_split", c.play_inverse.gap_gate_split);
    w.field("rest_hold", c.play_inverse.rest_hold).field("rest_point", c.play_inverse.rest_point);
    w.field("side_hysteresis", c.play_inverse.side_hysteresis);
  }
  if (c.kind == ControllerKind::BacklashInverse)
    w.field("inverse_width", c.inverse_width_ratio * nominal.d)
        .field("inverse_width_ratio", c.inverse_width_ratio)
        .field("gamma_compensation", false);
  if (is_ladrc(c.kind)) {
    const auto& l = c.ladrc;
    w.field("omega_c", l.omega_c).field("omega_o", l.omega_o).field("omega_ci", l.omega_ci).field("omega_oi", l.omega_oi);
    w.field("u_limit", l.u_limit);
  }
  if (c.kind == ControllerKind::Pid) {
    const auto& p = c.pid;
    w.field("omega_c", p.omega_c).field("omega_ci", p.omega_ci).field("n_filter", p.n_filter);
    w.field("u_limit", p.u_limit);
    const auto g = p.gains(nominal);
    w.key("gains").begin_object();
    w.field("kp", g.kp).field("ki", g.ki).field("kd", g.kd).field("tau", g.tau);
    w.field("kp_i", g.kpi).field("kd_i", g.kdi).field("tau_i", g.taui);
    w.end_object();
  }
}

/// The summary JSON of a run (keys as specified for build/reproduce/summary/<run>.json).
inline std::string summary_json(const RunResult& r) {
  JsonWriter w;
  const auto& c = r.config;
  w.begin_object();
  w.field("run", r.run.name).field("figure", r.run.figure).field("d", r.run.d);
  w.field("reference", to_string(r.run.kind));
  w.key("solver").begin_object();
  if (r.solver.kind == SolverKind::Cvode) {
    w.field("kind", "cvode_bdf").field("rtol", r.solver.cvode.rtol);
    w.field("atol_scale", r.solver.cvode.atol_scale);
    w.field("max_step", r.solver.cvode.max_step);
  } else if (r.solver.kind == SolverKind::Euler) {
    w.field("kind", "euler").field("ts", r.solver.euler_ts);
  } else {
    const SampledOptions& so = r.solver.sampled;
    w.field("kind", "sampled").field("ts", so.ts);
    w.field("discretization", to_string(so.discretization));
    w.field("plant_integrator", to_string(so.integrator));
    if (so.integrator == PlantIntegrator::Rk4) w.field("plant_substeps", so.substeps());
  }
  w.field("switching", to_string(c.phi.kind));
  w.field("epsilon", c.phi.kind == Switching::Sign ? 0.0 : c.phi.epsilon);
  if (r.solver.kind == SolverKind::Cvode) {
    w.field("steps", r.stats.steps).field("rhs_evals", r.stats.rhs_evals);
    w.field("jac_evals", r.stats.jac_evals).field("error_test_fails", r.stats.error_test_fails);
    w.field("nonlin_conv_fails", r.stats.nonlin_conv_fails).field("reinits", r.stats.reinits);
  }
  w.field("wall_s", r.wall_s);
  w.end_object();
  if (r.solver.kind == SolverKind::Sampled) {
    const SampledOptions& so = r.solver.sampled;
    const PlantParameters<double> t = c.truth.value_or(c.nominal);
    w.key("experiment").begin_object();
    w.field("backlash", to_string(so.backlash));
    w.field("encoder_resolution", so.sensors.encoder_resolution);
    w.field("noise_std", so.sensors.noise_std);
    w.field("noise_seed", static_cast<unsigned long long>(so.sensors.noise_seed));
    w.field("u_max", so.actuator.u_max).field("dac_bits", so.actuator.dac_bits);
    w.field("one_sample_delay", so.actuator.one_sample_delay);
    w.key("true_plant").begin_object();
    w.field("m1", t.m1).field("m2", t.m2).field("k1", t.k1).field("k2", t.k2);
    w.field("b1", t.b1).field("b2", t.b2).field("ka", t.ka).field("d", t.d);
    w.end_object();
    w.key("true_over_nominal").begin_object();
    const auto& n = c.nominal;
    w.field("m1", t.m1 / n.m1).field("m2", t.m2 / n.m2).field("k1", t.k1 / n.k1);
    w.field("k2", t.k2 / n.k2).field("b1", t.b1 / n.b1).field("b2", t.b2 / n.b2);
    w.field("ka", t.ka / n.ka).field("d", t.d / n.d);
    w.end_object();
    w.field("samples", r.sampled.samples);
    w.field("saturated_fraction",
            r.sampled.samples ? double(r.sampled.saturated_samples) / double(r.sampled.samples) : 0.0);
    w.field("max_abs_u_command", r.sampled.max_abs_u_command);
    w.end_object();
  }
  w.key("controller").begin_object();
  w.field("kind", to_string(r.controller.kind));
  baseline_parameter_fields(w, r.controller, c.nominal);
  if (r.controller.kind == ControllerKind::PlayInverse) {  // the outer gains (35) uses at this nominal gap
    const ControllerGains<double> g = r.controller.play_inverse.outer_gains(c.gains, c.nominal.d);
    w.field("outer_kp1", g.kp1).field("outer_kd1", g.kd1);
  }
  w.end_object();
  if (has_paper_cascade(r.controller.kind)) {
    w.key("gains").begin_object();
    w.field("kp1", c.gains.kp1).field("kd1", c.gains.kd1).field("kp2", c.gains.kp2).field("kd2", c.gains.kd2);
    w.field("u_limit", c.gains.u_limit);
    w.end_object();
    w.key("observer").begin_object();
    w.field("c1", c.observer.c1).field("c2", c.observer.c2).field("c3", c.observer.c3);
    w.field("c4", c.observer.c4).field("c5", c.observer.c5).field("c6", c.observer.c6);
    w.field("lambda_e", c.observer.lambda_e).field("lambda_x", c.observer.lambda_x);
    w.end_object();
    w.field("omega_c", c.filter.omega_c).field("filter_order", static_cast<long>(c.filter.order));
    w.field("gamma_scale", c.gamma_scale);
  }
  w.key("schedule").begin_object();
  w.field("gamma_on", c.schedule.gamma_on).field("psi_on", c.schedule.psi_on);
  w.end_object();
  w.field("t_final", r.options.t_final).field("output_dt", r.options.output_dt);
  w.key("paper").begin_object();
  w.field("error_after_compensation", r.run.paper_error).field("claim", r.run.paper_claim);
  w.end_object();
  w.key("phases").begin_array();
  for (const auto& p : r.phases) {
    w.begin_object();
    w.field("name", p.name).field("t0", p.t0).field("t1", p.t1);
    w.field("max_abs_e1", p.max_abs_e1).field("max_abs_u", p.max_abs_u);
    w.field("max_abs_u_band", p.max_abs_u_band).field("tv_u_band", p.tv_u_band);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  return w.str();
}

// The project's own tests and tools link adrc_runs (src/runs.cpp), which instantiates the run
// driver once for the whole build: with ADRC_EXTERN_RUNS defined (by that target) an includer
// compiles calls to it without instantiating the CVODE, Euler and sampled paths of every
// controller again. Users of the header-only library never define it.
#ifdef ADRC_EXTERN_RUNS
extern template RunResult run_config<0>(const PaperRun&, const ClosedLoopConfig<double>&, const ControllerSpec&,
                                        const SolverSettings&, const SimulationOptions&, const RunOutput&);
#endif

}  // namespace adrc::sim
