// Decision forest model files (tracker/decision_forest.h, Deserialize), then the
// forest classifying a small depth image: a model that loads must be safe to run.
//
// The model ends in a checksum that random bytes almost never match; the target
// rewrites it so the fuzzer reaches the parser behind it (the checksum test itself
// is trivial: one comparison).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "tracker/decision_forest.h"

namespace {

// FNV-1a, 64 bit: the model's checksum (tracker/decision_forest_io.cc).
std::uint64_t Fnv1a(const std::string& bytes, std::size_t size) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(bytes[i]);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// A hand-like blob at 400 mm on a 160x120 image (wide enough that a huge offset added
// to x can overflow), a near-range strip of 1-150 mm depths, background 0.
cv::Mat TestDepth() {
  cv::Mat depth(120, 160, CV_16UC1, cv::Scalar(0));
  for (int y = 30; y < 90; ++y) {
    for (int x = 50; x < 150; ++x) depth.at<std::uint16_t>(y, x) = 380 + (x + y) % 40;
  }
  for (int x = 0; x < 150; ++x) depth.at<std::uint16_t>(100, x) = x + 1;
  return depth;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= sizeof(std::uint64_t)) {
    const std::size_t body = bytes.size() - sizeof(std::uint64_t);
    const std::uint64_t checksum = Fnv1a(bytes, body);
    std::memcpy(&bytes[body], &checksum, sizeof checksum);
  }
  try {
    const handloop::tracker::DecisionForest forest =
        handloop::tracker::DecisionForest::Deserialize(bytes);
    static const cv::Mat depth = TestDepth();
    forest.Classify(depth);
    forest.Label(depth, 20, 20);
  } catch (const std::invalid_argument&) {
    // The reader's documented error for a bad model.
  }
  return 0;
}
