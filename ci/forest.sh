#!/usr/bin/env bash
# Trains the default part-label decision forest into BUILD/models/default.forest
# (tracker/FOREST.md), unless it is there already for the same inputs. Usage:
#   ci/forest.sh [BUILD_DIR] [--eval] [--force] [--print-stamp]
# BUILD_DIR (default build) holds tools/handloop. The inputs are the dataset config
# scenarios/forest/train.yaml, the settings scenarios/forest/default.conf, the model
# format version, the training sources and the checksum of the data's first items;
# their hash is the stamp
# BUILD/models/default.forest.stamp, and the forest is kept while the stamp matches.
# --force retrains anyway; --eval also generates scenarios/forest/heldout.yaml and
# writes eval-forest's figures to BUILD/models/default.eval.txt. Model and stamp are
# written to temporary names and renamed; on failure both are left as they were.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build eval=0 force=0 print_stamp=0
for arg in "$@"; do
  case "$arg" in
    --eval) eval=1 ;;
    --print-stamp) print_stamp=1 ;;
    --force) force=1 ;;
    -*) echo "ci/forest.sh: unknown option '$arg'" >&2; exit 2 ;;
    *) build=$arg ;;
  esac
done
handloop=$build/tools/handloop
conf=scenarios/forest/default.conf
if [ ! -x "$handloop" ]; then
  echo "ci/forest.sh: no $handloop (build first: ci/build.sh)" >&2
  exit 2
fi
# shellcheck source=/dev/null
source "$conf"
threads=$(nproc)
models=$build/models
model=$models/default.forest
work=$build/forest-work
version=$(sed -n 's/^constexpr std::uint32_t kVersion = \([0-9]*\);$/\1/p' \
  tracker/decision_forest_io.cc)
if [ -z "$version" ]; then
  echo "ci/forest.sh: no kVersion in tracker/decision_forest_io.cc" >&2
  exit 2
fi
# The data's own checksum too (its first 64 items, which are those of the training
# set: an item is a pure function of the config, the seed and its index), so that any
# change of the simulator's output retrains, whatever source file it came from.
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
if ! "$handloop" dataset --config scenarios/forest/train.yaml --count 64 --out "$probe/data" \
  --threads "$(nproc)" >"$probe/log" 2>&1; then
  echo "ci/forest.sh: generating the stamp's 64 probe items failed:" >&2
  tail -n 5 "$probe/log" >&2
  exit 1
fi
data_checksum=$(grep -o 'checksum [a-z0-9]*:[0-9a-f]*' "$probe/log") || {
  echo "ci/forest.sh: no checksum in the probe's output ($probe/log)" >&2
  exit 1
}
stamp=$( (echo "format $version"; echo "data $data_checksum"; cat scenarios/forest/train.yaml \
  "$conf" tracker/decision_forest_training.cc tracker/internal/forest_feature.h) |
  sha256sum | cut -d' ' -f1)
if [ "$print_stamp" = 1 ]; then
  echo "$stamp"
  exit 0
fi

fail() {
  echo "ci/forest.sh: $1 failed; the log is $2 (the default forest is unchanged)" >&2
  tail -n 5 "$2" >&2
  exit 1
}

mkdir -p "$models"
if [ "$force" = 0 ] && [ -f "$model" ] && [ "$(cat "$model.stamp" 2>/dev/null)" = "$stamp" ]; then
  echo "ci/forest.sh: $model is up to date (stamp $stamp)"
else
  start=$SECONDS
  rm -rf "$work"
  mkdir -p "$work"
  echo "ci/forest.sh: training the default forest ($DATASET_COUNT images, $TRAIN_FLAGS)"
  "$handloop" dataset --config scenarios/forest/train.yaml --count "$DATASET_COUNT" \
    --out "$work/train" --threads "$threads" >"$work/dataset.log" 2>&1 ||
    fail "generating the training set" "$work/dataset.log"
  # shellcheck disable=SC2086 # TRAIN_FLAGS is a list of flags
  "$handloop" train-forest --data "$work/train" --out "$work/default.forest" \
    --threads "$threads" $TRAIN_FLAGS >"$work/train.log" 2>&1 ||
    fail "training" "$work/train.log"
  echo "$stamp" >"$work/default.forest.stamp"
  mv -f "$work/default.forest" "$model"
  mv -f "$work/default.forest.stamp" "$model.stamp"
  cp "$work/train.log" "$models/default.train.txt"
  rm -rf "$work/train"
  echo "ci/forest.sh: $model in $((SECONDS - start)) s: $(tail -n 1 "$work/train.log")"
fi

if [ "$eval" = 1 ]; then
  mkdir -p "$work"
  rm -rf "$work/heldout"
  "$handloop" dataset --config scenarios/forest/heldout.yaml --count "$HELDOUT_COUNT" \
    --out "$work/heldout" --threads "$threads" >"$work/heldout.log" 2>&1 ||
    fail "generating the held-out set" "$work/heldout.log"
  "$handloop" eval-forest --model "$model" --data "$work/heldout" --threads "$threads" \
    >"$work/eval.txt" 2>&1 || fail "eval-forest" "$work/eval.txt"
  mv -f "$work/eval.txt" "$models/default.eval.txt"
  rm -rf "$work/heldout"
  head -n 3 "$models/default.eval.txt"
fi
