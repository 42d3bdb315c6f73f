// Labelled synthetic training depth (handloop dataset): item i of a dataset is a pure
// function of (config, seed, i), whatever the machine, the thread count, the shard or
// the order items are made in, so shards anywhere make exactly the items one run makes.
//
// An item: a hand pose sampled within the joint limits with the natural coupling of
// neighbouring fingers and of DIP to PIP, a global orientation of a desktop view (palm
// toward the camera, or away) or an egocentric one (the back of the hand, fingers
// pointing away), one of the configured hand shapes and sides, its palm 150-600 mm
// from the camera somewhere in the central part of the image, a background wall and a
// distractor sphere by chance, seen through the sensor model. Outputs: the sensor's
// depth, the part labels of the ideal render (DESIGN.md labels, 0 = not hand) and the
// ground truth (scenarios/README.md has the config keys; sim/DATASET.md the format).
#ifndef HANDLOOP_SIM_DATASET_H_
#define HANDLOOP_SIM_DATASET_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sim/camera.h"
#include "sim/hand_frame_renderer.h"
#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"
#include "sim/sensor_parameters.h"

namespace handloop::sim {

struct DatasetShape {
  HandShape shape;
  std::vector<std::string> keys;  // KEY=VALUE as written ("default" when none)
};

struct DatasetConfig {
  std::uint64_t seed = 1;
  CameraIntrinsics intrinsics;     // the Senz3D by default
  SensorProfile sensor;            // `senz3d` by default; frame drops are always off
  double distance_min_mm = 150.0;  // of the palm centre, along the camera's z
  double distance_max_mm = 600.0;
  double egocentric_fraction = 0.4;  // of items seen from the head, the rest desktop
  double palm_away_fraction = 0.25;  // of desktop items with the back of the hand shown
  std::vector<DatasetShape> shapes;  // at least one; chosen uniformly per item
  std::vector<Side> sides = {Side::kRight};
  double wall_probability = 0.6;  // a plane behind the hand
  double wall_gap_min_mm = 80.0;  // from the palm centre to the wall
  double wall_gap_max_mm = 400.0;
  double sphere_probability = 0.3;  // a distractor sphere somewhere in view
  std::string text;                 // the config file's text, for the manifest
};

// The default config: the Senz3D, `senz3d`, the default hand and three other shapes.
DatasetConfig DefaultDatasetConfig();

// Reads a YAML config (keys in sim/DATASET.md; every key optional). Throws InputError
// "file:line: key: problem" for unknown keys, wrong types, out-of-range values.
DatasetConfig LoadDatasetConfig(const std::filesystem::path& file);
DatasetConfig ParseDatasetConfig(const std::string& text, const std::string& file);

// What an item is made of, sampled before anything is rendered.
struct DatasetSample {
  int shape = 0;  // index into config.shapes
  Side side = Side::kRight;
  bool egocentric = false;
  SceneState scene;  // the hand pose (world = camera frame) and the extras
};

// The item's sample: a pure function of (config, index).
DatasetSample SampleDatasetItem(const DatasetConfig& config, std::uint64_t index);

struct DatasetItem {
  std::uint64_t index = 0;
  DatasetSample sample;
  cv::Mat depth;   // CV_16UC1, mm, as the sensor delivers it
  cv::Mat labels;  // CV_8UC1 part labels of the ideal render
  FrameGroundTruth truth;
};

// Renders items. The rigs (one per shape and side) are built once each, on first use,
// by the Worker that needs it first (so workers on several threads build different
// rigs at the same time, and rigs no item uses are never built); each thread makes its
// items through its own Worker.
class DatasetGenerator {
 public:
  explicit DatasetGenerator(DatasetConfig config);
  ~DatasetGenerator();

  class Worker {
   public:
    ~Worker();
    // Renders item `index` into item; the same index gives the same bytes on any
    // worker.
    void Make(std::uint64_t index, DatasetItem* item);

   private:
    friend class DatasetGenerator;
    struct Cameras;
    explicit Worker(const DatasetGenerator& generator);
    const DatasetGenerator& generator_;
    std::unique_ptr<Cameras> cameras_;
  };
  Worker MakeWorker() const { return Worker(*this); }

  const DatasetConfig& config() const { return config_; }

 private:
  struct RigSlot;
  const HandRig& Rig(size_t slot) const;  // builds it on first use; thread-safe

  DatasetConfig config_;
  std::vector<std::unique_ptr<RigSlot>> rigs_;  // [shape * 2 + side]
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_DATASET_H_
