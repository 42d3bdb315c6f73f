// Small helpers shared by the test programs (header only).
#ifndef HANDLOOP_TESTS_SIM_TEST_HELPERS_H_
#define HANDLOOP_TESTS_SIM_TEST_HELPERS_H_

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>

#include "sim/input_error.h"

namespace handloop::sim::testing {

inline constexpr double kDeg = M_PI / 180.0;

// The number in environment variable `name`, or fallback when it is unset (the
// DISABLED_ sweeps' knobs).
inline double EnvironmentNumber(const char* name, double fallback) {
  const char* value = std::getenv(name);
  return value ? std::atof(value) : fallback;
}

// The message of the InputError call throws, or "(no InputError)".
inline std::string InputErrorMessage(const std::function<void()>& call) {
  try {
    call();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no InputError)";
}

}  // namespace handloop::sim::testing

#endif  // HANDLOOP_TESTS_SIM_TEST_HELPERS_H_
