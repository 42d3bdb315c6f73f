// Numbers from and to the text of user-facing keys (shape keys, sensor keys): one
// parser with one kind of message, so every key reports bad values alike.
#ifndef HANDLOOP_SIM_INTERNAL_NUMBER_TEXT_H_
#define HANDLOOP_SIM_INTERNAL_NUMBER_TEXT_H_

#include <charconv>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "sim/input_error.h"

namespace handloop::sim::internal {

// Shortest text that reads back as the same double.
std::string FormatNumber(double value);

// "<what>: value <value> is outside [min, max]".
std::string OutsideRangeMessage(std::string_view what, std::string_view value, double min,
                                double max);

// Parses all of text as a T in [min, max], or throws InputError starting with what
// (e.g. "shape key 'length_mm'").
template <typename T>
T ParseNumberInRange(std::string_view what, std::string_view text, double min, double max) {
  T number{};
  const char* end = text.data() + text.size();
  const auto [parsed_end, error] = std::from_chars(text.data(), end, number);
  if (error == std::errc::result_out_of_range) {
    throw InputError(OutsideRangeMessage(what, text, min, max));
  }
  if (error != std::errc() || parsed_end != end) {
    throw InputError(std::string(what) + ": value '" + std::string(text) +
                     (std::is_integral_v<T> ? "' is not an integer" : "' is not a number"));
  }
  if (!(number >= min && number <= max)) {
    throw InputError(OutsideRangeMessage(what, text, min, max));
  }
  return number;
}

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_NUMBER_TEXT_H_
