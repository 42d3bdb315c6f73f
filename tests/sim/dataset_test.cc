#include "sim/dataset.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim/hand_pose.h"
#include "sim/input_error.h"

namespace handloop::sim {
namespace {

using ::testing::HasSubstr;

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return ab / std::sqrt(aa * bb);
}

TEST(DatasetSampleTest, ItemsArePureFunctionsOfConfigAndIndex) {
  const DatasetConfig config = DefaultDatasetConfig();
  const DatasetSample a = SampleDatasetItem(config, 17);
  const DatasetSample b = SampleDatasetItem(config, 17);
  EXPECT_EQ(a.scene.hand_pose.dofs, b.scene.hand_pose.dofs);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_NE(SampleDatasetItem(config, 18).scene.hand_pose.dofs, a.scene.hand_pose.dofs);
  DatasetConfig other = config;
  other.seed = 2;
  EXPECT_NE(SampleDatasetItem(other, 17).scene.hand_pose.dofs, a.scene.hand_pose.dofs);
  // Items beyond 2^32 are their own, not item i mod 2^32.
  EXPECT_NE(SampleDatasetItem(config, 17 + (std::uint64_t{1} << 32)).scene.hand_pose.dofs,
            a.scene.hand_pose.dofs);
}

TEST(DatasetSampleTest, PosesAreWithinLimitsCoupledAndSpreadOverViewsAndDistances) {
  const DatasetConfig config = DefaultDatasetConfig();
  constexpr int kItems = 2000;
  std::vector<double> index_mcp, middle_mcp, pip, dip;
  int egocentric = 0;
  std::set<int> shapes;
  for (int i = 0; i < kItems; ++i) {
    const DatasetSample sample = SampleDatasetItem(config, i);
    const HandPose& pose = sample.scene.hand_pose;
    EXPECT_NO_THROW(CheckWithinLimits(pose, "item " + std::to_string(i)));
    index_mcp.push_back(pose.dofs[FlexionDof(kIndexMcp)]);
    middle_mcp.push_back(pose.dofs[FlexionDof(kMiddleMcp)]);
    pip.push_back(pose.dofs[FlexionDof(kRingPip)]);
    dip.push_back(pose.dofs[FlexionDof(kRingDip)]);
    egocentric += sample.egocentric ? 1 : 0;
    shapes.insert(sample.shape);
    // The palm centre 150-600 mm along z (where the sampler puts it).
    const Eigen::Vector3d palm = pose.GlobalTransform() * Eigen::Vector3d(0, -50, 0);
    EXPECT_GE(palm.z(), config.distance_min_mm - 1e-9);
    EXPECT_LE(palm.z(), config.distance_max_mm + 1e-9);
  }
  EXPECT_GT(Correlation(index_mcp, middle_mcp), 0.6);  // neighbouring fingers move together
  EXPECT_GT(Correlation(pip, dip), 0.9);               // DIP follows PIP
  EXPECT_NEAR(egocentric / static_cast<double>(kItems), config.egocentric_fraction, 0.04);
  EXPECT_EQ(shapes.size(), config.shapes.size());
}

TEST(DatasetGeneratorTest, AnItemIsTheSameBytesWhicheverWorkerMakesItAndShowsTheHand) {
  DatasetConfig config = DefaultDatasetConfig();
  config.shapes.resize(1);  // one rig: a quick test
  const DatasetGenerator generator(config);
  DatasetGenerator::Worker first = generator.MakeWorker();
  DatasetGenerator::Worker second = generator.MakeWorker();
  DatasetItem a, b, c;
  first.Make(5, &a);
  first.Make(3, &b);
  second.Make(3, &c);
  EXPECT_EQ(cv::norm(b.depth, c.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(b.labels, c.labels, cv::NORM_INF), 0.0);
  EXPECT_EQ(b.truth.keypoints_camera, c.truth.keypoints_camera);

  std::set<int> labels_seen;
  int with_hand = 0, valid_hand_pixels = 0, hand_pixels = 0;
  constexpr int kItems = 40;
  for (int i = 0; i < kItems; ++i) {
    first.Make(i, &a);
    ASSERT_EQ(a.depth.type(), CV_16UC1);
    ASSERT_EQ(a.labels.type(), CV_8UC1);
    int pixels = 0;
    for (int v = 0; v < a.labels.rows; ++v) {
      for (int u = 0; u < a.labels.cols; ++u) {
        const int label = a.labels.at<std::uint8_t>(v, u);
        if (label == 0) continue;
        ASSERT_LE(label, kNumPartLabels);
        labels_seen.insert(label);
        ++pixels;
        const int depth = a.depth.at<std::uint16_t>(v, u);
        if (depth > 0 && depth < 32001) ++valid_hand_pixels;
      }
    }
    hand_pixels += pixels;
    with_hand += pixels >= 200 ? 1 : 0;
  }
  EXPECT_GE(with_hand, 0.9 * kItems);
  EXPECT_EQ(labels_seen.size(), static_cast<size_t>(kNumPartLabels));
  // Hands nearer than about 200 mm saturate (the sensor model): a third of these.
  EXPECT_GT(valid_hand_pixels, 0.6 * hand_pixels);
}

TEST(DatasetGeneratorTest, AnItemDoesNotDependOnTheItemsItsWorkerMadeBefore) {
  // Item 762 of the default config has a sub-ray through a shared triangle edge whose
  // hit depended on the BVH, which was built from the first item a worker's camera
  // made: one depth pixel was 312 or 325 mm by the order the items came in.
  const DatasetConfig config = DefaultDatasetConfig();
  const DatasetGenerator generator(config);
  constexpr std::uint64_t kItem = 762;
  const int shape = SampleDatasetItem(config, kItem).shape;
  std::vector<std::uint64_t> before;  // the first items of the same rig
  for (std::uint64_t i = 0; before.size() < 3; ++i) {
    if (SampleDatasetItem(config, i).shape == shape) before.push_back(i);
  }
  DatasetItem fresh, other;
  generator.MakeWorker().Make(kItem, &fresh);
  for (const std::uint64_t first : before) {
    DatasetGenerator::Worker worker = generator.MakeWorker();
    worker.Make(first, &other);
    worker.Make(kItem, &other);
    EXPECT_EQ(cv::norm(fresh.depth, other.depth, cv::NORM_INF), 0.0) << "after item " << first;
    EXPECT_EQ(cv::norm(fresh.labels, other.labels, cv::NORM_INF), 0.0) << "after item " << first;
  }
}

TEST(DatasetConfigTest, ParsesEveryKeyAndRefusesBadOnesWithTheLine) {
  const DatasetConfig config = ParseDatasetConfig(
      "seed: 9\n"
      "intrinsics: {width: 160, height: 120, fx: 112, fy: 115, cx: 80, cy: 60}\n"
      "sensor: {profile: senz3d_harsh, set: {depth_noise_mm_at_300mm: 3}}\n"
      "distance_mm: [200, 500]\n"
      "egocentric_fraction: 0.5\n"
      "palm_away_fraction: 0\n"
      "shapes: [default, {length_mm: 160}]\n"
      "sides: [left, right]\n"
      "background: {wall_probability: 1, wall_gap_mm: [50, 60], sphere_probability: 0}\n",
      "set.yaml");
  EXPECT_EQ(config.seed, 9u);
  EXPECT_EQ(config.intrinsics.width, 160);
  EXPECT_EQ(config.sensor.name, "senz3d_harsh");
  EXPECT_EQ(config.sensor.parameters.frame_drop_probability, 0.0);  // always off
  EXPECT_EQ(config.distance_min_mm, 200.0);
  EXPECT_EQ(config.shapes.size(), 2u);
  EXPECT_EQ(config.shapes[1].keys, std::vector<std::string>{"length_mm=160"});
  EXPECT_EQ(config.sides, (std::vector<Side>{Side::kLeft, Side::kRight}));
  EXPECT_EQ(config.wall_gap_max_mm, 60.0);

  const auto refused = [](const std::string& text) {
    try {
      ParseDatasetConfig(text, "bad.yaml");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(refused("seed: 1\ncolour: red\n"), HasSubstr("bad.yaml:2"));
  EXPECT_THAT(refused("distance_mm: [600, 150]\n"), HasSubstr("low above high"));
  EXPECT_THAT(refused("shapes: [{length_mm: 5}]\n"), HasSubstr("bad.yaml:1"));
  EXPECT_THAT(refused("sides: [up]\n"), HasSubstr("bad.yaml:1"));
  EXPECT_THAT(refused("sensor: {set: {no_such_key: 1}}\n"), HasSubstr("no_such_key"));
  EXPECT_THAT(refused("egocentric_fraction: 2\n"), HasSubstr("egocentric_fraction"));
}

}  // namespace
}  // namespace handloop::sim
