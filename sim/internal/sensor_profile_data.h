// The built-in sensor profiles' YAML text, compiled in from sim/sensor_profiles/ by
// the build (sim/CMakeLists.txt), so the library needs no data files at run time.
#ifndef HANDLOOP_SIM_INTERNAL_SENSOR_PROFILE_DATA_H_
#define HANDLOOP_SIM_INTERNAL_SENSOR_PROFILE_DATA_H_

#include <string_view>
#include <vector>

namespace handloop::sim::internal {

struct SensorProfileData {
  std::string_view name;
  std::string_view yaml;
};

// ideal, senz3d, senz3d_harsh: in that order.
const std::vector<SensorProfileData>& BuiltInSensorProfileData();

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_SENSOR_PROFILE_DATA_H_
