#!/usr/bin/env bash
# Builds the tests and the program with AddressSanitizer, UndefinedBehaviorSanitizer and
# LeakSanitizer (build-sanitize/, clang: ci/sanitize_build.sh, the same build the fuzz
# targets of ci/fuzz.sh use) and runs every unit test, then a short subset of the
# scenario library through `handloop run`; any sanitizer report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/sanitize_build.sh
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/ci/ubsan.supp"
export LSAN_OPTIONS="suppressions=$PWD/ci/lsan.supp"
# Unit tests only: the scenario tests (label scenario) are far too slow under ASan
# and are not even registered in a sanitizer build.
ctest --test-dir build-sanitize -L unit --output-on-failure --parallel "$(nproc)"

# A few scenarios at 5 fps instead of 60 (15-20 frames of the same motion): the whole
# closed loop (mesh, renderer, sensor, tracker with the default forest, metrics,
# reports) under the sanitizers. Their criteria are meant for 60 fps, so a verdict
# (exit 1) is fine here; bad input (2) or a sanitizer abort is not.
# The default forest when the Release build has it (.ci/run: ci/test.sh ran first),
# else the unit tests' small forest (the test_forest fixture just made it).
forest="${HANDLOOP_FOREST:-build/models/default.forest}"
if [ ! -f "$forest" ]; then
  forest=build-sanitize/test_forest/test.forest
  [ -f "$forest" ] ||
    bash tests/tools/make_test_forest.sh build-sanitize/tools/handloop build-sanitize/test_forest
fi
export HANDLOOP_FOREST="$forest"
short=build-sanitize/short_scenarios
rm -rf "$short"
mkdir -p "$short"
for name in pinch_fast harsh_noise exit_reenter; do
  sed 's/^fps: .*/fps: 5/' "scenarios/$name.yaml" >"$short/$name.yaml"
  status=0
  build-sanitize/tools/handloop run "$short/$name.yaml" --report "$short/$name" --threads 2 \
    >"$short/$name.log" 2>&1 || status=$?
  if [ "$status" -gt 1 ] || [ ! -f "$short/$name/report.json" ]; then
    cat "$short/$name.log" >&2
    echo "ci/sanitize.sh: scenario $name under the sanitizers: exit $status" >&2
    exit 1
  fi
  echo "ci/sanitize.sh: scenario $name (5 fps) under the sanitizers: exit $status (a verdict), no sanitizer report"
done
