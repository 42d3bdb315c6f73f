// Recorded depth frames (sim/recording.h, ReadRecordedDepth): PNG through libpng
// (sim/internal/png_reader.h), the header checked before the pixels.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_files.h"
#include "sim/input_error.h"
#include "sim/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = handloop::fuzz::WriteScratchFile("000000.png", data, size);
  try {
    handloop::sim::ReadRecordedDepth(file, handloop::sim::CameraIntrinsics());
  } catch (const handloop::sim::InputError&) {
  }
  return 0;
}
