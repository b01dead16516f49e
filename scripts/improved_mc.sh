#!/usr/bin/env bash
# The improved design's ±10 % Monte Carlo (docs/improved.md): each of the 8 runs with its true
# plant drawn within ±10 % of the nominal one in all 8 parameters (d included; the controller
# keeps the nominal model), MC_RUNS draws (default 100, seed 1), CVODE for the simulations and
# the sampled-data emulation for the _exp runs. Writes build/improved_mc/<run>.csv and .json,
# histograms.png and table.md (p50, p95 and p95 over the nominal band, against the goal
# p95 <= 2x nominal). About 8 min on 2 cores at MC_RUNS=100.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" != "--no-build" ]; then
  ./scripts/install-deps.sh
  cmake --workflow --preset build >/dev/null
fi
n=${MC_RUNS:-100}
if [ "$n" = 0 ]; then
  echo "improved_mc: MC_RUNS=0, the Monte Carlo is skipped"
  exit 0
fi
mc=${ADRC_MONTECARLO:-build/src/adrc-montecarlo}
sim=${ADRC_SIM:-build/src/adrc-sim}
out=build/improved_mc
rm -rf "$out"
mkdir -p "$out/nominal"
for r in fig08_tracking_d0.001 fig09_tracking_d0.01 fig11_regulation_d0.001 fig13_regulation_d0.01 \
         fig10_tracking_d0.001_exp fig11_regulation_d0.001_exp fig12_tracking_d0.01_exp fig13_regulation_d0.01_exp; do
  model=continuous
  case "$r" in *_exp) model=sampled ;; esac
  echo "improved_mc: $r ($model, $n draws)"
  "$mc" run --run "$r" --model "$model" --n "$n" --seed 1 --improved --out "$out/$r.csv" >/dev/null
  "$sim" --print-scenario "${r}_improved" >"$out/nominal/$r.json"
  "$sim" "$out/nominal/$r.json" --out "$out/nominal" >/dev/null
done
/usr/bin/python3 scripts/improved_mc_plot.py "$out"
