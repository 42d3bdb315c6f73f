// The AVX2 build of the pair loops (simd_target.h): the same sources in namespace
// internal::avx2, compiled with -mavx2 -mno-fma -ffp-contract=off
// (tracker/CMakeLists.txt).
#define HANDLOOP_SIMD_TARGET avx2
#include "tracker/internal/gaussian_row.cc"
#include "tracker/internal/similarity_pairs.cc"
