#!/usr/bin/env bash
# Mutation score of the test suite: each mutant of tests/mutants/mutants.tsv (one line: id, file,
# pattern, replacement, and the ctest -R regex of the tests that should catch it) is applied to
# a copy of the tree, only the two test binaries (adrc_core_tests, adrc_sim_tests) are rebuilt
# in build-mutants/, and the named tests run. A mutant is killed when one of them fails (or the
# build fails), survived otherwise. Prints one line per mutant and the score; exit 1 if any
# mutant survived. Not part of CI (about 1.5 min per mutant on 2 cores; README, Development).
#   usage: scripts/mutants.sh [ID ...]     (default: every mutant)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
root=$PWD
work=$root/build-mutants
src=$work/src
mkdir -p "$work"
rm -rf "$src"
git ls-files -z | (mkdir -p "$src" && cd "$root" && xargs -0 cp --parents -t "$src")
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
build() { cmake --build "$work/build" -j2 --target adrc_core_tests adrc_sim_tests >"$work/build.log" 2>&1; }
build || { echo "mutants: the unmutated tree does not build (see $work/build.log)"; exit 1; }
(cd "$work/build" && ctest -j2 -L 'core|sim' >"$work/baseline.log" 2>&1) ||
  { echo "mutants: the unmutated suite fails (see $work/baseline.log)"; exit 1; }
killed=0
total=0
survivors=()
start=$SECONDS
while IFS=$'\t' read -r id file pattern replacement targets; do
  [[ -z "$id" || "$id" == \#* ]] && continue
  if [[ $# -gt 0 && ! " $* " == *" $id "* ]]; then continue; fi
  total=$((total + 1))
  cp "$root/$file" "$src/$file"
  MUT_PATTERN=$pattern MUT_REPLACEMENT=$replacement /usr/bin/python3 - "$src/$file" <<'PY' || { echo "mutants: $id: pattern not found in $file"; exit 1; }
import os, sys
p = sys.argv[1]
s = open(p).read()
pat, rep = os.environ["MUT_PATTERN"], os.environ["MUT_REPLACEMENT"]
if s.count(pat) != 1:
    sys.exit(1)
open(p, "w").write(s.replace(pat, rep))
PY
  t0=$SECONDS
  if ! build; then
    verdict="killed (build)"
  elif (cd "$work/build" && ctest -j2 -R "$targets" >"$work/$id.log" 2>&1); then
    verdict="SURVIVED"
  else
    verdict="killed"
  fi
  cp "$root/$file" "$src/$file"
  [[ $verdict == SURVIVED ]] && survivors+=("$id") || killed=$((killed + 1))
  printf '%-26s %-16s %4d s  %s: %s -> %s\n' "$id" "$verdict" $((SECONDS - t0)) "$file" "$pattern" "$replacement"
done <"$root/tests/mutants/mutants.tsv"
build >/dev/null || true
echo "mutation score: $killed / $total killed in $((SECONDS - start)) s${survivors:+; survived: ${survivors[*]}}"
[[ ${#survivors[@]} -eq 0 ]]
