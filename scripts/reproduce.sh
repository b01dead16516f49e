#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (missing packages), builds, and regenerates every paper run
# under build/reproduce/: csv/<run>.csv, summary/<run>.json, figures/<run>.png, table.md (and
# the improved design's <run>_improved of each, docs/improved.md),
# the convergence evidence convergence.md, the inner-loop gain scan gain_scan.md and the
# experiment-emulation ablation experiment_ablation.md; and the sample-rate sweep under
# build/sample_rate/ (scripts/sample_rate.sh, docs/sample_rate.md); and the controller
# comparison under build/compare/ (scripts/compare.sh, docs/comparison.md); and one fair tuning
# round under build/tune_round/ (scripts/tune_round.sh, docs/tuning.md); and the limit-cycle
# analysis under build/limit_cycle/ (docs/limit_cycle.md); and the all-runs tuning round and the
# improved design's Monte Carlo under build/tune_round_all/, build/improved_mc/ (docs/improved.md).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --workflow --preset build
out=build/reproduce
rm -rf "$out"
mkdir -p "$out"
# The simulation runs (CVODE) and the experiment emulations (sampled data, realistic plant).
for ex in fig08_tracking_d0001 fig09_tracking_d001 fig11_regulation_d0001 fig13_regulation_d001 \
          fig10_tracking_d0001_exp fig11_regulation_d0001_exp fig12_tracking_d001_exp \
          fig13_regulation_d001_exp; do
  "build/examples/$ex" --out "$out"
  # The improved design at its one setting (docs/improved.md): <run>_improved.
  "build/examples/$ex" --improved --out "$out"
done
echo
echo "Convergence study (epsilon, tolerances, Euler):"
build/examples/convergence_study --out "$out/convergence.md"
echo
echo "Inner-loop gain scan (nonlinear loop, Euler):"
build/examples/gain_scan --out "$out/gain_scan.md"
echo
echo "The Gamma_hat limit cycle: harmonic balance against simulation (docs/limit_cycle.md):"
mkdir -p build/limit_cycle
build/examples/limit_cycle --out build/limit_cycle >/dev/null
echo "build/limit_cycle/limit_cycle.md"
echo
echo "Experiment emulation, one effect at a time:"
build/examples/experiment_ablation --out "$out/experiment_ablation.md"
echo
/usr/bin/python3 scripts/report.py "$out"
echo
echo "Sample-rate sweep (explicit vs implicit observers, Ts = 1e-5 .. 4.42e-3 s):"
./scripts/sample_rate.sh --no-build
echo
echo "Controller comparison (paper's ADRC, LADRC, PID, backlash inverse; rule defaults):"
./scripts/compare.sh --no-build
# One fair tuning round of every controller (docs/tuning.md): build/tune_round/.
./scripts/tune_round.sh --no-build
# The all-runs round (one setting for all 8 runs, every controller tuned alike):
# build/tune_round_all/ (docs/improved.md). The improved design's stored setting comes from the
# three-parameter robust round of its layer variant row with issue 11's goals as one objective,
# `./scripts/tune_round.sh --all-runs --robust 40 --third-param --goals --mc-ratio 2 --only
# play_inverse_st_spring_layer --out build/tune_mc2_40` (≈ 70 min; not run here).
./scripts/tune_round.sh --no-build --all-runs
# The fair 3 V round (every row told the same ±3 V command limit; the fig12_exp goal's 3 V):
# build/tune_round_all_u3_cmd3/ (docs/improved.md, ≈ 8 min).
./scripts/tune_round.sh --no-build --all-runs --u-max 3 --command-limit 3
# Both all-runs rounds again with a third parameter per row (kd1 for the cascades, LADRC's ω_o,
# the PID's N; docs/improved.md): build/tune_round_all_p3/, build/tune_round_all_u3_cmd3_p3/
# (≈ 9 min each).
./scripts/tune_round.sh --no-build --all-runs --third-param
./scripts/tune_round.sh --no-build --all-runs --u-max 3 --command-limit 3 --third-param
# The improved design under ±10 % plant uncertainty (docs/improved.md): build/improved_mc/.
./scripts/improved_mc.sh --no-build
echo
echo "Figures: $out/figures/   Table: $out/table.md"
echo "Convergence: $out/convergence.md   Gain scan: $out/gain_scan.md"
echo "Experiment ablation: $out/experiment_ablation.md"
echo "Sample-rate sweep: build/sample_rate/table.md, build/sample_rate/sweep.png"
echo "Controller comparison: build/compare/table.md, build/compare/figures/"
echo "Tuning rounds: build/tune_round/table.md, build/tune_round_all/table.md, build/tune_round_all_u3_cmd3/table.md"
echo "Limit cycle: build/limit_cycle/limit_cycle.md"
echo "Improved design: build/reproduce/table.md (column), build/improved_mc/table.md"
