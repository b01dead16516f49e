#!/usr/bin/env bash
# adrc-tune from the shell: a short search writes its summary, history and best scenario (which
# adrc-sim runs), the same inputs give the same history, and every bad input exits 2 with a
# message naming the problem and writes nothing.
# usage: tune_cli_test.sh ADRC_TUNE ADRC_SIM WORKDIR ADRC_MONTECARLO
set -u
tool=$1
sim=$2
work=$3
mc=$4
src=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
check() {  # check EXPECTED_RC EXPECTED_TEXT -- ARGS...
  local want=$1 text=$2
  shift 3
  "$tool" "$@" >out.txt 2>err.txt
  local rc=$?
  if [[ $rc != "$want" ]]; then echo "FAIL ($*): exit $rc, expected $want"; cat err.txt out.txt; fails=$((fails + 1)); fi
  if ! grep -qF -- "$text" err.txt out.txt; then echo "FAIL ($*): no '$text' in output"; cat err.txt out.txt; fails=$((fails + 1)); fi
}
"$sim" --print-scenario fig09_tracking_d0.01 --controller ladrc >ladrc.json || exit 1
"$sim" --print-scenario fig08_tracking_d0.001 >paper.json || exit 1
short=(--set simulation.t_final=1.5)
mkdir -p a b bad
check 0 "best (evaluation" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --param ladrc.omega_ci=60:120 \
  --budget 6 --out a
for f in a/summary.json a/history.csv a/best/fig09_tracking_d0.01.json; do
  [[ -s $f ]] || { echo "FAIL: $f missing"; fails=$((fails + 1)); }
done
/usr/bin/python3 - a <<'PY' || fails=$((fails + 1))
import csv, json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
for k in ("objective", "constraint", "algorithm", "budget", "seed", "parameters", "start", "best", "evaluations",
          "failed_candidates", "stop_reason", "wall_s"):
    assert k in s, f"summary lacks {k}"
assert "last phase's band max|e1|" in s["objective"], s["objective"]
rows = list(csv.DictReader(open(f"{d}/history.csv")))
assert len(rows) == s["evaluations"] <= 6, (len(rows), s["evaluations"])
best = min(float(r["objective [m]"]) for r in rows if r["feasible"] == "true")
assert abs(best - s["best"]["objective"]) <= 1e-9 * best, (best, s["best"])  # JSON: 10 digits
assert s["best"]["objective"] <= s["start"]["objective"]
sc = json.load(open(f"{d}/best/fig09_tracking_d0.01.json"))
assert abs(sc["ladrc"]["omega_c"] - s["parameters"][0]["best"]) <= 1e-9 * sc["ladrc"]["omega_c"], sc["ladrc"]
PY
# The best scenario runs in adrc-sim.
"$sim" a/best/fig09_tracking_d0.01.json --out a >/dev/null || { echo "FAIL: adrc-sim cannot run the best scenario"; fails=$((fails + 1)); }
# Same inputs, same history.
check 0 "best (evaluation" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --param ladrc.omega_ci=60:120 \
  --budget 6 --out b
cmp -s <(cut -d, -f1-5 a/history.csv) <(cut -d, -f1-5 b/history.csv) || { echo "FAIL: the same search gave another history"; fails=$((fails + 1)); }
# --progress: one flushed line per evaluation on stderr, a file here (not a terminal), each with
# its number, the budget and the objective that history.csv records for that evaluation.
mkdir -p p
check 0 "adrc-tune: evaluation 3 of 3: objective" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --budget 3 \
  --progress --out p
/usr/bin/python3 - err.txt p/history.csv <<'PY' || fails=$((fails + 1))
import csv, re, sys
lines = [l for l in open(sys.argv[1]) if l.startswith("adrc-tune: evaluation")]
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(lines) == len(rows) == 3, (lines, len(rows))
for i, (l, r) in enumerate(zip(lines, rows), 1):
    m = re.match(r"adrc-tune: evaluation (\d+) of 3: objective (\S+) m, max\|u\| (\S+) V, (\S+) s$", l.strip())
    assert m and int(m.group(1)) == i, l
    want = float(r["objective [m]"])
    assert abs(float(m.group(2)) - want) <= 1e-5 * want, (l, want)
    assert float(m.group(4)) >= 0, l
