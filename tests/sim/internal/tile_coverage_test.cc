#include "sim/internal/tile_coverage.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/camera.h"
#include "sim/render.h"
#include "tests/sim/render_test_scenes.h"

namespace handloop::sim::internal {
namespace {

using testing::Icosphere;
using testing::kDepthTolerance;
using testing::kInfinity;
using testing::MakeRenderer;
using testing::SphereDepth;
using testing::TestMesh;

TEST(TileCoverage, ProjectedBoundsHandleTheCameraPlane) {
  const CameraIntrinsics intrinsics;
  const PixelRect in_front =
      ProjectedBounds(intrinsics, {-10.0, -10.0, 390.0}, {10.0, 10.0, 410.0});
  // x: 160 +- 224.502 * 10 / 390 = 160 +- 5.76 -> pixels 155..165.
  EXPECT_EQ(in_front.x0, 155);
  EXPECT_EQ(in_front.x1, 166);
  EXPECT_EQ(in_front.y0, 115);
  EXPECT_EQ(in_front.y1, 126);
  const PixelRect straddling =
      ProjectedBounds(intrinsics, {-10.0, -10.0, -5.0}, {10.0, 10.0, 10.0});
  EXPECT_EQ(straddling.x1 - straddling.x0, intrinsics.width);
  EXPECT_EQ(straddling.y1 - straddling.y0, intrinsics.height);
  EXPECT_TRUE(ProjectedBounds(intrinsics, {-10.0, -10.0, -50.0}, {10.0, 10.0, -1.0}).Empty());
  EXPECT_TRUE(ProjectedBounds(intrinsics, {1.0, 0.0, 10.0}, {0.0, 1.0, 20.0}).Empty());
  EXPECT_TRUE(ProjectedBounds(intrinsics, {5000.0, -10.0, 100.0}, {5100.0, 10.0, 110.0}).Empty());
}

TEST(TileCoverage, HoldsTheSilhouetteAndLittleMore) {
  const CameraIntrinsics intrinsics;
  const Eigen::Vector3d center(-40.0, 25.0, 400.0);
  const double radius = 50.0;
  const TestMesh mesh = Icosphere(12, radius, center);
  std::vector<unsigned> indices;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) indices.push_back(static_cast<unsigned>(t[k]));
  }
  std::vector<float> xyz;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(p[k]));
  }
  TileCoverage coverage(intrinsics, 4, 2, indices, static_cast<int>(mesh.vertices.size()));
  EXPECT_LT(coverage.num_patches(), static_cast<int>(mesh.triangles.size()) / 8);
  ASSERT_TRUE(coverage.MarkMesh(xyz.data()));
  int silhouette_tiles = 0, covered_tiles = 0;
  for (int ty = 0; ty < intrinsics.height / 2; ++ty) {
    for (int tx = 0; tx < intrinsics.width / 4; ++tx) {
      bool in_silhouette = false;
      for (int v = 2 * ty; v < 2 * ty + 2; ++v) {
        for (int u = 4 * tx; u < 4 * tx + 4; ++u) {
          in_silhouette |= SphereDepth(intrinsics.RayDirection(u, v), center, radius) < kInfinity;
        }
      }
      silhouette_tiles += in_silhouette;
      covered_tiles += coverage.Covered(tx, ty);
      // The mesh covers the ball of radius - 1 mm (its chord error is ~0.1 mm), so a
      // tile whose centre ray meets that ball holds hit pixels and must be covered.
      const Eigen::Vector3d tile_centre = intrinsics.RayDirection(4 * tx + 1.5, 2 * ty + 0.5);
      if (SphereDepth(tile_centre, center, radius - 1.0) < kInfinity) {
        EXPECT_TRUE(coverage.Covered(tx, ty)) << tx << "," << ty;
      }
    }
  }
  ASSERT_GT(silhouette_tiles, 100);
  // Patches over-cover by about a patch along the silhouette only.
  EXPECT_LT(covered_tiles, 1.5 * silhouette_tiles);
  const PixelRect& bounds = coverage.bounds();
  EXPECT_FALSE(bounds.Empty());
  EXPECT_EQ(bounds.x0 % 4, 0);
  EXPECT_EQ(bounds.y0 % 2, 0);

  // A vertex at the camera plane cannot be projected: the caller must fall back.
  xyz[2] = 0.f;
  EXPECT_FALSE(coverage.MarkMesh(xyz.data()));
}

// The coverage as the renderer uses it: which rays DepthRenderer casts.

TEST(TileCoverage, RendererCastsOnlyRaysThatCanHit) {
  const CameraIntrinsics intrinsics;
  const int pixels = intrinsics.width * intrinsics.height;
  auto renderer = MakeRenderer(intrinsics, Icosphere(8, 20.0, {30.0, -20.0, 500.0}));
  RenderedFrame frame;
  renderer->Render(RenderOutputs{}, &frame);
  const RenderStats& stats = renderer->stats();
  EXPECT_GT(stats.hand_hits, 200);  // ~pi (20 * 224.5 / 500)^2 = 254 pixels
  EXPECT_EQ(stats.hand_hits, cv::countNonZero(frame.depth_mm));
  EXPECT_GE(stats.rays_cast, stats.hand_hits);
  // The projected box of the sphere's bounds: about 20 x 20 pixels.
  EXPECT_LT(stats.rays_cast, pixels / 100);

  // Behind the camera: nothing is traced at all.
  auto behind = MakeRenderer(intrinsics, Icosphere(8, 20.0, {0.0, 0.0, -100.0}));
  behind->Render(RenderOutputs{}, &frame);
  EXPECT_EQ(behind->stats().rays_cast, 0);
  EXPECT_EQ(cv::countNonZero(frame.depth_mm), 0);
}

TEST(TileCoverage, MeshCrossingTheCameraPlaneFallsBackToItsBvhBounds) {
  // A floor y = 100 from z = -100 (behind the camera) to z = 900: its projection is
  // unbounded, so the renderer must fall back to tracing the whole image.
  const CameraIntrinsics intrinsics;
  TestMesh floor;
  floor.vertices = {{-300.0, 100.0, -100.0},
                    {300.0, 100.0, -100.0},
                    {300.0, 100.0, 900.0},
                    {-300.0, 100.0, 900.0}};
  floor.triangles = {{0, 1, 2}, {0, 2, 3}};
  auto renderer = MakeRenderer(intrinsics, floor);
  RenderedFrame frame;
  renderer->Render(RenderOutputs{}, &frame);
  int hits = 0;
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3d direction = intrinsics.RayDirection(u, v);
      const float depth = frame.depth_mm.at<float>(v, u);
      const double z = direction.y() > 0.0 ? 100.0 / direction.y() : kInfinity;
      if (z < 899.0 && std::abs(z * direction.x()) < 299.0) {
        ++hits;
        ASSERT_NEAR(depth, z, kDepthTolerance) << "pixel " << u << "," << v;
      } else if (z > 901.0 || std::abs(z * direction.x()) > 301.0) {
        ASSERT_EQ(depth, 0.f) << "pixel " << u << "," << v;
      }
    }
  }
  EXPECT_GT(hits, 10000);
}

}  // namespace
}  // namespace handloop::sim::internal
