// Test helper: a small decision forest trained on simulated, labelled depth of the
// default hand (sim/dataset.h), for tests of the detection-guided tracker. Trained
// once per test binary, a few seconds; far smaller than the default forest, so its
// labels are rougher.
#ifndef HANDLOOP_TESTS_TRACKER_SMALL_FOREST_H_
#define HANDLOOP_TESTS_TRACKER_SMALL_FOREST_H_

#include <memory>
#include <vector>

#include "sim/dataset.h"
#include "tracker/decision_forest.h"

namespace handloop::tracker {

inline std::shared_ptr<const DecisionForest> SmallTestForest() {
  static const std::shared_ptr<const DecisionForest> forest = [] {
    sim::DatasetConfig data = sim::DefaultDatasetConfig();
    data.shapes.resize(1);  // the default hand, which the tests track
    data.distance_min_mm = 300.0;
    data.distance_max_mm = 500.0;
    data.seed = 11;
    const sim::DatasetGenerator generator(data);
    sim::DatasetGenerator::Worker worker = generator.MakeWorker();
    std::vector<ForestImage> images;
    for (int i = 0; i < 80; ++i) {
      sim::DatasetItem item;
      worker.Make(i, &item);
      images.push_back({item.depth.clone(), item.labels.clone(), cv::Mat()});
    }
    ForestTrainingConfig config;
    config.max_depth = 14;
    config.pixels_per_image = 300;
    config.offsets_per_node = 60;
    config.thresholds_per_offset = 8;
    config.threads = 2;
    auto trained = std::make_shared<DecisionForest>(config);
    for (int tree = 0; tree < 2; ++tree) {
      trained->AddTree(DecisionForest::TrainTree(images, config, tree));
    }
    return std::shared_ptr<const DecisionForest>(trained);
  }();
  return forest;
}

}  // namespace handloop::tracker

#endif  // HANDLOOP_TESTS_TRACKER_SMALL_FOREST_H_
