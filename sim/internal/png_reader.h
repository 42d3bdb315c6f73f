// Grey PNG decoding through libpng, for recorded depth: the handloop programs then
// need not load OpenCV's imgcodecs, whose image formats pull over a hundred shared
// libraries into every process (about 0.15 s of CPU at each start).
#ifndef HANDLOOP_SIM_INTERNAL_PNG_READER_H_
#define HANDLOOP_SIM_INTERNAL_PNG_READER_H_

#include <functional>
#include <opencv2/core.hpp>
#include <string>

namespace handloop::sim::internal {

// What a PNG's header says.
struct PngHeader {
  int width = 0, height = 0;
  int bit_depth = 0;  // per channel: 1, 2, 4, 8 or 16
  int channels = 0;   // 1 grey, 2 grey and alpha, 3 colour, 4 colour and alpha (palette: 3)
};

// The image in `bytes`: CV_16UC1 for a 16-bit grey PNG, CV_8UC1 for grey of 8 bits
// or fewer (expanded to 8), interlaced or not. check_header, when set, runs once the
// header is read and before any pixel is allocated, and may throw its own error (a
// size or kind the caller refuses). Anything else, colour or alpha included, and
// corrupt or truncated data throw InputError naming `name`.
cv::Mat DecodeGreyPng(const std::string& bytes, const std::string& name,
                      const std::function<void(const PngHeader&)>& check_header = {});

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_PNG_READER_H_
