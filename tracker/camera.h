// The depth camera's pinhole intrinsics as the tracker sees them (OpenCV camera frame:
// x right, y down, z forward; pixel centres at integer coordinates).
#ifndef HANDLOOP_TRACKER_CAMERA_H_
#define HANDLOOP_TRACKER_CAMERA_H_

namespace handloop::tracker {

struct CameraIntrinsics {
  int width = 320;
  int height = 240;
  double fx = 224.502;
  double fy = 230.494;
  double cx = 160.0;
  double cy = 120.0;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_CAMERA_H_
