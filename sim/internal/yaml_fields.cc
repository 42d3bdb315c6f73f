#include "sim/internal/yaml_fields.h"

#include <charconv>
#include <cmath>
#include <set>

#include "sim/input_error.h"
#include "sim/internal/number_text.h"

namespace handloop::sim::internal {
namespace {

// ParseNumberInRange's messages start with "<what>: "; the path replaces it here.
constexpr std::string_view kWhat = "value";

std::string KindName(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsNull()) return "nothing";
  return "'" + node.Scalar() + "'";
}

std::string JoinKeys(std::initializer_list<std::string_view> keys) {
  std::string text;
  for (std::string_view key : keys) text += (text.empty() ? "" : ", ") + std::string(key);
  return text;
}

}  // namespace

YamlField YamlField::Parse(const std::string& text, const std::string& file) {
  auto name = std::make_shared<const std::string>(file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw InputError(file + ":" + std::to_string(error.mark.line + 1) +
                     ": YAML syntax: " + error.msg);
  }
  return YamlField(root, "", 1, name);
}

void YamlField::Fail(const std::string& problem) const {
  throw InputError(Location() + ": " + (path_.empty() ? "" : path_ + ": ") + problem);
}

YamlField YamlField::Child(const YAML::Node& key, const YAML::Node& value,
                           const std::string& path) const {
  // An empty value has no position of its own: report its key's line.
  const int value_line = value.Mark().line;
  const int line = !value.IsNull() && value_line >= 0 ? value_line + 1 : key.Mark().line + 1;
  return YamlField(value, path, line, file_);
}

std::vector<std::pair<std::string, YamlField>> YamlField::Entries() const {
  if (!node_.IsMap()) Fail("needs a map of keys, got " + KindName(node_));
  std::vector<std::pair<std::string, YamlField>> entries;
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const YamlField key_field(entry.first, path_, entry.first.Mark().line + 1, file_);
    if (!entry.first.IsScalar()) key_field.Fail("keys must be plain words");
    const std::string key = entry.first.Scalar();
    const std::string path = path_.empty() ? key : path_ + "." + key;
    if (!seen.insert(key).second) {
      YamlField(entry.first, path, key_field.line(), file_).Fail("given twice");
    }
    entries.emplace_back(key, Child(entry.first, entry.second, path));
  }
  return entries;
}

void YamlField::ExpectMap(std::initializer_list<std::string_view> keys) const {
  for (const auto& entry : Entries()) {
    // A named copy: clang 14 (the fuzz build) cannot capture a structured binding.
    const std::string& key = entry.first;
    bool known = false;
    for (std::string_view k : keys) known = known || k == key;
    if (!known) {
      // The key's own line: the value may sit on later lines.
      const int key_line = [&] {
        for (const auto& node_entry : node_) {
          if (node_entry.first.Scalar() == key) return node_entry.first.Mark().line + 1;
        }
        return line_;
      }();
      YamlField(node_, path_, key_line, file_)
          .Fail("unknown key '" + key + "' (valid: " + JoinKeys(keys) + ")");
    }
  }
}

std::optional<YamlField> YamlField::Get(std::string_view key) const {
  for (auto& [name, value] : Entries()) {
    if (name == key) return value;
  }
  return std::nullopt;
}

YamlField YamlField::Required(std::string_view key) const {
  if (auto value = Get(key)) return *value;
  Fail("missing required key '" + std::string(key) + "'");
}

std::vector<YamlField> YamlField::Items() const {
  if (!node_.IsSequence()) Fail("needs a list, got " + KindName(node_));
  std::vector<YamlField> items;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    const YAML::Node item = node_[i];
    const int line = item.Mark().line >= 0 ? item.Mark().line + 1 : line_;
    items.push_back(YamlField(item, path_ + "[" + std::to_string(i) + "]", line, file_));
  }
  return items;
}

const std::string& YamlField::Scalar(std::string_view what) const {
  if (!node_.IsScalar()) Fail("needs " + std::string(what) + ", got " + KindName(node_));
  return node_.Scalar();
}

std::string YamlField::Text() const { return Scalar("a text value"); }

double YamlField::Number(double min, double max) const {
  const std::string& text = Scalar("a number");
  try {
    return ParseNumberInRange<double>(kWhat, text, min, max);
  } catch (const InputError& error) {
    Fail(std::string(error.what()).substr(kWhat.size() + 2));
  }
}

double YamlField::PositiveNumber(double max) const {
  const double value = Number(0.0, max);
  if (!(value > 0.0)) Fail("value " + Text() + " must be greater than 0");
  return value;
}

int YamlField::Integer(int min, int max) const {
  const std::string& text = Scalar("an integer");
  try {
    return ParseNumberInRange<int>(kWhat, text, min, max);
  } catch (const InputError& error) {
    Fail(std::string(error.what()).substr(kWhat.size() + 2));
  }
}

std::uint64_t YamlField::Uint64() const {
  const std::string& text = Scalar("an unsigned integer");
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    Fail("value '" + text + "' is not an unsigned 64-bit integer");
  }
  return value;
}

bool YamlField::Bool() const {
  const std::string& text = Scalar("true or false");
  if (text == "true") return true;
  if (text == "false") return false;
  Fail("value '" + text + "' is not true or false");
}

std::string YamlField::Choice(std::initializer_list<std::string_view> choices) const {
  const std::string& text = Scalar("one of " + JoinKeys(choices));
  for (std::string_view choice : choices) {
    if (text == choice) return text;
  }
  Fail("value '" + text + "' is not one of " + JoinKeys(choices));
}

Eigen::Vector3d YamlField::Vector3(double limit) const {
  const std::vector<YamlField> items = Items();
  if (items.size() != 3) Fail("needs 3 numbers [x, y, z], got " + std::to_string(items.size()));
  return {items[0].Number(-limit, limit), items[1].Number(-limit, limit),
          items[2].Number(-limit, limit)};
}

Eigen::Vector3d YamlField::Direction() const {
  const Eigen::Vector3d vector = Vector3(1e6);
  if (!(vector.norm() > 1e-9)) Fail("needs a non-zero direction");
  return vector.normalized();
}

}  // namespace handloop::sim::internal
