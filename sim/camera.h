// Pinhole camera: intrinsics and the OpenCV camera frame (x right, y down, z forward).
#ifndef HANDLOOP_SIM_CAMERA_H_
#define HANDLOOP_SIM_CAMERA_H_

#include <Eigen/Core>

namespace handloop::sim {

// Defaults are the Senz3D as used by the Dexter1 dataset.
struct CameraIntrinsics {
  int width = 320;
  int height = 240;
  double fx = 224.502;
  double fy = 230.494;
  double cx = 160.0;
  double cy = 120.0;

  // Pixel of a point in the camera frame (z > 0). Pixel centres sit at integer
  // coordinates: pixel (u, v) covers [u - 0.5, u + 0.5) x [v - 0.5, v + 0.5).
  Eigen::Vector2d Project(const Eigen::Vector3d& point) const {
    return {fx * point.x() / point.z() + cx, fy * point.y() / point.z() + cy};
  }
  // Direction of the ray through pixel (u, v), scaled so its z component is 1: the
  // ray parameter of a hit is then its z depth.
  Eigen::Vector3d RayDirection(double u, double v) const {
    return {(u - cx) / fx, (v - cy) / fy, 1.0};
  }
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_CAMERA_H_
