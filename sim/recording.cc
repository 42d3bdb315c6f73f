#include "sim/recording.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/input_error.h"
#include "sim/internal/json_lines.h"
#include "sim/internal/png_reader.h"
#include "sim/internal/yaml_fields.h"

namespace handloop::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Dexter1's value for "not annotated" is 3.2001e7; anything this large is not a position.
constexpr double kUnannotatedValue = 3.2e7;
constexpr double kDexter1Fps = 25.0;
constexpr double kPlainFolderFps = 30.0;

std::string LineAt(const fs::path& file, int line) {
  return file.string() + ":" + std::to_string(line);
}

// Names of digits by number ("9" before "10"), then the rest by name.
bool FrameNameOrder(const fs::path& a, const fs::path& b) {
  const std::string x = a.stem().string(), y = b.stem().string();
  const auto digits = [](const std::string& s) {
    return !s.empty() &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (digits(x) && digits(y) && x.size() != y.size()) return x.size() < y.size();
  return x < y;
}

std::vector<fs::path> PngsIn(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (entry.is_regular_file(error) && entry.path().extension() == ".png") {
      files.push_back(entry.path());
    }
  }
  if (error) throw InputError("cannot list '" + dir.string() + "': " + error.message());
  std::sort(files.begin(), files.end(), FrameNameOrder);
  return files;
}

CameraIntrinsics IntrinsicsFromJson(const json& value, const std::string& where) {
  CameraIntrinsics intrinsics;
  if (!value.is_object()) throw InputError(where + ": 'intrinsics' is not an object");
  auto number = [&](const char* key) {
    if (!value.contains(key) || !value[key].is_number() ||
        !std::isfinite(value[key].get<double>())) {
      throw InputError(where + ": intrinsics." + key + " missing or not a finite number");
    }
    return value[key].get<double>();
  };
  // Image sizes as the YAML intrinsics take them: whole numbers in [1, 100000] (a
  // larger double does not even convert to int).
  auto size = [&](const char* key) {
    const double value = number(key);
    if (!(value >= 1.0 && value <= 100000.0) || value != std::floor(value)) {
      throw InputError(where + ": intrinsics." + key + " must be a whole number in [1, 100000]");
    }
    return static_cast<int>(value);
  };
  intrinsics.width = size("width");
  intrinsics.height = size("height");
  intrinsics.fx = number("fx");
  intrinsics.fy = number("fy");
  intrinsics.cx = number("cx");
  intrinsics.cy = number("cy");
  if (intrinsics.width <= 0 || intrinsics.height <= 0 || !(intrinsics.fx > 0) ||
      !(intrinsics.fy > 0)) {
    throw InputError(where + ": intrinsics need width, height, fx and fy > 0");
  }
  return intrinsics;
}

void LoadOurLayout(const fs::path& frames_file, Recording* recording) {
  internal::ForEachJsonLine(frames_file, [recording](const json& record, const std::string& where) {
    if (!record.is_object() || !internal::Member(record, "frame").is_number_integer() ||
        !internal::Member(record, "timestamp").is_number()) {
      throw InputError(where + ": a frame needs an integer 'frame' and a number 'timestamp'");
    }
    RecordedFrame frame;
    frame.frame = internal::Member(record, "frame").get<int>();
    if (frame.frame != static_cast<int>(recording->frames.size())) {
      throw InputError(where + ": frame " + std::to_string(frame.frame) + ", expected " +
                       std::to_string(recording->frames.size()) + " (frames in order from 0)");
    }
    frame.timestamp_s = internal::Member(record, "timestamp").get<double>();
    if (internal::BooleanMember(record, "delivered", true, where)) {
      if (!internal::Member(record, "depth").is_string())
        throw InputError(where + ": 'depth' is not a path");
      frame.depth = recording->dir / internal::Member(record, "depth").get<std::string>();
    }
    if (recording->frames.empty() && record.contains("intrinsics")) {
      recording->intrinsics = IntrinsicsFromJson(internal::Member(record, "intrinsics"), where);
      recording->intrinsics_from_recording = true;
    }
    recording->frames.push_back(frame);
  });
  if (recording->frames.size() >= 2) {
    recording->fps = 1.0 / (recording->frames[1].timestamp_s - recording->frames[0].timestamp_s);
  }
}

