#!/usr/bin/env bash
# Builds every test with AddressSanitizer, UndefinedBehaviorSanitizer and
# LeakSanitizer into build-sanitize/ and runs them; any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/setup.sh
# -g1: line tables for the sanitizers' stack traces, without the full debug info that
# makes compiling and linking this build several minutes slower.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHANDLOOP_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DHANDLOOP_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize --parallel "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Unit tests only: the scenario tests (label scenario) are far too slow under ASan
# and are not even registered in a sanitizer build.
ctest --test-dir build-sanitize -L unit --output-on-failure --parallel "$(nproc)"
