#include "sim/render.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tests/sim/render_test_scenes.h"

namespace handloop::sim {
namespace {

using testing::BitwiseEqual;
using testing::Deformed;
using testing::Icosphere;
using testing::kAllOutputs;
using testing::kDepthTolerance;
using testing::kEveryOutput;
using testing::kInfinity;
using testing::kTiltedPlaneNormal;
using testing::kTiltedPlanePoint;
using testing::MakeRenderer;
using testing::MixedScene;
using testing::PlaneDepth;
using testing::PlaneQuad;
using testing::SphereDepth;
using testing::TestMesh;
using testing::WriteVertices;

void ExpectFramesBitwiseEqual(const RenderedFrame& a, const RenderedFrame& b) {
  EXPECT_TRUE(BitwiseEqual(a.depth_mm, b.depth_mm));
  EXPECT_TRUE(BitwiseEqual(a.depth_16u, b.depth_16u));
  EXPECT_TRUE(BitwiseEqual(a.labels, b.labels));
  EXPECT_TRUE(BitwiseEqual(a.object_ids, b.object_ids));
  EXPECT_TRUE(BitwiseEqual(a.normals, b.normals));
  EXPECT_TRUE(BitwiseEqual(a.incidence, b.incidence));
  EXPECT_TRUE(BitwiseEqual(a.cos_incidence, b.cos_incidence));
}

// The tilted quad seen through `intrinsics`: hits match the ray-plane depth, pixels
// whose rays pass clearly outside the quad are misses.
void ExpectTiltedQuadRendered(const CameraIntrinsics& intrinsics) {
  Eigen::Vector3d axis_u, axis_v;
  const double half_width = 200.0, half_height = 150.0;
  const TestMesh quad =
      PlaneQuad(kTiltedPlanePoint, kTiltedPlaneNormal, half_width, half_height, &axis_u, &axis_v);
  auto renderer = MakeRenderer(intrinsics, quad);
  RenderedFrame frame;
  renderer->Render(RenderOutputs{true, true, true, false}, &frame);
  ASSERT_EQ(frame.depth_mm.rows, intrinsics.height);
  ASSERT_EQ(frame.depth_mm.cols, intrinsics.width);
  int inside = 0, outside = 0;
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3d direction = intrinsics.RayDirection(u, v);
      const double z = PlaneDepth(direction);
      const Eigen::Vector3d offset = z * direction - kTiltedPlanePoint;
      const double along_u = std::abs(offset.dot(axis_u)), along_v = std::abs(offset.dot(axis_v));
      const float depth = frame.depth_mm.at<float>(v, u);
      // 0.1 mm either side of the edge is left to the float ray-triangle test.
      if (along_u < half_width - 0.1 && along_v < half_height - 0.1) {
        ++inside;
        ASSERT_NEAR(depth, z, kDepthTolerance) << "pixel " << u << "," << v;
        EXPECT_EQ(frame.depth_16u.at<std::uint16_t>(v, u), std::floor(depth + 0.5));
        EXPECT_EQ(frame.object_ids.at<std::uint8_t>(v, u), kObjectHand);
      } else if (along_u > half_width + 0.1 || along_v > half_height + 0.1) {
        ++outside;
        ASSERT_EQ(depth, 0.f) << "pixel " << u << "," << v;
        EXPECT_EQ(frame.depth_16u.at<std::uint16_t>(v, u), 0);
        EXPECT_EQ(frame.object_ids.at<std::uint8_t>(v, u), kObjectNone);
      }
    }
  }
  EXPECT_GT(inside, intrinsics.width * intrinsics.height / 10);
  EXPECT_GT(outside, intrinsics.width * intrinsics.height / 10);
  EXPECT_EQ(renderer->stats().hand_hits, cv::countNonZero(frame.depth_mm));
}

TEST(Render, TiltedPlanarMeshMatchesRayPlaneDepth) { ExpectTiltedQuadRendered(CameraIntrinsics{}); }

