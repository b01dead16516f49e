#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang++ (ASan + UBSan) and runs each for
# FUZZ_SECONDS (default 30) from the committed corpus tests/fuzz/corpus/<target>/. New inputs
# go to build-fuzz/corpus/<target>/ (copy interesting ones into the committed corpus by hand);
# a crash leaves its reproducer in build-fuzz/ and fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
# clang++ with the libFuzzer and sanitizer runtimes (on a fresh Debian 12 machine already; a
# machine without them gets them from apt like every other dependency).
ADRC_EXTRA_PACKAGES="clang libclang-rt-14-dev" ./scripts/install-deps.sh
seconds=${FUZZ_SECONDS:-30}
out=build-fuzz
mkdir -p "$out"
flags=(-std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -Iinclude -Isrc -I/usr/include/eigen3)
libs=(-lsundials_cvode -lsundials_nvecserial -lsundials_sunlinsoldense -lsundials_sunmatrixdense)
for target in scenario numerics; do
  echo "fuzz: building fuzz_$target"
  clang++ "${flags[@]}" "tests/fuzz/fuzz_$target.cpp" -o "$out/fuzz_$target" "${libs[@]}"
done
for target in scenario numerics; do
  mkdir -p "$out/corpus/$target"
  echo "fuzz: running fuzz_$target for $seconds s"
  (cd "$out" && ASAN_OPTIONS=detect_leaks=1 "./fuzz_$target" -max_total_time="$seconds" \
     -print_final_stats=1 -max_len=4096 "corpus/$target" "../tests/fuzz/corpus/$target" 2>&1 |
     tail -n 12)
done
echo "fuzz: no crash in ${seconds} s per target"
