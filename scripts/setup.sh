#!/usr/bin/env bash
# Everything swarmc needs on a fresh Debian machine: the Debian packages, the
# Python build tools, and swarmc itself (pip install . with its test extras).
set -euo pipefail
cd "$(dirname "$0")/.."

DEBIAN_PACKAGES=(cmake g++ libeigen3-dev libsundials-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev catch2 libnlopt-dev chromium)
missing=()
for p in "${DEBIAN_PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

python3 -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12"
python3 -m pip install -q --no-build-isolation ".[test]"
