// Part labels of the depth's quads (paper section 4.3): each quad of the quadtree gets
// the label with the most votes among its pixels, each pixel voting the decision
// forest's label for it. The detection-guided energy's label similarity factor
// (tracker/similarity_term.h) then matches these against the model Gaussians' labels.
#ifndef HANDLOOP_TRACKER_QUAD_LABELS_H_
#define HANDLOOP_TRACKER_QUAD_LABELS_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "tracker/decision_forest.h"
#include "tracker/depth_gaussians.h"

namespace handloop::tracker {

struct QuadLabelStats {
  std::int64_t pixels_classified = 0;  // forest evaluations (one per valid quad pixel)
  std::int64_t hand_quads = 0;         // quads whose majority is a hand part (1-12)
};

// Sets every gaussians[i].label to the majority vote of the forest's labels of its
// quad's pixels that are valid in `filtered` (the quadtree's input: only those pixels
// made the quad). The forest reads `depth`, the frame as the camera gave it, which is
// what it was trained on. Ties go to the lower label; a quad voting mostly 0 (not
// hand) gets 0, which no model Gaussian carries. depth and filtered: CV_16UC1 of one
// size, the quads inside it (as DepthGaussiansBuilder makes them).
// votes_per_side > 0 samples a quad wider than that on a votes_per_side^2 lattice of
// its pixels (the centre pixel of each cell) instead of voting every pixel: the vote
// of a quad, whose depth range is below epsilon_c, rarely needs them all, and the
// forest is the frame's costliest step (tracker/LATE_FUSION.md). A quad none
// of whose sampled pixels is valid votes with all of its pixels. 0: every pixel.
QuadLabelStats LabelQuads(const DecisionForest& forest, const cv::Mat& depth,
                          const cv::Mat& filtered, std::vector<ImageGaussian>* gaussians,
                          int votes_per_side = 0);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_QUAD_LABELS_H_
