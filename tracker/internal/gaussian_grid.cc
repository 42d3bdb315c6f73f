#include "tracker/internal/gaussian_grid.h"

#include <climits>
#include <cstdint>

namespace handloop::tracker::internal {
namespace {

// Cells smaller than this cost more in spans than they save in items: E_sim's reach is
// 17-60 px for the default model at 400 mm.
constexpr double kMinCell = 8.0;
constexpr int kMaxCellsPerSide = 256;
// Lattices wider than this get no tables (and their indices stay small).
constexpr double kMaxLatticeExtent = 1 << 20;

// floor(log4 sigma^2): one level per factor 2 in sigma.
int LevelKey(double sigma_squared) {
  if (!(sigma_squared > 0.0)) return INT_MIN;
  const int exponent = std::ilogb(sigma_squared);
  return exponent >= 0 ? exponent / 2 : -((1 - exponent) / 2);
}

int CellIndex(double coordinate, double origin, double inv_cell, int cells) {
  const double index = (coordinate - origin) * inv_cell;
  return index < cells - 1 ? static_cast<int>(index) : cells - 1;
}

}  // namespace

GaussianGrid::GaussianGrid(const std::vector<ImageGaussian>& gaussians, double exponent_cutoff) {
  const int n = static_cast<int>(gaussians.size());
  std::vector<int> keys(n);
  for (int i = 0; i < n; ++i) keys[i] = LevelKey(gaussians[i].sigma * gaussians[i].sigma);
  // The distinct keys, sorted: few (one per quad size), so by insertion.
  std::vector<int> distinct;
  for (const int key : keys) {
    const auto at = std::lower_bound(distinct.begin(), distinct.end(), key);
    if (at == distinct.end() || *at != key) distinct.insert(at, key);
  }
  levels_.resize(distinct.size());
  std::vector<int> level_of_input(n);
  std::vector<double> x_max(distinct.size(), -HUGE_VAL), y_max(distinct.size(), -HUGE_VAL);
  std::vector<double> min_sigma_squared(distinct.size(), HUGE_VAL);
  for (Level& level : levels_) level.x0 = level.y0 = HUGE_VAL;
  for (int i = 0; i < n; ++i) {
    const int l = static_cast<int>(std::lower_bound(distinct.begin(), distinct.end(), keys[i]) -
                                   distinct.begin());
    level_of_input[i] = l;
    const ImageGaussian& g = gaussians[i];
    Level& level = levels_[l];
    level.max_sigma_squared = std::max(level.max_sigma_squared, g.sigma * g.sigma);
    min_sigma_squared[l] = std::min(min_sigma_squared[l], g.sigma * g.sigma);
    level.x0 = std::min(level.x0, g.center.x());
    level.y0 = std::min(level.y0, g.center.y());
    x_max[l] = std::max(x_max[l], g.center.x());
    y_max[l] = std::max(y_max[l], g.center.y());
  }

  // Cells of about half a level's reach to itself, finite even for an infinite cutoff.
  int total_cells = 0;
  std::vector<int> first_cell(levels_.size());
  for (size_t l = 0; l < levels_.size(); ++l) {
    Level& level = levels_[l];
    level.uniform = min_sigma_squared[l] == level.max_sigma_squared;
    const double extent = std::max(x_max[l] - level.x0, y_max[l] - level.y0);
    const double self_reach = std::sqrt(4.0 * level.max_sigma_squared * exponent_cutoff);
    level.cell = std::min(std::max(kMinCell, 0.5 * self_reach), extent + 1.0);
    level.cell = std::max(level.cell, extent / (kMaxCellsPerSide - 1));
    level.inv_cell = 1.0 / level.cell;
    level.cols = static_cast<int>((x_max[l] - level.x0) * level.inv_cell) + 1;
    level.rows = static_cast<int>((y_max[l] - level.y0) * level.inv_cell) + 1;
    first_cell[l] = total_cells;
    total_cells += level.cols * level.rows;
  }

  // Counting sort by (level, cell), stable in the input order.
  std::vector<int> cell_of_input(n);
  std::vector<int> start(total_cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Level& level = levels_[level_of_input[i]];
    const int col = CellIndex(gaussians[i].center.x(), level.x0, level.inv_cell, level.cols);
    const int row = CellIndex(gaussians[i].center.y(), level.y0, level.inv_cell, level.rows);
    cell_of_input[i] = first_cell[level_of_input[i]] + row * level.cols + col;
    ++start[cell_of_input[i] + 1];
  }
  for (int c = 0; c < total_cells; ++c) start[c + 1] += start[c];
  for (size_t l = 0; l < levels_.size(); ++l) {
    Level& level = levels_[l];
    const int cells = level.cols * level.rows;
    level.cell_start.assign(start.begin() + first_cell[l],
                            start.begin() + first_cell[l] + cells + 1);
    level.begin = level.cell_start.front();
    level.end = level.cell_start.back();
  }

  // Padding: far from nothing in particular, unit sigma^2, masked by the loops anyway.
  x_.assign(n + kPadding, 0.0);
  y_.assign(n + kPadding, 0.0);
  sigma_squared_.assign(n + kPadding, 1.0);
  depth_.assign(n + kPadding, 0.0);
  label_.assign(n + kPadding, 0.0);
  source_.resize(n);
  level_of_.resize(n);
  std::vector<int> next(start.begin(), start.end() - 1);
  for (int i = 0; i < n; ++i) {
    const int item = next[cell_of_input[i]]++;
    const ImageGaussian& g = gaussians[i];
    x_[item] = g.center.x();
    y_[item] = g.center.y();
    sigma_squared_[item] = g.sigma * g.sigma;
    depth_[item] = g.depth;
    label_[item] = g.label;
    source_[item] = i;
    level_of_[item] = level_of_input[i];
  }
  column_.assign(n + kPadding, 0);
  row_.assign(n + kPadding, 0);
  for (Level& level : levels_) FindLattice(&level);
}

void GaussianGrid::FindLattice(Level* level) {
  level->lattice = false;
  if (!level->uniform || level->begin == level->end) return;
  // The step: the largest power of two dividing every integer offset from the corner.
  std::int64_t bits = 0;
  for (int i = level->begin; i < level->end; ++i) {
    const double dx = x_[i] - level->x0, dy = y_[i] - level->y0;
    if (!(dx <= kMaxLatticeExtent && dy <= kMaxLatticeExtent) || dx != std::floor(dx) ||
        dy != std::floor(dy)) {
      return;
    }
    bits |= static_cast<std::int64_t>(dx) | static_cast<std::int64_t>(dy);
  }
  const std::int64_t step = bits == 0 ? 1 : (bits & -bits);
  int columns = 0, rows = 0;
  for (int i = level->begin; i < level->end; ++i) {
    const auto column = static_cast<int>(static_cast<std::int64_t>(x_[i] - level->x0) / step);
    const auto row = static_cast<int>(static_cast<std::int64_t>(y_[i] - level->y0) / step);
    // The loops take x0 + step column for the centre: it must be the same double.
    if (level->x0 + static_cast<double>(step) * column != x_[i] ||
        level->y0 + static_cast<double>(step) * row != y_[i]) {
      std::fill(column_.begin() + level->begin, column_.begin() + level->end, 0);
      std::fill(row_.begin() + level->begin, row_.begin() + level->end, 0);
      return;
    }
    column_[i] = column;
    row_[i] = row;
    columns = std::max(columns, column + 1);
    rows = std::max(rows, row + 1);
  }
  level->lattice = true;
  level->step = static_cast<double>(step);
  level->inv_step = 1.0 / level->step;
  level->lattice_columns = columns;
  level->lattice_rows = rows;
}

}  // namespace handloop::tracker::internal
