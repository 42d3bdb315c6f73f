#!/usr/bin/env bash
# Rewrites every mesh of meshes/recipes.txt with the built handloop (build/ by default).
set -euo pipefail
cd "$(dirname "$0")"
handloop="${HANDLOOP:-../build/tools/handloop}"
grep -v '^#' recipes.txt | while read -r file arguments; do
  [ -n "$file" ] || continue
  # shellcheck disable=SC2086
  "$handloop" mesh --out "$file" $arguments
done