PY
# Without --progress a file gets no evaluation lines.
check 0 "best (evaluation" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --budget 2 --out p
grep -q "evaluation 1" err.txt && { echo "FAIL: evaluation lines without --progress"; fails=$((fails + 1)); }
# Robust mode: the p90 over seeded plant draws, stated in the summary; repeatable.
check 0 "objective: p90 over 3 plant draws" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --robust 3 --budget 2 --out b
grep -q '"robust_draws": 3' b/summary.json || { echo "FAIL: robust summary"; fails=$((fails + 1)); }
cp b/history.csv robust1.csv
check 0 "objective: p90 over 3 plant draws" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --robust 3 --budget 2 --threads 1 --out b
cmp -s <(cut -d, -f1-4 robust1.csv) <(cut -d, -f1-4 b/history.csv) || { echo "FAIL: robust search depends on the thread count"; fails=$((fails + 1)); }
# The robust objective is the Monte Carlo's: draw i of the tuner is adrc-montecarlo's run i (the
# same seed), so the start's p90 over 10 draws equals the nearest-rank p90 (9th of 10) of the
# bands that adrc-montecarlo writes for the same 10 plants, computed here from its CSV.
check 0 "objective: p90 over 10 plant draws" -- paper.json "${short[@]}" --param gains.kp1=100:200 --robust 10 --seed 7 \
  --budget 1 --out b
"$mc" run --run fig08_tracking_d0.001 --n 10 --seed 7 --t-final 1.5 --out mc.csv >/dev/null || { echo "FAIL: adrc-montecarlo"; fails=$((fails + 1)); }
/usr/bin/python3 - b/history.csv mc.csv <<'PY' || fails=$((fails + 1))
import csv, sys
tuned = float(next(csv.DictReader(open(sys.argv[1])))["objective [m]"])
rows = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith("#")))
assert len(rows) == 10 and all(r["diverged"] == "0" for r in rows), rows
last = [c for c in ("max_abs_e1_gamma+psi", "max_abs_e1_gamma", "max_abs_e1_none") if rows[0][c]][0]
bands = sorted(float(r[last]) for r in rows)
assert bands[0] < bands[-1], bands  # the draws do differ
assert abs(tuned - bands[8]) <= 1e-12 * bands[8], (tuned, bands)
PY
# Goals: each band is divided by its scenario's goal before the worst is taken. Checked against
# the goal-free objective of the same candidate (budget 1 = the start): one scenario at goal 2e-4 m
# gives its band / 2e-4; two scenarios give max(band_a / g_a, band_b / g_b) of their separate bands.
"$sim" --print-scenario fig13_regulation_d0.01 --controller ladrc >ladrc13.json || exit 1
mkdir -p g0 g1 g2 g3
check 0 "best (evaluation" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --budget 1 --out g0
check 0 "best (evaluation" -- ladrc13.json "${short[@]}" --param ladrc.omega_c=10:30 --budget 1 --out g1
check 0 "divided by its goal (fig09_tracking_d0.01 0.0002 m) [1]" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 \
  --goal fig09_tracking_d0.01=2e-4 --budget 1 --out g2
check 0 "(band/goal), constraint" -- ladrc13.json ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --budget 1 \
  --goal fig09_tracking_d0.01=3e-4 --goal fig13_regulation_d0.01=7e-5 --out g3
/usr/bin/python3 - g0 g1 g2 g3 <<'PY' || fails=$((fails + 1))
import csv, json, sys
def first(d, col):
    return float(next(csv.DictReader(open(f"{d}/history.csv")))[col])
