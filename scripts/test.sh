#!/usr/bin/env bash
# Every test: set up, then the C++ tests under ctest (a plain build and one
# with AddressSanitizer + UndefinedBehaviorSanitizer, which leaves the long
# numerical checks tagged [slow] to the plain build), then pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

jobs=$(nproc)
cmake -S . -B build/ctest -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/ctest -j"$jobs"
ctest --test-dir build/ctest --output-on-failure

cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DSWARMC_SANITIZE=ON >/dev/null
cmake --build build/asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/asan --output-on-failure

python3 -m pytest -q
