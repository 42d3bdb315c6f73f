#!/usr/bin/env bash
# The AVX2 build of the pair loops (tracker/internal/simd_target.h) may hold AVX code
# only in functions of namespace internal::avx2: any other function it emits (an inline
# function of a header, a std:: template) may be the copy the linker keeps for the
# whole program, and must run on CPUs without AVX. Fails naming such functions; also
# fails if the avx2 functions hold no AVX code (the target region had no effect).
# Usage: similarity_pairs_avx2_test.sh LIBRARY (libhandloop_tracker.a)
set -euo pipefail
library=$(realpath "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
ar x "$library" similarity_pairs_avx2.cc.o
# Per function: its name, then the number of VEX (v-prefixed) instructions in it.
objdump -d -C --no-show-raw-insn similarity_pairs_avx2.cc.o | awk '
  /^[0-9a-f]+ <.*>:$/ { name = substr($0, index($0, "<") + 1); sub(/>:$/, "", name); next }
  /^ +[0-9a-f]+:\t/ { split($0, fields, "\t"); if (fields[2] ~ /^v/) vex[name]++; else vex[name] += 0 }
  END { for (f in vex) print vex[f] "\t" f }' >functions.txt
outside=$(awk -F'\t' '$1 > 0 && $2 !~ /internal::avx2::/' functions.txt)
if [ -n "$outside" ]; then
  echo "similarity_pairs_avx2_test: AVX code outside internal::avx2 (count, function):" >&2
  echo "$outside" >&2
  exit 1
fi
inside=$(awk -F'\t' '$1 > 0 && $2 ~ /internal::avx2::/' functions.txt | wc -l)
if [ "$inside" -eq 0 ]; then
  echo "similarity_pairs_avx2_test: no AVX code in the AVX2 build" >&2
  exit 1
fi
echo "similarity_pairs_avx2_test: AVX code in $inside functions, all in internal::avx2;" \
  "$(awk -F'\t' '$1 == 0' functions.txt | wc -l) other functions without it"