b09, b13 = first(sys.argv[1], "objective [m]"), first(sys.argv[2], "objective [m]")
one = first(sys.argv[3], "objective [band/goal]")
assert abs(one - b09 / 2e-4) <= 1e-12 * one, (one, b09)
two = first(sys.argv[4], "objective [band/goal]")
want = max(b09 / 3e-4, b13 / 7e-5)
assert abs(two - want) <= 1e-12 * want, (two, b09, b13)
assert max(b09, b13) / want != 1.0  # the ratio changed which run is worst or by how much
s = json.load(open(f"{sys.argv[4]}/summary.json"))
assert s["objective_unit"] == "band/goal" and s["goals"] == {"fig13_regulation_d0.01": 7e-5, "fig09_tracking_d0.01": 3e-4}, s
assert json.load(open(f"{sys.argv[1]}/summary.json"))["objective_unit"] == "m"
PY
# --mc-ratio: issue 11's goals as one objective, max over the scenarios of max(b0/goal,
# p95/(R·b0)), checked against an oracle built from the other tools for the same candidate
# (budget 1 = the start): b0 from adrc-sim's nominal runs, the draws' bands and max|u| from
# adrc-montecarlo's CSV for the same 10 plants (seed 7), p95 = the nearest-rank 10th of 10, and
# the constraint max(nominal max|u|, p90 over the draws of the worst max|u|) - u_max. Two goal
# sets make each term the worst in one case (tight goals: the band term; loose: the ratio term),
# so that neither can be dropped unnoticed; R = 1.5 (not 2) so a hard-coded 2 fails.
"$sim" --print-scenario fig13_regulation_d0.01 >p13r.json || exit 1
"$mc" run --run fig13_regulation_d0.01 --n 10 --seed 7 --t-final 1.5 --out mc13.csv >/dev/null || { echo "FAIL: adrc-montecarlo fig13"; fails=$((fails + 1)); }
mkdir -p nom r1 r2
for f in paper.json p13r.json; do "$sim" "$f" "${short[@]}" --out nom >/dev/null || { echo "FAIL: adrc-sim $f"; fails=$((fails + 1)); }; done
check 0 "p95/(1.5·b0)) [1]" -- paper.json p13r.json "${short[@]}" --param gains.kp1=100:200 --robust 10 --seed 7 --budget 1 \
  --mc-ratio 1.5 --goal fig08_tracking_d0.001=1e-5 --goal fig13_regulation_d0.01=2e-5 --u-max 10 --out r1
check 0 "p95/(1.5·b0)) [1]" -- paper.json p13r.json "${short[@]}" --param gains.kp1=100:200 --robust 10 --seed 7 --budget 1 \
  --mc-ratio 1.5 --goal fig08_tracking_d0.001=1 --goal fig13_regulation_d0.01=1 --u-max 10 --out r2
/usr/bin/python3 - nom mc.csv mc13.csv r1 r2 <<'PY' || fails=$((fails + 1))
import csv, json, math, sys
nom, mc08, mc13, r1, r2 = sys.argv[1:]
def mc(path):
    rows = list(csv.DictReader(l for l in open(path) if not l.startswith("#")))
    assert len(rows) == 10 and all(r["diverged"] == "0" for r in rows), path
    last = [c for c in ("max_abs_e1_gamma+psi", "max_abs_e1_gamma", "max_abs_e1_none") if rows[0][c]][0]
    return [float(r[last]) for r in rows], [float(r["max_abs_u_band"]) for r in rows]
runs = {"fig08_tracking_d0.001": mc(mc08), "fig13_regulation_d0.01": mc(mc13)}
b0, u0 = {}, {}
for name in runs:
    ph = json.load(open(f"{nom}/{name}.json"))["phases"][-1]
    b0[name], u0[name] = ph["max_abs_e1"], ph["max_abs_u_band"]
worst_u = sorted(max(runs[n][1][d] for n in runs) for d in range(10))
u_want = max(max(u0.values()), worst_u[8]) - 10
for d, goals, term in ((r1, {"fig08_tracking_d0.001": 1e-5, "fig13_regulation_d0.01": 2e-5}, "band"),
                       (r2, {"fig08_tracking_d0.001": 1.0, "fig13_regulation_d0.01": 1.0}, "ratio")):
    band_t = {n: b0[n] / goals[n] for n in runs}
    ratio_t = {n: sorted(runs[n][0])[9] / (1.5 * b0[n]) for n in runs}
    want = max(max(band_t.values()), max(ratio_t.values()))
    assert want == max((band_t if term == "band" else ratio_t).values()), (d, band_t, ratio_t)
    row = next(csv.DictReader(open(f"{d}/history.csv")))
    got = float(row["objective [band/goal]"])
    assert abs(got - want) <= 1e-9 * want, (d, got, want, band_t, ratio_t)
    assert abs(float(row["constraint [V]"]) - u_want) <= 1e-9 * abs(u_want), (d, row, u_want)
    s = json.load(open(f"{d}/summary.json"))
    assert s["mc_ratio"] == 1.5 and s["robust_draws"] == 10, s
    per = {e["name"]: e for e in s["best"]["per_scenario"]}
    for n in runs:
        assert math.isclose(per[n]["nominal_band"], b0[n], rel_tol=1e-9), (n, per[n], b0[n])
        assert math.isclose(per[n]["p95_over_nominal"], 1.5 * ratio_t[n], rel_tol=1e-9), (n, per[n])