TEST(Render, CustomIntrinsicsAreHonoured) {
  CameraIntrinsics intrinsics;
  intrinsics.width = 640;
  intrinsics.height = 480;
  intrinsics.fx = 520.0;
  intrinsics.fy = 495.0;
  intrinsics.cx = 301.5;
  intrinsics.cy = 250.25;
  ExpectTiltedQuadRendered(intrinsics);

  // The sphere's centre ray lands on Project(center), off the image centre.
  const Eigen::Vector3d center(-60.0, 35.0, 500.0);
  DepthRenderer renderer(intrinsics, {}, 0, {});
  Primitive sphere;
  sphere.center = center;
  sphere.radius = 40.0;
  renderer.SetPrimitives({sphere});
  RenderedFrame frame;
  renderer.Render(RenderOutputs{}, &frame);
  const Eigen::Vector2d pixel = intrinsics.Project(center);
  const int u = static_cast<int>(std::lround(pixel.x())),
            v = static_cast<int>(std::lround(pixel.y()));
  EXPECT_NEAR(frame.depth_mm.at<float>(v, u),
              SphereDepth(intrinsics.RayDirection(u, v), center, 40.0), kDepthTolerance);
  const int radius_pixels = static_cast<int>(40.0 * intrinsics.fx / 500.0);
  EXPECT_EQ(frame.depth_mm.at<float>(v, u + radius_pixels + 3), 0.f);
  EXPECT_GT(frame.depth_mm.at<float>(v, u + radius_pixels - 3), 0.f);
}

TEST(Render, IcosphereMeshStaysWithinItsChordErrorOfTheSphere) {
  const CameraIntrinsics intrinsics;
  const Eigen::Vector3d center(-10.0, 8.0, 450.0);
  const double radius = 60.0;
  const TestMesh mesh = Icosphere(24, radius, center);
  ASSERT_EQ(mesh.triangles.size(), 20u * 24 * 24);
  // Every triangle lies between the sphere and the ball of radius `inner` (the least
  // distance from the centre to a triangle's plane).
  double inner = radius;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized();
    inner = std::min(inner, std::abs(n.dot(a - center)));
  }
  const double chord_error = radius - inner;
  ASSERT_LT(chord_error, 0.2);
  ASSERT_GT(chord_error, 0.0);

  auto renderer = MakeRenderer(intrinsics, mesh);
  RenderedFrame frame;
  renderer->Render(RenderOutputs{}, &frame);
  int checked = 0;
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3d direction = intrinsics.RayDirection(u, v);
      const double outer_z = SphereDepth(direction, center, radius);
      const double inner_z = SphereDepth(direction, center, inner);
      const float depth = frame.depth_mm.at<float>(v, u);
      if (inner_z < kInfinity) {
        ++checked;
        ASSERT_GE(depth, outer_z - kDepthTolerance) << "pixel " << u << "," << v;
        ASSERT_LE(depth, inner_z + kDepthTolerance) << "pixel " << u << "," << v;
      } else if (outer_z == kInfinity) {
        ASSERT_EQ(depth, 0.f) << "pixel " << u << "," << v;
      } else if (depth != 0.f) {  // the fringe between the two balls may go either way
        ASSERT_GE(depth, outer_z - kDepthTolerance);
      }
    }
  }
  EXPECT_GT(checked, 2500);
}

