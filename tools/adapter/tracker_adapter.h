// Plugs the real tracker (tracker/tracker.h) into the harness's interface
// (sim/tracker_interface.h). The only place sim/ and tracker/ meet, besides tests.
#ifndef HANDLOOP_TOOLS_ADAPTER_TRACKER_ADAPTER_H_
#define HANDLOOP_TOOLS_ADAPTER_TRACKER_ADAPTER_H_

#include <memory>
#include <string>

#include "sim/tracker_interface.h"
#include "tracker/tracker.h"

namespace handloop::adapter {

// The same conventions on both sides (DESIGN.md): only the types differ.
tracker::CameraIntrinsics TrackerIntrinsics(const sim::CameraIntrinsics& intrinsics);

// The tracker's configuration for a request: request.threads, then the scenario's
// keys (refused as "FILE:LINE: tracker.KEY: problem"), then the command line's
// ("--tracker KEY=VALUE: problem"), then the whole config validated (naming the
// scenario file). Throws sim::InputError.
tracker::TrackerConfig TrackerConfigForRequest(const sim::TrackerRequest& request);

// The default forest's model file: $HANDLOOP_FOREST when set, else the one the build
// trains (ci/forest.sh: BUILD/models/default.forest), else the installed one. Returns
// the first candidate that exists, or the build's path when none does (so the
// message names where it was expected).
std::string DefaultForestPath();

class TrackerAdapter : public sim::TrackerUnderTest {
 public:
  // forest: for late fusion (may be null for depth-only; see tracker::Tracker).
  TrackerAdapter(const sim::CameraIntrinsics& intrinsics, const tracker::TrackerConfig& config,
                 std::shared_ptr<const tracker::DecisionForest> forest = nullptr);

  sim::TrackerOutput Track(const cv::Mat& depth, double timestamp_s) override;
  std::vector<std::string> StageNames() const override;
  std::vector<std::string> CounterNames() const override;
  std::string Description() const override;

 private:
  tracker::Tracker tracker_;
  std::string description_;
};

// The factory the handloop program runs scenarios with. Late fusion without a forest
// key uses DefaultForestPath(); each forest file is loaded once per factory and shared
// by the trackers it makes (they only read it).
sim::TrackerFactory RealTrackerFactory();

}  // namespace handloop::adapter

#endif  // HANDLOOP_TOOLS_ADAPTER_TRACKER_ADAPTER_H_