PY
# --recheck: the best re-evaluated at copies perturbed in the last digits; --copies J: each
# candidate the worst of it and J digit copies. Oracle: adrc-sim's last phase at each copy's
# value, hand-computed here: the recheck's best·(1 + s·1e-7) for s = +1, −1, each copy's band;
# --copies' start and start·(1 ± 1e-3) (a step large enough to change the band), the first
# evaluation the worst band and the worst max|u| of the three.
mkdir -p rc cp
check 0 "recheck: 2 copies of the best perturbed by ±k·1e-07 relative" -- ladrc.json "${short[@]}" \
  --param ladrc.omega_c=10:30 --budget 2 --recheck 2 --digit-step 1e-7 --out rc
check 0 "the worst over it and 2 copies perturbed by ±k·0.001 relative (--copies)" -- ladrc.json "${short[@]}" \
  --param ladrc.omega_c=10:30 --budget 1 --copies 2 --digit-step 1e-3 --out cp
/usr/bin/python3 - rc cp "$sim" ladrc.json "${short[@]}" <<'PY' || fails=$((fails + 1))
import csv, json, subprocess, sys, tempfile
rc, cp, sim, scen, *short = sys.argv[1:]
def last_phase(omega_c):  # adrc-sim's last phase at ladrc.omega_c = omega_c
    with tempfile.TemporaryDirectory() as t:
        subprocess.run([sim, scen, *short, "--set", f"ladrc.omega_c={omega_c!r}", "--out", t], check=True, capture_output=True)
        return json.load(open(f"{t}/fig09_tracking_d0.01.json"))["phases"][-1]
s = json.load(open(f"{rc}/summary.json"))
r = s["recheck"]
assert r["copies"] == 2 and r["relative_step"] == 1e-7 and r["feasible"] == 2, r
best = s["parameters"][0]["best"]
for e, m in zip(r["evaluations"], (1, -1)):
    assert e["multiplier"] == m, e
    band = last_phase(best * (1 + m * 1e-7))["max_abs_e1"]
    assert abs(e["objective"] - band) <= 1e-9 * band, (e, band)  # JSON: 10 digits
assert r["min_objective"] == min(e["objective"] for e in r["evaluations"]), r
assert r["max_objective"] == max(e["objective"] for e in r["evaluations"]), r
s = json.load(open(f"{cp}/summary.json"))
assert s["copies"] == 2 and s["digit_step"] == 1e-3, s
start = s["parameters"][0]["start"]
phases = [last_phase(start * (1 + m * 1e-3)) for m in (0, 1, -1)]
bands, us = [p["max_abs_e1"] for p in phases], [p["max_abs_u_band"] for p in phases]
assert len(set(bands)) == 3, bands  # the copies differ, so the worst is a choice
row = next(csv.DictReader(open(f"{cp}/history.csv")))
got = float(row["objective [m]"])
assert abs(got - max(bands)) <= 1e-9 * max(bands), (got, bands)
assert abs(float(row["constraint [V]"]) - max(us)) <= 1e-9 * max(us), (row, us)
PY
check 2 "--copies must be >= 0, got -1" -- ladrc.json --param ladrc.omega_c=10:30 --copies -1 --out bad
check 2 "--recheck must be >= 0, got -1" -- ladrc.json --param ladrc.omega_c=10:30 --recheck -1 --out bad
check 2 "--digit-step must be in (0, 1e-3], got 0" -- ladrc.json --param ladrc.omega_c=10:30 --recheck 1 --digit-step 0 --out bad
check 2 "--digit-step must be in (0, 1e-3], got 0.1" -- ladrc.json --param ladrc.omega_c=10:30 --digit-step 0.1 --out bad
# The constraint's nominal part: on fig13 with seed 3 all 3 draws need less u than the nominal
# plant, so the constraint is the nominal runs' max|u| (a p90-only constraint would be lower).
"$mc" run --run fig13_regulation_d0.01 --n 3 --seed 3 --t-final 1.5 --out mc13s3.csv >/dev/null || { echo "FAIL: adrc-montecarlo seed 3"; fails=$((fails + 1)); }
mkdir -p r3
check 0 "p95/(1.5·b0)) [1]" -- p13r.json "${short[@]}" --param gains.kp1=100:200 --robust 3 --seed 3 --budget 1 \
  --mc-ratio 1.5 --goal fig13_regulation_d0.01=1 --u-max 10 --out r3
