// index.html (sim/harness_html.h) from runs of the test-only trackers: well-formed
// enough, every scenario named, snapshots that decode to the camera's size, text
// escaped, a frozen tracker's failed criterion listed, the same bytes on every write,
// and snapshot frames re-simulated bit for bit as the run captured them.
#include "sim/harness_html.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "sim/internal/html_snapshots.h"
#include "sim/internal/html_text.h"
#include "tests/sim/test_hands.h"
#include "tests/sim/test_trackers.h"

namespace handloop::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// 0.5 s at 60 fps (30 frames, room for 3 snapshots 1/6 s apart): an open hand closing
// while it drifts.
const char* const kScenario =
    "name: harness_html\n"
    "description: \"closes <fast> & 'far' \\\"away\\\"\"\n"
    "duration_s: 0.5\n"
    "motion:\n"
    "  keyframes:\n"
    "    - {t: 0, pose: open, position_mm: [0, 50, 400]}\n"
    "    - {t: 0.5, pose: fist, position_mm: [40, 50, 380]}\n"
    "criteria:\n"
    "  - {metric: tip_error_mm_mean, max: 5}\n"
    "  - {metric: pct_frames_tip_error_below_mm.20, min: 95}\n"
    "  - {metric: tracker_ms_p95, max: 1000}\n";

using testing::BoxRig;

// The oracle, remembering every depth image it was given (by call).
class RecordingTracker : public testing::OracleTracker {
 public:
  RecordingTracker(const HandRig& rig, const Scenario& scenario, std::vector<cv::Mat>* sink)
      : OracleTracker(rig, scenario), sink_(sink) {}
  TrackerOutput Track(const cv::Mat& depth, double timestamp_s) override {
    sink_->push_back(depth.clone());
    return OracleTracker::Track(depth, timestamp_s);
  }

 private:
  std::vector<cv::Mat>* sink_;
};

struct Runs {
  Scenario scenario = ParseScenario(kScenario, "html.yaml");
  ScenarioResult oracle;
  ScenarioResult frozen;
  std::vector<cv::Mat> oracle_depths;  // per tracked frame
};

const Runs& TheRuns() {
  static const Runs* runs = [] {
    auto* made = new Runs;
    const Scenario& scenario = made->scenario;
    made->oracle = EvaluateScenario(scenario, &BoxRig(),
                                    [&](const TrackerRequest&) {
                                      return std::make_unique<RecordingTracker>(
                                          BoxRig(), scenario, &made->oracle_depths);
                                    },
                                    {});
    made->frozen =
        EvaluateScenario(scenario, &BoxRig(),
                         [&](const TrackerRequest&) {
                           return std::make_unique<testing::FrozenTracker>(
                               std::make_unique<testing::OracleTracker>(BoxRig(), scenario));
                         },
                         {});
    return made;
  }();
  return *runs;
}

std::vector<HtmlScenario> Items() {
  const Runs& runs = TheRuns();
  return {{&runs.oracle, &runs.scenario, &BoxRig()}, {&runs.frozen, &runs.scenario, &BoxRig()}};
}

ReportContext Context() {
  ReportContext context;
  context.command = "test";
  context.tracker_overrides = {"a=<b>"};
  context.wall_s = 1.5;
  return context;
}

int Count(const std::string& text, const std::string& what) {
  int count = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++count;
  }
  return count;
}

