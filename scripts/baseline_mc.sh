#!/usr/bin/env bash
# The baselines' robust points on the improved design's Monte Carlo plants (docs/improved.md,
# "Under ±10 % uncertainty"): each baseline's setting from its robust round
# (`tune_round.sh --all-runs --robust 20`, its best/<run>.json scenario files) is rerun with
# scripts/mc_rerun.py --plants-only on the 100 draws of build/improved_mc/<run>.csv (seed 1), so
# that every row of the table meets the same plants. Writes build/baseline_mc/<row>/<run>.txt
# (one row per draw) and build/baseline_mc/table.md: per run and controller the nominal band of
# that setting, the p95 over the draws and their ratio. ≈ 5 min per row on 2 cores.
#
#   baseline_mc.sh [ROUND_DIR:ROW ...]
# Default rows: paper_adrc, ladrc and pid from build/tune_round_all_robust20_rest/, paper_alpha
# and backlash_inverse from build/tune_round_all_robust20_baselines/ (where docs/improved.md
# keeps them), and the improved design's own robust row from build/tune_round_all_robust20/.
# TABLE_ONLY=1 rebuilds table.md from the results already in build/baseline_mc/.
set -euo pipefail
cd "$(dirname "$0")/.."
rows=("$@")
if [ ${#rows[@]} -eq 0 ]; then
  rows=(build/tune_round_all_robust20_rest:paper_adrc build/tune_round_all_robust20_rest:ladrc
        build/tune_round_all_robust20_rest:pid build/tune_round_all_robust20_baselines:paper_alpha
        build/tune_round_all_robust20_baselines:backlash_inverse build/tune_round_all_robust20:play_inverse_st)
fi
runs="fig08_tracking_d0.001 fig09_tracking_d0.01 fig11_regulation_d0.001 fig13_regulation_d0.01
      fig10_tracking_d0.001_exp fig11_regulation_d0.001_exp fig12_tracking_d0.01_exp fig13_regulation_d0.01_exp"
out=build/baseline_mc
for r in $runs; do
  [ -s "build/improved_mc/$r.csv" ] || { echo "baseline_mc.sh: build/improved_mc/$r.csv is missing (run ./scripts/improved_mc.sh first)" >&2; exit 2; }
done
for spec in "${rows[@]}"; do
  dir=${spec%%:*}
  row=${spec#*:}
  [ "$dir" != "$spec" ] && [ -n "$row" ] || { echo "baseline_mc.sh: '$spec' is not ROUND_DIR:ROW" >&2; exit 2; }
  for r in $runs; do
    [ -s "$dir/$row/best/$r.json" ] || { echo "baseline_mc.sh: $dir/$row/best/$r.json is missing (run its robust round first)" >&2; exit 2; }
  done
done
if [ "${TABLE_ONLY:-0}" != 1 ]; then
rm -rf "$out"
for spec in "${rows[@]}"; do
  dir=${spec%%:*}
  row=${spec#*:}
  echo "baseline_mc: $row ($dir)"
  for r in $runs; do
    mkdir -p "$out/$row/$r/nominal"
    ./build/src/adrc-sim "$dir/$row/best/$r.json" --out "$out/$row/$r/nominal" >/dev/null
    rm -f "$out/$row/$r/nominal/$r.csv"
    /usr/bin/python3 scripts/mc_rerun.py "build/improved_mc/$r.csv" "$dir/$row/best/$r.json" --out "$out/$row/$r" \
      --plants-only --summaries-only >"$out/$row/$r.txt"
  done
done
fi
rowlist=$(for spec in "${rows[@]}"; do echo "${spec#*:}"; done)
# shellcheck disable=SC2086
/usr/bin/python3 - "$out" "$rowlist" $runs >"$out/table.md" <<'PY'
import json, math, re, sys
out, rows, runs = sys.argv[1], sys.argv[2].split(), sys.argv[3:]
def p95_of(path):  # from mc_rerun.py's last line: "... rerun p50 X p95 Y m, diverged N"
    m = re.search(r"rerun p50 \S+ p95 (\S+) m, diverged (\d+)", open(path).read())
    if not m:
        sys.exit(f"baseline_mc.sh: {path} has no mc_rerun.py summary line")
    return float(m.group(1)), int(m.group(2))
print("p95 over the 100 draws of build/improved_mc (seed 1) / the same setting's nominal band; "
      "in brackets the p95 [m] and, if any, the diverged draws.\n")
print("| controller (robust point) | " + " | ".join(runs) + " |")
print("|---|" + "---|" * len(runs))
for c in rows:
    cells = []
    for r in runs:
        nominal = json.load(open(f"{out}/{c}/{r}/nominal/{r}.json"))["phases"][-1]["max_abs_e1"]
        p95, div = p95_of(f"{out}/{c}/{r}.txt")
        ratio = "inf" if math.isinf(p95) else f"{p95 / nominal:.2f}"
        cells.append(f"{ratio} ({p95:.3g}{f', {div} diverged' if div else ''})")
    print(f"| {c} | " + " | ".join(cells) + " |")
PY
cat "$out/table.md"
