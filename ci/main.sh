#!/usr/bin/env bash
# The main job: installs dependencies, builds, renders the demo into out/demo and runs
# the regression suite over scenarios/ into out/report (report.json, index.html,
# frames/, junit.xml, compare.md: the run against the committed baseline).
# Exits 1 if a scenario's verdict is not as it expects or accuracy regressed against
# scenarios/baselines/report.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/setup.sh
bash ci/build.sh
./build/tools/handloop demo --out out/demo --overwrite
echo "main: the demo frames are in out/demo (preview/ for a person, depth/ and labels/ for programs)"
./build/tools/handloop suite scenarios/ --report out/report --junit out/report/junit.xml \
  --threads "$(nproc)" --overwrite --baseline scenarios/baselines/report.json
echo "main: the suite's report is out/report/index.html and report.json (JUnit: junit.xml;"
echo "main: against the baseline: compare.md)"
