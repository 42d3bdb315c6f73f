#include "sim/harness_evaluation.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "sim/input_error.h"
#include "sim/scenario_rig.h"

namespace handloop::sim {
namespace {

// The known names, with every object's entries folded into NAME.*, for a message.
std::string KnownNamesText(const std::vector<std::string>& names) {
  std::vector<std::string> shown;
  for (const std::string& name : names) {
    const size_t dot = name.find('.');
    const std::string entry = dot == std::string::npos ? name : name.substr(0, dot) + ".*";
    if (std::find(shown.begin(), shown.end(), entry) == shown.end()) shown.push_back(entry);
  }
  std::string text;
  for (const std::string& entry : shown) text += (text.empty() ? "" : ", ") + entry;
  return text;
}

}  // namespace

void CheckCriteria(const Scenario& scenario, const std::vector<std::string>& stage_names,
                   const std::vector<std::string>& counter_names) {
  const std::vector<std::string> names = MetricNames(stage_names, counter_names);
  for (const Criterion& criterion : scenario.criteria) {
    if (std::binary_search(names.begin(), names.end(), criterion.metric)) continue;
    std::string problem = "unknown metric";
    if (criterion.metric == "output_hash") problem = "not a number";
    throw InputError(criterion.where.Text() + ": criteria metric '" + criterion.metric +
                     "': " + problem + " (metrics: " + KnownNamesText(names) + ")");
  }
}

std::vector<CriterionResult> EvaluateCriteria(const Scenario& scenario,
                                              const ScenarioMetrics& metrics, ClockMode clock) {
  std::vector<CriterionResult> results;
  for (const Criterion& criterion : scenario.criteria) {
    CriterionResult result;
    result.metric = criterion.metric;
    result.min = criterion.min;
    result.max = criterion.max;
    result.where = criterion.where;
    // Unset: wall-clock metrics are optional, others gate. A realtime run never gates.
    result.optional = criterion.optional.value_or(IsWallClockMetric(criterion.metric)) ||
                      clock == ClockMode::kRealtime;
    const auto found = metrics.values.find(criterion.metric);
    result.value = found == metrics.values.end() ? std::nan("") : found->second;
    result.passed = std::isfinite(result.value) &&
                    (!criterion.min || result.value >= *criterion.min) &&
                    (!criterion.max || result.value <= *criterion.max);
    results.push_back(result);
  }
  return results;
}

ScenarioResult EvaluateScenario(const Scenario& scenario, const HandRig* rig,
                                const TrackerFactory& factory, const HarnessOptions& options) {
  std::unique_ptr<TrackerUnderTest> tracker = MakeScenarioTracker(scenario, factory, options);
  CheckCriteria(scenario, tracker->StageNames(), tracker->CounterNames());
  ScenarioResult result;
  result.name = scenario.name;
  result.file = scenario.source.file;
  result.expect_pass = scenario.expect_pass;
  result.clock = options.clock;
  std::optional<HandRig> built;
  if (rig == nullptr) rig = &built.emplace(BuildScenarioRig(scenario.hand));
  result.run = RunScenario(scenario, *rig, tracker.get(), options);
  result.metrics = ComputeMetrics(result.run, scenario.fps);
  result.criteria = EvaluateCriteria(scenario, result.metrics, options.clock);
  result.passed = std::all_of(result.criteria.begin(), result.criteria.end(),
                              [](const CriterionResult& c) { return c.passed || c.optional; });
  result.as_expected = result.passed == scenario.expect_pass;
  return result;
}

}  // namespace handloop::sim
