// The text readers of recordings (sim/recording.h): frames.jsonl of our layout,
// intrinsics files (YAML or JSON) and annotations (JSON lines or Dexter1's Pos3D.txt).
// The first byte picks the reader.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_files.h"
#include "sim/input_error.h"
#include "sim/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  namespace sim = handloop::sim;
  namespace fuzz = handloop::fuzz;
  const std::uint8_t reader = data[0] % 5;
  ++data;
  --size;
  fuzz::ClearScratchDirectory();
  try {
    switch (reader) {
      case 0: {
        fuzz::WriteScratchFile("recording/frames.jsonl", data, size);
        sim::LoadRecording(fuzz::ScratchDirectory() / "recording");
        break;
      }
      case 1:
        sim::LoadIntrinsics(fuzz::WriteScratchFile("intrinsics.yaml", data, size));
        break;
      case 2:
        sim::LoadIntrinsics(fuzz::WriteScratchFile("intrinsics.json", data, size));
        break;
      case 3:
        sim::LoadAnnotations(fuzz::WriteScratchFile("Pos3D.txt", data, size), 8);
        break;
      default:
        sim::LoadAnnotations(fuzz::WriteScratchFile("annotations.jsonl", data, size), 8);
        break;
    }
  } catch (const sim::InputError&) {
  }
  return 0;
}
