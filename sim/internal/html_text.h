// Text helpers of the HTML report (sim/harness_html.h): escaping, fixed-precision
// numbers (locale-independent, so the page is the same byte for byte) and base64.
#ifndef HANDLOOP_SIM_INTERNAL_HTML_TEXT_H_
#define HANDLOOP_SIM_INTERNAL_HTML_TEXT_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace handloop::sim::internal {

// & < > " ' as character references: safe in element text and quoted attributes.
std::string EscapeHtml(std::string_view text);

// value with `decimals` digits after the point; "n/a" when not finite.
std::string Fixed(double value, int decimals);

// Standard base64 (RFC 4648, with padding).
std::string Base64(const std::vector<std::uint8_t>& bytes);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_HTML_TEXT_H_