/usr/bin/python3 - nom mc13s3.csv r3 <<'PY' || fails=$((fails + 1))
import csv, json, sys
u0 = json.load(open(f"{sys.argv[1]}/fig13_regulation_d0.01.json"))["phases"][-1]["max_abs_u_band"]
us = sorted(float(r["max_abs_u_band"]) for r in csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith("#")))
assert len(us) == 3 and us[2] < u0, (us, u0)  # the case has teeth: the nominal run needs the most
got = float(next(csv.DictReader(open(f"{sys.argv[3]}/history.csv")))["constraint [V]"])
assert abs(got - (u0 - 10)) <= 1e-9 * abs(u0 - 10), (got, u0, us)
PY
check 2 "--mc-ratio needs --robust N" -- paper.json "${short[@]}" --param gains.kp1=100:200 --budget 1 --mc-ratio 2 \
  --goal fig08_tracking_d0.001=1e-4 --out bad
check 2 "--mc-ratio needs --goal" -- paper.json "${short[@]}" --param gains.kp1=100:200 --budget 1 --robust 2 --mc-ratio 2 --out bad
check 2 "--mc-ratio" -- paper.json "${short[@]}" --param gains.kp1=100:200 --budget 1 --robust 2 --mc-ratio 0 \
  --goal fig08_tracking_d0.001=1e-4 --out bad
# --stages: the constraint that every compensation stage lowers the band. Checked against the
# phases adrc-sim writes for the same candidate (budget 1 = the start), with all three phases in
# a short horizon: the worst band_k/band_(k-1) - 1 over the runs' stages. The two cases are
# chosen so that the worst is a Γ̃ stage (fig09, schedule 0.5/1.0 s: +9 % against its Ψ̃ stage's
# +4 %, and fig13's two) in one and a Ψ̃ stage (fig13, 0.75/1.25 s: +24 % against −82 %) in the
# other, so that neither stage can be left out unnoticed.
"$sim" --print-scenario fig09_tracking_d0.01 >p09.json || exit 1
"$sim" --print-scenario fig13_regulation_d0.01 >p13.json || exit 1
stages_case() {  # stages_case GAMMA_ON PSI_ON FILE...
  local g=$1 p=$2
  shift 2
  local stg=(--set simulation.t_final=1.5 --set schedule.gamma_on="$g" --set schedule.psi_on="$p")
  rm -rf s1 s2 && mkdir -p s1 s2
  "$tool" "$@" "${stg[@]}" --param simulation.divergence_limit=5:20 --budget 1 --stages --u-max 10 --out s1 >out.txt 2>err.txt
  local rc=$?
  { [[ $rc == 0 || $rc == 3 ]] && grep -qF ", stage constraint " out.txt; } ||
    { echo "FAIL: --stages run (exit $rc)"; cat err.txt out.txt; fails=$((fails + 1)); }
  for f in "$@"; do "$sim" "$f" "${stg[@]}" --out s2 >/dev/null || { echo "FAIL: adrc-sim $f"; fails=$((fails + 1)); }; done
  /usr/bin/python3 - s1 s2 <<'PY' || fails=$((fails + 1))
import csv, glob, json, sys
row = next(csv.DictReader(open(f"{sys.argv[1]}/history.csv")))
got = float(row["stage constraint [1]"])
changes = []
for f in glob.glob(f"{sys.argv[2]}/*.json"):
    b = [p["max_abs_e1"] for p in json.load(open(f))["phases"]]
    assert len(b) == 3, (f, b)
    changes += [b[k] / b[k - 1] - 1 for k in (1, 2)]
worst = max(changes)
assert abs(got - worst) <= 1e-9 * max(1.0, abs(worst)), (got, changes)
s = json.load(open(f"{sys.argv[1]}/summary.json"))
assert "every stage lowers the band" in s["constraint"] and "max|u|" in s["constraint"], s["constraint"]
assert abs(s["start"]["stage_constraint"] - got) <= 1e-9 * max(1.0, abs(got)), s["start"]
u_ok = float(row["constraint [V]"]) <= 0
assert (row["feasible"] == "true") == (u_ok and got <= 0), (row, got)
PY
}
stages_case 0.5 1.0 p09.json p13.json
stages_case 0.75 1.25 p13.json
check 2 "--stages: no scenario has a compensation stage" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --budget 1 \
  --stages --out bad