std::vector<std::string> SplitNumbers(const std::string& line) {
  std::string spaced = line;
  std::replace_if(
      spaced.begin(), spaced.end(), [](char c) { return c == ',' || c == ';' || c == '\t'; }, ' ');
  std::istringstream words(spaced);
  return {std::istream_iterator<std::string>(words), {}};
}

void FillUnannotated(int frame_count, Annotations* annotations) {
  std::array<Eigen::Vector3d, kNumKeypoints> unknown;
  unknown.fill(Eigen::Vector3d::Constant(kNaN));
  annotations->annotated.assign(frame_count, false);
  annotations->truth.assign(frame_count, unknown);
}

void LoadPos3d(const fs::path& file, int frame_count, Annotations* annotations) {
  annotations->format = "dexter1_pos3d";
  std::istringstream lines(internal::ReadWholeFile(file));
  std::string line;
  int line_number = 0, frame = 0;
  static constexpr int kTips[] = {4, 8, 12, 16, 20};  // thumb, index, middle, ring, little
  while (std::getline(lines, line)) {
    ++line_number;
    const std::vector<std::string> words = SplitNumbers(line);
    if (words.empty()) continue;
    const std::string where = LineAt(file, line_number);
    if (words.size() != 15) {
      throw InputError(where + ": " + std::to_string(words.size()) +
                       " numbers, expected 15 (x y z of 5 fingertips)");
    }
    if (frame >= frame_count) {
      throw InputError(where + ": annotation for frame " + std::to_string(frame) +
                       ", but the recording has " + std::to_string(frame_count) + " frames");
    }
    double values[15];
    bool annotated = true;
    for (int i = 0; i < 15; ++i) {
      size_t used = 0;
      try {
        values[i] = std::stod(words[i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != words[i].size() || !std::isfinite(values[i])) {
        throw InputError(where + ": '" + words[i] + "' is not a number");
      }
      if (std::abs(values[i]) >= kUnannotatedValue) annotated = false;
    }
    if (annotated) {
      annotations->annotated[frame] = true;
      for (int tip = 0; tip < 5; ++tip) {
        annotations->truth[frame][kTips[tip]] =
            Eigen::Vector3d(values[3 * tip], values[3 * tip + 1], values[3 * tip + 2]);
      }
    }
    ++frame;
  }
}

void LoadJsonLines(const fs::path& file, int frame_count, Annotations* annotations) {
  annotations->format = "jsonl";
  internal::ForEachJsonLine(file, [&](const json& record, const std::string& where) {
    if (!record.is_object() || !internal::Member(record, "frame").is_number_integer()) {
      throw InputError(where + ": an annotation needs an integer 'frame'");
    }
    const int frame = internal::Member(record, "frame").get<int>();
    if (frame < 0 || frame >= frame_count) {
      throw InputError(where + ": frame " + std::to_string(frame) + ", but the recording has " +
                       std::to_string(frame_count) + " frames");
    }
    const json& keypoints = internal::Member(record, "keypoints_camera_mm");
    if (!keypoints.is_array() || keypoints.size() != kNumKeypoints) {
      throw InputError(where + ": 'keypoints_camera_mm' must be 21 [x, y, z] in mm");
    }
    for (int k = 0; k < kNumKeypoints; ++k) {
      const json& point = keypoints[k];
      if (!point.is_array() || point.size() != 3 || !point[0].is_number() ||
          !point[1].is_number() || !point[2].is_number()) {
        throw InputError(where + ": keypoints_camera_mm[" + std::to_string(k) +
                         "] is not [x, y, z]");
      }
      annotations->truth[frame][k] =
          Eigen::Vector3d(point[0].get<double>(), point[1].get<double>(), point[2].get<double>());
    }
    annotations->annotated[frame] = true;
  });
}

}  // namespace

Recording LoadRecording(const fs::path& dir, double fps) {
  Recording recording;
  recording.dir = dir;
  if (!fs::is_directory(dir)) {
    throw InputError("--input '" + dir.string() + "': not a directory");
  }
  std::vector<fs::path> pngs;
  if (fs::is_regular_file(dir / "frames.jsonl")) {
    recording.layout = "handloop";
    LoadOurLayout(dir / "frames.jsonl", &recording);
  } else if (fs::is_directory(dir / "tof" / "depth")) {
    recording.layout = "dexter1";
    pngs = PngsIn(dir / "tof" / "depth");
    recording.fps = fps > 0.0 ? fps : kDexter1Fps;
  } else {
    recording.layout = "png";
    pngs = PngsIn(fs::is_directory(dir / "depth") ? dir / "depth" : dir);
    recording.fps = fps > 0.0 ? fps : kPlainFolderFps;
  }
  for (size_t i = 0; i < pngs.size(); ++i) {
    recording.frames.push_back({static_cast<int>(i), i / recording.fps, pngs[i]});
  }
  if (recording.frames.empty()) {
    throw InputError("--input '" + dir.string() +
                     "': no frames (frames.jsonl, tof/depth/*.png, depth/*.png or *.png)");
  }
  return recording;
}

CameraIntrinsics LoadIntrinsics(const fs::path& file) {
  const internal::YamlField root =
      internal::YamlField::Parse(internal::ReadWholeFile(file), file.string());
  root.ExpectMap({"width", "height", "fx", "fy", "cx", "cy"});
  CameraIntrinsics intrinsics;
  intrinsics.width = root.Required("width").Integer(1, 100000);
  intrinsics.height = root.Required("height").Integer(1, 100000);
  intrinsics.fx = root.Required("fx").PositiveNumber(1e7);
  intrinsics.fy = root.Required("fy").PositiveNumber(1e7);
  intrinsics.cx = root.Required("cx").Number(-1e7, 1e7);
  intrinsics.cy = root.Required("cy").Number(-1e7, 1e7);
  return intrinsics;
}

cv::Mat ReadRecordedDepth(const fs::path& file, const CameraIntrinsics& intrinsics) {
  // The header is checked before the pixels are read: a wrong frame costs nothing.
  return internal::DecodeGreyPng(
      internal::ReadWholeFile(file), file.string(), [&](const internal::PngHeader& header) {
        if (header.bit_depth != 16 || header.channels != 1) {
          throw InputError(file.string() + ": not 16-bit single-channel depth (" +
                           std::to_string(header.bit_depth) + "-bit, " +
                           std::to_string(header.channels) + " channel(s))");
        }
        if (header.width != intrinsics.width || header.height != intrinsics.height) {
          throw InputError(file.string() + ": " + std::to_string(header.width) + "x" +
                           std::to_string(header.height) + ", but the intrinsics are " +
                           std::to_string(intrinsics.width) + "x" +
                           std::to_string(intrinsics.height) + " (--intrinsics FILE)");
        }
      });
}

Annotations LoadAnnotations(const fs::path& file, int frame_count) {
  if (!fs::is_regular_file(file)) {
    throw InputError("--annotations '" + file.string() + "': no such file");
  }
  Annotations annotations;
  FillUnannotated(frame_count, &annotations);
  if (file.extension() == ".txt") {
    LoadPos3d(file, frame_count, &annotations);
  } else {
    LoadJsonLines(file, frame_count, &annotations);
  }
  return annotations;
}

ScenarioRun TrackRecording(const Recording& recording, const Annotations* annotations,
                           TrackerUnderTest* tracker) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  ScenarioRun run;
  run.clock = ClockMode::kDeterministic;
  run.stage_names = tracker->StageNames();
  run.counter_names = tracker->CounterNames();
  run.tracker_description = tracker->Description();
  for (const RecordedFrame& frame : recording.frames) {
    FrameRecord record;
    record.frame = frame.frame;
    record.time_s = record.timestamp_s = frame.timestamp_s;
    record.delivered = frame.depth.has_value();
    record.annotated = annotations != nullptr && annotations->annotated[frame.frame];
    record.truth.fill(Eigen::Vector3d::Constant(kNaN));
    if (record.annotated) record.truth = annotations->truth[frame.frame];
    if (record.delivered) {
      const cv::Mat depth = ReadRecordedDepth(*frame.depth, recording.intrinsics);
      const Clock::time_point called = Clock::now();
      record.output = tracker->Track(depth, frame.timestamp_s);
      record.latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - called).count();
      record.tracked = true;
      CheckTrackerOutput(record.output, run.tracker_description, record.frame);
    }
    run.frames.push_back(std::move(record));
  }
  run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return run;
}

}  // namespace handloop::sim
