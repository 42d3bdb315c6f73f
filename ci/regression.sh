#!/usr/bin/env bash
# The regression job CI runs on every tracker change: installs dependencies, builds,
# and runs the default suite (scenarios/) with a JUnit report for the CI system, then
# compares it with the committed baseline (scenarios/baselines/report.json).
# Usage: ci/regression.sh [OUT]   (default out/regression: OUT/report.json, OUT/frames/,
# OUT/index.html, OUT/junit.xml, OUT/compare.md for a CI comment).
# HANDLOOP_SHARD=K/N runs one shard without the comparison: join the shards with
# handloop merge, then handloop compare scenarios/baselines/report.json MERGED
# (ci/examples/ does exactly that on Slurm, Kubernetes and GitHub Actions).
# Exit 0 every verdict as expected and no regression, 1 otherwise, 2 bad input.
# After a deliberate tracker change: handloop suite scenarios/ --report DIR
#   --baseline scenarios/baselines/report.json --update-baseline, and commit the file.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/regression}"
bash ci/setup.sh
bash ci/build.sh
select=(--baseline scenarios/baselines/report.json)
if [ -n "${HANDLOOP_SHARD:-}" ]; then select=(--shard "$HANDLOOP_SHARD"); fi
./build/tools/handloop suite scenarios/ --report "$out" --junit "$out/junit.xml" \
  --threads "$(nproc)" --overwrite "${select[@]}"
