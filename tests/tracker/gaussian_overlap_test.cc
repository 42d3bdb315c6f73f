#include "tracker/gaussian_overlap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace handloop::tracker {
namespace {

double Gaussian(double distance_squared, double sigma) {
  return std::exp(-distance_squared / (2.0 * sigma * sigma));
}

TEST(GaussianOverlapTest, TwoDimensionalClosedFormMatchesNumericIntegration) {
  const double sp = 3.0, sq = 5.0, ax = 0.0, ay = 0.0, bx = 4.0, by = -2.5;
  // Midpoint rule on a grid out to 8 sigma: its error is far below the tolerance.
  const double step = 0.05;
  double integral = 0.0;
  for (double x = -45.0; x < 45.0; x += step) {
    for (double y = -45.0; y < 45.0; y += step) {
      const double cx = x + step / 2, cy = y + step / 2;
      integral += Gaussian((cx - ax) * (cx - ax) + (cy - ay) * (cy - ay), sp) *
                  Gaussian((cx - bx) * (cx - bx) + (cy - by) * (cy - by), sq) * step * step;
    }
  }
  const double distance_squared = (ax - bx) * (ax - bx) + (ay - by) * (ay - by);
  EXPECT_NEAR(Overlap2d(sp * sp, sq * sq, distance_squared) / integral, 1.0, 1e-6);
}

TEST(GaussianOverlapTest, ThreeDimensionalClosedFormMatchesNumericIntegration) {
  const double sp = 4.0, sq = 6.0;
  const double b[3] = {3.0, -2.0, 5.0};
  const double step = 0.25;
  double integral = 0.0;
  for (double x = -40.0; x < 40.0; x += step) {
    for (double y = -40.0; y < 40.0; y += step) {
      for (double z = -40.0; z < 40.0; z += step) {
        const double cx = x + step / 2, cy = y + step / 2, cz = z + step / 2;
        const double da = cx * cx + cy * cy + cz * cz;
        const double db =
            (cx - b[0]) * (cx - b[0]) + (cy - b[1]) * (cy - b[1]) + (cz - b[2]) * (cz - b[2]);
        integral += Gaussian(da, sp) * Gaussian(db, sq) * step * step * step;
      }
    }
  }
  EXPECT_NEAR(Overlap3d(sp * sp, sq * sq, b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) / integral, 1.0,
              1e-6);
}

TEST(GaussianOverlapTest, LogDerivativeMatchesFiniteDifferences) {
  const double sq = 7.0, d2 = 30.0;
  for (double sp : {1.0, 4.0, 20.0}) {
    const double h = 1e-6 * sp;
    const double numeric =
        (std::log(Overlap2d(sp + h, sq, d2)) - std::log(Overlap2d(sp - h, sq, d2))) / (2 * h);
    EXPECT_NEAR(LogOverlap2dBySigmaSquared(sp, sq, d2), numeric, 1e-7);
  }
}

}  // namespace
}  // namespace handloop::tracker
