#!/usr/bin/env bash
# The regression suite on a Slurm cluster: an array job runs N shards of the suite
# (handloop suite --shard K/N), and a job that depends on the whole array merges them
# and compares the merged report with the committed baseline.
#
# Usage, from a checkout on a filesystem every node sees, built with ci/build.sh:
#   ci/examples/slurm_suite.sh [N] [OUT]     (default 4 shards, out/slurm/JOBID)
# Each array task asks for 2 CPUs and runs 2 scenarios at a time. Results:
# OUT/shard-K/ per shard, OUT/logs/, OUT/merged/ (report.json, frames/) and OUT/compare.md;
# the merge job exits 1 when a verdict is not as expected or accuracy regressed.
set -euo pipefail
cd "$(dirname "$0")/../.."
shards="${1:-4}"
stamp="$(date +%Y%m%d-%H%M%S)"
out="$(realpath -m "${2:-out/slurm/$stamp}")"
mkdir -p "$out/logs"
handloop="$(realpath build/tools/handloop)"
[ -x "$handloop" ] || { echo "slurm_suite: build first (bash ci/build.sh)" >&2; exit 2; }

# A verdict not as expected (exit 1) still leaves the shard's report for the merge.
array_job=$(sbatch --parsable --job-name=handloop-suite --array="1-$shards" \
  --cpus-per-task=2 --output="$out/logs/shard-%a.log" --chdir="$PWD" \
  --wrap="$handloop suite scenarios/ --report $out/shard-\$SLURM_ARRAY_TASK_ID \
    --shard \$SLURM_ARRAY_TASK_ID/$shards --threads 2 || [ \$? -eq 1 ]")
merge_job=$(sbatch --parsable --job-name=handloop-merge --dependency="afterok:$array_job" \
  --output="$out/logs/merge.log" --chdir="$PWD" \
  --wrap="$handloop merge $out/shard-* --report $out/merged; merged=\$?; \
    $handloop compare scenarios/baselines/report.json $out/merged --markdown $out/compare.md; \
    compared=\$?; exit \$(( merged > compared ? merged : compared ))")
echo "slurm_suite: array job $array_job ($shards shards), merge job $merge_job; results in $out"
