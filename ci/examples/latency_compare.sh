#!/usr/bin/env bash
# Tracker time of this checkout against another revision, measured in one job on one
# machine: builds BASE_REV in a temporary git worktree, runs the suite RUNS times per
# side, interleaved (base, candidate, base, candidate, ...) and one scenario at a time
# so the two builds see the same machine, then judges with handloop compare and its
# repeated runs (sim/HARNESS.md, "Comparing reports"): tracker time gates, with a
# signed-rank test over frames and a minimum effect size, and accuracy is compared too.
#
# Usage: ci/examples/latency_compare.sh BASE_REV [RUNS] [OUT]
#   RUNS: runs per side (default 2, the least that gates); OUT: default out/latency,
#   which gets base-N/, candidate-N/ and compare.md (for a CI comment).
#   SCENARIOS: the scenario files or directories (default scenarios/), run by both.
# BASE_REV must have this report schema (schema_version 1, handloop suite).
# Exit: that of handloop compare (0 no regression, 1 regression, 2 bad input).
set -euo pipefail
cd "$(dirname "$0")/../.."
base_rev="${1:?usage: ci/examples/latency_compare.sh BASE_REV [RUNS] [OUT]}"
runs="${2:-2}"
out="${3:-out/latency}"
read -r -a scenarios <<<"${SCENARIOS:-scenarios/}"

bash ci/build.sh
scratch="$(mktemp -d)"
trap 'git worktree remove --force "$scratch/base" >/dev/null 2>&1 || true; rm -rf "$scratch"' EXIT
git worktree add --detach "$scratch/base" "$base_rev" >/dev/null
cmake -S "$scratch/base" -B "$scratch/base/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$scratch/base/build" --parallel "$(nproc)" --target handloop

rm -rf "$out"
mkdir -p "$out"
declare -A program=([base]="$scratch/base/build/tools/handloop" [candidate]=./build/tools/handloop)
for run in $(seq 1 "$runs"); do
  for side in base candidate; do
    echo "latency_compare: $side run $run of $runs"
    # Exit 1 (a verdict not as expected) still gives a report to compare.
    "${program[$side]}" suite "${scenarios[@]}" --report "$out/$side-$run" --threads 1 \
      >"$out/$side-$run.log" || [ $? -eq 1 ]
  done
done
more=()
for run in $(seq 2 "$runs"); do
  more+=(--base-run "$out/base-$run" --candidate-run "$out/candidate-$run")
done
./build/tools/handloop compare "$out/base-1" "$out/candidate-1" "${more[@]}" \
  --markdown "$out/compare.md"
