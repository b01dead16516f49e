#!/usr/bin/env bash
# scripts/gap_observability.py on a hand-made CSV: with M2 = 1, K2 = 2, B2 = 1 the script's
# q = (Γ̂ + x̂4)/2; the rows give |q| = 0.0048, 0.0052, 0.0050, 0.0010, 0.0200, 0.0047. From
# D/2 = 0.005 the ±10 % band [0.0045, 0.0055] holds 0.0048, 0.0052, 0.0050, 0.0047 (mean
# 0.004925, whose band keeps the same four): d = 0.00985 m, 4 of 6 samples. Bad inputs are
# refused by name.
# usage: gap_observability_test.sh SCRIPT WORKDIR
set -u
script=$1
work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
{
  echo "t [s],x1 [m],Gamma_hat [m/s^2],x4_hat [m/s]"
  for row in "0,0,0.0090,0.0006" "1,0,0.0100,0.0004" "2,0,-0.0110,0.0010" "3,0,0.0020,0" "4,0,0.0380,0.0020" "5,0,0.0094,0"; do
    echo "$row"
  done
} >run.csv
out=$(/usr/bin/python3 "$script" run.csv 0.01 0 5 1 2 1) || { echo "FAIL: exit $?"; fails=$((fails + 1)); }
[[ $out == *"estimated d = 0.00985 m (0.9850 of D = 0.01 m); 66.7 % of the samples in its ±10 % band"* ]] ||
  { echo "FAIL: estimate: $out"; fails=$((fails + 1)); }
cut -d, -f1-3 run.csv >nox4.csv
err=$(/usr/bin/python3 "$script" nox4.csv 0.01 0 5 2>&1) && { echo "FAIL: accepted a CSV without x4_hat"; fails=$((fails + 1)); }
[[ $err == *"has no column x4_hat"* ]] || { echo "FAIL: message: $err"; fails=$((fails + 1)); }
err=$(/usr/bin/python3 "$script" run.csv 0.01 10 20 2>&1) && { echo "FAIL: accepted an empty window"; fails=$((fails + 1)); }
[[ $err == *"no samples in [10.0, 20.0] s"* ]] || { echo "FAIL: message: $err"; fails=$((fails + 1)); }
err=$(/usr/bin/python3 "$script" run.csv 0.1 0 5 1 2 1 2>&1) && { echo "FAIL: accepted a run without a contact cluster"; fails=$((fails + 1)); }
[[ $err == *"no contact cluster"* ]] || { echo "FAIL: message: $err"; fails=$((fails + 1)); }
err=$(/usr/bin/python3 "$script" run.csv 0.01 0 5 1 0 1 2>&1) && { echo "FAIL: accepted K2 = 0"; fails=$((fails + 1)); }
[[ $err == *"need D, M2, K2 > 0"* ]] || { echo "FAIL: message: $err"; fails=$((fails + 1)); }
[[ $fails == 0 ]] && echo "gap_observability: all checks passed" || echo "$fails failure(s)"
exit $((fails != 0))
