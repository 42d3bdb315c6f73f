#!/usr/bin/env bash
# The one instrumented build (build-sanitize/, clang): AddressSanitizer, UndefinedBehavior-
# Sanitizer and LeakSanitizer everywhere, plus libFuzzer's coverage hooks so the fuzz
# targets link against the same libraries as the sanitizer tests (HANDLOOP_FUZZ).
# Usage: ci/sanitize_build.sh [TARGET...] (default: everything but the benchmarks).
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/setup.sh
# -O1 -g1: the sanitizers' usual optimisation, compiled faster than -O2; line tables for
# their stack traces without the full debug info that makes linking minutes slower.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DHANDLOOP_FUZZ=ON -DHANDLOOP_BUILD_BENCHMARKS=OFF -DCMAKE_UNITY_BUILD=ON >/dev/null
targets=()
for target in "$@"; do targets+=(--target "$target"); done
cmake --build build-sanitize --parallel "$(nproc)" "${targets[@]}"
