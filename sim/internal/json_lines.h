// Reading the harness's text files: whole files and JSON lines, with every problem an
// InputError naming the file (and line).
#ifndef HANDLOOP_SIM_INTERNAL_JSON_LINES_H_
#define HANDLOOP_SIM_INTERNAL_JSON_LINES_H_

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace handloop::sim::internal {

// The whole file; InputError "cannot read FILE".
std::string ReadWholeFile(const std::filesystem::path& file);

// Calls visit(record, "FILE:LINE") for each non-empty line, parsed; a line that is not
// JSON is an InputError "FILE:LINE: not JSON: ...". visit may throw its own.
void ForEachJsonLine(
    const std::filesystem::path& file,
    const std::function<void(const nlohmann::json& record, const std::string& where)>& visit);

// value as JSON, null when it is not finite (JSON has no NaN or infinity).
nlohmann::json NumberOrNull(double value);

// The member `key` of `object`, or null if object is not an object or has no such
// member. Readers of outside JSON use this, never `const json::operator[]`: on a
// missing key that reads past the object (undefined behaviour, found by fuzz/).
const nlohmann::json& Member(const nlohmann::json& object, const std::string& key);

// The boolean member `key` of `object`, `fallback` if absent; InputError
// "WHERE: 'KEY' is not true or false" for another type (json::value would throw
// nlohmann's type_error, which names neither the file nor the key).
bool BooleanMember(const nlohmann::json& object, const std::string& key, bool fallback,
                   const std::string& where);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_JSON_LINES_H_
