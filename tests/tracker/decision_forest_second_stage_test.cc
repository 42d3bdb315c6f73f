// The decision forest's second stage (auto-context, tracker/FOREST.md): trees that also
// read the first stage's labels. Training, inference and the model file of such forests.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "tests/tracker/forest_test_scenes.h"
#include "tracker/decision_forest.h"

namespace handloop::tracker {
namespace {

using ::testing::HasSubstr;

// A flat bar at `depth_mm` in six parts along its length, labels 1-6 (told apart only
// by how far a pixel is from the bar's ends), in front of a wall 40 mm behind over the
// image's left half (foreground the trees must tell from the bar).
ForestImage BarScene(double depth_mm, int centre_x, int centre_y) {
  ForestImage image = testing::EmptyForestImage();
  image.depth(cv::Rect(0, 0, 160, 240)).setTo(depth_mm + 40);
  testing::DrawBar(&image, depth_mm, centre_x, centre_y, 6);
  return image;
}

std::vector<ForestImage> BarScenes() {
  std::vector<ForestImage> images;
  for (int i = 0; i < 12; ++i) images.push_back(BarScene(300 + 20 * i, 120 + 7 * i, 130 + i % 5));
  return images;
}

ForestTrainingConfig TwoStageConfig(int threads) {
  ForestTrainingConfig config;
  config.max_depth = 10;
  config.pixels_per_image = 200;
  config.offsets_per_node = 30;
  config.min_samples_per_leaf = 5;
  config.hand_fraction = 0.6f;
  config.far_clamp_mm = 25.0f;
  config.max_offset = 15000.0f;  // probes that land on the bar
  config.unary_fraction = 0.3f;
  config.context_fraction = 0.7f;
  config.threads = threads;
  return config;
}

// Two first-stage trees, of depth 3 so that their labels are rough and the second
// stage has to lean on them, then two second-stage trees on their labels.
DecisionForest TrainTwoStages(std::vector<ForestImage> images, const ForestTrainingConfig& config) {
  DecisionForest forest(config);
  ForestTrainingConfig shallow = config;
  shallow.max_depth = 3;
  for (int tree = 0; tree < 2; ++tree) {
    forest.AddTree(DecisionForest::TrainTree(images, shallow, tree));
  }
  for (ForestImage& image : images) image.first_stage = forest.Classify(image.depth);
  for (int tree = 2; tree < 4; ++tree) {
    forest.AddTree(DecisionForest::TrainTree(images, config, tree, 1));
  }
  return forest;
}

// The second stage as decision_forest.h documents it, on the trees as trained: depth
// nodes read the depth (with the far clamp), context nodes [L(probe) == part] on the
// first stage's labels L; the output is the second stage's average.
std::array<float, kForestLabels> ReferenceSecondStage(const DecisionForest& forest,
                                                      const cv::Mat& depth,
                                                      const cv::Mat& first_stage, int x, int y) {
  const ForestTrainingConfig& c = forest.config();
  const auto inside = [&](int px, int py) {
    return px >= 0 && py >= 0 && px < depth.cols && py < depth.rows;
  };
  const auto at = [&](int px, int py) {
    if (!inside(px, py)) return kForestBackgroundMm;
    const float z = depth.at<std::uint16_t>(py, px);
    return z < c.min_depth_mm || z > c.max_depth_mm ? kForestBackgroundMm : z;
  };
  const float inverse = 1.0f / at(x, y);
  const float deepest = at(x, y) + c.far_clamp_mm;
  const auto round = [](float t) { return static_cast<int>(t + std::copysign(0.5f, t)); };
  const auto probe = [&](const float o[2], int part) -> float {
    const int px = x + round(o[0] * inverse), py = y + round(o[1] * inverse);
    if (part == 0) return std::min(deepest, at(px, py));
    return inside(px, py) && first_stage.at<std::uint8_t>(py, px) == part ? 1.0f : 0.0f;
  };
  std::array<float, kForestLabels> sum{};
  for (const DecisionTree& tree : forest.trees()) {
    if (tree.stage != 1) continue;
    int index = 0;
    while (tree.nodes[index].left >= 0) {
      const ForestNode& node = tree.nodes[index];
      const float f = probe(node.u, node.part) - probe(node.v, node.part);
      index = f < node.threshold ? node.left : node.left + 1;
    }
    const auto& leaf = tree.leaves[tree.nodes[index].leaf];
    for (int l = 0; l < kForestLabels; ++l) sum[l] += leaf[l] / 2;
  }
  return sum;
}

TEST(DecisionForestSecondStageTest, InferenceWalksBothStagesAsDocumented) {
  const DecisionForest forest = TrainTwoStages(BarScenes(), TwoStageConfig(2));
  ASSERT_TRUE(forest.HasSecondStage());
  int context_nodes = 0, depth_nodes = 0;
  for (const DecisionTree& tree : forest.trees()) {
    for (const ForestNode& node : tree.nodes) {
      if (node.left < 0 || tree.stage == 0) continue;
      (node.part != 0 ? context_nodes : depth_nodes) += 1;
    }
  }
  // Both kinds of candidates win splits in the second stage.
  EXPECT_GT(context_nodes, 0);
  EXPECT_GT(depth_nodes, 0);
  int compared = 0, stages_differ = 0;
  for (const ForestImage& scene :
       {BarScene(350, 60, 120), BarScene(170, 290, 30), BarScene(580, 160, 225)}) {
    cv::Mat depth = scene.depth.clone();
    depth(cv::Rect(150, 110, 8, 4)).setTo(0);  // holes
    const cv::Mat first_stage = forest.FirstStage().Classify(depth);
    const cv::Mat classified = forest.Classify(depth);
    std::vector<cv::Point> pixels = {{-1, 3}, {320, 3}};
    for (int y = 0; y < depth.rows; ++y) {
      for (int x = 0; x < depth.cols; ++x) pixels.emplace_back(x, y);
    }
    std::vector<std::uint8_t> labels;
    forest.Labels(depth, pixels, &labels);
    for (size_t i = 0; i < pixels.size(); ++i) {
      const cv::Point p = pixels[i];
      const bool in_image = p.x >= 0 && p.y >= 0 && p.x < depth.cols && p.y < depth.rows;
      const bool foreground =
          in_image && depth.at<std::uint16_t>(p) >= 150 && depth.at<std::uint16_t>(p) <= 600;
      if (!foreground) {
        ASSERT_EQ(labels[i], 0) << p.x << "," << p.y;
        continue;
      }
      const auto reference = ReferenceSecondStage(forest, depth, first_stage, p.x, p.y);
      int best = 0;
      for (int l = 1; l < kForestLabels; ++l) best = reference[l] > reference[best] ? l : best;
      ASSERT_EQ(labels[i], best) << p.x << "," << p.y;
      ASSERT_EQ(classified.at<std::uint8_t>(p), best) << p.x << "," << p.y;
      stages_differ += first_stage.at<std::uint8_t>(p) != best ? 1 : 0;
      // The per-pixel reference (slow: a first-stage walk per context probe) on a sample.
      if (p.x % 7 == 0 && p.y % 5 == 0) {
        ASSERT_EQ(forest.Distribution(depth, p.x, p.y), reference) << p.x << "," << p.y;
        ASSERT_EQ(forest.Label(depth, p.x, p.y), best) << p.x << "," << p.y;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 30000);
  EXPECT_GT(stages_differ, 0);  // the output is the second stage's, not the first's
}

TEST(DecisionForestSecondStageTest, AForestIsByteForByteTheSameWhateverTheThreadCount) {
  std::vector<std::string> models;
  for (const int threads : {1, 2, 3}) {
    ForestTrainingConfig config = TwoStageConfig(threads);
    config.offsets_per_node = 7;  // candidates shared out unevenly among 2 and 3 threads
    models.push_back(TrainTwoStages(BarScenes(), config).Serialize());
  }
  EXPECT_EQ(models[0], models[1]);
  EXPECT_EQ(models[0], models[2]);
}

TEST(DecisionForestSecondStageTest, ModelFilesRoundTrip) {
  const DecisionForest forest = TrainTwoStages(BarScenes(), TwoStageConfig(2));
  const std::string bytes = forest.Serialize();
  const DecisionForest loaded = DecisionForest::Deserialize(bytes);
  EXPECT_EQ(loaded.Serialize(), bytes);
  ASSERT_EQ(loaded.trees().size(), 4u);
  EXPECT_EQ(loaded.trees()[1].stage, 0);
  EXPECT_EQ(loaded.trees()[2].stage, 1);
  EXPECT_FLOAT_EQ(loaded.config().context_fraction, 0.7f);
  const ForestImage scene = BarScene(400, 150, 140);
  EXPECT_EQ(cv::countNonZero(loaded.Classify(scene.depth) != forest.Classify(scene.depth)), 0);
  EXPECT_EQ(loaded.FirstStage().trees().size(), 2u);
}

TEST(DecisionForestSecondStageTest, TreesInTheWrongStageOrPartAreRefused) {
  const std::vector<ForestImage> images = BarScenes();
  const ForestTrainingConfig config = TwoStageConfig(2);
  const DecisionForest two_stages = TrainTwoStages(images, config);
  const DecisionTree first = two_stages.trees()[0], second = two_stages.trees()[2];
  const auto refused = [&](const std::vector<DecisionTree>& trees) -> std::string {
    DecisionForest forest(config);
    try {
      for (const DecisionTree& tree : trees) forest.AddTree(tree);
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "";
  };
  EXPECT_THAT(refused({second}), HasSubstr("without first-stage trees"));
  EXPECT_THAT(refused({first, second, first}), HasSubstr("after second-stage ones"));
  DecisionTree bad_stage = second;
  bad_stage.stage = 2;
  EXPECT_THAT(refused({first, bad_stage}), HasSubstr("stage 2"));
  DecisionTree context_in_first = first;
  context_in_first.nodes[0].part = 3;
  EXPECT_THAT(refused({context_in_first}), HasSubstr("reads part 3"));
  for (const int part : {-1, 13}) {
    DecisionTree bad_part = second;
    bad_part.nodes[0].part = part;
    EXPECT_THAT(refused({first, bad_part}), HasSubstr("reads part " + std::to_string(part)));
  }
  EXPECT_EQ(refused({first, second, second}), "");
  // A second-stage tree trains only with the first stage's labels.
  EXPECT_THROW(DecisionForest::TrainTree(images, config, 2, 1), std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker
