// DIR/index.html: the harness's report for a person, self-contained (inline CSS and
// SVG, PNG snapshots as data URIs; no network, no scripts).
//
// At the top a summary table (verdict, fingertip error, % of frames below 15/20/25/30
// mm, frames lost, tracker time, output hash) with each scenario's failed criteria
// linked to its section. Per scenario: its criteria, the fingertip error over time
// (the paper's figure 6: lost frames shaded, criteria bounds drawn), the error CDF,
// a tracker-time histogram, and snapshots of the 3 worst frames by fingertip error (at
// least 1/6 s apart, so one error peak does not take all three):
// the sensor's depth colour-mapped, the ground-truth skeleton green and the tracked
// one red. The snapshots are re-simulated (a frame is a pure function of the
// scenario, its seed and the frame index), so a run keeps no images.
//
// The page is a pure function of its inputs: the same results give the same bytes
// (its only wall-clock figures are the run's own timings).
#ifndef HANDLOOP_SIM_HARNESS_HTML_H_
#define HANDLOOP_SIM_HARNESS_HTML_H_

#include <filesystem>
#include <string>
#include <vector>

#include "sim/harness_evaluation.h"
#include "sim/harness_report.h"
#include "sim/recording.h"

namespace handloop::sim {

struct HtmlScenario {
  const ScenarioResult* result = nullptr;  // required
  // The scenario and its hand, to re-simulate the snapshot frames; without both the
  // section has no snapshots (and no description without the scenario).
  const Scenario* scenario = nullptr;
  const HandRig* rig = nullptr;
  // Or a recorded sequence (handloop track, sim/recording.h): snapshots from its depth
  // files, of the worst scored frames, or of frames spread over it without annotations.
  const Recording* recording = nullptr;
};

// Snapshots per scenario.
inline constexpr int kHtmlSnapshots = 3;

// The page's text.
std::string HtmlReport(const std::vector<HtmlScenario>& scenarios, const ReportContext& context);

// Writes HtmlReport to dir/index.html (dir is created if missing; the file is written
// beside and renamed into place). Throws InputError if it cannot be written.
void WriteHtmlReport(const std::vector<HtmlScenario>& scenarios, const ReportContext& context,
                     const std::filesystem::path& dir);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HARNESS_HTML_H_
