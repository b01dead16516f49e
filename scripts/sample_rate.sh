#!/usr/bin/env bash
# The sample-rate sweep of docs/sample_rate.md: the paper's controller with explicit-Euler and
# implicit (set-valued sign) observers at Ts from 1e-5 s to the ECP's 4.42 ms, on
# fig10_tracking_d0.001_exp, fig12_tracking_d0.01_exp and the nominal sampled fig08 loop.
# Writes build/sample_rate/{sweep.json,sweep.csv,table.md,sweep.png}. About 2 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" != "--no-build" ]; then
  ./scripts/install-deps.sh
  cmake --workflow --preset build >/dev/null
fi
out=build/sample_rate
rm -rf "$out"
mkdir -p "$out"
build/examples/sample_rate --out "$out"
/usr/bin/python3 scripts/sample_rate_plot.py "$out"
