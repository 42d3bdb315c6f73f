// handloop track end to end: a scenario rendered by handloop render --scenario and
// tracked from disk gives exactly the closed loop's result; the Dexter1 layout and
// Pos3D.txt annotations; bad recordings refused with exit 2 and no report.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/sim/test_hands.h"
#include "tests/tools/cli/cli_runner.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

using testing::ReadText;
using Result = testing::CliResult;
using testing::RunHandloop;

json Metrics(const fs::path& report) {
  return json::parse(ReadText(report / "report.json"))["scenarios"][0]["metrics"];
}

std::vector<json> Lines(const fs::path& file) {
  std::vector<json> lines;
  std::istringstream text(ReadText(file));
  std::string line;
  while (std::getline(text, line)) {
    if (!line.empty()) lines.push_back(json::parse(line));
  }
  return lines;
}

class TrackCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sim::testing::FreshTempDir(
        std::string("track_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    // 0.25 s (15 frames) of a moving hand through the Senz3D model.
    std::ofstream(dir_ / "wave.yaml")
        << "name: wave\nseed: 7\nduration_s: 0.25\nmotion:\n  keyframes:\n"
           "    - {t: 0, pose: open, position_mm: [0, 40, 400]}\n"
           "    - {t: 0.25, pose: pinch, position_mm: [20, 40, 380]}\ncriteria:\n"
           "  - {metric: tip_error_mm_mean, max: 1000}\n";
  }
  fs::path Render() {
    const fs::path out = dir_ / "recording";
    const Result result = RunHandloop("render --scenario " + (dir_ / "wave.yaml").string() +
                                      " --out " + out.string());
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return out;
  }
  void ExpectNoReport(const fs::path& report) {
    EXPECT_FALSE(fs::exists(report));
    for (const auto& entry : fs::directory_iterator(report.parent_path())) {
      EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("partial")));
    }
  }
  fs::path dir_;
};