TEST(Render, LabelsFollowTheDominantVertex) {
  const CameraIntrinsics intrinsics;
  // Two halves of a plane at z = 500 sharing no vertices: left labelled 3, right 7.
  TestMesh halves;
  for (int half = 0; half < 2; ++half) {
    const int first = static_cast<int>(halves.vertices.size());
    const double x0 = half == 0 ? -100.0 : 0.0;
    for (int row = 0; row <= 4; ++row) {
      for (int col = 0; col <= 5; ++col) {
        halves.vertices.emplace_back(x0 + 20.0 * col, -80.0 + 40.0 * row, 500.0);
        halves.labels.push_back(half == 0 ? 3 : 7);
      }
    }
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col < 5; ++col) {
        const int corner = first + row * 6 + col;
        halves.triangles.emplace_back(corner, corner + 1, corner + 7);
        halves.triangles.emplace_back(corner, corner + 7, corner + 6);
      }
    }
  }
  auto renderer = MakeRenderer(intrinsics, halves);
  RenderedFrame frame;
  renderer->Render(RenderOutputs{true, true, false, false}, &frame);
  int left = 0, right = 0;
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3d point = 500.0 * intrinsics.RayDirection(u, v);
      const std::uint8_t label = frame.labels.at<std::uint8_t>(v, u);
      const bool on_mesh = std::abs(point.x()) < 99.5 && std::abs(point.y()) < 79.5;
      if (!on_mesh) {
        if (std::abs(point.x()) > 100.5 || std::abs(point.y()) > 80.5) {
          ASSERT_EQ(label, 0);
        }
      } else if (point.x() < -0.5) {
        ++left;
        ASSERT_EQ(label, 3) << "pixel " << u << "," << v;
      } else if (point.x() > 0.5) {
        ++right;
        ASSERT_EQ(label, 7) << "pixel " << u << "," << v;
      }
    }
  }
  EXPECT_GT(left, 1000);
  EXPECT_GT(right, 1000);

  // One triangle labelled 1, 2, 3 by vertex: each pixel takes the label of its
  // largest barycentric weight.
  TestMesh triangle;
  triangle.vertices = {{-100.0, -80.0, 500.0}, {100.0, -60.0, 500.0}, {-20.0, 90.0, 500.0}};
  triangle.triangles = {{0, 1, 2}};
  triangle.labels = {1, 2, 3};
  auto single = MakeRenderer(intrinsics, triangle);
  single->Render(RenderOutputs{true, true, false, false}, &frame);
  const Eigen::Vector3d& p0 = triangle.vertices[0];
  const Eigen::Vector3d e1 = triangle.vertices[1] - p0, e2 = triangle.vertices[2] - p0;
  const double area = e1.x() * e2.y() - e1.y() * e2.x();
  int checked = 0;
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3d q = 500.0 * intrinsics.RayDirection(u, v) - p0;
      const double w1 = (q.x() * e2.y() - q.y() * e2.x()) / area;
      const double w2 = (e1.x() * q.y() - e1.y() * q.x()) / area;
      const std::array<double, 3> w = {1.0 - w1 - w2, w1, w2};
      if (*std::min_element(w.begin(), w.end()) < 0.01) continue;  // near or off an edge
      std::array<double, 3> sorted = w;
      std::sort(sorted.begin(), sorted.end());
      if (sorted[2] - sorted[1] < 0.01) continue;  // no clear winner
      const int dominant = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
      ++checked;
      ASSERT_EQ(frame.labels.at<std::uint8_t>(v, u), dominant + 1) << "pixel " << u << "," << v;
    }
  }
  EXPECT_GT(checked, 1000);

  // Primitives carry no part label.
  Primitive ball;
  ball.center = {-30.0, 0.0, 300.0};
  ball.radius = 20.0;
  single->SetPrimitives({ball});
  single->Render(RenderOutputs{true, true, false, false}, &frame);
  const Eigen::Vector2d ball_pixel = intrinsics.Project(ball.center);
  const int ball_u = static_cast<int>(ball_pixel.x()), ball_v = static_cast<int>(ball_pixel.y());
  EXPECT_GT(frame.depth_mm.at<float>(ball_v, ball_u), 0.f);
  EXPECT_EQ(frame.labels.at<std::uint8_t>(ball_v, ball_u), 0);
  EXPECT_EQ(single->stats().primitive_hits,
            cv::countNonZero(frame.depth_mm) - single->stats().hand_hits);
}

