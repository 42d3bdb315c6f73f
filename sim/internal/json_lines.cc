#include "sim/internal/json_lines.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "sim/input_error.h"

namespace handloop::sim::internal {

std::string ReadWholeFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot read " + file.string());
  // In blocks, not character by character: finalizing a dataset reads every
  // item's annotation back.
  std::string text;
  char block[65536];
  while (in.read(block, sizeof block) || in.gcount() > 0) text.append(block, in.gcount());
  if (in.bad()) throw InputError("cannot read " + file.string());
  return text;
}

void ForEachJsonLine(
    const std::filesystem::path& file,
    const std::function<void(const nlohmann::json& record, const std::string& where)>& visit) {
  std::istringstream lines(ReadWholeFile(file));
  std::string line;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(line_number);
    nlohmann::json record;
    try {
      record = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& error) {
      throw InputError(where + ": not JSON: " + error.what());
    }
    visit(record, where);
  }
}

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

const nlohmann::json& Member(const nlohmann::json& object, const std::string& key) {
  static const nlohmann::json kNull;
  if (!object.is_object()) return kNull;
  const auto found = object.find(key);
  return found == object.end() ? kNull : *found;
}

bool BooleanMember(const nlohmann::json& object, const std::string& key, bool fallback,
                   const std::string& where) {
  const nlohmann::json& value = Member(object, key);
  if (value.is_null()) return fallback;
  if (!value.is_boolean()) throw InputError(where + ": '" + key + "' is not true or false");
  return value.get<bool>();
}

}  // namespace handloop::sim::internal
