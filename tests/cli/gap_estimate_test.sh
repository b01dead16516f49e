#!/usr/bin/env bash
# The online gap estimate of adrc/play_inverse_adrc.hpp (play_inverse.gap_rate) in the closed
# loop, against the one thing it is not told: the emulated plant's true gap. fig12_exp at the
# improved setting of 2026-12-16 (kp1 = 346.99, w/d = 0.0643, kd1 = 3.76, the setting the
# estimate was designed and measured at; at the stored setting of 2026-12-18 it moves more slowly,
# 0.95 of the wide truth after 60 s, docs/improved.md) with truth.d 9 % above and 8 % below the
# controller's nominal 0.01 m, 60 s,
# Ts = 1e-5 s, play backlash. The estimate starts at d = 0.01 m; after 60 s it must be within
# 3 % of the truth (measured 2026-12-17: 0.989 and 0.995 of it, docs/improved.md), i.e. it moved
# most of the way from the nominal d. Without gap_rate the recorded d̂ stays d. On the wide draw
# the band falls (measured 7.29e-4 -> 4.77e-4 m); asserted at < 0.85x, outside the ±20 % the
# emulation bands move with rounding-level changes (tests/improved_test.cpp).
# usage: gap_estimate_test.sh ADRC_SIM WORKDIR
set -u
sim=$1
work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
"$sim" --print-scenario fig12_tracking_d0.01_exp_improved --set gains.kp1=346.9893521159944 \
  --set play_inverse.width_ratio=0.06431275056808552 --set gains.kd1=3.76 >f12.json || exit 1
run() {  # run DIR TRUTH_D GAP_RATE
  mkdir -p "$1" && "$sim" f12.json --set "truth.d=$2" --set "play_inverse.gap_rate=$3" --out "$1" >/dev/null ||
    { echo "FAIL: adrc-sim $1"; fails=$((fails + 1)); }
}
run wide0 0.0109 0 &
run wide1 0.0109 1 &
wait
run narrow1 0.0092 1
last() {  # last DIR COLUMN_PREFIX: the column's last value
  /usr/bin/python3 -c "
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
i = [k for k, c in enumerate(rows[0]) if c.startswith(sys.argv[2])][0]
print(rows[-1][i])" "$1/fig12_tracking_d0.01_exp_improved.csv" "$2"
}
band() { /usr/bin/python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['phases'][-1]['max_abs_e1'])" \
  "$1/fig12_tracking_d0.01_exp_improved.json"; }
within() { /usr/bin/python3 -c "import sys; a, b, t = map(float, sys.argv[1:]); sys.exit(not abs(a / b - 1) <= t)" "$@"; }
for case in "wide1 0.0109" "narrow1 0.0092"; do
  set -- $case
  d_hat=$(last "$1" gap_hat)
  within "$d_hat" "$2" 0.03 || { echo "FAIL: $1: d_hat $d_hat not within 3 % of the true $2"; fails=$((fails + 1)); }
done
[[ $(last wide0 gap_hat) == 0.01 ]] || { echo "FAIL: gap_rate 0 moved d_hat: $(last wide0 gap_hat)"; fails=$((fails + 1)); }
b0=$(band wide0) b1=$(band wide1)
/usr/bin/python3 -c "import sys; sys.exit(not float(sys.argv[2]) < 0.85 * float(sys.argv[1]))" "$b0" "$b1" ||
  { echo "FAIL: wide gap: band $b1 with the estimate, $b0 without"; fails=$((fails + 1)); }
[[ $fails == 0 ]] && echo "gap_estimate: all checks passed (wide: d_hat $(last wide1 gap_hat), band $b0 -> $b1)" ||
  echo "$fails failure(s)"
exit $((fails != 0))