TEST(Render, NormalsAndIncidenceOfATiltedPlane) {
  const CameraIntrinsics intrinsics;
  Eigen::Vector3d axis_u, axis_v;
  const TestMesh quad =
      PlaneQuad(kTiltedPlanePoint, kTiltedPlaneNormal, 1000.0, 1000.0, &axis_u, &axis_v);
  auto mesh_renderer = MakeRenderer(intrinsics, quad);
  Primitive plane;
  plane.type = Primitive::Type::kPlane;
  plane.center = kTiltedPlanePoint;
  plane.normal = kTiltedPlaneNormal;  // faces away: the renderer must turn it around
  plane.object_id = kObjectBackground;
  DepthRenderer primitive_renderer(intrinsics, {}, 0, {});
  primitive_renderer.SetPrimitives({plane});
  const Eigen::Vector3d facing = -kTiltedPlaneNormal;
  for (DepthRenderer* renderer : {mesh_renderer.get(), &primitive_renderer}) {
    RenderedFrame frame;
    renderer->Render(kAllOutputs, &frame);
    ASSERT_EQ(frame.normals.type(), CV_32FC3);
    for (int v = 0; v < intrinsics.height; v += 3) {
      for (int u = 0; u < intrinsics.width; u += 3) {
        const Eigen::Vector3d direction = intrinsics.RayDirection(u, v);
        const cv::Vec3f normal = frame.normals.at<cv::Vec3f>(v, u);
        for (int axis = 0; axis < 3; ++axis) ASSERT_NEAR(normal[axis], facing[axis], 1e-5);
        const double expected = std::acos(facing.dot(-direction.normalized()));
        ASSERT_NEAR(frame.incidence.at<float>(v, u), expected, 1e-5) << u << "," << v;
      }
    }
  }

  // A sphere's normal points from its centre to the hit.
  Primitive ball;
  ball.center = {0.0, 0.0, 400.0};
  ball.radius = 50.0;
  primitive_renderer.SetPrimitives({ball});
  RenderedFrame frame;
  primitive_renderer.Render(kAllOutputs, &frame);
  for (const auto& [u, v] : {std::pair{160, 120}, {175, 110}, {150, 135}}) {
    const Eigen::Vector3d direction = intrinsics.RayDirection(u, v);
    const Eigen::Vector3d expected =
        (SphereDepth(direction, ball.center, ball.radius) * direction - ball.center) / ball.radius;
    const cv::Vec3f normal = frame.normals.at<cv::Vec3f>(v, u);
    for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(normal[axis], expected[axis], 1e-5);
  }
}

// A deformed copy of the sphere: moved, squashed and rippled.
TEST(Render, RefitEqualsAFreshBuildAndUncommittedWritesThrow) {
  const CameraIntrinsics intrinsics;
  const Eigen::Vector3d center(0.0, 0.0, 450.0);
  TestMesh mesh = Icosphere(16, 60.0, center);
  for (const Eigen::Vector3d& p : mesh.vertices) mesh.labels.push_back(p.y() < 0.0 ? 4 : 9);
  const std::vector<Eigen::Vector3d> moved = Deformed(mesh, center);

  auto refitted = MakeRenderer(intrinsics, mesh);
  RenderedFrame before;
  refitted->Render(kAllOutputs, &before);
  WriteVertices(moved, refitted.get());
  RenderedFrame after_refit;
  refitted->Render(kAllOutputs, &after_refit);

  TestMesh fresh_mesh = mesh;
  fresh_mesh.vertices = moved;
  auto fresh = MakeRenderer(intrinsics, fresh_mesh);
  RenderedFrame fresh_frame;
  fresh->Render(kAllOutputs, &fresh_frame);

  ExpectFramesBitwiseEqual(after_refit, fresh_frame);
  EXPECT_EQ(refitted->stats().rays_cast, fresh->stats().rays_cast);
  EXPECT_EQ(refitted->stats().hand_hits, fresh->stats().hand_hits);
  EXPECT_FALSE(BitwiseEqual(before.depth_mm, after_refit.depth_mm));  // it did move

  refitted->MutableVertices();
  EXPECT_THROW(refitted->Render(kAllOutputs, &after_refit), std::logic_error);
  refitted->CommitVertices();
  EXPECT_NO_THROW(refitted->Render(kAllOutputs, &after_refit));

  DepthRenderer never_committed(intrinsics, mesh.triangles, static_cast<int>(mesh.vertices.size()),
                                mesh.labels);
  EXPECT_THROW(never_committed.Render(kAllOutputs, &after_refit), std::logic_error);
}

