#!/usr/bin/env bash
# The improved design's ±10 % Monte Carlo (docs/improved.md): each of the 8 runs with its true
# plant drawn within ±10 % of the nominal one in all 8 parameters (d included; the controller
# keeps the nominal model), MC_RUNS draws (default 100, seed 1), CVODE for the simulations and
# the sampled-data emulation for the _exp runs. Writes build/improved_mc/<run>.csv and .json,
# histograms.png and table.md (p50, p95 and p95 over the nominal band, against the goal
# p95 <= 2x nominal). About 8 min on 2 cores at MC_RUNS=100.
#
# A candidate instead of the stored setting (to check a tuning result before adopting it):
#   improved_mc.sh [--no-build] --kp1 X --width-ratio W [--kd1 K] [--lambda-e L --lambda-x L] [--out DIR]
# runs the same draws with play_inverse at that kp1 and w/d (kd1 the paper's 3.76 unless given;
# super-twisting observers when given, λ = 0 otherwise), the nominal bands with the same edits,
# into DIR (default build/improved_mc_candidate).
set -euo pipefail
cd "$(dirname "$0")/.."
build=1
out=
mc_setting=(--improved)
sim_setting=()
candidate=0
need() { [ "$2" -ge 2 ] || { echo "improved_mc.sh: $1 needs a value" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    --kp1) need "$1" $#; candidate=1; mc_kp1=$2; sim_setting+=(--set "gains.kp1=$2"); shift ;;
    --width-ratio) need "$1" $#; candidate=1; mc_w=$2; sim_setting+=(--set "play_inverse.width_ratio=$2"); shift ;;
    --kd1) need "$1" $#; candidate=1; mc_kd1=$2; shift ;;
    --lambda-e) need "$1" $#; candidate=1; mc_le=$2; shift ;;
    --lambda-x) need "$1" $#; candidate=1; mc_lx=$2; shift ;;
    --out) need "$1" $#; out=$2; shift ;;
    *) echo "improved_mc.sh: unknown option $1 (use --no-build, --kp1, --width-ratio, --kd1, --lambda-e, --lambda-x, --out)" >&2; exit 2 ;;
  esac
  shift
done
if [ "$candidate" = 1 ]; then
  [ -n "${mc_kp1:-}" ] && [ -n "${mc_w:-}" ] || { echo "improved_mc.sh: a candidate needs both --kp1 and --width-ratio" >&2; exit 2; }
  # λ not given is 0 in both the draws and the nominal runs (the stored setting's λ is not
  # inherited by a candidate).
  mc_setting=(--controller play_inverse --kp1 "$mc_kp1" --width-ratio "$mc_w" --lambda-e "${mc_le:-0}" --lambda-x "${mc_lx:-0}")
  if [ -n "${mc_kd1:-}" ]; then
    mc_setting+=(--kd1 "$mc_kd1")
    sim_setting+=(--set "gains.kd1=$mc_kd1")
  fi
  sim_setting+=(--set "observer.lambda_e=${mc_le:-0}" --set "observer.lambda_x=${mc_lx:-0}")
  out=${out:-build/improved_mc_candidate}
fi
out=${out:-build/improved_mc}
if [ "$build" = 1 ]; then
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
rm -rf "$out"
mkdir -p "$out/nominal"
for r in fig08_tracking_d0.001 fig09_tracking_d0.01 fig11_regulation_d0.001 fig13_regulation_d0.01 \
         fig10_tracking_d0.001_exp fig11_regulation_d0.001_exp fig12_tracking_d0.01_exp fig13_regulation_d0.01_exp; do
  model=continuous
  case "$r" in *_exp) model=sampled ;; esac
  echo "improved_mc: $r ($model, $n draws)"
  "$mc" run --run "$r" --model "$model" --n "$n" --seed 1 "${mc_setting[@]}" --out "$out/$r.csv" >/dev/null
  "$sim" --print-scenario "${r}_improved" "${sim_setting[@]}" >"$out/nominal/$r.json"
  "$sim" "$out/nominal/$r.json" --out "$out/nominal" >/dev/null
done
/usr/bin/python3 scripts/improved_mc_plot.py "$out"
