#!/usr/bin/env bash
# Every test: set up, then the C++ tests under ctest, then pytest.
# SWARMC_SANITIZE=1 adds a build of the C++ tests with AddressSanitizer +
# UndefinedBehaviorSanitizer (-O1, only swarmc_tests) and runs its fast cases
# (the long numerical checks tagged [slow] are left to the plain build). It is
# opt-in: on two idle cores that build costs about 8.7 minutes and its run 1,
# beside the 7.5 of the rest, and the command must stay well under 15
# (BENCHMARKS.md#bench-sanitizer has the cheaper variants measured; none fits).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

jobs=$(nproc)
cmake -S . -B build/ctest -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/ctest -j"$jobs"
ctest --test-dir build/ctest --output-on-failure

if [ "${SWARMC_SANITIZE:-0}" = 1 ]; then
  # -O1, as AddressSanitizer's documentation suggests: the cases run 7x faster than at -O0.
  cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DSWARMC_SANITIZE=ON \
    -DSWARMC_BUILD_PYTHON=OFF >/dev/null
  cmake --build build/asan -j"$jobs" --target swarmc_tests
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 build/asan/swarmc_tests "~[slow]"
fi

python3 -m pytest -q
