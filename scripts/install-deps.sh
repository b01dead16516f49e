#!/usr/bin/env bash
# Installs the Debian 12 packages adrc needs, if any are missing: apt-get as root, sudo
# otherwise, and a clear message when neither is possible. Sourced by test.sh and reproduce.sh.
set -euo pipefail

ADRC_PACKAGES=(cmake g++ libeigen3-dev libsundials-dev libgtest-dev libbenchmark-dev
               python3-matplotlib nlohmann-json3-dev libcli11-dev libnlopt-cxx-dev)
# Callers may add packages for optional parts, e.g. bench.sh adds libboost-dev (odeint, used by
# the benchmark comparison only).
# shellcheck disable=SC2206
ADRC_PACKAGES+=(${ADRC_EXTRA_PACKAGES:-})

missing=()
for pkg in "${ADRC_PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi

echo "adrc: installing missing Debian packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  SUDO=(sudo -n)
else
  echo "adrc: cannot install ${missing[*]}: not root and sudo is unavailable or needs a password." >&2
  echo "adrc: install them yourself: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