TEST(Render, BitwiseDeterministicAcrossRunsAndThreadCounts) {
  CameraIntrinsics intrinsics;
  intrinsics.width = 640;
  intrinsics.height = 480;
  intrinsics.fx = 449.004;
  intrinsics.fy = 460.988;
  intrinsics.cx = 320.0;
  intrinsics.cy = 240.0;
  const Eigen::Vector3d center(10.0, 5.0, 420.0);
  TestMesh mesh = Icosphere(20, 60.0, center);
  for (const Eigen::Vector3d& p : mesh.vertices) {
    mesh.labels.push_back(
        static_cast<std::uint8_t>(1 + (p.x() > center.x()) + 2 * (p.y() > center.y())));
  }
  const std::vector<Eigen::Vector3d> moved = Deformed(mesh, center);
  std::vector<Primitive> primitives(4);
  primitives[0].type = Primitive::Type::kPlane;
  primitives[0].center = {0.0, 0.0, 700.0};
  primitives[0].normal = {0.1, -0.2, 1.0};
  primitives[0].object_id = kObjectBackground;
  primitives[1].type = Primitive::Type::kBox;
  primitives[1].center = {-90.0, 40.0, 520.0};
  primitives[1].half_extents = {40.0, 30.0, 25.0};
  primitives[1].rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()).toRotationMatrix();
  primitives[2].type = Primitive::Type::kCapsule;
  primitives[2].center = {-20.0, 30.0, 300.0};  // in front of the sphere
  primitives[2].end = {40.0, 50.0, 320.0};
  primitives[2].radius = 12.0;
  primitives[2].object_id = kObjectOccluder + 1;
  primitives[3].center = {60.0, 60.0, 400.0};
  primitives[3].radius = 25.0;
  primitives[3].object_id = kObjectOccluder + 2;

  std::vector<RenderedFrame> frames;
  std::vector<RenderStats> stats;
  for (int threads : {1, 2, 3}) {
    auto renderer = MakeRenderer(intrinsics, mesh, threads);
    renderer->SetPrimitives(primitives);
    RenderedFrame first;
    renderer->Render(kEveryOutput, &first);
    WriteVertices(moved, renderer.get());
    for (int repeat = 0; repeat < 2; ++repeat) {
      frames.emplace_back();
      renderer->Render(kEveryOutput, &frames.back());
      stats.push_back(renderer->stats());
    }
  }
  ASSERT_GT(stats[0].hand_hits, 5000);
  ASSERT_GT(stats[0].primitive_hits, 100000);
  for (int id : {2, 3, 4, 5}) {  // background, box, capsule, sphere
    ASSERT_GT(cv::countNonZero(frames[0].object_ids == id), 100) << id;
  }
  for (size_t i = 1; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    ExpectFramesBitwiseEqual(frames[0], frames[i]);
    EXPECT_EQ(stats[i].rays_cast, stats[0].rays_cast);
    EXPECT_EQ(stats[i].hand_hits, stats[0].hand_hits);
    EXPECT_EQ(stats[i].primitive_hits, stats[0].primitive_hits);
  }
}

TEST(Render, ReusesBuffersAndReleasesUnrequestedImages) {
  const CameraIntrinsics intrinsics;
  auto renderer = MakeRenderer(intrinsics, Icosphere(8, 40.0, {0.0, 0.0, 400.0}));
  RenderedFrame frame;
  renderer->Render(kAllOutputs, &frame);
  const uchar* depth_buffer = frame.depth_mm.data;
  renderer->Render(RenderOutputs{true, false, false, false}, &frame);
  EXPECT_EQ(frame.depth_mm.data, depth_buffer);
  EXPECT_TRUE(frame.labels.empty());
  EXPECT_TRUE(frame.object_ids.empty());
  EXPECT_TRUE(frame.normals.empty());
  EXPECT_TRUE(frame.incidence.empty());
  EXPECT_EQ(frame.depth_16u.type(), CV_16U);
}

