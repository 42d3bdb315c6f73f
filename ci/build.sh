#!/usr/bin/env bash
# Configures and builds handloop (Release) into build/. Usage: ci/build.sh [cmake args...]
# Then trains the default decision forest into build/models/default.forest unless it is
# up to date (ci/forest.sh; HANDLOOP_SKIP_FOREST=1 skips it).
set -euo pipefail
cd "$(dirname "$0")/.."
# Unity batches (CMake): sources compiled a few at a time share their headers'
# parsing and template instantiation, about a third less compile time.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON "$@" >/dev/null
cmake --build build --parallel "$(nproc)"
if [ "${HANDLOOP_SKIP_FOREST:-0}" != 1 ]; then
  bash ci/forest.sh build
fi
