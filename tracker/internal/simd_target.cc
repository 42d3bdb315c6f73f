// The choice between the builds of the pair loops (simd_target.h) and the public
// functions that make it.
#include "tracker/internal/simd_target.h"

#include "tracker/internal/gaussian_row.h"
#include "tracker/internal/similarity_pairs.h"

namespace handloop::tracker::internal {
namespace {

LoopTarget DetectLoopTarget() {
#if defined(HANDLOOP_HAVE_AVX2_LOOPS)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return LoopTarget::kAvx2;
#endif
  return LoopTarget::kBaseline;
}

LoopTarget& Target() {
  static LoopTarget target = DetectLoopTarget();
  return target;
}

bool Avx2() { return Target() == LoopTarget::kAvx2; }

}  // namespace

LoopTarget ActiveLoopTarget() { return Target(); }

bool Avx2LoopsAvailable() { return DetectLoopTarget() == LoopTarget::kAvx2; }

void SetLoopTargetForTesting(LoopTarget target) {
  Target() = target == LoopTarget::kAvx2 && Avx2LoopsAvailable() ? target : LoopTarget::kBaseline;
}

Workspace& ThreadWorkspace() {
  thread_local Workspace workspace;
  return workspace;
}

void ResizeWorkspace(std::vector<Span>* v, std::size_t size) { v->resize(size); }
void ResizeWorkspace(std::vector<double>* v, std::size_t size) { v->resize(size); }
void ResizeWorkspace(std::vector<LevelQuery>* v, std::size_t size) { v->resize(size); }

#if !defined(HANDLOOP_HAVE_AVX2_LOOPS)
// Never called (Avx2() is false): definitions so that the dispatch below links.
namespace avx2 {
void FillGaussianRow(double, double, double, int, int, double, double, double*) {}
void PrepareLinear(const GaussianGrid&, double, const Projected&, bool, Workspace*, Prepared*,
                   std::size_t, int) {}
PairSums SumLinear(const GaussianGrid&, double, const Projected&,
                   const SimilarityFactor::LinearDepthForm&, double, bool, Exclusive,
                   const Workspace&, const Prepared&, double*, const double*) {
  return {};
}
double ImageSelfOverlap(const GaussianGrid&, double, int, double*) { return 0.0; }
}  // namespace avx2
#endif

void FillGaussianRow(double centre, double origin, double step, int first, int n, double a,
                     double reach, double* row) {
  (Avx2() ? avx2::FillGaussianRow : baseline::FillGaussianRow)(centre, origin, step, first, n, a,
                                                               reach, row);
}

void PrepareLinear(const GaussianGrid& grid, double cutoff, const Projected& p, bool tables,
                   Workspace* w, Prepared* at, std::size_t level_end, int first_item) {
  (Avx2() ? avx2::PrepareLinear : baseline::PrepareLinear)(grid, cutoff, p, tables, w, at,
                                                           level_end, first_item);
}

PairSums SumLinear(const GaussianGrid& grid, double cutoff, const Projected& p,
                   const SimilarityFactor::LinearDepthForm& form, double label, bool gradient,
                   Exclusive mode, const Workspace& w, const Prepared& at, double* explained,
                   const double* slope) {
  return (Avx2() ? avx2::SumLinear : baseline::SumLinear)(grid, cutoff, p, form, label, gradient,
                                                          mode, w, at, explained, slope);
}

double ImageSelfOverlap(const GaussianGrid& grid, double cutoff, int a, double* r) {
  return (Avx2() ? avx2::ImageSelfOverlap : baseline::ImageSelfOverlap)(grid, cutoff, a, r);
}

}  // namespace handloop::tracker::internal
