#!/usr/bin/env bash
# One fair tuning round (docs/tuning.md): every controller of docs/comparison.md gets the same
# objective (the worst last-phase band over fig09_tracking_d0.01 and fig13_regulation_d0.01,
# subject to max|u| <= 3 V in the band windows: the d = 10 mm goals of the improved-design
# issue), the same algorithm (COBYLA), the same budget (BUDGET, default 40 evaluations) and two
# parameters each, starting from its rule's defaults:
#   paper_adrc        gains.kp1 [50, 400] 1/s², filter.omega_c [5, 200] rad/s
#   ladrc             ladrc.omega_c [8, 40], ladrc.omega_ci [40, 200] rad/s
#   pid               pid.omega_c [8, 40], pid.omega_ci [40, 200] rad/s
#   backlash_inverse  gains.kp1 [50, 400] 1/s², backlash_inverse.width [1e-4, 5e-3] m
# and the first improved design of the limit-cycle study, the paper's controller with α·Γ̃:
#   paper_alpha       filter.gamma_scale [0, 1], filter.omega_c [5, 200] rad/s (from α = 1)
# Writes build/tune_round/<controller>/ (adrc-tune's outputs and history.png) and
# build/tune_round/table.md. A few minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" != "--no-build" ]; then
  ./scripts/install-deps.sh
  cmake --workflow --preset build >/dev/null
fi
budget=${BUDGET:-40}
out=build/tune_round
rm -rf "$out"
mkdir -p "$out"
sim=${ADRC_SIM:-build/src/adrc-sim}
tune=${ADRC_TUNE:-build/src/adrc-tune}
declare -A params=(
  [paper_adrc]="--param gains.kp1=50:400 --param filter.omega_c=5:200"
  [ladrc]="--param ladrc.omega_c=8:40 --param ladrc.omega_ci=40:200"
  [pid]="--param pid.omega_c=8:40 --param pid.omega_ci=40:200"
  [backlash_inverse]="--param gains.kp1=50:400 --param backlash_inverse.width=1e-4:5e-3"
  [paper_alpha]="--param filter.gamma_scale=0:1 --param filter.omega_c=5:200"
)
{
  echo "| controller | start: worst band [m] | start: max abs u band [V] | tuned: worst band [m] | tuned: max abs u band [V] | evaluations (failed) | tuned parameters |"
  echo "|---|---|---|---|---|---|---|"
} >"$out/table.md"
for c in paper_adrc ladrc pid backlash_inverse paper_alpha; do
  d="$out/$c"
  mkdir -p "$d"
  kind=$c
  [ "$c" = paper_alpha ] && kind=paper_adrc
  "$sim" --print-scenario fig09_tracking_d0.01 --controller "$kind" >"$d/fig09.json"
  "$sim" --print-scenario fig13_regulation_d0.01 --controller "$kind" >"$d/fig13.json"
  # The inverse's width starts from the rule d/10 = 1e-3 m, written out so that it can be tuned.
  if [ "$c" = backlash_inverse ]; then
    for f in "$d/fig09.json" "$d/fig13.json"; do
      /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j.setdefault('backlash_inverse',{})['width']=1e-3; json.dump(j,open(sys.argv[1],'w'),indent=2)" "$f"
    done
  fi
  echo "tune_round: $c"
  rc=0
  # shellcheck disable=SC2086
  "$tune" "$d/fig09.json" "$d/fig13.json" ${params[$c]} --u-max 3 --budget "$budget" --out "$d" >"$d/log.txt" || rc=$?
  [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || { cat "$d/log.txt"; exit "$rc"; }
  /usr/bin/python3 scripts/tune_plot.py "$d" >/dev/null
  /usr/bin/python3 - "$d" "$c" >>"$out/table.md" <<'PY'
import json, sys
d, c = sys.argv[1], sys.argv[2]
s = json.load(open(f"{d}/summary.json"))
u_max = 3.0
ps = ", ".join(f"{p['key']} = {p['best']:.4g} {p['unit']}" for p in s["parameters"])
st, b = s["start"], s["best"]
print(f"| {c} | {st['objective']:.3g} | {st['constraint'] + u_max:.3g} | {b['objective']:.3g}{'' if b['feasible'] else ' (infeasible)'} | "
      f"{b['constraint'] + u_max:.3g} | {s['evaluations']} ({s['failed_candidates']}) | {ps} |")
PY
done
cat "$out/table.md"
