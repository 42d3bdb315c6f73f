#include "tracker/abduction_flexion_term.h"

#include <cmath>

namespace handloop::tracker {

double AbductionFlexionTerm::Evaluate(const EnergyState& state, PoseGradient* gradient,
                                      EnergyCounters* /*counters*/) const {
  const Pose& pose = *state.pose;
  double sum = 0.0;
  for (const auto& [flex, abd] :
       {std::pair{kIndexMcpFlex, kIndexMcpAbd}, std::pair{kMiddleMcpFlex, kMiddleMcpAbd},
        std::pair{kRingMcpFlex, kRingMcpAbd}, std::pair{kPinkyMcpFlex, kPinkyMcpAbd}}) {
    const double f = pose[flex];
    const double a = pose[abd];
    // s(f) and ds/df; C1 at 0 and pi/2 (sin^2 has zero slope at both).
    double s = 0.0, ds = 0.0;
    if (f >= M_PI / 2.0) {
      s = 1.0;
    } else if (f > 0.0) {
      s = std::sin(f) * std::sin(f);
      ds = std::sin(2.0 * f);
    }
    const double limit0 = GetDofInfo(abd).upper;  // symmetric table limit (30 degrees)
    const double limit = limit0 * (1.0 - reduction_ * s);
    const double excess = std::abs(a) - limit;
    if (excess <= 0.0) continue;
    sum += excess * excess;
    if (gradient) {
      (*gradient)[abd] += 2.0 * excess * (a < 0.0 ? -1.0 : 1.0);
      (*gradient)[flex] += 2.0 * excess * limit0 * reduction_ * ds;
    }
  }
  return sum;
}

}  // namespace handloop::tracker
