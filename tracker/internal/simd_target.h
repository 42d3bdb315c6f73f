// The pair loops (similarity_pairs.cc, gaussian_row.cc) are compiled twice: for the
// baseline instruction set into namespace internal::baseline, and, on x86-64, for AVX2
// into internal::avx2 by similarity_pairs_avx2.cc, which includes both files with
// HANDLOOP_SIMD_AVX2 set to 1, inside a region of target("avx2") functions. The AVX2
// build gains from VEX's three-operand forms (fewer register copies) and takes four
// lanes a step where the baseline takes two; it has no FMA, so every operation rounds
// as in the baseline build and the results are bitwise the same on any CPU. The
// public functions of similarity_pairs.h and gaussian_row.h pick one at run time
// (ActiveLoopTarget).
#ifndef HANDLOOP_TRACKER_INTERNAL_SIMD_TARGET_H_
#define HANDLOOP_TRACKER_INTERNAL_SIMD_TARGET_H_

#ifndef HANDLOOP_SIMD_AVX2
#define HANDLOOP_SIMD_AVX2 0
#endif
#if HANDLOOP_SIMD_AVX2
#define HANDLOOP_SIMD_TARGET avx2
#else
#define HANDLOOP_SIMD_TARGET baseline
#endif

namespace handloop::tracker::internal {

enum class LoopTarget { kBaseline, kAvx2 };

// The build the public pair loops run: kAvx2 when it was built (x86-64) and this CPU
// has AVX2, else kBaseline. Decided once per process.
LoopTarget ActiveLoopTarget();

// Tests: runs the given build from now on (kAvx2 only where Avx2LoopsAvailable()).. Not
// thread-safe; call before any tracking.
void SetLoopTargetForTesting(LoopTarget target);
bool Avx2LoopsAvailable();

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_SIMD_TARGET_H_