std::vector<std::uint8_t> DecodeBase64(const std::string& text) {
  std::vector<std::uint8_t> bytes;
  std::uint32_t word = 0;
  int bits = 0;
  for (const char c : text) {
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* found = std::strchr(alphabet, c);
    if (c == '=' || found == nullptr) break;
    word = word << 6 | static_cast<std::uint32_t>(found - alphabet);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<std::uint8_t>(word >> bits & 0xff));
    }
  }
  return bytes;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(HtmlTextTest, EscapesAndEncodes) {
  EXPECT_EQ(internal::EscapeHtml("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(internal::Base64({}), "");
  const std::string foobar = "foobar";
  for (size_t n = 0; n <= foobar.size(); ++n) {
    const std::vector<std::uint8_t> bytes(foobar.begin(), foobar.begin() + n);
    const char* expected[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
    EXPECT_EQ(internal::Base64(bytes), expected[n]);
    EXPECT_EQ(DecodeBase64(internal::Base64(bytes)), bytes);
  }
  EXPECT_EQ(internal::Fixed(std::nan(""), 1), "n/a");
  EXPECT_EQ(internal::Fixed(-0.01, 1), "0.0");
}

TEST(HarnessHtmlTest, WritesAWellFormedSelfContainedPage) {
  const std::string dir = testing::FreshTempDir("harness_html");
  WriteHtmlReport(Items(), Context(), dir);
  ASSERT_TRUE(std::filesystem::exists(dir + "/index.html"));
  const std::string html = ReadFile(dir + "/index.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_THAT(html, HasSubstr("</html>"));
  // Three plots per scenario, each closed.
  EXPECT_EQ(Count(html, "<svg"), 6);
  EXPECT_EQ(Count(html, "</svg>"), 6);
  EXPECT_EQ(Count(html, "<section"), Count(html, "</section>"));
  EXPECT_EQ(Count(html, "<table"), Count(html, "</table>"));
  EXPECT_GE(Count(html, "harness_html"), 2);
  // Nothing from the network, no scripts (the SVG namespace URI is only a name).
  for (const char* external :
       {"src=\"http", "href=\"http", "<link", "@import", "url(", "<script"}) {
    EXPECT_EQ(html.find(external), std::string::npos) << external;
  }
  // The snapshots: 3 per scenario, PNGs of the camera's size.
  const CameraIntrinsics& intrinsics = TheRuns().scenario.camera.intrinsics;
  const std::string prefix = "data:image/png;base64,";
  int images = 0;
  for (size_t at = html.find(prefix); at != std::string::npos; at = html.find(prefix, at + 1)) {
    const size_t start = at + prefix.size();
    const std::vector<std::uint8_t> png =
        DecodeBase64(html.substr(start, html.find('"', start) - start));
    const cv::Mat image = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty());
    EXPECT_EQ(image.cols, intrinsics.width);
    EXPECT_EQ(image.rows, intrinsics.height);
    EXPECT_EQ(image.channels(), 3);
    ++images;
  }
  EXPECT_EQ(images, 2 * kHtmlSnapshots);
}

TEST(HarnessHtmlTest, EscapesText) {
  const std::string html = HtmlReport(Items(), Context());
  EXPECT_THAT(html, HasSubstr("closes &lt;fast&gt; &amp; &#39;far&#39; &quot;away&quot;"));
  EXPECT_THAT(html, Not(HasSubstr("<fast>")));
  EXPECT_THAT(html, HasSubstr("a=&lt;b&gt;"));
}

TEST(HarnessHtmlTest, ListsTheFrozenTrackersFailedCriteriaLinkedToItsSection) {
  ASSERT_TRUE(TheRuns().oracle.passed);
  ASSERT_FALSE(TheRuns().frozen.passed);
  const std::string html = HtmlReport(Items(), Context());
  EXPECT_THAT(html, HasSubstr("NOT as expected: harness_html"));
  EXPECT_THAT(html, HasSubstr("<a href=\"#s2-harness_html-criteria\">tip_error_mm_mean = "));
  EXPECT_THAT(html, HasSubstr("id=\"s2-harness_html-criteria\""));
  EXPECT_THAT(html, HasSubstr("<b>FAILED</b>"));
  EXPECT_THAT(html, HasSubstr("class=\"verdict fail\">FAILED"));
  EXPECT_THAT(html, HasSubstr("class=\"verdict pass\">passed"));
  // The oracle fails nothing: its summary row says none.
  const size_t first_row = html.find("href=\"#s1-harness_html\"");
  ASSERT_NE(first_row, std::string::npos);
  const std::string row = html.substr(first_row, html.find("</tr>", first_row) - first_row);
  EXPECT_THAT(row, HasSubstr("<td>none</td>"));
}

TEST(HarnessHtmlTest, TheSameResultsGiveTheSameBytes) {
  const std::string a = testing::FreshTempDir("harness_html_a");
  const std::string b = testing::FreshTempDir("harness_html_b");
  WriteHtmlReport(Items(), Context(), a);
  WriteHtmlReport(Items(), Context(), b);
  const std::string first = ReadFile(a + "/index.html");
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, ReadFile(b + "/index.html"));
  EXPECT_FALSE(std::filesystem::exists(a + "/.index.html.partial"));
}

TEST(HarnessHtmlTest, RecapturesTheFramesTheTrackerSawBitForBit) {
  const Runs& runs = TheRuns();
  std::map<int, int> call_of_frame;
  for (const FrameRecord& record : runs.oracle.run.frames) {
    if (record.tracked) call_of_frame[record.frame] = static_cast<int>(call_of_frame.size());
  }
  ASSERT_EQ(call_of_frame.size(), runs.oracle_depths.size());
  internal::FrameRecapturer recapturer(runs.scenario, BoxRig(), 2);
  // Out of order, as the worst frames come.
  for (const int frame : {14, 3, 9, 0}) {
    const CapturedFrame& captured = recapturer.Capture(frame);
    const cv::Mat& seen = runs.oracle_depths.at(call_of_frame.at(frame));
    ASSERT_EQ(captured.sensor.depth.size(), seen.size());
    EXPECT_EQ(cv::countNonZero(captured.sensor.depth != seen), 0) << "frame " << frame;
    EXPECT_EQ(captured.truth.keypoints_camera, runs.oracle.run.frames[frame].truth);
  }
}

TEST(HarnessHtmlTest, WorstFramesAreTheLargestTipErrorsFirstAndApart) {
  const ScenarioMetrics& metrics = TheRuns().frozen.metrics;
  for (const int separation : {1, 4}) {
    const std::vector<int> worst = internal::WorstFrames(metrics, 3, separation);
    ASSERT_EQ(worst.size(), 3u);
    for (size_t i = 1; i < worst.size(); ++i) {
      EXPECT_GE(metrics.frames[worst[i - 1]].tip_error_mm, metrics.frames[worst[i]].tip_error_mm);
      for (size_t j = 0; j < i; ++j) EXPECT_GE(std::abs(worst[i] - worst[j]), separation);
    }
    // A frame left out is no worse than the last kept, or near a worse kept one.
    for (size_t i = 0; i < metrics.frames.size(); ++i) {
      if (std::find(worst.begin(), worst.end(), static_cast<int>(i)) != worst.end()) continue;
      const double error = metrics.frames[i].tip_error_mm;
      const bool shadowed = std::any_of(worst.begin(), worst.end(), [&](int kept) {
        return std::abs(kept - static_cast<int>(i)) < separation &&
               metrics.frames[kept].tip_error_mm >= error;
      });
      EXPECT_TRUE(shadowed || error <= metrics.frames[worst.back()].tip_error_mm) << i;
    }
  }
}

}  // namespace
}  // namespace handloop::sim
