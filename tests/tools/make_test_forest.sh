#!/usr/bin/env bash
# The unit tests' forest (a CTest fixture): a small decision forest trained on 60
# simulated items of the default hand, about 7 s. The tests that run the real tracker
# through the handloop tools find it through HANDLOOP_FOREST, so they test late fusion
# without the default forest (ci/forest.sh) and in any build, sanitizers included.
# Usage: make_test_forest.sh HANDLOOP_BINARY OUT_DIR   (writes OUT_DIR/test.forest)
set -euo pipefail
handloop=$1
out=$2
mkdir -p "$out"
rm -rf "$out/data"  # a dataset of an older build would be refused, not resumed
printf 'seed: 5\nshapes: [default]\ndistance_mm: [300, 500]\n' > "$out/dataset.yaml"
"$handloop" dataset --config "$out/dataset.yaml" --count 60 --out "$out/data" --threads 2 >/dev/null
"$handloop" train-forest --data "$out/data" --out "$out/test.forest" --trees 2 --max-depth 14 \
  --pixels-per-image 300 --offsets-per-node 60 --thresholds-per-offset 8
