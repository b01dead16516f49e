#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (missing packages), builds and runs the whole ctest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --workflow --preset test
