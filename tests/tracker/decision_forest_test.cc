#include "tracker/decision_forest.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "tests/tracker/forest_test_scenes.h"

namespace handloop::tracker {
namespace {

using ::testing::HasSubstr;

// A bar at `depth_mm`, seen at `scale` (pixels per mm at that depth): left third label
// 1, middle 2, right third 3; a small disc above it label 4. What is where depends only
// on the geometry around a pixel, in millimetres: the depth-invariant features see it
// the same at any distance.
ForestImage Scene(double depth_mm, int centre_x, int centre_y) {
  ForestImage image = testing::EmptyForestImage();
  const double px_per_mm = testing::PixelsPerMm(depth_mm);
  const int half_height = testing::DrawBar(&image, depth_mm, centre_x, centre_y, 3);
  const int disc_y = centre_y - half_height - static_cast<int>(std::lround(20 * px_per_mm));
  const int radius = static_cast<int>(std::lround(8 * px_per_mm));
  cv::circle(image.depth, {centre_x, disc_y}, radius, cv::Scalar(depth_mm - 10), cv::FILLED);
  cv::circle(image.labels, {centre_x, disc_y}, radius, cv::Scalar(4), cv::FILLED);
  return image;
}

double Accuracy(const DecisionForest& forest, const ForestImage& image) {
  const cv::Mat labels = forest.Classify(image.depth);
  int right = 0, total = 0;
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) {
      if (image.depth.at<std::uint16_t>(y, x) == 0) continue;
      ++total;
      right += labels.at<std::uint8_t>(y, x) == image.labels.at<std::uint8_t>(y, x) ? 1 : 0;
    }
  }
  return static_cast<double>(right) / total;
}

ForestTrainingConfig SmallConfig(int threads) {
  ForestTrainingConfig config;
  config.max_depth = 12;
  config.pixels_per_image = 300;
  config.offsets_per_node = 40;
  config.threads = threads;
  return config;
}

std::vector<ForestImage> TrainingScenes() {
  std::vector<ForestImage> images;
  for (int i = 0; i < 12; ++i) {
    images.push_back(Scene(300 + 20 * i, 120 + 7 * i, 130 + (i % 5) * 6));
  }
  return images;
}

TEST(DecisionForestTest, LearnsPartsThatGeneraliseAcrossDepthAndPosition) {
  DecisionForest forest(SmallConfig(2));
  const std::vector<ForestImage> images = TrainingScenes();
  for (int tree = 0; tree < 3; ++tree) {
    forest.AddTree(DecisionForest::TrainTree(images, forest.config(), tree));
  }
  EXPECT_GT(Accuracy(forest, images[3]), 0.9);
  // One split cannot tell four parts apart: the accuracy above is learnt (measured:
  // 0.97 / 0.95 / 0.97 against 0.52).
  DecisionForest stump(SmallConfig(1));
  ForestTrainingConfig shallow = SmallConfig(1);
  shallow.max_depth = 1;
  stump.AddTree(DecisionForest::TrainTree(images, shallow, 0));
  EXPECT_LT(Accuracy(stump, Scene(250, 200, 150)), 0.7);
  // Unseen: nearer (larger in the image) and elsewhere.
  EXPECT_GT(Accuracy(forest, Scene(250, 200, 150)), 0.8);
  EXPECT_GT(Accuracy(forest, Scene(520, 90, 110)), 0.8);
  // Background stays 0.
  const cv::Mat labels = forest.Classify(images[0].depth);
  EXPECT_EQ(labels.at<std::uint8_t>(5, 5), 0);
}

TEST(DecisionForestTest, ATreeIsTheSameWhateverTheThreadCount) {
  const std::vector<ForestImage> images = TrainingScenes();
  const DecisionTree one = DecisionForest::TrainTree(images, SmallConfig(1), 0);
  const DecisionTree two = DecisionForest::TrainTree(images, SmallConfig(2), 0);
  ASSERT_EQ(one.nodes.size(), two.nodes.size());
  ASSERT_GT(one.nodes.size(), 7u);
  EXPECT_EQ(std::memcmp(one.nodes.data(), two.nodes.data(), one.nodes.size() * sizeof(ForestNode)),
            0);
  EXPECT_EQ(one.leaves, two.leaves);
  // Another tree index draws another bag and other candidates.
  const DecisionTree other = DecisionForest::TrainTree(images, SmallConfig(1), 1);
  EXPECT_NE(std::memcmp(one.nodes.data(), other.nodes.data(),
                        std::min(one.nodes.size(), other.nodes.size()) * sizeof(ForestNode)),
            0);
}

