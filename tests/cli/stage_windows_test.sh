#!/usr/bin/env bash
# scripts/stage_windows.py on hand-made runs whose windows and bands are computed by hand:
#   regulation (pulse): r jumps at t = 3 s; phases "none" [0, 2) and "gamma+psi" [2, 4]. The last
#     phase's windows are [2, 3) and [3, 4) (the last 1 s of each plateau, half-open: t = 4 is
#     outside, and its e1 of 0.05/0.09 m must not count). With the stage e1 = 0.002, −0.003,
#     0.001, 0.0015 m at t = 2, 2.5, 3, 3.5: band 0.003, RMS sqrt(16.25e-6/4) = 0.002016 m;
#     without it 0.004, 0.001, 0.002, 0.001: band 0.004, RMS sqrt(22e-6/4) = 0.002345 m, change
#     0.003/0.004 − 1 = −25 %.
#     Phase "none" has the one window [1, 2): bands 0.0007 both, change 0 %.
#   tracking (sine): phases [0, 5) and [5, 20]; the last window is [10, 20] and includes t = 20
#     (e1 at t = 7.5 is outside): band 0.004 m with the stage, 0.002 m without, +100 %.
# A summary whose band is not the CSV's exits 1; bad input exits 2 naming it.
# usage: stage_windows_test.sh SCRIPT WORKDIR
set -u
script=$1
work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
check() { [[ $out == *"$1"* ]] || { echo "FAIL: missing '$1' in: $out"; fails=$((fails + 1)); }; }
H="t [s],r [m],x1 [m],e1 [m],e3 [m]"
cat >reg.json <<'J'
{"run": "reg", "reference": "pulse",
 "phases": [{"name": "none", "t0": 0, "t1": 2, "max_abs_e1": 0.0007},
            {"name": "gamma+psi", "t0": 2, "t1": 4, "max_abs_e1": 0.003}]}
J
{
  echo "$H"
  echo "0,0,0,0.02,0.001"; echo "0.5,0,0,0.02,0.001"; echo "1,0,0,0.0005,0.001"; echo "1.5,0,0,0.0007,0.001"
  echo "2,0,0,0.002,0.001"; echo "2.5,0,0,-0.003,0.001"; echo "3,0.01,0,0.001,0.001"; echo "3.5,0.01,0,0.0015,0.001"
  echo "4,0.01,0,0.05,0.001"
} >reg_with.csv
{
  echo "$H"
  echo "0,0,0,0.03,0.002"; echo "0.5,0,0,0.03,0.002"; echo "1,0,0,0.0007,0.002"; echo "1.5,0,0,0.0007,0.002"
  echo "2,0,0,0.004,0.002"; echo "2.5,0,0,0.001,0.002"; echo "3,0.01,0,0.002,0.002"; echo "3.5,0.01,0,0.001,0.002"
  echo "4,0.01,0,0.09,0.002"
} >reg_without.csv
out=$(/usr/bin/python3 "$script" reg.json reg_with.csv reg_without.csv 2>&1) || { echo "FAIL: exit $?: $out"; fails=$((fails + 1)); }
check "reg: phase 'gamma+psi', 2 window(s): [2, 3), [3, 4)"
check "| with the stage | 0.003 | 0.002016 | 0.001 |"
check "| without | 0.004 | 0.002345 | 0.002 |"
check "stage change of the band in the same windows: -25.00 %"
out=$(/usr/bin/python3 "$script" reg.json reg_with.csv reg_without.csv --phase none 2>&1) || { echo "FAIL: --phase none exit $?: $out"; fails=$((fails + 1)); }
check "phase 'none', 1 window(s): [1, 2)"
check "stage change of the band in the same windows: +0.00 %"
cat >trk.json <<'J'
{"run": "trk", "reference": "sine",
 "phases": [{"name": "none", "t0": 0, "t1": 5, "max_abs_e1": 0.9},
            {"name": "gamma", "t0": 5, "t1": 20, "max_abs_e1": 0.004}]}
J
mk_trk() {
  echo "$H"
  for t in 0 2.5; do echo "$t,0,0,0.9,0"; done
  echo "5,0,0,0.001,0"; echo "7.5,0,0,0.8,0"
  for t in 10 12.5 15 17.5; do echo "$t,0,0,0.001,0"; done
  echo "20,0,0,$1,0"
}
mk_trk 0.004 >trk_with.csv
mk_trk 0.002 >trk_without.csv
out=$(/usr/bin/python3 "$script" trk.json trk_with.csv trk_without.csv 2>&1) || { echo "FAIL: tracking exit $?: $out"; fails=$((fails + 1)); }
check "trk: phase 'gamma', 1 window(s): [10, 20]"
check "stage change of the band in the same windows: +100.00 %"
# A summary that is not the CSV's run: exit 1, naming both values.
sed 's/"max_abs_e1": 0.003/"max_abs_e1": 0.0031/' reg.json >other.json
out=$(/usr/bin/python3 "$script" other.json reg_with.csv reg_without.csv 2>&1)
rc=$?
[ "$rc" = 1 ] || { echo "FAIL: a mismatched summary gave exit $rc: $out"; fails=$((fails + 1)); }
check "give 0.003 m, the summary 0.0031 m"
# Bad input, each refused with exit code 2 and a message naming it.
refuse() {
  local want=$1
  shift
  out=$(/usr/bin/python3 "$script" "$@" 2>&1)
  local rc=$?
  [ "$rc" = 2 ] || { echo "FAIL: exit $rc for $*: $out"; fails=$((fails + 1)); }
  check "$want"
}
refuse "cannot read missing.json" missing.json reg_with.csv reg_without.csv
echo "{" >bad.json
refuse "bad.json is not JSON" bad.json reg_with.csv reg_without.csv
echo '{"phases": []}' >empty.json
refuse "empty.json has no phases" empty.json reg_with.csv reg_without.csv
refuse "has no phase 'gamma' (it has none, gamma+psi)" reg.json reg_with.csv reg_without.csv --phase gamma
cut -d, -f1-4 reg_without.csv >noe3.csv
refuse "noe3.csv has no 'e3' column" reg.json reg_with.csv noe3.csv
sed 's/^2.5,0,0,0.001/2.5,0,0,nan/' reg_without.csv >nan.csv
refuse "nan.csv has a value in t, r, e1 or e3 that is not a finite number" reg.json reg_with.csv nan.csv
sed 's/^2.5,/2.6,/' reg_without.csv >grid.csv
refuse "do not have the same samples in the windows" reg.json reg_with.csv grid.csv
refuse "cannot read nothere.csv" reg.json reg_with.csv nothere.csv
echo "stage_windows_test: $fails failure(s)"
[ "$fails" = 0 ]
