// PNG files for the handloop tools, through libpng rather than OpenCV's imgcodecs,
// whose image formats pull over a hundred shared libraries into every process.
#ifndef HANDLOOP_SIM_PNG_FILES_H_
#define HANDLOOP_SIM_PNG_FILES_H_

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace handloop::sim {

// A grey PNG file as CV_16UC1 (16-bit) or CV_8UC1 (8 bits or fewer). Throws
// InputError naming the file when it cannot be read, is not a PNG, is corrupt or
// truncated, or is not grey.
cv::Mat ReadGreyPng(const std::filesystem::path& file);

// The PNG bytes of a CV_8UC1, CV_16UC1 or CV_8UC3 (blue-green-red) image; levels 0-9
// (0 stores the rows uncompressed). Throws InputError for another type.
std::string EncodePng(const cv::Mat& image, int compression_level = 6);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_PNG_FILES_H_
