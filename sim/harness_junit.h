// JUnit XML for CI systems: one <testsuite>, one <testcase> per scenario.
//
// A scenario whose verdict is as expected is a passing testcase (an `expect: fail`
// scenario that failed its criteria included). One that is not gets a <failure> whose
// message and text list the failed gating criteria (metric, bound, value, file:line),
// or, for an `expect: fail` scenario that passed, say so. Optional criteria never fail
// a testcase; failed ones are listed in <system-out>. Every text is XML-escaped.
#ifndef HANDLOOP_SIM_HARNESS_JUNIT_H_
#define HANDLOOP_SIM_HARNESS_JUNIT_H_

#include <string>
#include <vector>

#include "sim/harness_evaluation.h"

namespace handloop::sim {

struct JUnitOptions {
  std::string suite_name = "handloop";  // the <testsuite> name
  double wall_s = 0.0;                  // the <testsuite> time
};

// The document: <testsuite name tests failures errors="0" skipped="0" time> with a
// <testcase classname="handloop.scenario" name file time> per result, in the given order.
std::string JUnitXml(const std::vector<ScenarioResult>& results, const JUnitOptions& options = {});

// Text with &, <, >, " and ' replaced by entities, and control characters other than
// tab, newline and carriage return (not allowed in XML 1.0) by '?'.
std::string XmlEscape(const std::string& text);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HARNESS_JUNIT_H_