TEST(Render, Depth16RoundsToMillimetresAndDropsOutOfRange) {
  const CameraIntrinsics intrinsics;
  DepthRenderer renderer(intrinsics, {}, 0, {});
  RenderedFrame frame;
  for (const auto& [z, expected] :
       {std::pair{1234.4, 1234}, {1234.6, 1235}, {65534.4, 65534}, {70000.0, 0}}) {
    Primitive plane;
    plane.type = Primitive::Type::kPlane;
    plane.center = {0.0, 0.0, z};
    plane.normal = Eigen::Vector3d::UnitZ();
    plane.object_id = kObjectBackground;
    renderer.SetPrimitives({plane});
    renderer.Render(RenderOutputs{}, &frame);
    EXPECT_NEAR(frame.depth_mm.at<float>(10, 10), z, 1e-2 * z / 1000.0);
    EXPECT_EQ(frame.depth_16u.at<std::uint16_t>(10, 10), expected) << z;
  }
}

TEST(Render, CosIncidenceIsTheCosineOfTheIncidence) {
  const CameraIntrinsics intrinsics;
  auto renderer = MixedScene(intrinsics, 1);
  RenderedFrame frame;
  renderer->Render(kEveryOutput, &frame);
  ASSERT_EQ(frame.cos_incidence.type(), CV_32F);
  std::array<int, 256> checked{};  // per object id
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const float cosine = frame.cos_incidence.at<float>(v, u);
      const std::uint8_t id = frame.object_ids.at<std::uint8_t>(v, u);
      if (frame.depth_mm.at<float>(v, u) == 0.f) {
        ASSERT_EQ(cosine, 0.f) << u << "," << v;
        continue;
      }
      ASSERT_GE(cosine, 0.f);
      ASSERT_LE(cosine, 1.f);
      ASSERT_NEAR(cosine, std::cos(frame.incidence.at<float>(v, u)), 1e-5) << u << "," << v;
      // And the normal's, independently of the incidence image.
      const cv::Vec3f n = frame.normals.at<cv::Vec3f>(v, u);
      const Eigen::Vector3d direction = intrinsics.RayDirection(u, v).normalized();
      ASSERT_NEAR(cosine, -(n[0] * direction.x() + n[1] * direction.y() + n[2] * direction.z()),
                  1e-5)
          << u << "," << v;
      ++checked[id];
    }
  }
  for (int id : {1, 2, 3, 4, 5, 12}) {  // hand, planes, box, capsule, sphere
    EXPECT_GT(checked[id], 100) << id;
  }

  // Cosines alone match those rendered with everything.
  RenderedFrame cosines_only;
  renderer->Render(RenderOutputs{false, false, false, false, true}, &cosines_only);
  EXPECT_TRUE(BitwiseEqual(cosines_only.cos_incidence, frame.cos_incidence));
  EXPECT_TRUE(cosines_only.depth_mm.empty());
}

TEST(Render, RejectsBadInput) {
  const CameraIntrinsics intrinsics;
  const std::vector<Eigen::Vector3i> triangle = {{0, 1, 2}};
  EXPECT_THROW(DepthRenderer(intrinsics, triangle, 2, {}), std::invalid_argument);
  EXPECT_THROW(DepthRenderer(intrinsics, triangle, 3, {1, 2}), std::invalid_argument);
  EXPECT_THROW(DepthRenderer(intrinsics, triangle, 3, {}, 0), std::invalid_argument);
  CameraIntrinsics no_focal = intrinsics;
  no_focal.fx = 0.0;
  EXPECT_THROW(DepthRenderer(no_focal, triangle, 3, {}), std::invalid_argument);

  DepthRenderer renderer(intrinsics, triangle, 3, {});
  Primitive flat;
  flat.radius = 0.0;
  EXPECT_THROW(renderer.SetPrimitives({flat}), std::invalid_argument);
  Primitive skewed;
  skewed.type = Primitive::Type::kBox;
  skewed.rotation(0, 1) = 0.5;
  EXPECT_THROW(renderer.SetPrimitives({skewed}), std::invalid_argument);
  Primitive no_normal;
  no_normal.type = Primitive::Type::kPlane;
  no_normal.normal.setZero();
  EXPECT_THROW(renderer.SetPrimitives({no_normal}), std::invalid_argument);
  Primitive unnamed;
  unnamed.object_id = kObjectNone;
  EXPECT_THROW(renderer.SetPrimitives({unnamed}), std::invalid_argument);
}

}  // namespace
}  // namespace handloop::sim
