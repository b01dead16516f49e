#!/usr/bin/env bash
# scripts/mc_goals.py on hand-made mc_rerun.py tables and adrc-sim summaries, every printed value
# computed by hand: 10 draws per run, each run's band a fixed fraction of its goal (0.1, 0.2, …,
# 0.8 of the goal in the order of issue 11's table, so fig13_exp is the worst run by default),
# with three draws changed: draw 1 fig12_exp at 1.5x its goal, draw 3 fig13 at 2.0x, draw 7 fig08
# diverged. Worst band/goal per draw: 0.8, 1.5, 0.8, 2.0, 0.8, 0.8, 0.8, inf, 0.8, 0.8; the p90
# (nearest rank) over draws 0..2 is 1.5 and over all 10 the 9th smallest, 2.0. The goals are typed
# here from issue 11, not taken from the script. Bad input exits 2 naming it.
# usage: mc_goals_test.sh SCRIPT WORKDIR
set -u
script=$1
work=$2
rm -rf "$work" && mkdir -p "$work/mc" "$work/nom" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# The fixtures in one go: RUN.txt as mc_rerun.py prints it, RUN.json as adrc-sim's summary (a
# nominal band of 0.4 of the goal; the p95 1.5x that, 0.6 of the goal; fig09's 2.5x, the goal).
/usr/bin/python3 - "$work" <<'PY' || exit 1
import json, sys
w = sys.argv[1]
runs = ["fig08_tracking_d0.001", "fig09_tracking_d0.01", "fig11_regulation_d0.001", "fig13_regulation_d0.01",
        "fig10_tracking_d0.001_exp", "fig11_regulation_d0.001_exp", "fig12_tracking_d0.01_exp", "fig13_regulation_d0.01_exp"]
goals = [1e-4, 3e-4, 1e-4, 3e-4, 1e-4, 1e-4, 5e-4, 5e-4]
for k, (r, g) in enumerate(zip(runs, goals)):
    lines = ["| draw | true d [m] | study band [m] | rerun band [m] |", "|---|---|---|---|"]
    for i in range(10):
        f = {(6, 1): 1.5, (3, 3): 2.0}.get((k, i), 0.1 * (k + 1))
        b = "diverged" if (k, i) == (0, 7) else f"{f * g:.4g}"
        lines.append(f"| {i} | 0.01 | 1e-4 | {b} |")
    p95 = (2.5 if k == 1 else 1.5) * 0.4 * g
    lines.append(f"draws 10: study p50 1e-4 p95 2e-4 m; rerun p50 1e-4 p95 {p95:.3g} m, diverged {int(k == 0)}")
    open(f"{w}/mc/{r}.txt", "w").write("\n".join(lines) + "\n")
    json.dump({"phases": [{"max_abs_e1": 1.0}, {"max_abs_e1": 0.4 * g}]}, open(f"{w}/nom/{r}.json", "w"))
PY
out=$(/usr/bin/python3 "$script" "$work/mc" "$work/nom" --first 3 2>&1) || fail "exit $? on good input: $out"
row() { grep -F "| $1 |" <<<"$out"; }
# The last column is each run's worst draw (the first of equal ones): fig09 all at 0.2 of its
# goal (draw 0), fig12_exp draw 1 at 1.5x, fig08 draw 7 diverged, fig13 draw 3 at 2.0x.
[[ $(row fig09_tracking_d0.01) == "| fig09_tracking_d0.01 | 0.00012 | 0.0003 | 2.5 | not met | 1 | 6e-05 (draw 0) |" ]] ||
  fail "fig09's row: '$(row fig09_tracking_d0.01)'"
[[ $(row fig12_tracking_d0.01_exp) == "| fig12_tracking_d0.01_exp | 0.0002 | 0.0003 | 1.5 | met | 0.6 | 0.00075 (draw 1) |" ]] ||
  fail "fig12_exp's row: '$(row fig12_tracking_d0.01_exp)'"
[[ $(row fig13_regulation_d0.01) == "| fig13_regulation_d0.01 | 0.00012 | 0.00018 | 1.5 | met | 0.6 | 0.0006 (draw 3) |" ]] ||
  fail "fig13's row: '$(row fig13_regulation_d0.01)'"
[[ $(row fig08_tracking_d0.001) == "| fig08_tracking_d0.001 | 4e-05 | 6e-05 | 1.5 | met | 0.6 | diverged (draw 7) |" ]] ||
  fail "fig08's row: '$(row fig08_tracking_d0.001)'"
grep -qx "ratio goals met: 7 of 8" <<<"$out" || fail "ratio count: $out"
grep -qx "G (p90 of the worst band/goal): draws 0..2 1.5, all 10 2" <<<"$out" || fail "G: $out"
grep -q "worst run per draw: fig13_regulation_d0.01_exp 7, " <<<"$out" || fail "worst counts: $out"
for r in fig13_regulation_d0.01 fig08_tracking_d0.001 fig12_tracking_d0.01_exp; do
  grep -q "worst run per draw: .*$r 1" <<<"$out" || fail "worst count of $r: $out"
done
# Over all 10 draws the p90 is the 9th smallest (2.0), not the diverged 10th.
out10=$(/usr/bin/python3 "$script" "$work/mc" "$work/nom" --first 10 2>&1)
grep -qx "G (p90 of the worst band/goal): draws 0..9 2, all 10 2" <<<"$out10" || fail "G over 10: $out10"
# The default --first is 20, more than these tables have.
expect_error() {
  local msg=$1 err rc
  shift
  err=$(/usr/bin/python3 "$script" "$@" 2>&1 >/dev/null)
  rc=$?
  [[ $rc == 2 ]] || fail "$* exited $rc, not 2"
  [[ $err == *"$msg"* ]] || fail "$*: message '$err' lacks '$msg'"
}
expect_error "--first 20 but the tables have only 10 draws" "$work/mc" "$work/nom"
expect_error "--first must be >= 1" "$work/mc" "$work/nom" --first 0
expect_error "cannot read $work/none/fig08_tracking_d0.001.txt" "$work/none" "$work/nom" --first 3
cp -r "$work/mc" "$work/mc_short"
sed -i '/^| 9 |/d' "$work/mc_short/fig11_regulation_d0.001.txt"
expect_error "fig11_regulation_d0.001 has draws" "$work/mc_short" "$work/nom" --first 3
cp -r "$work/mc" "$work/mc_nosum"
sed -i '/^draws /d' "$work/mc_nosum/fig13_regulation_d0.01.txt"
expect_error "fig13_regulation_d0.01.txt has no mc_rerun.py summary line" "$work/mc_nosum" "$work/nom" --first 3
cp -r "$work/nom" "$work/nom_bad"
echo '{"phases": []}' >"$work/nom_bad/fig10_tracking_d0.001_exp.json"
expect_error "fig10_tracking_d0.001_exp.json has no phases" "$work/mc" "$work/nom_bad" --first 3
[[ $fails == 0 ]] && echo "mc_goals: all checks passed" || echo "$fails failure(s)"
exit $((fails != 0))
