// Plugs the real tracker (tracker/tracker.h) into the harness's interface
// (sim/tracker_interface.h). The only place sim/ and tracker/ meet, besides tests.
#ifndef HANDLOOP_TOOLS_ADAPTER_TRACKER_ADAPTER_H_
#define HANDLOOP_TOOLS_ADAPTER_TRACKER_ADAPTER_H_

#include <memory>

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

class TrackerAdapter : public sim::TrackerUnderTest {
 public:
  TrackerAdapter(const sim::CameraIntrinsics& intrinsics, const tracker::TrackerConfig& config);

  sim::TrackerOutput Track(const cv::Mat& depth, double timestamp_s) override;
  std::vector<std::string> StageNames() const override;
  std::vector<std::string> CounterNames() const override;
  std::string Description() const override;

 private:
  tracker::Tracker tracker_;
  std::string description_;
};

// The factory the handloop program runs scenarios with.
sim::TrackerFactory RealTrackerFactory();

}  // namespace handloop::adapter

#endif  // HANDLOOP_TOOLS_ADAPTER_TRACKER_ADAPTER_H_
