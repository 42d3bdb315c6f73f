// Scenes of analytic primitives for the sensor model's tests, with the geometry the
// tests compute independently of the renderer: header-only, as the test build lists
// test sources by glob.
#ifndef HANDLOOP_TESTS_SIM_SENSOR_TEST_SCENES_H_
#define HANDLOOP_TESTS_SIM_SENSOR_TEST_SCENES_H_

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "sim/render.h"
#include "sim/tof_sensor.h"
#include "tests/sim/render_test_scenes.h"

namespace handloop::sim::testing {

// A background plane facing the camera at z = distance.
inline Primitive FrontalPlane(double distance_mm) {
  Primitive plane;
  plane.type = Primitive::Type::kPlane;
  plane.center = Eigen::Vector3d(0, 0, distance_mm);
  plane.normal = -Eigen::Vector3d::UnitZ();
  plane.object_id = kObjectBackground;
  return plane;
}

// The step-edge box: front face 120 x 120 mm at z = 500 (200 mm before a wall at
// 700 mm), turned 10 degrees about the optical axis so its edges cross pixels at
// every sub-pixel offset.
inline constexpr double kStepBoxFrontMm = 500.0;
inline constexpr double kStepBoxHalfSideMm = 60.0;
inline constexpr double kStepBoxTurn = 10.0 * M_PI / 180.0;
inline Primitive StepBox() {
  Primitive box;
  box.type = Primitive::Type::kBox;
  box.center = Eigen::Vector3d(0, 0, kStepBoxFrontMm + 50.0);
  box.half_extents = Eigen::Vector3d(kStepBoxHalfSideMm, kStepBoxHalfSideMm, 50.0);
  box.rotation = Eigen::AngleAxisd(kStepBoxTurn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.object_id = kObjectOccluder;
  return box;
}

// Where the ray through pixel (x, y) meets a plane primitive, and the amplitude the
// sensor model's formula gives it: albedo cos(incidence) (300 / range)^2.
class PlaneGeometry {
 public:
  PlaneGeometry(const CameraIntrinsics& intrinsics, const Primitive& plane, double albedo)
      : intrinsics_(intrinsics), plane_(plane), albedo_(albedo) {
    plane_.normal.normalize();
  }
  Eigen::Vector3d Direction(double x, double y) const { return intrinsics_.RayDirection(x, y); }
  // z of the hit; negative or infinite when the ray misses.
  double Z(double x, double y) const {
    return plane_.normal.dot(plane_.center) / plane_.normal.dot(Direction(x, y));
  }
  double Range(double x, double y) const { return Z(x, y) * Direction(x, y).norm(); }
  double Amplitude(double x, double y) const {
    const Eigen::Vector3d d = Direction(x, y);
    const double cosine = std::abs(plane_.normal.dot(d)) / d.norm();
    const double range = Range(x, y);
    return albedo_ * cosine * (300.0 / range) * (300.0 / range);
  }

 private:
  CameraIntrinsics intrinsics_;
  Primitive plane_;
  double albedo_;
};

// Primitives rendered once (no mesh); Measure runs a fresh sensor on the render.
class PrimitiveScene {
 public:
  explicit PrimitiveScene(std::vector<Primitive> primitives, int threads = 1)
      : primitives_(primitives), renderer_(CameraIntrinsics(), {}, 0, {}, threads) {
    renderer_.SetPrimitives(std::move(primitives));
    renderer_.Render(TimeOfFlightSensor::RequiredOutputs(), &ideal_);
  }
  SensorFrame Measure(const SensorParameters& parameters, std::uint64_t seed,
                      std::uint32_t frame_index, int threads = 1) const {
    TimeOfFlightSensor sensor(CameraIntrinsics(), parameters, seed, threads);
    SensorFrame frame;
    sensor.BeginFrame(frame_index);
    for (size_t k = 0; k < sensor.ExposureOffsets().size(); ++k)
      sensor.AddExposure(ideal_, renderer_);
    sensor.FinishFrame(frame_index / 60.0, &frame);
    return frame;
  }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  const RenderedFrame& ideal() const { return ideal_; }
  const DepthRenderer& renderer() const { return renderer_; }

 private:
  std::vector<Primitive> primitives_;
  DepthRenderer renderer_;
  RenderedFrame ideal_;
};

inline bool BitwiseEqual(const SensorFrame& a, const SensorFrame& b) {
  return a.delivered == b.delivered && a.timestamp == b.timestamp &&
         BitwiseEqual(a.depth, b.depth) && BitwiseEqual(a.amplitude, b.amplitude) &&
         BitwiseEqual(a.status, b.status);
}

}  // namespace handloop::sim::testing

#endif  // HANDLOOP_TESTS_SIM_SENSOR_TEST_SCENES_H_
