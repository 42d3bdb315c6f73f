#include "sim/png_files.h"

#include "sim/internal/json_lines.h"
#include "sim/internal/png_reader.h"
#include "sim/internal/png_writer.h"

namespace handloop::sim {

cv::Mat ReadGreyPng(const std::filesystem::path& file) {
  return internal::DecodeGreyPng(internal::ReadWholeFile(file), file.string());
}

std::string EncodePng(const cv::Mat& image, int compression_level) {
  return internal::EncodePng(image, compression_level);
}

}  // namespace handloop::sim
