#!/usr/bin/env bash
# Builds the benchmarks in Release, runs them once (every ratio below is formed from medians
# measured in this one process run), times the fig08 example end to end (median of 5 whole-process
# runs, CVODE and Euler), and writes build/bench/bench.json and build/bench/table.md.
# Extra arguments go to the benchmark binary (e.g. --benchmark_filter=PaperRun).
set -euo pipefail
cd "$(dirname "$0")/.."
ADRC_EXTRA_PACKAGES="libboost-dev" ./scripts/install-deps.sh
cmake --preset bench >/dev/null
cmake --build --preset bench
mkdir -p build/bench
build/bench-build/bench/adrc_bench --accuracy build/bench/accuracy.json \
  --benchmark_repetitions=5 --benchmark_out=build/bench/raw.json --benchmark_out_format=json "$@"
# End to end: the fig08 example as a whole process (CVODE, and the paper's fixed-step Euler at
# 1e-5 s for comparison), CSV and summary JSON included; median of 5 runs each.
/usr/bin/python3 - build/bench-build/examples/fig08_tracking_d0001 build/bench <<'PY'
import json, os, statistics, subprocess, sys, tempfile, time
exe, root = sys.argv[1], sys.argv[2]
out = {}
with tempfile.TemporaryDirectory() as tmp:
    for solver in ("cvode", "euler"):
        walls = []
        for _ in range(5):
            t0 = time.perf_counter()
            subprocess.run([exe, "--solver", solver, "--out", tmp], check=True, stdout=subprocess.DEVNULL)
            walls.append(time.perf_counter() - t0)
        out[solver] = {"median_s": statistics.median(walls), "runs_s": walls}
json.dump(out, open(os.path.join(root, "e2e.json"), "w"), indent=2)
PY
/usr/bin/python3 scripts/bench_report.py build/bench
