#!/usr/bin/env bash
# scripts/creep_at_rest.py on a hand-made run whose windows are computed by hand, with an
# asymmetric true plant (m2 = 0.7 kg, k2 = 90 N/m, b2 = 2.5 kg/s, d = 0.01 m, ρ = 10/d):
#   plateau r = 0 over [0, 2) s: Δx = 0.015 m, 1.5·d beyond the centre, so DZ = Δx − d/2 = 0.01 m
#     and DZ′ = 1 to 9 digits: creep = −k2·0.01/b2 = −0.36 m/s, tau_open = b2/k2 = 0.0278 s;
#     x4 = −0.36 m/s (x4/creep 1, balance 0), e1 = 3.6e-3 m: tau_loop = 0.01 s; in contact.
#   a move (ṙ ≠ 0) over [2, 2.5) s, then plateau r = 0.01 over [2.5, 4] s: Δx = 0, the gap's
#     centre, DZ = 0 and DZ′(0) = 1 − tanh 5 = 9.0799859e-5: tau_open = 2.5/(90·9.0799859e-5)
#     = 305.9 s; x4 = 1e-6 m/s with no tail force: balance +1; e1 = −2e-4 m: tau_loop = 200 s.
# Windows [1, 2) and [3, 4) (the last 1 s of each plateau, half-open). Bad input is refused by name.
# usage: creep_at_rest_test.sh SCRIPT WORKDIR
set -u
script=$1
work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
check() { [[ $out == *"$1"* ]] || { echo "FAIL: missing '$1' in: $out"; fails=$((fails + 1)); }; }
cat >scenario.json <<'J'
{"plant": {"m1": 0.49, "m2": 0.49, "k2": 77.81, "b2": 1.84, "d": 0.02, "rho": 0.0},
 "truth": {"m2": 0.7, "k2": 90.0, "b2": 2.5, "d": 0.01},
 "schedule": {"gamma_on": 0.0, "psi_on": 0.0}}
J
{
  echo "t [s],r [m],rd [m/s],x1 [m],x2 [m/s],x3 [m],x4 [m/s],e1 [m]"
  for t in 0 0.25 0.5 0.75 1 1.25 1.5 1.75; do echo "$t,0,0,0.001,0,0.016,-0.36,0.0036"; done
  echo "2,0.005,0.01,0.001,0,0.016,-0.36,0.0036"
  echo "2.25,0.008,0.01,0.002,0,0.002,1e-6,-2e-4"
  for t in 2.5 2.75 3 3.25 3.5 3.75 4; do echo "$t,0.01,0,0.002,0,0.002,1e-6,-2e-4"; done
} >run.csv
out=$(/usr/bin/python3 "$script" scenario.json run.csv) || { echo "FAIL: exit $?: $out"; fails=$((fails + 1)); }
check "m2 = 0.7 kg, k2 = 90 N/m, b2 = 2.5 kg/s, d = 0.01 m, rho = 1000 1/m; DZ'(0) = 9.08e-05"
check "| [1, 2) | 0.0036 | +0.015 .. +0.015 | yes | -0.36 | -0.36 | 1 | +"
check " | 0.0278 | 0.01 |"
# the first window's balance is the tail e^(−2ρ(Δx − d/2)) = e^(−20) ≈ 2e-9 of DZ at most
[[ $out =~ \|\ \+[0-9.]+e-(09|1[0-9])\ \|\ 0\.0278 ]] || { echo "FAIL: first window's balance not below 1e-8: $out"; fails=$((fails + 1)); }
check "| [3, 4) | 0.0002 | +0 .. +0 | no | +1e-06 | +0 | nan | +1 | 306 | 200 |"
check "windows in contact: 1 of 2;"
# --from past the first plateau leaves only the second window.
out=$(/usr/bin/python3 "$script" scenario.json run.csv --from 2.5)
[[ $out == *"| [1, 2)"* ]] && { echo "FAIL: --from 2.5 kept [1, 2): $out"; fails=$((fails + 1)); }
check "windows in contact: 0 of 1; x4/creep median n/a (no tail force)"
# The true plant from draw 3 of a study (k2 = 45 there): creep and tau_open halve/double.
{
  echo "# adrc monte carlo: run=fig13_regulation_d0.01 model=continuous n=2 seed=1"
  echo "index,m1,m2,k1,k2,b1,b2,ka,d,diverged"
  echo "2,0.5,0.7,120,90,1.7,2.5,1.2,0.01,0"
  echo "3,0.5,0.7,120,45,1.7,2.5,1.2,0.01,0"
} >study.csv
out=$(/usr/bin/python3 "$script" scenario.json run.csv --truth-from study.csv --draw 3)
check "k2 = 45 N/m"
check "| [1, 2) | 0.0036 | +0.015 .. +0.015 | yes | -0.36 | -0.18 | 2 | "
check " | 0.0556 | 0.01 |"
# A constant force F2 = 0.45 N on m2 enters the creep: (−0.9 + 0.45)/2.5 = −0.18 m/s, and the
# balance of the first window (x4 = −0.36, no longer the creep) is (2.5·(−0.36) + 0.9 − 0.45)/
# (0.9 + 0.9 + 0.45) = −0.2.
sed 's/"schedule"/"forces": {"f1": 0.0, "f2": 0.45},\n "schedule"/' scenario.json >force.json
out=$(/usr/bin/python3 "$script" force.json run.csv)
check "| [1, 2) | 0.0036 | +0.015 .. +0.015 | yes | -0.36 | -0.18 | 2 | -0.2 | 0.0278 | 0.01 |"
# Bad input, each refused with exit code 2 and a message naming it.
refuse() {
  local what=$1 expect=$2
  shift 2
  err=$(/usr/bin/python3 "$script" "$@" 2>&1)
  rc=$?
  [[ $rc == 2 && $err == *"$expect"* ]] || { echo "FAIL: $what: exit $rc: $err"; fails=$((fails + 1)); }
}
sed 's/"b2": 2.5/"b2": -1/' scenario.json >neg.json
refuse "negative b2" "plant/truth b2 must be a positive number, got -1" neg.json run.csv
cut -d, -f1-6,8 run.csv >nox4.csv
refuse "no x4 column" "has no column x4 [m/s]" scenario.json nox4.csv
refuse "missing CSV" "cannot read nothere.csv" scenario.json nothere.csv
refuse "no plateau after --from" "no plateau of r lasting 1 s after t = 10.0 s" scenario.json run.csv --from 10
sed 's/"psi_on": 0.0/"psi_on": null/' scenario.json >nopsi.json
refuse "no psi_on" "no schedule.psi_on; give --from" nopsi.json run.csv
sed 's/"d": 0.01}/"d": 0.01, "backlash": "play"}/' scenario.json >play.json
refuse "a play-backlash truth" "true backlash is 'play' (truth.backlash)" play.json run.csv
refuse "a draw not in the study" "study.csv has no draw 7" scenario.json run.csv --truth-from study.csv --draw 7
refuse "--draw alone" "--truth-from and --draw go together" scenario.json run.csv --draw 3
refuse "a study that is not one" "is not an adrc-montecarlo study (no column index" scenario.json run.csv --truth-from run.csv --draw 3
[[ $fails == 0 ]] && echo "creep_at_rest: all checks passed" || echo "$fails failure(s)"
exit $((fails != 0))
