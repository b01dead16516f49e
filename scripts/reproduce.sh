#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (missing packages), builds, and regenerates every paper run
# under build/reproduce/: csv/<run>.csv, summary/<run>.json, figures/<run>.png, table.md,
# the convergence evidence convergence.md and the inner-loop gain scan gain_scan.md.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --workflow --preset build
out=build/reproduce
rm -rf "$out"
mkdir -p "$out"
for ex in fig08_tracking_d0001 fig09_tracking_d001 fig11_regulation_d0001 fig13_regulation_d001; do
  "build/examples/$ex" --out "$out"
done
echo
echo "Convergence study (epsilon, tolerances, Euler):"
build/examples/convergence_study --out "$out/convergence.md"
echo
echo "Inner-loop gain scan (nonlinear loop, Euler):"
build/examples/gain_scan --out "$out/gain_scan.md"
echo
/usr/bin/python3 scripts/report.py "$out"
echo
echo "Figures: $out/figures/   Table: $out/table.md"
echo "Convergence: $out/convergence.md   Gain scan: $out/gain_scan.md"
