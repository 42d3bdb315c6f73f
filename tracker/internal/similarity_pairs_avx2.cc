// The AVX2 build of the pair loops (simd_target.h): gaussian_row.cc and
// similarity_pairs.cc again, in namespace internal::avx2, every function of theirs
// compiled for AVX2 (without FMA) by a target region. The headers they use are included
// first, outside the region (not similarity_pairs.cc's fragment similarity_pair_steps.inc,
// which it includes inside), so that their inline functions stay baseline code: the
// linker keeps one copy of such a function for the whole program, which must run on
// any x86-64 CPU (tests/tracker/internal/similarity_pairs_avx2_test.sh checks it).
#define HANDLOOP_SIMD_AVX2 1

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "tracker/gaussian_overlap.h"
#include "tracker/internal/gaussian_grid.h"
#include "tracker/internal/gaussian_row.h"
#include "tracker/internal/simd_target.h"
#include "tracker/internal/similarity_pairs.h"
#include "tracker/internal/vec2.h"

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

#include "tracker/internal/vec4.h"
// clang-format off: the order matters (similarity_pairs.cc calls FillGaussianRow).
#include "tracker/internal/gaussian_row.cc"
#include "tracker/internal/similarity_pairs.cc"
// clang-format on

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
