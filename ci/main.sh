#!/usr/bin/env bash
# The main job: installs dependencies, builds, and renders the demo into out/demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/setup.sh
bash ci/build.sh
./build/tools/handloop demo --out out/demo --overwrite
echo "main: the demo frames are in out/demo (preview/ for a person, depth/ and labels/ for programs)"
