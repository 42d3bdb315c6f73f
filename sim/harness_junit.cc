#include "sim/harness_junit.h"

#include <cmath>
#include <cstdio>

namespace handloop::sim {
namespace {

std::string Number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string Seconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", std::isfinite(value) ? value : 0.0);
  return text;
}

std::string Bound(const CriterionResult& criterion) {
  std::string text;
  if (criterion.min) text += ">= " + Number(*criterion.min);
  if (criterion.max)
    text += std::string(text.empty() ? "" : " and ") + "<= " + Number(*criterion.max);
  return text;
}

// "metric: value V, bound >= A and <= B (file:line)"
std::string CriterionLine(const CriterionResult& criterion) {
  return criterion.metric + ": value " + Number(criterion.value) + ", bound " + Bound(criterion) +
         " (" + criterion.where.Text() + ")";
}

std::string Metric(const ScenarioResult& result, const std::string& name) {
  const auto found = result.metrics.values.find(name);
  return found == result.metrics.values.end() ? "null" : Number(found->second);
}

std::string Testcase(const ScenarioResult& result) {
  std::string xml = "  <testcase classname=\"handloop.scenario\" name=\"" + XmlEscape(result.name) +
                    "\" file=\"" + XmlEscape(result.file) + "\" time=\"" +
                    Seconds(result.run.wall_s) + "\">\n";
  if (!result.as_expected) {
    std::string message;
    std::string text;
    if (result.expect_pass) {
      int failed = 0;
      for (const CriterionResult& criterion : result.criteria) {
        if (criterion.passed || criterion.optional) continue;
        message += std::string(failed++ == 0 ? "" : "; ") + CriterionLine(criterion);
        text += CriterionLine(criterion) + "\n";
      }
      message = std::to_string(failed) + " criteria failed: " + message;
    } else {
      message = "expected to fail, but every gating criterion passed";
      for (const CriterionResult& criterion : result.criteria) {
        if (!criterion.optional) text += "passed: " + CriterionLine(criterion) + "\n";
      }
    }
    xml += "    <failure type=\"criteria\" message=\"" + XmlEscape(message) + "\">" +
           XmlEscape(text) + "</failure>\n";
  }
  std::string out = "expect " + std::string(result.expect_pass ? "pass" : "fail") + ", " +
                    (result.passed ? "passed" : "failed") + "; " +
                    std::to_string(result.run.frames.size()) + " frames, tip error mean " +
                    Metric(result, "tip_error_mm_mean") + " mm, " +
                    Metric(result, "pct_frames_tip_error_below_mm.20") + "% < 20 mm, output_hash " +
                    result.metrics.output_hash + "\n";
  for (const CriterionResult& criterion : result.criteria) {
    if (criterion.optional && !criterion.passed) {
      out += "optional criterion failed: " + CriterionLine(criterion) + "\n";
    }
  }
  xml += "    <system-out>" + XmlEscape(out) + "</system-out>\n";
  xml += "  </testcase>\n";
  return xml;
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        const auto byte = static_cast<unsigned char>(c);
        escaped += byte < 0x20 && c != '\t' && c != '\n' && c != '\r' ? '?' : c;
    }
  }
  return escaped;
}

std::string JUnitXml(const std::vector<ScenarioResult>& results, const JUnitOptions& options) {
  int failures = 0;
  for (const ScenarioResult& result : results) failures += result.as_expected ? 0 : 1;
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += "<testsuite name=\"" + XmlEscape(options.suite_name) + "\" tests=\"" +
         std::to_string(results.size()) + "\" failures=\"" + std::to_string(failures) +
         "\" errors=\"0\" skipped=\"0\" time=\"" + Seconds(options.wall_s) + "\">\n";
  for (const ScenarioResult& result : results) xml += Testcase(result);
  xml += "</testsuite>\n";
  return xml;
}

}  // namespace handloop::sim
