#!/usr/bin/env bash
# scripts/mc_rerun.py: a 3-draw Monte Carlo (fig08, 3 s, asymmetric draws of seed 9) rerun
# draw by draw through adrc-sim must give the study's bands (two separate code paths: the
# study's run_config loop and adrc-sim's scenario files); a scenario that differs from the
# study's controller (kp1 = 300) must be caught (exit 1); --known-gap changes the controller's
# d; --plants-only accepts another controller; a diverging draw is counted; bad inputs exit 2
# naming the problem.
# usage: mc_rerun_test.sh SCRIPT ADRC_MONTECARLO ADRC_SIM WORKDIR
set -u
script=$1
mc=$2
sim=$3
work=$4
rm -rf "$work" && mkdir -p "$work/o" && cd "$work" || exit 1
export ADRC_SIM=$sim
fails=0
"$mc" run --run fig08_tracking_d0.001 --n 3 --seed 9 --t-final 3 --out study.csv >/dev/null || { echo "FAIL: study"; exit 1; }
"$sim" --print-scenario fig08_tracking_d0.001 --set simulation.t_final=3 >same.json
"$sim" --print-scenario fig08_tracking_d0.001 --set simulation.t_final=3 --set gains.kp1=300 >other.json
"$sim" --print-scenario fig12_tracking_d0.01_exp --set simulation.t_final=3 >sampled.json
out=$(/usr/bin/python3 "$script" study.csv same.json --out o) || { echo "FAIL: exit $? on the same scenario: $out"; fails=$((fails + 1)); }
[[ $out == *"draws 3: "* && $out == *"reproduces the study's band on every draw"* ]] || { echo "FAIL: same: $out"; fails=$((fails + 1)); }
[[ -s o/draw0/fig08_tracking_d0.001.csv ]] || { echo "FAIL: no CSV of draw 0"; fails=$((fails + 1)); }
err=$(/usr/bin/python3 "$script" study.csv other.json --out o 2>&1 >/dev/null)
rc=$?
[[ $rc == 1 && $err == *"does not reproduce the study's band on draws"* ]] || { echo "FAIL: other scenario: exit $rc: $err"; fails=$((fails + 1)); }
out=$(/usr/bin/python3 "$script" study.csv same.json --out o --first 2 --known-gap) || { echo "FAIL: --known-gap exit $?"; fails=$((fails + 1)); }
[[ $out == *"(controller told d)"* && $out == *"draws 2: "* ]] || { echo "FAIL: --known-gap: $out"; fails=$((fails + 1)); }
d0=$(/usr/bin/python3 -c 'import csv,sys; r=list(csv.DictReader(l for l in open("study.csv") if l[0] != "#")); print(r[0]["d"])')
/usr/bin/python3 - "$d0" <<'PY' || { echo "FAIL: --known-gap did not give the controller the drawn d"; fails=$((fails + 1)); }
import json, sys
s = json.load(open("o/draw0/fig08_tracking_d0.001.json"))
sys.exit(0 if abs(s["d"] - float(sys.argv[1])) <= 1e-12 else 1)
PY
out=$(/usr/bin/python3 "$script" study.csv other.json --out o --plants-only --summaries-only) || { echo "FAIL: --plants-only exit $?"; fails=$((fails + 1)); }
[[ $out == *"diverged 0"* && -s o/draw2/fig08_tracking_d0.001.json && ! -e o/draw2/fig08_tracking_d0.001.csv ]] ||
  { echo "FAIL: --plants-only --summaries-only: $out"; fails=$((fails + 1)); }
# A draw that adrc-sim reports as diverged (exit 3; here a divergence limit of 1 mm) is counted, not fatal.
out=$(/usr/bin/python3 "$script" study.csv same.json --out o --first 1 --set simulation.divergence_limit=0.001 --summaries-only) ||
  { echo "FAIL: diverging draw: exit $?"; fails=$((fails + 1)); }
[[ $out == *"| diverged |"* && $out == *"diverged 1"* ]] || { echo "FAIL: diverging draw: $out"; fails=$((fails + 1)); }
expect2() {  # expect2 TEXT ARGS...: exit 2 with TEXT in the message
  local text=$1
  shift
  local e
  e=$(/usr/bin/python3 "$script" "$@" 2>&1 >/dev/null)
  local rc=$?
  [[ $rc == 2 && $e == *"$text"* ]] || { echo "FAIL ($*): exit $rc: $e"; fails=$((fails + 1)); }
}
expect2 "is not an adrc-montecarlo study" same.json same.json --out o
expect2 "but the study's model is 'continuous'" study.csv sampled.json --out o
expect2 "is not a writable directory" study.csv same.json --out no/such/dir
expect2 "--first must be >= 0" study.csv same.json --out o --first -1
expect2 "unknown key 'bogus.key'" study.csv same.json --out o --set bogus.key=1
[[ $fails == 0 ]] && echo "mc_rerun: all checks passed" || echo "$fails failure(s)"
exit $((fails != 0))
