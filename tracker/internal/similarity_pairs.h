// E_sim's pair loops (tracker/similarity_term.h) over a GaussianGrid: for one projected
// model Gaussian the sums over its pairs with the frame's image Gaussians, vectorized
// for a SimilarityFactor::LinearDepthForm and one virtual call per pair otherwise; and
// for one image Gaussian its share of E(C_I, C_I).
//
// The vectorized loops run in passes: PrepareLinear stores the spans of the grid near
// the Gaussian and one overlap exp per candidate, in a loop of its own (inside the
// pair loop the exps would form a latency-bound chain); SumLinear sums the pairs. On
// a lattice level (GaussianGrid::Level::lattice, a quadtree's quads of one size)
// exp(-(du^2 + dv^2) / (2 s)) = ex[column] ey[row] instead: PrepareLinear fills one
// table entry per lattice column and row within reach (by a two-multiply recurrence
// from an exp every few entries), and the pair loop multiplies two entries per pair.
#ifndef HANDLOOP_TRACKER_INTERNAL_SIMILARITY_PAIRS_H_
#define HANDLOOP_TRACKER_INTERNAL_SIMILARITY_PAIRS_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tracker/internal/gaussian_grid.h"
#include "tracker/similarity_term.h"

namespace handloop::tracker::internal {

// A model Gaussian as projected (paper section 3.2).
struct Projected {
  double u, v;         // centre, pixels
  double sp;           // sigma_p^2, pixels^2
  double model_depth;  // d_p = z - k sigma_h
};

// Sums over one model Gaussian's pairs, f the factor and D the overlap:
// value = sum f D, du = sum f D du / s, dv likewise, inv = sum f D / s,
// exponent_inv = sum f D e / s (s = s_p^2 + s_q^2, e the exponent) and
// depth = sum (d f / d d_p) D: the gradient follows from these.
struct PairSums {
  double value = 0.0, du = 0.0, dv = 0.0, inv = 0.0, exponent_inv = 0.0, depth = 0.0;
  std::int64_t pairs = 0;
};

// What the pair loops do with each pair's f D for the exclusivity: nothing (off), add
// it to A_q (kScatter), or weigh it and its derivatives by g'(A_q / T_q) (kWeighted).
enum class Exclusive { kOff, kScatter, kWeighted };

// A run of one level's image Gaussians near a model Gaussian.
struct Span {
  int begin, end, level;
};

// One level's constants for one model Gaussian: 1 / s and the overlap's scale
// 2 pi s_p^2 s_q^2 / s, for the level's largest sigma; with tables, where its column
// and row tables start in Workspace::tables and the lattice column and row of their
// first entries.
struct LevelQuery {
  double inv = 0.0, scale = 0.0;
  bool tables = false;
  std::size_t columns = 0, rows = 0;
  int first_column = 0, first_row = 0;
};

// Where one model Gaussian's spans, exps, tables and level constants lie in a
// Workspace.
struct Prepared {
  std::size_t span_begin = 0, span_end = 0, exp_begin = 0, exp_end = 0, level_begin = 0;
  std::size_t table_begin = 0, table_end = 0;
};

// Per-thread buffers of the pair loops, reused across calls: no allocation per
// evaluation once grown, so Evaluate stays const and thread-safe.
struct Workspace {
  std::vector<Span> spans;
  std::vector<double> exps;  // per lane: minus the exponent, then its exp
  std::vector<LevelQuery> levels;
  std::vector<double> tables;  // lattice levels' exps by column and by row
  // Exclusivity: A_q and then g'(A_q / T_q) per grid item (padded), and where each
  // model Gaussian's data start.
  std::vector<double> explained, slope;
  std::vector<Prepared> prepared;
};

Workspace& ThreadWorkspace();

// Resizes a Workspace vector. Defined in the baseline build only, so that the AVX2
// build of the pair loops emits no copy of std::vector's growth (simd_target.h).
void ResizeWorkspace(std::vector<Span>* v, std::size_t size);
void ResizeWorkspace(std::vector<double>* v, std::size_t size);
void ResizeWorkspace(std::vector<LevelQuery>* v, std::size_t size);

// Spans, per-level constants, exps and (with `tables`, on lattice levels) tables of
// Gaussian p, stored in w from the offsets in *at (which gets their ends): only levels
// below level_end, and in the last of them only items from first_item on.
void PrepareLinear(const GaussianGrid& grid, double cutoff, const Projected& p, bool tables,
                   Workspace* w, Prepared* at, std::size_t level_end = SIZE_MAX,
                   int first_item = 0);

// The sums over what PrepareLinear stored at `at`, for factor `form` and model label
// `label`. explained and slope are per grid item (kScatter, kWeighted).
PairSums SumLinear(const GaussianGrid& grid, double cutoff, const Projected& p,
                   const SimilarityFactor::LinearDepthForm& form, double label, bool gradient,
                   Exclusive mode, const Workspace& w, const Prepared& at, double* explained,
                   const double* slope);

// The same for any factor: one virtual call per pair within its depth support.
// explained, when not null, gets each pair's f D added at its item; slope, when not
// null, weighs each pair by its item's entry.
PairSums GenericFactorPairs(const GaussianGrid& grid, double cutoff, const Projected& p,
                            const SimilarityFactor& factor, const PosedGaussian& model,
                            const std::vector<ImageGaussian>& image, bool gradient,
                            double* explained, const double* slope);

// E(C_I, C_I) of item `a` with itself and with every earlier item (times 2: both
// orders): every item of the levels below its own (smaller sigmas) and the later items
// of its own level. So each pair is summed once, by the item of the coarser level,
// whose query of a finer level takes fewer, longer spans than the reverse. r, when not null, gets
// each pair's D_ab added to r[a] and r[b] and D_aa to r[a]: over every a, r[a] = R_a = sum_b D_ab.
double ImageSelfOverlap(const GaussianGrid& grid, double cutoff, int a, double* r);

// The builds the functions above pick from (simd_target.h); GenericFactorPairs, not
// vectorized, has one.
#define HANDLOOP_PAIR_LOOPS_OF_ONE_BUILD                                                         \
  void PrepareLinear(const GaussianGrid&, double, const Projected&, bool, Workspace*, Prepared*, \
                     std::size_t, int);                                                          \
  PairSums SumLinear(const GaussianGrid&, double, const Projected&,                              \
                     const SimilarityFactor::LinearDepthForm&, double, bool, Exclusive,          \
                     const Workspace&, const Prepared&, double*, const double*);                 \
  double ImageSelfOverlap(const GaussianGrid&, double, int, double*);
namespace baseline {
HANDLOOP_PAIR_LOOPS_OF_ONE_BUILD
}
namespace avx2 {
HANDLOOP_PAIR_LOOPS_OF_ONE_BUILD
}
#undef HANDLOOP_PAIR_LOOPS_OF_ONE_BUILD

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_SIMILARITY_PAIRS_H_
