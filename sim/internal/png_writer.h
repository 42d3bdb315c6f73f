// PNG encoding through libpng: grey for the dataset writer's hot loop, colour for the
// report's snapshots (without OpenCV's imgcodecs: sim/internal/png_reader.h says why).
//
// cv::imencode spends several milliseconds on a 320x240 16-bit image whatever the
// compression level (its filter heuristics and byte-wise output). Here level 0 stores
// the rows as they are (no filter, stored deflate blocks: about 0.5 ms per item's two
// images), and levels 1-9 use the Up filter with run-length deflate, the fastest
// combination that still compresses depth well (about 40 KB instead of 150 KB, at
// several milliseconds). Every output is a standard PNG any reader decodes exactly.
#ifndef HANDLOOP_SIM_INTERNAL_PNG_WRITER_H_
#define HANDLOOP_SIM_INTERNAL_PNG_WRITER_H_

#include <opencv2/core.hpp>
#include <string>

namespace handloop::sim::internal {

// image: CV_8UC1, CV_16UC1 (grey) or CV_8UC3 (colour in OpenCV's blue-green-red
// order). Throws InputError for another type or if libpng fails. At level 0 a grey
// image's bytes are written without libpng, exactly as libpng writes them (their
// layout depends on the image's size alone; png_writer.cc).
std::string EncodePng(const cv::Mat& image, int compression_level);
// The same into *png, reusing its memory (the dataset writer's buffers, item after item).
void EncodePng(const cv::Mat& image, int compression_level, std::string* png);

// Always through libpng: the reference for level 0's direct writer.
std::string EncodePngThroughLibpng(const cv::Mat& image, int compression_level);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_PNG_WRITER_H_
