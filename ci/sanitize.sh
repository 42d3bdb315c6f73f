#!/usr/bin/env bash
# Builds every test with AddressSanitizer, UndefinedBehaviorSanitizer and
# LeakSanitizer into build-sanitize/ and runs them; any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/setup.sh
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHANDLOOP_SANITIZE=ON \
  -DHANDLOOP_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize --parallel "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Unit tests only: the scenario tests (label scenario) are far too slow under ASan
# and are not even registered in a sanitizer build.
ctest --test-dir build-sanitize -L unit --output-on-failure --parallel "$(nproc)"