TEST(DecisionForestTest, LabelIsTheArgmaxOfTheDistributionAndAgreesWithClassify) {
  DecisionForest forest(SmallConfig(1));
  const std::vector<ForestImage> images = TrainingScenes();
  for (int tree = 0; tree < 2; ++tree) {
    forest.AddTree(DecisionForest::TrainTree(images, forest.config(), tree));
  }
  const ForestImage scene = Scene(330, 170, 120);
  const cv::Mat classified = forest.Classify(scene.depth);
  std::vector<cv::Point> pixels;
  int foreground = 0;
  for (int y = 0; y < scene.depth.rows; y += 3) {
    for (int x = 0; x < scene.depth.cols; x += 3) {
      pixels.emplace_back(x, y);
      const std::uint8_t label = forest.Label(scene.depth, x, y);
      ASSERT_EQ(label, classified.at<std::uint8_t>(y, x)) << x << "," << y;
      if (scene.depth.at<std::uint16_t>(y, x) == 0) {
        ASSERT_EQ(label, 0);
        continue;
      }
      ++foreground;
      const auto distribution = forest.Distribution(scene.depth, x, y);
      for (int l = 0; l < kForestLabels; ++l) {
        // The argmax; an equal probability only at a higher label.
        ASSERT_TRUE(distribution[l] < distribution[label] ||
                    (distribution[l] == distribution[label] && l >= label));
      }
    }
  }
  EXPECT_GT(foreground, 100);
  std::vector<std::uint8_t> labels;
  forest.Labels(scene.depth, pixels, &labels);
  ASSERT_EQ(labels.size(), pixels.size());
  for (size_t i = 0; i < pixels.size(); ++i) {
    ASSERT_EQ(labels[i], classified.at<std::uint8_t>(pixels[i].y, pixels[i].x));
  }
  // Outside the image and without trees: 0.
  EXPECT_EQ(forest.Label(scene.depth, -1, 5), 0);
  EXPECT_EQ(forest.Label(scene.depth, 320, 5), 0);
  EXPECT_EQ(DecisionForest(SmallConfig(1)).Label(scene.depth, 170, 120), 0);
}

// Labels and Classify walk a padded copy of the frame (the fast walk, or the reference
// when a probe could reach too far for it); both must give Label()'s per-pixel
// reference labels everywhere: near the image edges, outside it, on background.
// A wall `gap_mm` behind the scene's bar over the image's left `share`.
void AddWall(cv::Mat* depth, double gap_mm, double share) {
  double bar_mm = 0;
  cv::minMaxLoc(*depth, nullptr, &bar_mm);
  cv::Mat left = (*depth)(cv::Rect(0, 0, static_cast<int>(depth->cols * share), depth->rows));
  left.setTo(bar_mm + gap_mm, left == 0);
}

