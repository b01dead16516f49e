// adrc/sim/improved.hpp — the improved design's one setting for all 8 runs (docs/improved.md):
// the paper's cascade with the hysteresis-aware inverse (adrc/play_inverse_adrc.hpp,
// controller.kind = play_inverse), at the values found by the fair all-runs tuning round,
// `./scripts/tune_round.sh --all-runs` (its play_inverse row: COBYLA, 40 evaluations, the same
// objective and budget as every other controller's row). Every other parameter is the paper
// run's. Kept apart from adrc/sim/scenario.hpp so that tools which only run the design do not
// compile the scenario-file machinery.
#pragma once

#include "adrc/sim/paper_runs.hpp"

namespace adrc::sim {

struct ImprovedSetting {
  double kp1;          ///< outer gain kp1 of (35) [1/s²]
  double width_ratio;  ///< inverse smoothing width w/d [–]
};
inline constexpr ImprovedSetting kImprovedSetting{211.2880294231992, 0.055774574708295735};

/// The improved controller (its kind and width) and gains: the paper's `gains` with kp1 set.
inline void apply_improved(ControllerSpec& controller, ControllerGains<double>& gains) {
  controller = ControllerSpec{};
  controller.kind = ControllerKind::PlayInverse;
  controller.play_inverse.width_ratio = kImprovedSetting.width_ratio;
  gains.kp1 = kImprovedSetting.kp1;
}

/// A paper run with the improved design at the run's default solver (what
/// `build/examples/<run> --improved` and `adrc-sim <run>_improved` run, without the file layer).
template <int = 0>
RunResult run_improved(const PaperRun& run, const RunOutput& out) {
  const SolverSettings s = default_settings(run);
  ClosedLoopConfig<double> cfg = paper_config(run, s);
  ControllerSpec c;
  apply_improved(c, cfg.gains);
  PaperRun meta = run;
  meta.name = run.name + "_improved";
  return run_config(meta, cfg, c, s, SimulationOptions{}, out);
}

}  // namespace adrc::sim
