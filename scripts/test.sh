#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (missing packages), builds and runs the whole ctest suite.
# Under CI (CI set in the environment) adrc's own targets are built with -Werror.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
if [ -n "${CI:-}" ]; then
  cmake --workflow --preset test-ci
else
  cmake --workflow --preset test
fi
