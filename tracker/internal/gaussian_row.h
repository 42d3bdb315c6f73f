// One row of a lattice's overlap table (tracker/internal/similarity_pairs.h): the exps
// of a Gaussian's distances to evenly spaced points, most by a recurrence.
#ifndef HANDLOOP_TRACKER_INTERNAL_GAUSSIAN_ROW_H_
#define HANDLOOP_TRACKER_INTERNAL_GAUSSIAN_ROW_H_

namespace handloop::tracker::internal {

// Entries FillGaussianRow may write past the end of its row.
inline constexpr int kGaussianRowPadding = 32;

// row[k] = exp(-a d_k^2), d_k = centre - (origin + step (first + k)), for k in [0, n)
// with |d_k| <= reach (and up to two entries more either side), 0 elsewhere: entries
// beyond the reach only meet pairs beyond the cutoff, which the loops mask. Entries are
// within about 1e-13 relative of exp (exps clamped at -700 as ExpNonPositive's
// callers clamp). Writes up to kGaussianRowPadding entries past n.
void FillGaussianRow(double centre, double origin, double step, int first, int n, double a,
                     double reach, double* row);

// The builds the function above picks from (simd_target.h).
namespace baseline {
void FillGaussianRow(double, double, double, int, int, double, double, double*);
}
namespace avx2 {
void FillGaussianRow(double, double, double, int, int, double, double, double*);
}

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_GAUSSIAN_ROW_H_
