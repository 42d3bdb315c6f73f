#!/usr/bin/env bash
# The AVX2 build of the pair loops (tracker/internal/simd_target.h) must define no
# shared (weak) code outside namespace internal::avx2: the linker keeps one copy of
# such a function for the whole program, and an AVX2 copy of, say, std::vector's
# growth would then run on CPUs without AVX2. Fails naming the symbols.
# Usage: similarity_pairs_avx2_test.sh LIBRARY (libhandloop_tracker.a)
set -euo pipefail
library=$1
symbols=$(nm -A -C "$library" | grep '^[^:]*:similarity_pairs_avx2\.cc\.o:' || true)
if [ -z "$symbols" ]; then
  echo "similarity_pairs_avx2_test: no similarity_pairs_avx2.cc.o in $library" >&2
  exit 1
fi
shared=$(awk '$2 == "W"' <<<"$symbols" | grep -v 'handloop::tracker::internal::avx2::' || true)
if [ -n "$shared" ]; then
  echo "similarity_pairs_avx2_test: the AVX2 pair loops define shared code:" >&2
  echo "$shared" >&2
  exit 1
fi
count=$(awk '$2 == "T" || $2 == "t" || $2 == "W"' <<<"$symbols" | wc -l)
echo "similarity_pairs_avx2_test: $count functions, all in internal::avx2 or local"
