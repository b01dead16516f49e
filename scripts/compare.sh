#!/usr/bin/env bash
# The controller comparison of docs/comparison.md: the paper's ADRC, cascaded LADRC and the
# backlash inverse, each with its rule's defaults, on the 8 runs. Writes build/compare/:
# table.md, table.json, csv/<run>_<controller>.csv and figures/<run>_compare.png.
# About 10 s on 2 cores. (The Monte Carlo columns are not computed yet: null in table.json.)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" != "--no-build" ]; then
  ./scripts/install-deps.sh
  cmake --workflow --preset build >/dev/null
fi
out=build/compare
rm -rf "$out"
mkdir -p "$out"
build/examples/compare --out "$out"
/usr/bin/python3 scripts/compare_plot.py "$out"
