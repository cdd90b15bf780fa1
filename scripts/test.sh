#!/usr/bin/env bash
# Every test: set up, then the C++ tests under ctest, then pytest.
# SWARMC_SANITIZE=1 adds a build with AddressSanitizer + UndefinedBehaviorSanitizer
# and runs ctest under it (it leaves the long numerical checks tagged [slow] to
# the plain build); it is opt-in because that build alone costs about as much
# as the rest of the run and CI must stay well under 15 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

jobs=$(nproc)
cmake -S . -B build/ctest -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/ctest -j"$jobs"
ctest --test-dir build/ctest --output-on-failure

if [ "${SWARMC_SANITIZE:-0}" = 1 ]; then
  cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DSWARMC_SANITIZE=ON >/dev/null
  cmake --build build/asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build/asan --output-on-failure
fi

python3 -m pytest -q
