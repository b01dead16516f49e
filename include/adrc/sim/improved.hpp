// adrc/sim/improved.hpp — the improved design's one setting for all 8 runs (docs/improved.md):
// the paper's cascade with the hysteresis-aware inverse (adrc/play_inverse_adrc.hpp,
// controller.kind = play_inverse), super-twisting observers (27), (28) (design 4,
// adrc/sliding_mode_observer.hpp) and the play model's spring force in observer (27) and in (36)
// (play_inverse.spring_model, ψm = −k2/m1·clamp(Δx − p̂, ±d/2) [m/s²]; design 6) and, on a
// quantized measurement (the sampled emulations' encoder), the observers' switching regularized at
// one count: φ(e) = e/(|e| + ε), ε = sampled.encoder_resolution [m] (design 9; the CVODE runs keep
// their tanh). The values (the tuner's best point to the last digit) were found by the
// three-parameter robust all-runs round with both on and issue 11's goals as one objective,
// `./scripts/tune_round.sh --all-runs --robust 40 --third-param --goals --mc-ratio 2 --only play_inverse_st_spring_layer`
// (kp1, w/d and the outer damping kd1 of (35); COBYLA, 40 evaluations; objective the worst over
// the 8 runs of max(nominal band/goal, p95 over 40 seeded ±10 % plants/(2·nominal band)),
// max|u| ≤ 10 V on the nominal plant and in the draws' p90), adopted by the rule written before
// it ran (docs/improved.md, "Issue 11's goals as one objective"). λ is not tuned:
// Levant's rule λ = 1.5·sqrt(c/1.1) from each observer's own c, stated before any result. Every
// other parameter is the paper run's. Kept apart from adrc/sim/scenario.hpp so that tools which
// only run the design do not compile the scenario-file machinery.
#pragma once

#include "adrc/sim/paper_runs.hpp"

namespace adrc::sim {

struct ImprovedSetting {
  double kp1;          ///< outer gain kp1 of (35) [1/s²]
  double kd1;          ///< outer damping kd1 of (35) [1/s] (the paper's 3.76 until 2026-12-18)
  /// The commanded-voltage limit gains.u_limit of (36) [V] (adrc/controller.hpp), 0 = none: the
  /// amplifier's clip alone.
  double u_limit;
  /// The inverse and its estimation options (controller.play_inverse, adrc/play_inverse_adrc.hpp):
  /// the width w/d [–], the play model's spring force ψm in observer (27) and (36)
  /// (spring_model, since 2026-12-18), and any of the options the designs after it added. Every
  /// field not set here is the option's default, off.
  PlayInverseParameters play_inverse;
  double lambda_e;     ///< super-twisting gain of observer (27) [m^0.5/s]: 1.5·sqrt(c3/1.1), c3 = 10
  double lambda_x;     ///< super-twisting gain of observer (28) [m^0.5/s]: 1.5·sqrt(c6/1.1), c6 = 5
  /// The observers' switching at one encoder count on a quantized measurement (since 2026-12-18,
  /// fifth session; apply_improved_switching).
  bool encoder_layer;
};
// Earlier settings, as {kp1, kd1, w/d, λe, λx, spring_model, encoder_layer} (no command limit):
// until 2026-12-22 (fourteenth session): {400.0, 12.35557517, 0.05869718145, 4.523, 3.198, true, true};
// until 2026-12-18 (fifth session): {397.8725991, 13.30749804, 0.01270592727, 4.523, 3.198, true, false};
// until 2026-12-18 (third session): {318.9873985, 8.608743401, 0.02201968395, 4.523, 3.198, false, false}.
/// The stored setting (built field by field: the library is C++17, without designated initializers).
constexpr ImprovedSetting stored_improved_setting() {
  ImprovedSetting s{};
  s.kp1 = 344.7800216210527;
  s.kd1 = 6.039595228266782;
  s.u_limit = 0.0;
  s.play_inverse.width_ratio = 0.07080670115822896;
  s.play_inverse.spring_model = true;
  s.lambda_e = 4.523;
  s.lambda_x = 3.198;
  s.encoder_layer = true;
  return s;
}
inline constexpr ImprovedSetting kImprovedSetting = stored_improved_setting();

/// The improved design's observer switching on a run with solver settings `s`: the one-count
/// boundary layer on a quantized measurement (use_encoder_layer), when the setting has it.
inline void apply_improved_switching(SolverSettings& s) {
  if (kImprovedSetting.encoder_layer) use_encoder_layer(s);
}

/// The improved controller (its kind and every play-inverse option), gains (the paper's `gains`
/// with kp1, kd1 and the command limit set) and observers (the paper's `observer` with λe, λx set).
inline void apply_improved(ControllerSpec& controller, ControllerGains<double>& gains, ObserverGains<double>& observer) {
  controller = ControllerSpec{};
  controller.kind = ControllerKind::PlayInverse;
  controller.play_inverse = kImprovedSetting.play_inverse;
  gains.kp1 = kImprovedSetting.kp1;
  gains.kd1 = kImprovedSetting.kd1;
  gains.u_limit = kImprovedSetting.u_limit;
  observer.lambda_e = kImprovedSetting.lambda_e;
  observer.lambda_x = kImprovedSetting.lambda_x;
}

/// A paper run with the improved design at the run's default solver (what
/// `build/examples/<run> --improved` and `adrc-sim <run>_improved` run, without the file layer).
template <int = 0>
RunResult run_improved(const PaperRun& run, const RunOutput& out) {
  SolverSettings s = default_settings(run);
  apply_improved_switching(s);
  ClosedLoopConfig<double> cfg = paper_config(run, s);
  ControllerSpec c;
  apply_improved(c, cfg.gains, cfg.observer);
  PaperRun meta = run;
  meta.name = run.name + "_improved";
  return run_config(meta, cfg, c, s, SimulationOptions{}, out);
}

}  // namespace adrc::sim