TEST(DecisionForestTest, FastInferenceEqualsThePerPixelReference) {
  std::vector<ForestImage> images = TrainingScenes();
  for (size_t i = 0; i < images.size(); i += 2) AddWall(&images[i].depth, 30 + 5 * i, 0.6);
  for (const float max_offset : {15000.0f, 60000.0f, 400000.0f /* no fast walk */}) {
    ForestTrainingConfig config = SmallConfig(2);
    config.max_offset = max_offset;
    config.min_samples_per_leaf = 2;
    config.hand_fraction = 0.5f;  // the walls are most of the foreground
    config.hole_mm = max_offset == 60000.0f ? 0.0f : kForestBackgroundMm;  // both hole rules
    config.far_clamp_mm = max_offset == 15000.0f ? 0.0f : 25.0f;  // with and without the clamp
    DecisionForest forest(config);
    for (int tree = 0; tree < 3; ++tree) {
      forest.AddTree(DecisionForest::TrainTree(images, config, tree));
    }
    ForestTrainingConfig without = config;
    without.far_clamp_mm = 0;
    DecisionForest unclamped(without);  // the same trees
    for (const DecisionTree& tree : forest.trees()) unclamped.AddTree(tree);
    int clamp_decides = 0;  // pixels whose label the clamp changes
    for (const ForestImage& scene :
         {Scene(350, 10, 120), Scene(160, 300, 20), Scene(590, 160, 230)}) {
      cv::Mat depth = scene.depth.clone();
      AddWall(&depth, 60, 0.5);
      depth.at<std::uint16_t>(5, 5) = 700;        // outside the working volume
      depth(cv::Rect(150, 110, 12, 6)).setTo(0);  // no measurement: holes in the bar
      std::vector<cv::Point> pixels = {{-1, 3}, {320, 3}, {4, -2}, {4, 240}};
      for (int y = 0; y < depth.rows; ++y) {
        for (int x = 0; x < depth.cols; ++x) pixels.emplace_back(x, y);
      }
      std::vector<std::uint8_t> labels;
      forest.Labels(depth, pixels, &labels);
      const cv::Mat classified = forest.Classify(depth);
      int hand = 0;
      for (size_t i = 0; i < pixels.size(); ++i) {
        const cv::Point p = pixels[i];
        const std::uint8_t reference = forest.Label(depth, p.x, p.y);
        ASSERT_EQ(labels[i], reference) << max_offset << ": " << p.x << "," << p.y;
        if (p.x >= 0 && p.y >= 0 && p.x < depth.cols && p.y < depth.rows) {
          ASSERT_EQ(classified.at<std::uint8_t>(p), reference) << p.x << "," << p.y;
        }
        hand += reference != 0 ? 1 : 0;
        clamp_decides += unclamped.Label(depth, p.x, p.y) != reference ? 1 : 0;
      }
      EXPECT_GT(hand, 50) << max_offset;
    }
    // The clamp matters on these scenes, so a fast walk without it would differ.
    if (config.far_clamp_mm > 0) {
      EXPECT_GT(clamp_decides, 100) << max_offset;
    }
  }
}

TEST(DecisionForestTest, AForestIsByteForByteTheSameWhateverTheThreadCount) {
  const std::vector<ForestImage> images = TrainingScenes();
  std::vector<std::string> models;
  for (const int threads : {1, 2, 3}) {
    ForestTrainingConfig config = SmallConfig(threads);
    config.offsets_per_node = 7;  // candidates shared out unevenly among 2 and 3 threads
    DecisionForest forest(config);
    for (int tree = 0; tree < 2; ++tree) {
      forest.AddTree(DecisionForest::TrainTree(images, config, tree));
    }
    ASSERT_GT(forest.trees()[0].nodes.size(), 7u);
    models.push_back(forest.Serialize());
  }
  EXPECT_EQ(models[0], models[1]);
  EXPECT_EQ(models[0], models[2]);
}

// The feature as decision_forest.h documents it, on the trees as trained: what the flat
// copy inference walks must give.
std::array<float, kForestLabels> ReferenceDistribution(const DecisionForest& forest,
                                                       const cv::Mat& depth, int x, int y) {
  const ForestTrainingConfig& c = forest.config();
  const auto at = [&](int px, int py) {
    if (px < 0 || py < 0 || px >= depth.cols || py >= depth.rows) return kForestBackgroundMm;
    const float z = depth.at<std::uint16_t>(py, px);
    return z < c.min_depth_mm || z > c.max_depth_mm ? kForestBackgroundMm : z;
  };
  const float inverse = 1.0f / at(x, y);
  const float deepest = c.far_clamp_mm > 0 ? at(x, y) + c.far_clamp_mm : kForestBackgroundMm;
  const auto probe = [&](const float o[2]) {
    const auto round = [](float t) { return static_cast<int>(t + std::copysign(0.5f, t)); };
    return std::min(deepest, at(x + round(o[0] * inverse), y + round(o[1] * inverse)));
  };
  std::array<float, kForestLabels> sum{};
  for (const DecisionTree& tree : forest.trees()) {
    int index = 0;
    while (tree.nodes[index].left >= 0) {
      const ForestNode& node = tree.nodes[index];
      index = probe(node.u) - probe(node.v) < node.threshold ? node.left : node.left + 1;
    }
    const auto& leaf = tree.leaves[tree.nodes[index].leaf];
    for (int l = 0; l < kForestLabels; ++l) sum[l] += leaf[l] / forest.trees().size();
  }
  return sum;
}

