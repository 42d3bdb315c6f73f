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

// A glTF 2.0 binary of `json_text` and a BIN chunk `bin`, each padded to 4 bytes as
// the format wants (spaces and zeros).
inline std::string GlbBytes(std::string json_text, std::string bin) {
  while (json_text.size() % 4 != 0) json_text += ' ';
  while (bin.size() % 4 != 0) bin += '\0';
  const auto u32 = [](size_t value) {
    std::string bytes(4, '\0');
    for (int i = 0; i < 4; ++i) bytes[i] = static_cast<char>((value >> (8 * i)) & 0xff);
    return bytes;
  };
  return "glTF" + u32(2) + u32(12 + 8 + json_text.size() + 8 + bin.size()) + u32(json_text.size()) +
         "JSON" + json_text + u32(bin.size()) + std::string("BIN\0", 4) + bin;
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
