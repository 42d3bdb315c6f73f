// Typed, checked reading of hand-written YAML documents (scenario files): every value
// knows its key path and line, so every problem becomes one InputError
// "file:line: key.path: problem".
#ifndef HANDLOOP_SIM_INTERNAL_YAML_FIELDS_H_
#define HANDLOOP_SIM_INTERNAL_YAML_FIELDS_H_

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace handloop::sim::internal {

class YamlField {
 public:
  // The document's root. Throws InputError with the line of a YAML syntax error.
  static YamlField Parse(const std::string& text, const std::string& file);

  [[noreturn]] void Fail(const std::string& problem) const;
  int line() const { return line_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  std::string Location() const { return *file_ + ":" + std::to_string(line_); }

  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }

  // Checks the node is a map with no key twice and none outside `keys`.
  void ExpectMap(std::initializer_list<std::string_view> keys) const;
  // Map entries in file order (checks the node is a map, keys scalar, no duplicates);
  // each value's path is path.key.
  std::vector<std::pair<std::string, YamlField>> Entries() const;
  std::optional<YamlField> Get(std::string_view key) const;
  YamlField Required(std::string_view key) const;
  // Sequence items, path[i].
  std::vector<YamlField> Items() const;

  std::string Text() const;  // any scalar
  double Number(double min, double max) const;
  // In (min, max]: for quantities that must be positive.
  double PositiveNumber(double max) const;
  int Integer(int min, int max) const;
  std::uint64_t Uint64() const;
  bool Bool() const;
  std::string Choice(std::initializer_list<std::string_view> choices) const;
  // [x, y, z], each within [-limit, limit].
  Eigen::Vector3d Vector3(double limit) const;
  // A non-zero [x, y, z], normalized.
  Eigen::Vector3d Direction() const;

 private:
  YamlField(YAML::Node node, std::string path, int line, std::shared_ptr<const std::string> file)
      : node_(std::move(node)), path_(std::move(path)), line_(line), file_(std::move(file)) {}
  YamlField Child(const YAML::Node& key, const YAML::Node& value, const std::string& path) const;
  const std::string& Scalar(std::string_view what) const;

  YAML::Node node_;
  std::string path_;
  int line_;
  std::shared_ptr<const std::string> file_;
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_YAML_FIELDS_H_
