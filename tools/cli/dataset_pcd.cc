#include "tools/cli/dataset_pcd.h"

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <limits>

#include "sim/input_error.h"

namespace handloop::cli {

std::function<void(const sim::DatasetItem&, const std::filesystem::path&)> WritePointCloud(
    const sim::CameraIntrinsics& intrinsics) {
  return [intrinsics](const sim::DatasetItem& item, const std::filesystem::path& file) {
    pcl::PointCloud<pcl::PointXYZL> cloud(item.depth.cols, item.depth.rows);
    cloud.is_dense = false;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int v = 0; v < item.depth.rows; ++v) {
      for (int u = 0; u < item.depth.cols; ++u) {
        pcl::PointXYZL& point = cloud.at(u, v);
        const std::uint16_t z = item.depth.at<std::uint16_t>(v, u);
        point.label = item.labels.at<std::uint8_t>(v, u);
        // 0 and the DepthSense codes (32001, 32002) are no measurement.
        if (z == 0 || z >= 32001) {
          point.x = point.y = point.z = nan;
          continue;
        }
        const Eigen::Vector3d ray = intrinsics.RayDirection(u, v) * z;
        point.x = static_cast<float>(ray.x());
        point.y = static_cast<float>(ray.y());
        point.z = static_cast<float>(ray.z());
      }
    }
    // Written beside and renamed, as the writer does with every file.
    const std::filesystem::path partial =
        file.parent_path() / ("." + file.filename().string() + ".partial");
    if (pcl::io::savePCDFileBinary(partial.string(), cloud) != 0) {
      throw sim::InputError("cannot write " + partial.string());
    }
    std::error_code error;
    std::filesystem::rename(partial, file, error);
    if (error) throw sim::InputError("cannot write " + file.string());
  };
}

}  // namespace handloop::cli
