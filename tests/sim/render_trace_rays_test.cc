// DepthRenderer::TraceRays (sim/render_trace_rays.cc): sub-pixel rays with Render's
// nearest-hit rules.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "sim/render.h"
#include "tests/sim/render_test_scenes.h"

namespace handloop::sim {
namespace {

using testing::kDepthTolerance;
using testing::kEveryOutput;
using testing::MakeRenderer;
using testing::MixedScene;
using testing::PlaneQuad;
using testing::SphereDepth;
using testing::TestMesh;

TEST(Render, TiesGoToTheMeshThenToEarlierPrimitives) {
  const CameraIntrinsics intrinsics;
  // A box's front face and a plane, both exactly at z = 500: either wins by order.
  Primitive box;
  box.type = Primitive::Type::kBox;
  box.center = {0.0, 0.0, 520.0};
  box.half_extents = {50.0, 40.0, 20.0};
  box.object_id = kObjectOccluder;
  Primitive plane;
  plane.type = Primitive::Type::kPlane;
  plane.center = {0.0, 0.0, 500.0};
  plane.normal = Eigen::Vector3d::UnitZ();
  plane.object_id = kObjectBackground;
  Primitive twin = plane;  // the same plane again, under another id
  twin.object_id = kObjectBackground + 1;
  const Eigen::Vector2d inside = intrinsics.Project({0.0, 0.0, 500.0});
  const int u = static_cast<int>(inside.x()), v = static_cast<int>(inside.y());
  DepthRenderer renderer(intrinsics, {}, 0, {});
  RenderedFrame frame;
  const RenderOutputs outputs{true, false, true, false, true};
  const std::vector<std::pair<std::vector<Primitive>, int>> cases = {
      {{box, plane}, kObjectOccluder},
      {{plane, box}, kObjectBackground},
      {{plane, twin, box}, kObjectBackground},
      {{twin, plane}, kObjectBackground + 1}};
  for (const auto& [primitives, expected] : cases) {
    renderer.SetPrimitives(primitives);
    renderer.Render(outputs, &frame);
    EXPECT_EQ(frame.depth_mm.at<float>(v, u), 500.f);
    EXPECT_EQ(frame.object_ids.at<std::uint8_t>(v, u), expected);
    const float point[2] = {static_cast<float>(u), static_cast<float>(v)};
    RayHit hit;
    renderer.TraceRays(point, 1, &hit);
    EXPECT_EQ(hit.z, 500.f);
    EXPECT_EQ(hit.object_id, expected);
  }
}

TEST(Render, TraceRaysAtPixelCentresMatchRender) {
  CameraIntrinsics intrinsics;
  intrinsics.width = 160;
  intrinsics.height = 120;
  intrinsics.fx = 112.3;
  intrinsics.fy = 115.2;
  intrinsics.cx = 79.5;
  intrinsics.cy = 61.25;
  std::vector<float> points;
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      points.push_back(static_cast<float>(u));
      points.push_back(static_cast<float>(v));
    }
  }
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    auto renderer = MixedScene(intrinsics, threads);
    RenderedFrame frame;
    renderer->Render(kEveryOutput, &frame);
    std::vector<RayHit> hits(points.size() / 2);
    renderer->TraceRays(points.data(), static_cast<int>(hits.size()), hits.data());
    std::array<int, 256> seen{};
    for (int v = 0; v < intrinsics.height; ++v) {
      for (int u = 0; u < intrinsics.width; ++u) {
        const RayHit& hit = hits[v * intrinsics.width + u];
        ASSERT_EQ(hit.z, frame.depth_mm.at<float>(v, u)) << u << "," << v;
        ASSERT_EQ(hit.object_id, frame.object_ids.at<std::uint8_t>(v, u)) << u << "," << v;
        ASSERT_EQ(hit.cos_incidence, frame.cos_incidence.at<float>(v, u)) << u << "," << v;
        ++seen[hit.object_id];
      }
    }
    for (int id : {1, 2, 3, 4, 5, 12}) {  // hand, planes, box, capsule, sphere
      EXPECT_GT(seen[id], 20) << id;
    }
  }
}

TEST(Render, TraceRaysBeyondTheImageStillHitWhatIsThere) {
  const CameraIntrinsics intrinsics;
  // A sphere straddling the left image border, the mesh quad straddling the top one.
  Primitive ball;
  ball.center = {-160.0 / intrinsics.fx * 400.0, 0.0, 400.0};
  ball.radius = 30.0;
  Primitive wall;
  wall.type = Primitive::Type::kPlane;
  wall.center = {0.0, 0.0, 900.0};
  wall.normal = Eigen::Vector3d::UnitZ();
  wall.object_id = kObjectBackground;
  Eigen::Vector3d axis_u, axis_v;
  const TestMesh quad = PlaneQuad({0.0, -120.0 / intrinsics.fy * 500.0, 500.0},
                                  Eigen::Vector3d::UnitZ(), 40.0, 40.0, &axis_u, &axis_v);
  auto renderer = MakeRenderer(intrinsics, quad);
  renderer->SetPrimitives({ball, wall});
  const float points[] = {-10.f, 120.f, 160.f, -12.f, 400.f, 300.f, -1e6f, 0.f};
  RayHit hits[4];
  renderer->TraceRays(points, 4, hits);
  EXPECT_EQ(hits[0].object_id, kObjectOccluder);
  EXPECT_NEAR(hits[0].z, SphereDepth(intrinsics.RayDirection(-10.0, 120.0), ball.center, 30.0),
              kDepthTolerance);
  EXPECT_EQ(hits[1].object_id, kObjectHand);
  EXPECT_NEAR(hits[1].z, 500.0, kDepthTolerance);
  EXPECT_EQ(hits[2].object_id, kObjectBackground);
  EXPECT_EQ(hits[2].z, 900.f);
  EXPECT_NEAR(hits[2].cos_incidence, 1.0 / intrinsics.RayDirection(400.0, 300.0).norm(), 1e-6);
  EXPECT_EQ(hits[3].object_id, kObjectBackground);  // planes are infinite

  renderer->MutableVertices();
  EXPECT_THROW(renderer->TraceRays(points, 4, hits), std::logic_error);
  renderer->CommitVertices();
  EXPECT_THROW(renderer->TraceRays(nullptr, 4, hits), std::invalid_argument);
  EXPECT_NO_THROW(renderer->TraceRays(nullptr, 0, nullptr));
}

}  // namespace
}  // namespace handloop::sim