TEST_F(TrackCommandTest, ARenderedScenarioTrackedFromDiskEqualsTheClosedLoop) {
  const fs::path recording = Render();
  const fs::path tracked = dir_ / "tracked", closed = dir_ / "closed";
  const Result track =
      RunHandloop("track --input " + recording.string() + " --annotations " +
                  (recording / "frames.jsonl").string() + " --report " + tracked.string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  EXPECT_THAT(track.output, HasSubstr("handloop layout, 15 frames at 60 fps"));
  ASSERT_EQ(RunHandloop("run " + (dir_ / "wave.yaml").string() + " --report " + closed.string())
                .exit_code,
            0);
  const json a = Metrics(tracked), b = Metrics(closed);
  // The same depth, intrinsics and timestamps: the same poses, bit for bit.
  EXPECT_EQ(a["output_hash"], b["output_hash"]);
  for (const char* metric : {"tip_error_mm_mean", "keypoint_error_mm_max", "jitter_mm_per_frame2",
                             "tip_speed_m_per_s_p95", "frames_scored", "frames_lost"}) {
    EXPECT_EQ(a[metric], b[metric]) << metric;
  }
  EXPECT_EQ(a["pct_frames_tip_error_below_mm"], b["pct_frames_tip_error_below_mm"]);
  EXPECT_EQ(a["frames_scored"], 15);
  const std::vector<json> frames = Lines(tracked / "frames.jsonl");
  ASSERT_EQ(frames.size(), 15u);
  EXPECT_EQ(frames[3]["estimate_mm"], Lines(closed / "frames.jsonl")[3]["estimate_mm"]);
  // The tracker's pose too: its 26 DOFs by name.
  EXPECT_EQ(frames[3]["pose"].size(), 26u);
  EXPECT_TRUE(frames[3]["pose"]["index_mcp_flex"].is_number());
  EXPECT_THAT(ReadText(tracked / "index.html"), HasSubstr("data:image/png;base64,"));
  EXPECT_EQ(json::parse(ReadText(tracked / "report.json"))["command"], "track");

  // Without annotations: tracked, nothing scored, snapshots all the same.
  const fs::path unscored = dir_ / "unscored";
  ASSERT_EQ(RunHandloop("track --input " + recording.string() + " --report " + unscored.string())
                .exit_code,
            0);
  EXPECT_EQ(Metrics(unscored)["output_hash"], b["output_hash"]);
  EXPECT_EQ(Metrics(unscored)["frames_scored"], 0);
  EXPECT_TRUE(Metrics(unscored)["tip_error_mm_mean"].is_null());
  EXPECT_THAT(ReadText(unscored / "index.html"), HasSubstr("(not annotated)"));
}

TEST_F(TrackCommandTest, Dexter1LayoutWithPos3dFingertipsIsScoredOnItsAnnotatedFrames) {
  const fs::path recording = Render();
  const std::vector<json> rendered = Lines(recording / "frames.jsonl");
  // tof/depth/0.png ... 14.png: "10" must come after "9".
  const fs::path dexter = dir_ / "dexter" / "wave";
  fs::create_directories(dexter / "tof" / "depth");
  std::ofstream pos3d(dir_ / "dexter" / "Pos3D.txt");
  for (size_t i = 0; i < rendered.size(); ++i) {
    fs::copy_file(recording / rendered[i]["depth"].get<std::string>(),
                  dexter / "tof" / "depth" / (std::to_string(i) + ".png"));
    if (i % 4 == 3) {  // unlabelled, as Dexter1 writes it
      for (int v = 0; v < 15; ++v) pos3d << (v ? "," : "") << "3.2001e+07";
    } else {
      for (int tip = 0; tip < 5; ++tip) {
        const json& p = rendered[i]["keypoints_camera_mm"][4 + 4 * tip];
        pos3d << (tip ? "," : "") << p[0].get<double>() << "," << p[1].get<double>() << ","
              << p[2].get<double>();
      }
    }
    pos3d << "\n";
  }
  pos3d.close();
  const fs::path tracked = dir_ / "tracked", closed = dir_ / "closed";
  const Result result =
      RunHandloop("track --input " + dexter.string() + " --fps 60 --annotations " +
                  (dir_ / "dexter" / "Pos3D.txt").string() + " --report " + tracked.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("dexter1 layout, 15 frames"));
  EXPECT_THAT(result.output, HasSubstr("12 frames scored (dexter1_pos3d)"));
  const json metrics = Metrics(tracked);
  EXPECT_EQ(metrics["frames_scored"], 12);
  EXPECT_TRUE(metrics["keypoint_error_mm_mean"].is_null());  // only fingertips known
  EXPECT_TRUE(metrics["jitter_mm_per_frame2"].is_null());

  // Per frame the same fingertip error as the closed loop (the same depth in the same
  // order, printed positions to 6 significant digits).
  ASSERT_EQ(RunHandloop("run " + (dir_ / "wave.yaml").string() + " --report " + closed.string())
                .exit_code,
            0);
  const std::vector<json> ours = Lines(tracked / "frames.jsonl");
  const std::vector<json> loop = Lines(closed / "frames.jsonl");
  ASSERT_EQ(ours.size(), loop.size());
  for (size_t i = 0; i < ours.size(); ++i) {
    EXPECT_EQ(ours[i]["estimate_mm"], loop[i]["estimate_mm"]) << i;
    if (i % 4 == 3) {
      EXPECT_FALSE(ours[i]["scored"].get<bool>()) << i;
    } else {
      EXPECT_NEAR(ours[i]["tip_error_mm"].get<double>(), loop[i]["tip_error_mm"].get<double>(),
                  1e-3)
          << i;
    }
  }
}

TEST_F(TrackCommandTest, BadRecordingsExitTwoAndWriteNothing) {
  const fs::path recording = Render();
  const fs::path report = dir_ / "report";
  const auto track = [&](const std::string& arguments) {
    return RunHandloop("track " + arguments + " --report " + report.string());
  };
  Result result = track("--input " + (dir_ / "none").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("none': not a directory"));
  fs::create_directories(dir_ / "empty");
  result = track("--input " + (dir_ / "empty").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("no frames"));

  // Intrinsics of another size: the first frame is refused, naming it.
  std::ofstream(dir_ / "small.yaml") << "{width: 160, height: 120, fx: 112, fy: 115, cx: 80, "
                                        "cy: 60}\n";
  result =
      track("--input " + recording.string() + " --intrinsics " + (dir_ / "small.yaml").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("000000.png: 320x240, but the intrinsics are 160x120"));
  std::ofstream(dir_ / "bad.yaml") << "{width: 320, height: 240, fx: 0, fy: 1, cx: 1, cy: 1}\n";
  result = track("--input " + recording.string() + " --intrinsics " + (dir_ / "bad.yaml").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("bad.yaml:1: fx"));

  // An 8-bit image among the frames.
  fs::create_directories(dir_ / "eight" / "depth");
  fs::copy_file(recording / "preview" / "000000.png", dir_ / "eight" / "depth" / "0.png");
  result = track("--input " + (dir_ / "eight").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("0.png: not 16-bit single-channel depth"));

  // Annotations: a short Pos3D line, more frames than the recording, a bad JSON line.
  std::ofstream(dir_ / "Pos3D.txt") << "1 2 3 4 5 6 7 8 9 10 11 12 13 14\n";
  result =
      track("--input " + recording.string() + " --annotations " + (dir_ / "Pos3D.txt").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("Pos3D.txt:1: 14 numbers, expected 15"));
  std::ofstream(dir_ / "many.jsonl") << R"({"frame": 99, "keypoints_camera_mm": []})"
                                     << "\n";
  result =
      track("--input " + recording.string() + " --annotations " + (dir_ / "many.jsonl").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("many.jsonl:1: frame 99, but the recording has 15"));
  result = track("--input " + recording.string() + " --tracker particles=0");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("particles"));
  ExpectNoReport(report);

  // render --scenario takes its hand, camera and sensor from the scenario.
  result = RunHandloop("render --scenario " + (dir_ / "wave.yaml").string() +
                       " --pose fist --out " + (dir_ / "r2").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("--pose with --scenario"));
  EXPECT_FALSE(fs::exists(dir_ / "r2"));
}

}  // namespace
}  // namespace handloop::cli
