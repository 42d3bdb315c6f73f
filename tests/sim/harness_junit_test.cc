// JUnit XML: a testcase per scenario, failures only for unexpected verdicts, escaping.
#include "sim/harness_junit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace handloop::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

CriterionResult Criterion(const std::string& metric, double max, double value, bool optional) {
  CriterionResult criterion;
  criterion.metric = metric;
  criterion.max = max;
  criterion.value = value;
  criterion.passed = value <= max;
  criterion.optional = optional;
  criterion.where = {"scenarios/x.yaml", 12};
  return criterion;
}

ScenarioResult Result(const std::string& name, bool expect_pass,
                      std::vector<CriterionResult> criteria) {
  ScenarioResult result;
  result.name = name;
  result.file = "scenarios/" + name + ".yaml";
  result.expect_pass = expect_pass;
  result.criteria = std::move(criteria);
  result.passed = true;
  for (const CriterionResult& c : result.criteria) result.passed &= c.passed || c.optional;
  result.as_expected = result.passed == expect_pass;
  result.metrics.values["tip_error_mm_mean"] = 7.5;
  result.metrics.output_hash = "fnv1a64:0123456789abcdef";
  result.run.wall_s = 1.25;
  return result;
}

size_t Count(const std::string& text, const std::string& part) {
  size_t count = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++count;
  }
  return count;
}

TEST(HarnessJUnitTest, OneTestcasePerScenarioAndFailuresOnlyWhenUnexpected) {
  const std::vector<ScenarioResult> results = {
      Result("good", true, {Criterion("tip_error_mm_mean", 10, 7.5, false)}),
      Result("bad", true,
             {Criterion("tip_error_mm_mean", 5, 7.5, false), Criterion("frames_lost", 0, 3, false),
              Criterion("tracker_ms_p95", 1, 9, true)}),
      Result("must_fail", false, {Criterion("tip_error_mm_mean", 0.001, 7.5, false)}),
      Result("fails_to_fail", false, {Criterion("tip_error_mm_mean", 10, 7.5, false)}),
  };
  JUnitOptions options;
  options.wall_s = 12.5;
  const std::string xml = JUnitXml(results, options);
  EXPECT_THAT(xml, HasSubstr("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite "));
  EXPECT_THAT(xml, HasSubstr("<testsuite name=\"handloop\" tests=\"4\" failures=\"2\" errors=\"0\" "
                             "skipped=\"0\" time=\"12.500\">"));
  EXPECT_EQ(Count(xml, "<testsuite "), 1u);
  EXPECT_EQ(Count(xml, "<testcase "), 4u);
  EXPECT_EQ(Count(xml, "</testcase>"), 4u);
  EXPECT_THAT(xml, HasSubstr("<testcase classname=\"handloop.scenario\" name=\"good\" "
                             "file=\"scenarios/good.yaml\" time=\"1.250\">"));
  // Exactly two failures: bad (two gating criteria, not the optional one) and
  // fails_to_fail; must_fail failed as expected.
  EXPECT_EQ(Count(xml, "<failure "), 2u);
  const size_t bad = xml.find("name=\"bad\"");
  const size_t bad_end = xml.find("</testcase>", bad);
  const std::string bad_case = xml.substr(bad, bad_end - bad);
  EXPECT_THAT(bad_case, HasSubstr("message=\"2 criteria failed: tip_error_mm_mean: value 7.5, "
                                  "bound &lt;= 5 (scenarios/x.yaml:12); frames_lost"));
  EXPECT_THAT(bad_case, HasSubstr("frames_lost: value 3, bound &lt;= 0 (scenarios/x.yaml:12)\n"));
  EXPECT_THAT(bad_case, HasSubstr("optional criterion failed: tracker_ms_p95"));
  EXPECT_THAT(bad_case.substr(0, bad_case.find("<system-out>")), Not(HasSubstr("tracker_ms_p95")));
  const size_t must_fail = xml.find("name=\"must_fail\"");
  const std::string must_fail_case =
      xml.substr(must_fail, xml.find("</testcase>", must_fail) - must_fail);
  EXPECT_THAT(must_fail_case, Not(HasSubstr("<failure")));
  EXPECT_THAT(xml, HasSubstr("expected to fail, but every gating criterion passed"));
  EXPECT_THAT(xml, HasSubstr("output_hash fnv1a64:0123456789abcdef"));
}

TEST(HarnessJUnitTest, EscapesEveryText) {
  EXPECT_EQ(XmlEscape("a<b>&\"c'\x01\td\n"), "a&lt;b&gt;&amp;&quot;c&apos;?\td\n");
  ScenarioResult result = Result("x", true, {Criterion("tip_error_mm_mean", 1, 7.5, false)});
  result.file = "dir/<&\"'>.yaml";
  result.criteria[0].where.file = "a&b.yaml";
  const std::string xml = JUnitXml({result}, {"suite <1> & \"2\"", 0.0});
  EXPECT_THAT(xml, HasSubstr("name=\"suite &lt;1&gt; &amp; &quot;2&quot;\""));
  EXPECT_THAT(xml, HasSubstr("file=\"dir/&lt;&amp;&quot;&apos;&gt;.yaml\""));
  EXPECT_THAT(xml, HasSubstr("(a&amp;b.yaml:12)"));
  EXPECT_THAT(xml, Not(HasSubstr("a&b")));
}

TEST(HarnessJUnitTest, EmptySuiteIsValid) {
  EXPECT_THAT(JUnitXml({}), HasSubstr("tests=\"0\" failures=\"0\""));
  EXPECT_THAT(JUnitXml({}), HasSubstr("</testsuite>\n"));
}

}  // namespace
}  // namespace handloop::sim
