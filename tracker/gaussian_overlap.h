// Closed forms of the overlap integral of two unnormalized isotropic Gaussians
// G(x) = exp(-|x - mu|^2 / (2 sigma^2)) (DESIGN.md, paper equation 4 with unit weights),
// in 2D (image Gaussians) and 3D (model Gaussians), and their derivatives.
#ifndef HANDLOOP_TRACKER_GAUSSIAN_OVERLAP_H_
#define HANDLOOP_TRACKER_GAUSSIAN_OVERLAP_H_

#include <cmath>

namespace handloop::tracker {

// Integral over the plane of G_p G_q for 2D Gaussians whose centres are
// distance_squared apart: 2 pi s_p^2 s_q^2 / (s_p^2 + s_q^2) exp(-d^2 / (2 (s_p^2 + s_q^2))).
inline double Overlap2d(double sigma_p_squared, double sigma_q_squared, double distance_squared) {
  const double sum = sigma_p_squared + sigma_q_squared;
  return 2.0 * M_PI * sigma_p_squared * sigma_q_squared / sum *
         std::exp(-distance_squared / (2.0 * sum));
}

// Integral over space of G_p G_q for 3D Gaussians:
// (2 pi)^(3/2) (s_p^2 s_q^2 / (s_p^2 + s_q^2))^(3/2) exp(-d^2 / (2 (s_p^2 + s_q^2))).
inline double Overlap3d(double sigma_p_squared, double sigma_q_squared, double distance_squared) {
  const double sum = sigma_p_squared + sigma_q_squared;
  const double reduced = sigma_p_squared * sigma_q_squared / sum;
  constexpr double kTwoPiToThreeHalves = 15.749609945653303;  // (2 pi)^1.5
  return kTwoPiToThreeHalves * reduced * std::sqrt(reduced) *
         std::exp(-distance_squared / (2.0 * sum));
}

// d log Overlap2d / d sigma_p^2.
inline double LogOverlap2dBySigmaSquared(double sigma_p_squared, double sigma_q_squared,
                                         double distance_squared) {
  const double sum = sigma_p_squared + sigma_q_squared;
  return 1.0 / sigma_p_squared - 1.0 / sum + distance_squared / (2.0 * sum * sum);
}

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_GAUSSIAN_OVERLAP_H_
