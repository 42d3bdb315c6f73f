// E_smo, the smoothness penalty (paper equation 9): the squared second difference of
// the pose over the last three frames, sum_j (0.5 (theta_j^{t-2} + theta_j^t) -
// theta_j^{t-1})^2. The paper sums millimetres and radians alike; here translations
// are divided by mm_per_radian first, so 50 mm of wrist motion weighs like one radian
// of a joint (about what one radian moves a fingertip).
#ifndef HANDLOOP_TRACKER_SMOOTHNESS_TERM_H_
#define HANDLOOP_TRACKER_SMOOTHNESS_TERM_H_

#include "tracker/energy_term.h"

namespace handloop::tracker {

class SmoothnessTerm : public EnergyTerm {
 public:
  explicit SmoothnessTerm(double mm_per_radian = 50.0);

  // The poses of the two previous frames (t-1 and t-2). Without history the term is 0.
  void SetHistory(const Pose& previous, const Pose& before_previous);
  void ClearHistory() { has_history_ = false; }
  bool has_history() const { return has_history_; }

  double Evaluate(const EnergyState& state, PoseGradient* gradient,
                  EnergyCounters* counters) const override;

 private:
  double mm_per_radian_;
  bool has_history_ = false;
  Pose previous_ = Pose::Zero();
  Pose before_previous_ = Pose::Zero();
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_SMOOTHNESS_TERM_H_
