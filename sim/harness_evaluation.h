// A scenario's verdict: its criteria evaluated on its metrics (sim/harness_metrics.h).
//
// A criterion {metric, min, max, optional} passes when the metric's value is a number
// within [min, max]; NaN (a statistic without samples) fails. A criterion is optional
// (reported, never failing) as its `optional` says; unset, criteria on wall-clock
// metrics (IsWallClockMetric: tracker_ms_*, stage_ms_*, latency_ms_*,
// frames_dropped_busy) are optional, since shared machines are noisy, and all others
// gate; an explicit `optional: false` makes a wall-clock criterion gate. Every
// criterion of a realtime run is optional. A scenario has `passed` when every
// non-optional criterion passes, and is `as_expected` when that matches its `expect`
// (an `expect: fail` scenario is as expected when it does not pass).
#ifndef HANDLOOP_SIM_HARNESS_EVALUATION_H_
#define HANDLOOP_SIM_HARNESS_EVALUATION_H_

#include <optional>
#include <string>
#include <vector>

#include "sim/harness.h"
#include "sim/harness_metrics.h"
#include "sim/scenario.h"

namespace handloop::sim {

struct CriterionResult {
  std::string metric;
  std::optional<double> min;
  std::optional<double> max;
  double value = 0.0;
  bool passed = false;
  bool optional = false;  // as evaluated (EvaluateCriteria)
  SourceLocation where;
};

struct ScenarioResult {
  std::string name;
  std::string file;
  bool expect_pass = true;
  bool passed = false;
  bool as_expected = false;
  ClockMode clock = ClockMode::kDeterministic;
  ScenarioMetrics metrics;
  std::vector<CriterionResult> criteria;
  ScenarioRun run;
};

// Refuses (InputError "file:line: criteria metric 'x': ...") a criterion whose metric
// is not one MetricNames gives for these stage and counter names.
void CheckCriteria(const Scenario& scenario, const std::vector<std::string>& stage_names,
                   const std::vector<std::string>& counter_names);

std::vector<CriterionResult> EvaluateCriteria(const Scenario& scenario,
                                              const ScenarioMetrics& metrics, ClockMode clock);

// Checks the tracker overrides and the criteria, then runs the closed loop, scores it
// and gives the verdict. rig: the scenario's hand, or null to build it after the
// checks (sim/scenario_rig.h). Throws InputError for bad input before any frame is
// simulated.
ScenarioResult EvaluateScenario(const Scenario& scenario, const HandRig* rig,
                                const TrackerFactory& factory, const HarnessOptions& options);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HARNESS_EVALUATION_H_