class InferenceWalksTheTreesAsDocumented : public ::testing::TestWithParam<float> {};

TEST_P(InferenceWalksTheTreesAsDocumented, WithThisFarClamp) {
  ForestTrainingConfig config = SmallConfig(2);
  config.unary_fraction = 0.3f;
  config.far_clamp_mm = GetParam();
  DecisionForest forest(config);
  const std::vector<ForestImage> images = TrainingScenes();
  for (int tree = 0; tree < 3; ++tree) {
    forest.AddTree(DecisionForest::TrainTree(images, config, tree));
  }
  int unary = 0, inner = 0;
  for (const DecisionTree& tree : forest.trees()) {
    for (const ForestNode& node : tree.nodes) {
      if (node.left < 0) continue;
      ++inner;
      unary += node.v[0] == 0 && node.v[1] == 0 ? 1 : 0;
    }
  }
  // Both kinds of candidates win splits.
  EXPECT_GT(unary, 0);
  EXPECT_LT(unary, inner);
  const ForestImage scene = Scene(410, 150, 140);
  int compared = 0;
  for (int y = 0; y < scene.depth.rows; ++y) {
    for (int x = 0; x < scene.depth.cols; ++x) {
      if (scene.depth.at<std::uint16_t>(y, x) == 0) continue;
      ASSERT_EQ(forest.Distribution(scene.depth, x, y),
                ReferenceDistribution(forest, scene.depth, x, y))
          << x << "," << y;
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);  // every pixel of the bar and the disc
  EXPECT_GT(forest.MemoryBytes(), forest.Serialize().size());
}

// 0: Shotton et al.'s feature. 15 mm: the background (10000 mm) and the disc's
// surroundings read 15 mm behind the pixel, so the trees' thresholds lie in +-25 mm
// and a walk without the clamp takes other branches.
INSTANTIATE_TEST_SUITE_P(DecisionForestTest, InferenceWalksTheTreesAsDocumented,
                         ::testing::Values(0.0f, 15.0f));

TEST(DecisionForestTest, ModelFilesRoundTripAndDamageIsRefused) {
  DecisionForest forest(SmallConfig(1));
  const std::vector<ForestImage> images = TrainingScenes();
  forest.AddTree(DecisionForest::TrainTree(images, forest.config(), 0));
  forest.AddTree(DecisionForest::TrainTree(images, forest.config(), 1));
  const std::string bytes = forest.Serialize();
  const DecisionForest back = DecisionForest::Deserialize(bytes);
  ASSERT_EQ(back.trees().size(), 2u);
  EXPECT_EQ(back.config().max_depth, 12);
  EXPECT_EQ(back.config().far_clamp_mm, 0.0f);
  // Leaves are stored to 1/65535: the labels come out the same.
  EXPECT_EQ(
      cv::norm(back.Classify(images[2].depth), forest.Classify(images[2].depth), cv::NORM_INF),
      0.0);
  const auto refused = [](const std::string& damaged) {
    try {
      DecisionForest::Deserialize(damaged);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(refused("not a model"), HasSubstr("bad magic"));
  EXPECT_THAT(refused(bytes.substr(0, bytes.size() / 2)), HasSubstr("forest model"));
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x40;
  EXPECT_THAT(refused(flipped), HasSubstr("checksum"));
  std::string version = bytes;
  version[8] = 7;
  EXPECT_THAT(refused(version), HasSubstr("version 7"));
  version[8] = 4;  // before second-stage trees
  EXPECT_THAT(refused(version), HasSubstr("version 4, this handloop reads 5"));
  // The clamp round-trips; a negative one (a valid checksum, so written on purpose) is
  // refused.
  ForestTrainingConfig clamped = SmallConfig(1);
  clamped.far_clamp_mm = 100.0f;
  EXPECT_EQ(DecisionForest::Deserialize(DecisionForest(clamped).Serialize()).config().far_clamp_mm,
            100.0f);
  clamped.far_clamp_mm = -1.0f;
  EXPECT_THAT(refused(DecisionForest(clamped).Serialize()), HasSubstr("far clamp"));
  // A hole value the fast walk cannot store as a depth (forest_fuzzer found -5.9e14).
  for (const float hole : {-1.0f, 10001.0f, std::numeric_limits<float>::quiet_NaN()}) {
    ForestTrainingConfig holes = SmallConfig(1);
    holes.hole_mm = hole;
    EXPECT_THAT(refused(DecisionForest(holes).Serialize()), HasSubstr("hole value")) << hole;
  }
}

// A model must be safe to run once it loads: offsets beyond what a pixel coordinate
// holds (x + u / d overflowed int, undefined behaviour), working volumes that let
// d = 0 through, and child indices at int's limit (the range check's left + 1
// overflowed: found by forest_fuzzer in CI) are refused by the reader, or for a
// tree already by AddTree, which the reader calls.
TEST(DecisionForestTest, ModelsThatCannotBeRunSafelyAreRefused) {
  const auto refused = [](float offset, float min_depth_mm, std::int32_t left = 1) {
    try {
      ForestTrainingConfig config;
      config.min_depth_mm = min_depth_mm;
      DecisionForest forest(config);
      DecisionTree tree;
      tree.nodes.resize(3);
      tree.nodes[0].u[0] = offset;
      tree.nodes[0].left = left;
      tree.nodes[1].leaf = 0;
      tree.nodes[2].leaf = 1;
      tree.leaves.resize(2);
      tree.leaves[0].fill(0.0f);
      tree.leaves[1].fill(0.0f);
      tree.leaves[0][1] = tree.leaves[1][2] = 1.0f;
      forest.AddTree(tree);
      DecisionForest::Deserialize(forest.Serialize());
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused(60000.0f, 150.0f), "accepted");
  EXPECT_THAT(refused(3.2e11f, 150.0f), HasSubstr("node 0 has offset"));
  EXPECT_THAT(refused(std::numeric_limits<float>::quiet_NaN(), 150.0f),
              HasSubstr("node 0 has offset"));
  EXPECT_THAT(refused(100.0f, 0.0f), HasSubstr("forest model: working volume"));
  EXPECT_THAT(refused(100.0f, 150.0f, std::numeric_limits<std::int32_t>::max()),
              HasSubstr("node 0 refers outside its tree"));
  EXPECT_THAT(refused(100.0f, 150.0f, 0), HasSubstr("node 0 refers outside its tree"));
}

// A damaged model can give a node two parents at different depths (forest_fuzzer
// found one): the fast walk must still take as many steps as the longest path, here
// 0-1-3-5-9 (4 steps) while node 9's other parent, 7, is at depth 2.
TEST(DecisionForestTest, ASharedChildIsWalkedToItsLeaf) {
  DecisionTree tree;
  tree.nodes.resize(11);
  // Inner nodes with u = v = 0 (f = 0) and threshold 1: every pixel goes left.
  for (const auto& [node, left] :
       std::vector<std::pair<int, int>>{{0, 1}, {1, 3}, {2, 7}, {3, 5}, {5, 9}, {7, 9}}) {
    tree.nodes[node].left = left;
    tree.nodes[node].threshold = 1.0f;
  }
  int leaf = 0;
  for (const int node : {4, 6, 8, 9, 10}) tree.nodes[node].leaf = leaf++;
  tree.leaves.resize(leaf);
  for (auto& distribution : tree.leaves) {
    distribution.fill(0.0f);
    distribution[2] = 1.0f;
  }
  tree.leaves[3].fill(0.0f);  // node 9's
  tree.leaves[3][7] = 1.0f;
  DecisionForest forest(SmallConfig(1));
  forest.AddTree(tree);
  const ForestImage scene = Scene(400, 160, 120);
  EXPECT_EQ(forest.Label(scene.depth, 160, 120), 7);
  EXPECT_EQ(forest.Classify(scene.depth).at<std::uint8_t>(120, 160), 7);
}

}  // namespace
}  // namespace handloop::tracker
