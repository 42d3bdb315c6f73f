#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, in the sanitizer build build-sanitize/)
# and runs each on seeds made from the repository's files. Any crash, sanitizer
# report, leak, timeout or out-of-memory fails the run and prints the reproducer.
# Usage: ci/fuzz.sh [TARGET...] (default every fuzz/*_fuzzer.cc).
#
# By default (CI) each target runs a fixed number of inputs (the table below, about
# 20 s each on 2 cores) from seed 1 on a fresh corpus: the same commit fuzzes the same
# inputs on every machine, so a CI finding reproduces with this script. Longer
# campaigns bound the time instead and keep their corpus:
#   HANDLOOP_FUZZ_SECONDS  per target: run for this long, not the fixed count
#   HANDLOOP_FUZZ_SEED     libFuzzer's seed (default 1; 0 picks one from the clock)
#   HANDLOOP_FUZZ_JOBS     targets at once (default: the number of cores)
#   HANDLOOP_FUZZ_WORK     seeds, corpora, logs, findings (default build-sanitize/fuzz-runs)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${HANDLOOP_FUZZ_SECONDS:-}"
seed="${HANDLOOP_FUZZ_SEED:-1}"
jobs="${HANDLOOP_FUZZ_JOBS:-$(nproc)}"
bash ci/sanitize_build.sh fuzz_targets

if [ "$#" -gt 0 ]; then
  targets=("$@")
else
  targets=()
  for source in fuzz/*_fuzzer.cc; do targets+=("$(basename "$source" .cc)"); done
fi

work="${HANDLOOP_FUZZ_WORK:-build-sanitize/fuzz-runs}"
rm -rf "$work/seeds" "$work/logs" "$work/findings"
[ -z "$seconds" ] && rm -rf "$work/corpus"  # fixed runs start from the seeds alone
mkdir -p "$work/logs" "$work/findings" "$work/corpus"
python3 fuzz/make_seeds.py . "$work/seeds"

# One target: new inputs go to its corpus (kept between runs of this build), the
# seeds are read only; the log and any reproducer are named after the target.
run_target() {
  local target="$1"
  local dictionary=()
  case "$target" in
    recording_fuzzer | report_comparison_fuzzer | merge_fuzzer) dictionary=(-dict=fuzz/dictionaries/json.dict) ;;
    scenario_fuzzer) dictionary=(-dict=fuzz/dictionaries/scenario_fuzzer.dict) ;;
  esac
  # Inputs per target in CI: about 20 s each at 2 targets at once on this 2-core machine.
  local bound
  case "$target" in
    forest_fuzzer) bound=(-runs=100000) ;;  # seeds that load: about 1300 inputs/s
    tracker_config_fuzzer) bound=(-runs=300000) ;;
    depth_png_fuzzer | recording_fuzzer) bound=(-runs=40000) ;;
    scenario_fuzzer | sensor_profile_fuzzer | report_comparison_fuzzer) bound=(-runs=25000) ;;
    merge_fuzzer) bound=(-runs=15000) ;;
    rig_mapping_fuzzer) bound=(-runs=8000) ;;
    mesh_fuzzer) bound=(-runs=40000) ;;
    *) bound=(-runs=10000) ;;
  esac
  [ -n "$seconds" ] && bound=(-max_total_time="$seconds")
  # Mutations of the 8 kB cut-down meshes, not of the 346 kB hand (10 times slower).
  [ "$target" = mesh_fuzzer ] && bound+=(-max_len=16384)
  mkdir -p "$work/corpus/$target" "$work/seeds/$target"
  # -timeout: seconds one input may take (the mesh target reads a 350 kB glTF under ASan
  # on a loaded machine); -rss_limit_mb also caps single allocations (malloc_limit_mb).
  build-sanitize/fuzz/"$target" -seed="$seed" "${bound[@]}" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/findings/$target-" "${dictionary[@]}" \
    "$work/corpus/$target" "$work/seeds/$target" >"$work/logs/$target.log" 2>&1
  echo $? >"$work/logs/$target.status"
}

export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/ci/ubsan.supp"
export LSAN_OPTIONS="suppressions=$PWD/ci/lsan.supp"
for target in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  (set +e; run_target "$target") &
done
wait
failed=()
for target in "${targets[@]}"; do
  if [ "$(cat "$work/logs/$target.status")" = 0 ]; then
    echo "ci/fuzz.sh: $target: $(grep -E '^Done [0-9]+ runs in' "$work/logs/$target.log" | tail -1 |
      sed 's/Done \([0-9]*\) runs in \([0-9]*\) second(s)/\1 inputs in \2 s/'), nothing found"
  else
    failed+=("$target")
    echo "ci/fuzz.sh: $target FOUND A PROBLEM (log $work/logs/$target.log):" >&2
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$work/logs/$target.log" | head -20 >&2
    for reproducer in "$work/findings/$target-"*; do
      [ -e "$reproducer" ] && echo "  reproduce: build-sanitize/fuzz/$target $reproducer" >&2
    done
  fi
done
if [ "${#failed[@]}" -gt 0 ]; then
  echo "ci/fuzz.sh: findings in ${failed[*]} (fuzz/README.md: reproducing a finding)" >&2
  exit 1
fi
echo "ci/fuzz.sh: ${#targets[@]} targets, ${seconds:-a fixed number of inputs}${seconds:+ s} each, nothing found"
