// Sensor profile files (sim/sensor_parameters.h, `--sensor PROFILE.yaml`).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_files.h"
#include "sim/input_error.h"
#include "sim/sensor_parameters.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = handloop::fuzz::WriteScratchFile("profile.yaml", data, size).string();
  try {
    const handloop::sim::SensorProfile profile = handloop::sim::LoadSensorProfile(file);
    // What every output records of it.
    handloop::sim::SensorProfileJson(profile);
  } catch (const handloop::sim::InputError&) {
  }
  return 0;
}
