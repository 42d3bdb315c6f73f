#include "sim/internal/number_text.h"

namespace handloop::sim::internal {

std::string FormatNumber(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string OutsideRangeMessage(std::string_view what, std::string_view value, double min,
                                double max) {
  return std::string(what) + ": value " + std::string(value) + " is outside [" + FormatNumber(min) +
         ", " + FormatNumber(max) + "]";
}

}  // namespace handloop::sim::internal
