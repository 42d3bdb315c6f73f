#include "tracker/hand_blob.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace handloop::tracker {
namespace {

struct Moments {
  int pixels = 0;
  double sum_depth = 0.0;
  Eigen::Vector3d sum_point = Eigen::Vector3d::Zero();
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;  // image coordinates
};

}  // namespace

std::optional<HandBlob> FindNearestBlob(const cv::Mat& filtered, const CameraIntrinsics& intrinsics,
                                        int min_pixels, double max_step_mm) {
  if (filtered.type() != CV_16UC1) {
    throw std::invalid_argument("FindNearestBlob: depth must be CV_16UC1");
  }
  const int width = filtered.cols, height = filtered.rows;
  std::vector<int> blob_of(static_cast<size_t>(width) * height, -1);
  std::vector<int> stack;
  std::optional<HandBlob> best;
  int blobs = 0;
  for (int start = 0; start < width * height; ++start) {
    if (blob_of[start] >= 0 || filtered.at<std::uint16_t>(start / width, start % width) == 0) {
      continue;
    }
    // Flood fill, depth first: a fixed visiting order, so fixed sums.
    Moments m;
    blob_of[start] = blobs;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int index = stack.back();
      stack.pop_back();
      const int x = index % width, y = index / width;
      const double z = filtered.at<std::uint16_t>(y, x);
      ++m.pixels;
      m.sum_depth += z;
      m.sum_point += Eigen::Vector3d((x - intrinsics.cx) * z / intrinsics.fx,
                                     (y - intrinsics.cy) * z / intrinsics.fy, z);
      m.sx += x;
      m.sy += y;
      m.sxx += double(x) * x;
      m.sxy += double(x) * y;
      m.syy += double(y) * y;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const int neighbour = ny * width + nx;
          if (blob_of[neighbour] >= 0) continue;
          const double nz = filtered.at<std::uint16_t>(ny, nx);
          if (nz == 0 || std::abs(nz - z) > max_step_mm) continue;
          blob_of[neighbour] = blobs;
          stack.push_back(neighbour);
        }
      }
    }
    ++blobs;
    if (m.pixels < min_pixels) continue;
    const double mean_depth = m.sum_depth / m.pixels;
    if (best && !(mean_depth < best->mean_depth_mm)) continue;
    HandBlob blob;
    blob.pixels = m.pixels;
    blob.mean_depth_mm = mean_depth;
    blob.centroid = m.sum_point / m.pixels;
    blob.image_centre = Eigen::Vector2d(m.sx, m.sy) / m.pixels;
    Eigen::Matrix2d covariance;
    const double cx = blob.image_centre.x(), cy = blob.image_centre.y();
    covariance << m.sxx / m.pixels - cx * cx, m.sxy / m.pixels - cx * cy,
        m.sxy / m.pixels - cx * cy, m.syy / m.pixels - cy * cy;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
    const Eigen::Vector2d axis = solver.eigenvectors().col(1);  // largest eigenvalue
    blob.image_angle = std::atan2(axis.y(), axis.x());
    const double small = std::max(solver.eigenvalues()(0), 1e-9);
    blob.elongation = std::sqrt(std::max(solver.eigenvalues()(1), small) / small);
    best = blob;
  }
  return best;
}

}  // namespace handloop::tracker
