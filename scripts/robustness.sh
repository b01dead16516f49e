#!/usr/bin/env bash
# The Monte Carlo robustness study of docs/robustness.md: the true plant drawn uniformly within
# ±10 % and ±20 % of nominal on all eight plant parameters (m1 m2 k1 k2 b1 b2 ka d), for
# d = 0.001 and d = 0.01 (the Fig. 8 and Fig. 9 tracking runs), on the continuous closed loop
# (N_CONT runs each) and on the experiment emulation (N_SAMPLED runs each), plus a sweep of the
# spread up to ±50 % on the continuous loop. Writes build/robustness/: one CSV + JSON per
# study, robustness.md and figures/*.png. About 10 minutes on 2 cores with the defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --workflow --preset build >/dev/null
N_CONT=${N_CONT:-500}
N_SAMPLED=${N_SAMPLED:-100}
N_SWEEP=${N_SWEEP:-200}
SEED=${SEED:-2026}
out=build/robustness
rm -rf "$out"
mkdir -p "$out"
tool=build/src/adrc-montecarlo
for run in fig08_tracking_d0.001 fig09_tracking_d0.01; do
  for s in 0.1 0.2; do
    echo "== $run, spread $s, continuous (N = $N_CONT)"
    "$tool" run --run "$run" --spread "$s" --n "$N_CONT" --seed "$SEED" \
      --out "$out/${run}_continuous_s$s.csv"
    echo "== $run, spread $s, sampled experiment emulation (N = $N_SAMPLED)"
    "$tool" run --run "$run" --spread "$s" --n "$N_SAMPLED" --seed "$SEED" --model sampled \
      --out "$out/${run}_sampled_s$s.csv"
  done
  for s in 0.3 0.4 0.5; do
    echo "== $run, spread $s, continuous (N = $N_SWEEP)"
    "$tool" run --run "$run" --spread "$s" --n "$N_SWEEP" --seed "$SEED" \
      --out "$out/${run}_continuous_s$s.csv"
  done
done
/usr/bin/python3 scripts/robustness_report.py "$out"