# The convergence plot reads either objective column.
for d in g0 g3; do
  /usr/bin/python3 "$src/scripts/tune_plot.py" "$d" >/dev/null && [[ -s $d/history.png ]] ||
    { echo "FAIL: tune_plot.py on $d"; fails=$((fails + 1)); }
done
check 2 "no scenario is named 'fig13'" -- ladrc.json --param ladrc.omega_c=10:30 --goal fig13=1e-4 --out bad
check 2 "has no goal; with --goal every scenario needs one" -- ladrc.json ladrc13.json --param ladrc.omega_c=10:30 \
  --goal fig09_tracking_d0.01=1e-4 --out bad
check 2 "--goal fig09_tracking_d0.01 is given twice" -- ladrc.json --param ladrc.omega_c=10:30 --goal fig09_tracking_d0.01=1e-4 \
  --goal fig09_tracking_d0.01=2e-4 --out bad
check 2 "is not a finite number > 0" -- ladrc.json --param ladrc.omega_c=10:30 --goal fig09_tracking_d0.01=0 --out bad
check 2 "is not a finite number > 0" -- ladrc.json --param ladrc.omega_c=10:30 --goal fig09_tracking_d0.01=nan --out bad
check 2 "expected NAME=BAND" -- ladrc.json --param ladrc.omega_c=10:30 --goal 1e-4 --out bad
check 2 "2 scenarios have that name" -- ladrc.json ladrc.json --param ladrc.omega_c=10:30 --goal fig09_tracking_d0.01=1e-4 --out bad
check 2 "ParameterSpread.m1 = 1.5" -- ladrc.json --param ladrc.omega_c=10:30 --robust 2 --spread 1.5 --out bad
# A constraint that no candidate can meet: exit 3, outputs written and saying so.
check 3 "NOT FEASIBLE" -- ladrc.json "${short[@]}" --param ladrc.omega_c=10:30 --u-max 0.001 --budget 3 --out b
grep -q '"feasible": false' b/summary.json || { echo "FAIL: infeasible summary"; fails=$((fails + 1)); }
# Diverging candidates are reported, not fatal: with a divergence limit of at most 0.2 mm every
# candidate "diverges" on the 1 cm sine, so all are failed and none is feasible (exit 3).
check 3 "(3 failed candidates)" -- paper.json "${short[@]}" --set simulation.divergence_limit=1.5e-4 \
  --param simulation.divergence_limit=1e-4:2e-4 --budget 3 --out b
grep -q '"failed_candidates": 3' b/summary.json || { echo "FAIL: failed candidates not counted"; fails=$((fails + 1)); }
grep -q 'diverged: ' b/history.csv || { echo "FAIL: history lacks the divergence"; fails=$((fails + 1)); }
# Bad input.
check 2 "unknown key 'ladrc.omega'" -- ladrc.json --param ladrc.omega=1:2 --out bad
check 2 "empty or inverted bounds" -- ladrc.json --param ladrc.omega_c=30:10 --out bad
check 2 "empty or inverted bounds" -- ladrc.json --param ladrc.omega_c=20:20 --out bad
check 2 "expected KEY=LO:HI" -- ladrc.json --param ladrc.omega_c=20 --out bad
check 2 "--budget must be > 0, got 0" -- ladrc.json --param ladrc.omega_c=10:30 --budget 0 --out bad
check 2 "gains.kp1: the key has no effect in ladrc.json" -- ladrc.json --param gains.kp1=100:200 --out bad
check 2 "only number keys can be tuned" -- ladrc.json --param solver.kind=1:2 --out bad
check 2 "which is outside the bounds" -- ladrc.json --param ladrc.omega_c=30:40 --out bad
check 2 "unknown tuning algorithm 'lbfgs'" -- ladrc.json --param ladrc.omega_c=10:30 --algorithm lbfgs --out bad
check 2 "is given twice" -- ladrc.json --param ladrc.omega_c=10:30 --param ladrc.omega_c=10:20 --out bad
check 1 "does not exist" -- ladrc.json --param ladrc.omega_c=10:30 --out no/such
[[ -z $(ls bad) ]] || { echo "FAIL: bad input left files in bad/"; fails=$((fails + 1)); }
if [[ $fails != 0 ]]; then echo "$fails failure(s)"; exit 1; fi
echo "ok"
