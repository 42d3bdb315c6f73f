#include "tracker/quad_labels.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace handloop::tracker {
namespace {

// A one-split forest: f = D(x) - D(far off the image) = d(x) - background, so the
// split is on the pixel's own depth: nearer than 400 mm is part 3, else 0 (not hand).
DecisionForest DepthSplitForest() {
  ForestTrainingConfig config;
  config.min_depth_mm = 150;
  config.max_depth_mm = 600;
  DecisionForest forest(config);
  DecisionTree tree;
  ForestNode root;
  root.v[0] = 1e7f;  // 1e7 / d pixels: always off the image
  root.threshold = 400.0f - kForestBackgroundMm;
  root.left = 1;
  ForestNode near_leaf, far_leaf;
  near_leaf.leaf = 0;
  far_leaf.leaf = 1;
  tree.nodes = {root, near_leaf, far_leaf};
  std::array<float, kForestLabels> near{}, far{};
  near[3] = 1.0f;
  far[0] = 1.0f;
  tree.leaves = {near, far};
  forest.AddTree(tree);
  return forest;
}

ImageGaussian Quad(int x0, int y0, int size) {
  ImageGaussian quad{};
  quad.center = Eigen::Vector2d(x0 + 0.5 * (size - 1), y0 + 0.5 * (size - 1));
  quad.size = size;
  quad.label = 99;
  return quad;
}

class QuadLabelsTest : public ::testing::Test {
 protected:
  // Columns 0-19 at 300 mm, 20-39 at 500 mm; every pixel valid.
  QuadLabelsTest()
      : depth_(40, 40, CV_16UC1, cv::Scalar(500)), filtered_(40, 40, CV_16UC1, cv::Scalar(1)) {
    depth_(cv::Rect(0, 0, 20, 40)).setTo(300);
  }

  const DecisionForest forest_ = DepthSplitForest();
  cv::Mat depth_;
  cv::Mat filtered_;
};

TEST_F(QuadLabelsTest, EachQuadTakesItsPixelsMajority) {
  std::vector<ImageGaussian> quads = {Quad(0, 0, 8),     // all near: part 3
                                      Quad(24, 8, 8),    // all far: not hand
                                      Quad(17, 16, 4),   // 3 near columns, 1 far: 3
                                      Quad(19, 20, 4),   // 1 near, 3 far: 0
                                      Quad(18, 24, 4)};  // 2 and 2: the lower label, 0
  const QuadLabelStats stats = LabelQuads(forest_, depth_, filtered_, &quads);
  EXPECT_EQ(quads[0].label, 3);
  EXPECT_EQ(quads[1].label, 0);
  EXPECT_EQ(quads[2].label, 3);
  EXPECT_EQ(quads[3].label, 0);
  EXPECT_EQ(quads[4].label, 0);
  EXPECT_EQ(stats.pixels_classified, 64 + 64 + 16 * 3);
  EXPECT_EQ(stats.hand_quads, 2);
}

TEST_F(QuadLabelsTest, OnlyThePixelsValidInTheFilteredDepthVote) {
  // The far half of a mixed quad is not in the quadtree's input: the near pixels win.
  filtered_(cv::Rect(20, 0, 20, 40)).setTo(0);
  std::vector<ImageGaussian> quads = {Quad(19, 20, 4)};
  const QuadLabelStats stats = LabelQuads(forest_, depth_, filtered_, &quads);
  EXPECT_EQ(quads[0].label, 3);
  EXPECT_EQ(stats.pixels_classified, 4);
}

// With votes_per_side 2, an 8-pixel quad votes with the centre pixel of each 4 x 4
// cell (offsets 2 and 6): for Quad(16, 0, 8) columns 18 (near) and 22 (far), 2 votes
// each, so the tie goes to 0 although 4 of its 8 columns are near; a 2-pixel quad
// still votes every pixel. A quad whose sampled pixels are all invalid votes with all
// of its pixels.
TEST_F(QuadLabelsTest, WideQuadsVoteWithALatticeOfTheirPixels) {
  std::vector<ImageGaussian> quads = {Quad(16, 0, 8), Quad(13, 8, 8), Quad(0, 30, 2)};
  QuadLabelStats stats = LabelQuads(forest_, depth_, filtered_, &quads, 2);
  EXPECT_EQ(quads[0].label, 0);  // columns 18, 22: a tie
  EXPECT_EQ(quads[1].label, 3);  // columns 15, 19: both near
  EXPECT_EQ(quads[2].label, 3);
  EXPECT_EQ(stats.pixels_classified, 4 + 4 + 4);
  std::vector<ImageGaussian> every = {Quad(13, 8, 8)};
  EXPECT_EQ(LabelQuads(forest_, depth_, filtered_, &every, 0).pixels_classified, 64);

  // Only rows 8 and 9 valid: no sampled pixel (rows 10 and 14), so all 16 valid vote.
  filtered_.setTo(0);
  filtered_(cv::Rect(0, 8, 40, 2)).setTo(1);
  std::vector<ImageGaussian> sparse = {Quad(13, 8, 8)};
  stats = LabelQuads(forest_, depth_, filtered_, &sparse, 2);
  EXPECT_EQ(stats.pixels_classified, 16);
  EXPECT_EQ(sparse[0].label, 3);  // columns 13-19 near (14 votes), 20 far (2)
}

TEST_F(QuadLabelsTest, AQuadReachingPastTheImageVotesWithItsPixelsInside) {
  std::vector<ImageGaussian> quads = {Quad(32, 32, 16)};  // 8 x 8 of it inside, far
  const QuadLabelStats stats = LabelQuads(forest_, depth_, filtered_, &quads);
  EXPECT_EQ(quads[0].label, 0);
  EXPECT_EQ(stats.pixels_classified, 64);
}

}  // namespace
}  // namespace handloop::tracker
