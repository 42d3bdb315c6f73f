#include "sim/internal/analytic_primitives.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "sim/camera.h"
#include "sim/render.h"
#include "tests/sim/render_test_scenes.h"

namespace handloop::sim::internal {
namespace {

using testing::kAllOutputs;
using testing::kDepthTolerance;
using testing::kInfinity;
using testing::kTiltedPlaneNormal;
using testing::kTiltedPlanePoint;
using testing::MakeRenderer;
using testing::PlaneDepth;
using testing::PlaneQuad;
using testing::SphereDepth;
using testing::TestMesh;

TEST(AnalyticPrimitive, CameraInsideAShapeSeesItsInside) {
  const Eigen::Vector3d forward(0.0, 0.0, 1.0);
  Primitive sphere;
  sphere.center = {0.0, 0.0, 10.0};
  sphere.radius = 50.0;
  EXPECT_NEAR(PreparedPrimitive(sphere).Intersect(forward), 60.0, 1e-9);
  Primitive box;
  box.type = Primitive::Type::kBox;
  box.half_extents = {10.0, 10.0, 30.0};
  EXPECT_NEAR(PreparedPrimitive(box).Intersect(forward), 30.0, 1e-9);
  Primitive capsule;
  capsule.type = Primitive::Type::kCapsule;
  capsule.center = {0.0, 0.0, -20.0};
  capsule.end = {0.0, 0.0, 20.0};
  capsule.radius = 5.0;
  const PreparedPrimitive prepared(capsule);
  EXPECT_NEAR(prepared.Intersect(forward), 25.0, 1e-9);
  EXPECT_NEAR(prepared.Intersect({1.0, 0.0, 1.0}), 5.0, 1e-9);  // exits the body at x = 5
  // Behind the camera: no hit.
  Primitive behind;
  behind.center = {0.0, 0.0, -100.0};
  behind.radius = 10.0;
  EXPECT_EQ(PreparedPrimitive(behind).Intersect(forward), kInfinity);
  // Normals face the camera, also from inside.
  const Eigen::Vector3d normal = PreparedPrimitive(sphere).Normal(60.0 * forward, forward);
  EXPECT_NEAR(normal.z(), -1.0, 1e-12);
}

// The primitives as DepthRenderer draws them, against closed forms per pixel.

TEST(AnalyticPrimitive, RenderedPlaneMatchesRayPlaneDepth) {
  const CameraIntrinsics intrinsics;
  DepthRenderer renderer(intrinsics, {}, 0, {});
  Primitive plane;
  plane.type = Primitive::Type::kPlane;
  plane.center = kTiltedPlanePoint;
  plane.normal = 3.0 * kTiltedPlaneNormal;  // any length
  plane.object_id = kObjectBackground;
  renderer.SetPrimitives({plane});
  RenderedFrame frame;
  renderer.Render(kAllOutputs, &frame);
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      ASSERT_NEAR(frame.depth_mm.at<float>(v, u), PlaneDepth(intrinsics.RayDirection(u, v)),
                  kDepthTolerance);
    }
  }
  EXPECT_EQ(cv::countNonZero(frame.object_ids == kObjectBackground),
            intrinsics.width * intrinsics.height);
  EXPECT_EQ(cv::countNonZero(frame.labels), 0);
  EXPECT_EQ(renderer.stats().rays_cast, 0);  // primitives are not ray cast
  EXPECT_EQ(renderer.stats().primitive_hits, intrinsics.width * intrinsics.height);
}

TEST(AnalyticPrimitive, RenderedSphereMatchesClosedForm) {
  const CameraIntrinsics intrinsics;
  const Eigen::Vector3d center(25.0, -15.0, 420.0);
  const double radius = 60.0;
  DepthRenderer renderer(intrinsics, {}, 0, {});
  Primitive sphere;
  sphere.center = center;
  sphere.radius = radius;
  renderer.SetPrimitives({sphere});
  RenderedFrame frame;
  renderer.Render(kAllOutputs, &frame);
  int hits = 0, skipped = 0;
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      double gap = 0.0;
      const double z = SphereDepth(intrinsics.RayDirection(u, v), center, radius, &gap);
      const float depth = frame.depth_mm.at<float>(v, u);
      // Both sides decide the silhouette at the pixel centre in double precision;
      // only rays within rounding of tangent (|gap| ~ 1e-9 mm^2) could disagree.
      if (std::abs(gap) < 1e-6) {
        ++skipped;
      } else if (gap > 0.0) {
        ++hits;
        ASSERT_NEAR(depth, z, kDepthTolerance) << "pixel " << u << "," << v;
        EXPECT_EQ(frame.object_ids.at<std::uint8_t>(v, u), kObjectOccluder);
      } else {
        ASSERT_EQ(depth, 0.f) << "pixel " << u << "," << v;
      }
    }
  }
  EXPECT_EQ(skipped, 0);
  EXPECT_GT(hits, 3000);  // ~pi (60 * 224.5 / 420)^2 = 3300 pixels
  EXPECT_EQ(renderer.stats().primitive_hits, hits);
}

