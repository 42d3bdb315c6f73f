#!/usr/bin/env bash
# The regression job CI runs on every tracker change: installs dependencies, builds,
# and runs the default suite (scenarios/) with a JUnit report for the CI system.
# Usage: ci/regression.sh [OUT]   (default out/regression: OUT/report.json, OUT/frames/,
# OUT/junit.xml). HANDLOOP_SHARD=K/N runs one shard (join them with handloop merge).
# Exit 0 every verdict as expected, 1 some not, 2 bad input.
#
# Not yet: comparing the report against the committed baseline (scenarios/baselines/,
# handloop compare) comes with that part of issue 5; today the verdicts are the
# scenarios' own criteria.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/regression}"
bash ci/setup.sh
bash ci/build.sh
shard=()
if [ -n "${HANDLOOP_SHARD:-}" ]; then shard=(--shard "$HANDLOOP_SHARD"); fi
./build/tools/handloop suite scenarios/ --report "$out" --junit "$out/junit.xml" \
  --threads "$(nproc)" --overwrite "${shard[@]}"
