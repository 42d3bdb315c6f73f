// Recorded depth sequences (handloop track): the step before hardware trials. The same
// tracker interface and evaluator as the closed loop, with frames read from disk
// instead of simulated (sim/HARNESS.md, "Recorded depth").
//
// Layouts of a recording directory, tried in this order:
//  - ours (`handloop render`, `handloop dataset`): DIR/frames.jsonl, one object per
//    frame in order with `frame`, `timestamp`, `delivered` and `depth` (a path relative
//    to DIR, null for a frame the sensor dropped) and `intrinsics`;
//  - Dexter1: DIR/tof/depth/*.png;
//  - a plain folder: DIR/depth/*.png, else DIR/*.png.
// PNG frames are taken in name order (names of digits by their number); they are
// 16-bit single-channel depth in mm of z, 0 and values outside the working volume
// (the DepthSense codes 32001, 32002) meaning no measurement.
//
// Annotations (ground truth for the evaluator only; the tracker never sees them):
//  - our JSON lines: per line `frame` and `keypoints_camera_mm` (21 x 3, DESIGN.md
//    order, camera frame), as frames.jsonl of `handloop render` has them;
//  - Dexter1's Pos3D.txt: a line per frame of the recording, 15 numbers (x y z in mm,
//    the depth camera's frame, of the thumb, index, middle, ring and little
//    fingertips), separated by spaces, tabs, commas or semicolons. A frame with a
//    value of 3.2e7 or more (Dexter1 writes 3.2001e+07) is not annotated. Only the
//    fingertips are known: keypoint-error and jitter metrics are null.
#ifndef HANDLOOP_SIM_RECORDING_H_
#define HANDLOOP_SIM_RECORDING_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/camera.h"
#include "sim/harness.h"

namespace handloop::sim {

struct RecordedFrame {
  int frame = 0;
  double timestamp_s = 0.0;
  std::optional<std::filesystem::path> depth;  // none: the sensor dropped it
};

struct Recording {
  std::filesystem::path dir;
  std::string layout;  // "handloop", "dexter1" or "png"
  CameraIntrinsics intrinsics;
  bool intrinsics_from_recording = false;  // else the Senz3D default or --intrinsics
  double fps = 0.0;
  std::vector<RecordedFrame> frames;
};

// fps: the frame rate for layouts without timestamps (frame i at i / fps); <= 0 takes
// the layout's default (Dexter1 25, a plain folder 30). Throws InputError naming the
// directory or file and the problem (no frames, a bad frames.jsonl line).
Recording LoadRecording(const std::filesystem::path& dir, double fps = 0.0);

// Intrinsics from a YAML or JSON file with width, height, fx, fy, cx, cy (all
// required, positive; cx, cy finite). Throws InputError naming the file and key.
CameraIntrinsics LoadIntrinsics(const std::filesystem::path& file);

// A frame's depth: CV_16UC1 of the intrinsics' size, or InputError naming the file
// (unreadable, another type, another size).
cv::Mat ReadRecordedDepth(const std::filesystem::path& file, const CameraIntrinsics& intrinsics);

// Ground truth per recording frame: keypoints, NaN where not annotated.
struct Annotations {
  std::string format;                                             // "jsonl" or "dexter1_pos3d"
  std::vector<bool> annotated;                                    // per recording frame
  std::vector<std::array<Eigen::Vector3d, kNumKeypoints>> truth;  // per recording frame
};

// Reads annotations for `frame_count` frames: Pos3D.txt (by its name, or any *.txt)
// or JSON lines. Throws InputError naming the file, line and problem; more annotated
// frames than the recording has is an error, fewer leaves the rest unannotated.
Annotations LoadAnnotations(const std::filesystem::path& file, int frame_count);

// Tracks every delivered frame in order, deterministically (ClockMode::kDeterministic),
// and records it as the closed loop does; annotations may be null (nothing scored).
ScenarioRun TrackRecording(const Recording& recording, const Annotations* annotations,
                           TrackerUnderTest* tracker);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_RECORDING_H_
