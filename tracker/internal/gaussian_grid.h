// An index over a frame's image Gaussians for E_sim's pair loops: their centres,
// sigma^2, depths and labels as structure-of-arrays, bucketed into levels by sigma (a
// factor of 2 apart, so a quadtree's quad sizes are one level each and the cutoff's
// reach can use a level's own largest sigma instead of the frame's), and within a
// level by a uniform grid of cells stored row by row. The cells of one row within an x
// range are then one contiguous span of items, so a query for the items near a point
// is a few contiguous loops (ForEachSpan) instead of a scan of a strip of the image.
// A uniform level whose centres lie on a square lattice (a quadtree's quads of one
// size) is marked as such, with each item's lattice column and row: for one query
// point the level's overlap exps then factor into one per lattice column and row.
#ifndef HANDLOOP_TRACKER_INTERNAL_GAUSSIAN_GRID_H_
#define HANDLOOP_TRACKER_INTERNAL_GAUSSIAN_GRID_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include "tracker/depth_gaussians.h"

namespace handloop::tracker::internal {

class GaussianGrid {
 public:
  // Entries readable past the last item (zero sigma^2 and far away), so loops may load
  // whole vectors at the end of a span and mask the extra lanes.
  static constexpr int kPadding = 2;

  struct Level {
    double max_sigma_squared = 0.0;
    bool uniform = true;        // every item has sigma^2 == max_sigma_squared (a quadtree's levels)
    double x0 = 0.0, y0 = 0.0;  // the first cell's corner
    double cell = 1.0;          // cell side, pixels
    double inv_cell = 1.0;      // 1 / cell: queries and binning use the same product
    int cols = 1, rows = 1;
    int begin = 0, end = 0;  // its items
    // First item of each cell, row-major, then `end`: cell c holds
    // [cell_start[c], cell_start[c + 1]).
    std::vector<int> cell_start;
    // Lattice: uniform, and every item's centre is exactly (x0 + step column(i),
    // y0 + step row(i)), integers in [0, lattice_columns) x [0, lattice_rows).
    bool lattice = false;
    double step = 1.0;
    double inv_step = 1.0;  // exact: steps are powers of two
    int lattice_columns = 0, lattice_rows = 0;
  };

  // Items are ordered by level (smallest sigma first), cell, then input order.
  // exponent_cutoff sizes the cells (about half of a level's reach to itself).
  GaussianGrid(const std::vector<ImageGaussian>& gaussians, double exponent_cutoff);

  int size() const { return static_cast<int>(source_.size()); }
  const std::vector<Level>& levels() const { return levels_; }
  // Level of each item (0 = the smallest sigma).
  int level_of(int item) const { return level_of_[item]; }
  const double* x() const { return x_.data(); }
  const double* y() const { return y_.data(); }
  const double* sigma_squared() const { return sigma_squared_.data(); }
  const double* depth() const { return depth_.data(); }
  const double* label() const { return label_.data(); }
  // Lattice position of each item on a lattice level (0 elsewhere and in the padding).
  const int* column() const { return column_.data(); }
  const int* row() const { return row_.data(); }
  // Index of an item in the vector the grid was built from.
  int source(int item) const { return source_[item]; }

  // Calls visit(begin, end) for spans of `level`'s items covering every item whose
  // centre lies within `reach` of (u, v) (the cells a disc of that radius touches, row
  // by row; reach may be infinite), in a fixed order.
  template <typename Visit>
  void ForEachSpan(const Level& level, double u, double v, double reach, Visit&& visit) const {
    // The level's fields in locals: visit's stores could alias them.
    const double x0 = level.x0, y0 = level.y0, cell = level.cell, inv_cell = level.inv_cell;
    const int cols = level.cols, rows = level.rows;
    const double top = (v - reach - y0) * inv_cell;
    const double bottom = (v + reach - y0) * inv_cell;
    double left = (u - reach - x0) * inv_cell;
    double right = (u + reach - x0) * inv_cell;
    if (!(bottom >= 0.0) || !(top < rows) || !(right >= 0.0) || !(left < cols)) return;
    const int row_first = top > 0.0 ? static_cast<int>(top) : 0;
    const int row_last = bottom < rows - 1 ? static_cast<int>(bottom) : rows - 1;
    const double last_col = cols - 1;
    const int* const cell_start = level.cell_start.data();
    // Narrowing each row to the disc pays off only when it spans several cells.
    const bool disc = reach > 2.0 * cell;
    for (int row = row_first; row <= row_last; ++row) {
      if (disc) {
        // The disc's half-width over this row's band of y.
        const double band_top = y0 + row * cell;
        const double dy = std::max({0.0, band_top - v, v - (band_top + cell)});
        const double half = std::sqrt(std::max(0.0, reach * reach - dy * dy));
        left = (u - half - x0) * inv_cell;
        right = (u + half - x0) * inv_cell;
        if (!(right >= 0.0) || !(left < cols)) continue;
      }
      const int col_first = left > 0.0 ? static_cast<int>(left) : 0;
      const int col_last = right < last_col ? static_cast<int>(right) : cols - 1;
      const int* cells = cell_start + row * cols;
      const int begin = cells[col_first], end = cells[col_last + 1];
      if (begin < end) visit(begin, end);
    }
  }

 private:
  // Sets level->lattice and the rest, and the items' columns and rows.
  void FindLattice(Level* level);

  std::vector<Level> levels_;
  std::vector<int> level_of_;
  std::vector<double> x_, y_, sigma_squared_, depth_, label_;
  std::vector<int> column_, row_;
  std::vector<int> source_;
};

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_GAUSSIAN_GRID_H_
