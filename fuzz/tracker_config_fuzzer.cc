// The tracker's KEY=VALUE settings (tracker/tracker_config.h): `--tracker KEY=VALUE`
// and a scenario's `tracker:` map. One setting per input line.
#include <cstddef>
#include <cstdint>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tracker/tracker_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  std::map<std::string, std::string> values;
  try {
    for (std::string line; std::getline(lines, line);) {
      auto [key, value] = handloop::tracker::SplitKeyValue(line);
      values[key] = value;
    }
    const handloop::tracker::TrackerConfig config = handloop::tracker::TrackerConfigFromMap(values);
    // What reports record of it.
    handloop::tracker::TrackerConfigValues(config);
  } catch (const std::invalid_argument&) {
    // The documented error for a bad key or value.
  }
  return 0;
}
