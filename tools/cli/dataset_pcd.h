// handloop dataset --pcd: an organized PCL cloud per item.
#ifndef HANDLOOP_TOOLS_CLI_DATASET_PCD_H_
#define HANDLOOP_TOOLS_CLI_DATASET_PCD_H_

#include <filesystem>
#include <functional>

#include "sim/camera.h"
#include "sim/dataset.h"

namespace handloop::cli {

// Writes a binary PCD of pcl::PointXYZL, organized (width x height of the image):
// per pixel the camera-frame point in millimetres from the depth (NaN for no
// measurement) and the pixel's part label.
std::function<void(const sim::DatasetItem&, const std::filesystem::path&)> WritePointCloud(
    const sim::CameraIntrinsics& intrinsics);

}  // namespace handloop::cli

#endif  // HANDLOOP_TOOLS_CLI_DATASET_PCD_H_
