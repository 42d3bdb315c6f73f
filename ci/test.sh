#!/usr/bin/env bash
# Installs dependencies, builds, and runs every test (CTest; GoogleTest underneath):
# labels unit, integration and scenario (each scenarios/*.yaml through handloop run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/setup.sh
bash ci/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