TEST(AnalyticPrimitive, RenderedBoxAndCapsuleMatchClosedFormsAndNearerWins) {
  const CameraIntrinsics intrinsics;
  const double angle = 0.4;
  Primitive box;
  box.type = Primitive::Type::kBox;
  box.center = {0.0, 0.0, 500.0};
  box.half_extents = {80.0, 60.0, 20.0};
  box.rotation = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  box.object_id = kObjectOccluder;
  Primitive capsule;
  capsule.type = Primitive::Type::kCapsule;
  capsule.center = {-60.0, -90.0, 400.0};
  capsule.end = {60.0, -90.0, 400.0};
  capsule.radius = 15.0;
  capsule.object_id = kObjectOccluder + 1;
  Primitive ball;
  ball.center = {0.0, 0.0, 420.0};
  ball.radius = 20.0;
  ball.object_id = kObjectOccluder + 2;
  DepthRenderer renderer(intrinsics, {}, 0, {});
  renderer.SetPrimitives({box, capsule, ball});
  RenderedFrame frame;
  renderer.Render(kAllOutputs, &frame);
  const int cu = static_cast<int>(intrinsics.cx), cv = static_cast<int>(intrinsics.cy);
  const auto depth = [&](int u, int v) { return frame.depth_mm.at<float>(v, u); };
  const auto id = [&](int u, int v) { return frame.object_ids.at<std::uint8_t>(v, u); };

  // The ball in front of the box hides the box's centre.
  EXPECT_NEAR(depth(cu, cv), 400.0, kDepthTolerance);
  EXPECT_EQ(id(cu, cv), kObjectOccluder + 2);
  // Every ray of the centre column that meets the box's front face (normal
  // R e_z = (sin a, 0, cos a)) does so at z = c_z - h_z / cos a.
  for (int v : {cv - 20, cv + 20}) {
    EXPECT_NEAR(depth(cu, v), 500.0 - 20.0 / std::cos(angle), kDepthTolerance) << v;
    EXPECT_EQ(id(cu, v), kObjectOccluder);
  }
  // Past the box's rotated edge: nothing.
  EXPECT_EQ(depth(cu + 100, cv), 0.f);

  // Capsule body, centre column: the ray (0, t dy, t) is 15 mm from the axis line
  // y = -90, z = 400 where (t dy + 90)^2 + (t - 400)^2 = 15^2.
  const int v_body = 68;
  const double dy = intrinsics.RayDirection(cu, v_body).y();
  const double a = dy * dy + 1.0, b = 90.0 * dy - 400.0, c = 90.0 * 90.0 + 400.0 * 400.0 - 225.0;
  const double body_z = (-b - std::sqrt(b * b - a * c)) / a;
  EXPECT_NEAR(depth(cu, v_body), body_z, kDepthTolerance);
  EXPECT_EQ(id(cu, v_body), kObjectOccluder + 1);
  // Beyond the segment's end only the end cap is hit.
  const Eigen::Vector2d beyond_end = intrinsics.Project({70.0, -90.0, 390.0});
  const int u_cap = static_cast<int>(std::lround(beyond_end.x()));
  const int v_cap = static_cast<int>(std::lround(beyond_end.y()));
  const double cap_z = SphereDepth(intrinsics.RayDirection(u_cap, v_cap), capsule.end, 15.0);
  ASSERT_LT(cap_z, kInfinity);
  EXPECT_NEAR(depth(u_cap, v_cap), cap_z, kDepthTolerance);
  EXPECT_EQ(id(u_cap, v_cap), kObjectOccluder + 1);

  // Mesh against primitives: a quad at z = 450 covering the centre is nearer than
  // the box but behind the ball; a background plane at 800 fills the rest.
  Eigen::Vector3d axis_u, axis_v;
  const TestMesh quad =
      PlaneQuad({0.0, 0.0, 450.0}, Eigen::Vector3d::UnitZ(), 30.0, 30.0, &axis_u, &axis_v);
  auto with_mesh = MakeRenderer(intrinsics, quad);
  Primitive background;
  background.type = Primitive::Type::kPlane;
  background.center = {0.0, 0.0, 800.0};
  background.normal = Eigen::Vector3d::UnitZ();
  background.object_id = kObjectBackground;
  with_mesh->SetPrimitives({box, capsule, ball, background});
  with_mesh->Render(kAllOutputs, &frame);
  EXPECT_EQ(id(cu, cv), kObjectOccluder + 2);  // ball (400) before the quad (450)
  EXPECT_NEAR(depth(cu, cv), 400.0, kDepthTolerance);
  const int v_in = cv + 14;  // y = 14 / 230.5 * 450 = 27 mm: inside the quad, outside the ball
  EXPECT_EQ(id(cu, v_in), kObjectHand);
  EXPECT_NEAR(depth(cu, v_in), 450.0, kDepthTolerance);
  EXPECT_EQ(id(cu, cv + 20), kObjectOccluder);  // box (~521) past the quad's edge
  EXPECT_EQ(id(5, 5), kObjectBackground);
  EXPECT_NEAR(depth(5, 5), 800.0, kDepthTolerance);
}

}  // namespace
}  // namespace handloop::sim::internal
