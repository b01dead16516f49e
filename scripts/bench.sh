#!/usr/bin/env bash
# Builds the benchmarks in Release, runs them once (every ratio below is formed from medians
# measured in this one process run), and writes build/bench/bench.json and build/bench/table.md.
# Extra arguments go to the benchmark binary (e.g. --benchmark_filter=PaperRun).
set -euo pipefail
cd "$(dirname "$0")/.."
ADRC_EXTRA_PACKAGES="libboost-dev" ./scripts/install-deps.sh
cmake --preset bench >/dev/null
cmake --build --preset bench
mkdir -p build/bench
build/bench-build/bench/adrc_bench --accuracy build/bench/accuracy.json \
  --benchmark_repetitions=5 --benchmark_out=build/bench/raw.json --benchmark_out_format=json "$@"
/usr/bin/python3 scripts/bench_report.py build/bench
