#!/usr/bin/env bash
# The controller comparison of docs/comparison.md: the paper's ADRC, cascaded LADRC, cascaded
# PID and the backlash inverse, each with its rule's defaults, on the 8 runs, and the ±10 %
# Monte Carlo (MC_RUNS plants, default 200, seed 1) of each on the d = 0.01 runs. Writes
# build/compare/: table.md, table.json, csv/<run>_<controller>.csv, figures/<run>_compare.png.
# About 10 s on 2 cores without the Monte Carlo (MC_RUNS=0), about 12 min with 200.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" != "--no-build" ]; then
  ./scripts/install-deps.sh
  cmake --workflow --preset build >/dev/null
fi
out=build/compare
rm -rf "$out"
mkdir -p "$out"
mc=${MC_RUNS:-200}
if [ "$mc" -gt 0 ]; then
  build/examples/compare --out "$out" --mc "$mc"
else
  build/examples/compare --out "$out"
fi
/usr/bin/python3 scripts/compare_plot.py "$out"
