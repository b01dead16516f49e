#!/usr/bin/env bash
# scripts/gap_crossings.py on a hand-made CSV whose side changes are counted by hand: q = x3 − x1
# − p̂ with d = 0.01 m visits +, middle, −, −, +, near-middle (|q| < d/4), +, − → 3 changes; a
# window that leaves out the last sample sees 2. A CSV without p̂ is refused by name.
# usage: gap_crossings_test.sh SCRIPT WORKDIR
set -u
script=$1
work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
{
  echo "t [s],x1 [m],x3 [m],u [V],deflection_hat [m]"
  # q:         +0.004        0             -0.004        -0.003        +0.0045        +0.002        +0.003        -0.003
  for row in "0,0.001,0.005,1,0" "1,0.001,0.001,-2,0" "2,0.005,0.002,10,0.001" "3,0.004,0.002,-1,0.001" \
             "4,0.0,0.0055,0.5,0.001" "5,0.0,0.003,0.5,0.001" "6,0.0,0.004,-10,0.001" "7,0.004,0.002,3,0.001"; do
    echo "$row"
  done
} >run.csv
out=$(/usr/bin/python3 "$script" run.csv 0.01 0 7) || { echo "FAIL: exit $?"; fails=$((fails + 1)); }
[[ $out == *": 3 side changes in [0, 7] s (0.43/s); max|u| 10 V, at 10 V in 25.00 % of the samples"* ]] ||
  { echo "FAIL: whole window: $out"; fails=$((fails + 1)); }
out=$(/usr/bin/python3 "$script" run.csv 0.01 0 6.5)
[[ $out == *": 2 side changes in [0, 6.5] s"* ]] || { echo "FAIL: shorter window: $out"; fails=$((fails + 1)); }
cut -d, -f1-4 run.csv >nodefl.csv
err=$(/usr/bin/python3 "$script" nodefl.csv 0.01 0 7 2>&1) && { echo "FAIL: accepted a CSV without p_hat"; fails=$((fails + 1)); }
[[ $err == *"has no column deflection_hat"* ]] || { echo "FAIL: message: $err"; fails=$((fails + 1)); }
err=$(/usr/bin/python3 "$script" run.csv 0 0 7 2>&1) && { echo "FAIL: accepted D = 0"; fails=$((fails + 1)); }
[[ $err == *"need D > 0"* ]] || { echo "FAIL: message: $err"; fails=$((fails + 1)); }
err=$(/usr/bin/python3 "$script" run.csv 0.01 20 30 2>&1) && { echo "FAIL: accepted an empty window"; fails=$((fails + 1)); }
[[ $err == *"no samples in [20.0, 30.0] s"* ]] || { echo "FAIL: message: $err"; fails=$((fails + 1)); }
[[ $fails == 0 ]] && echo "gap_crossings: all checks passed" || echo "$fails failure(s)"
exit $((fails != 0))
