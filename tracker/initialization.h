// Starting the tracker with no prior, from depth alone (first frame and recovery):
// an open hand placed on the nearest blob (tracker/hand_blob.h), tried in a small set
// of global orientations, each optimized briefly; the best is then optimized further.
#ifndef HANDLOOP_TRACKER_INITIALIZATION_H_
#define HANDLOOP_TRACKER_INITIALIZATION_H_

#include <vector>

#include "tracker/camera.h"
#include "tracker/energy.h"
#include "tracker/hand_blob.h"
#include "tracker/optimizer.h"
#include "tracker/tracker_config.h"

namespace handloop::tracker {

// The trial start poses: the open hand (every joint angle 0) and the half-curled one
// (finger flexions 0.6 rad), each with its wrist-to-middle-knuckle axis turned onto
// the blob's principal axis, both ways along it, and 30 degrees either side, each
// with the palm toward and away from the camera (24 poses);
// translated so the model's Gaussian centres have their mean one mean sigma behind
// the blob's centroid (the blob is the surface, the centres lie inside).
std::vector<Pose> InitialPoses(const HandModel& model, const HandBlob& blob);

struct InitializationResult {
  Pose pose = Pose::Zero();
  double energy = 0.0;
  int trials = 0;       // optimizations of a start pose, on either energy
  int iterations = 0;   // gradient evaluations, all trials together
  bool guided = false;  // the winning trial ran on the detection-guided energy
};

// Optimizes every trial for config.iterations, then the best (highest energy, the
// first on ties) for config.final_iterations more. The energy's image must be set;
// its smoothness history is cleared (there is no motion to be smooth with).
// guided, when not null, is the detection-guided energy on the same frame (labelled
// quads): every trial is then also optimized on it and its result scored by `energy`,
// so labels can pick the orientation the depth alone cannot tell (palm toward or away,
// which end is the wrist); the final stage stays on `energy`. Its history is cleared too.
InitializationResult InitializeFromBlob(Energy& energy, Energy* guided, const HandBlob& blob,
                                        const InitializationConfig& config,
                                        const OptimizerConfig& optimizer);
inline InitializationResult InitializeFromBlob(Energy& energy, const HandBlob& blob,
                                               const InitializationConfig& config,
                                               const OptimizerConfig& optimizer) {
  return InitializeFromBlob(energy, nullptr, blob, config, optimizer);
}

// R = Rz Ry Rx as the pose's three global rotation DOFs (tracker/pose.h).
Eigen::Vector3d EulerXyzFromRotation(const Eigen::Matrix3d& rotation);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_INITIALIZATION_H_
