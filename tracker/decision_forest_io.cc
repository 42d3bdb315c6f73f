// The forest's model file (decision_forest.h): magic, version, config, trees, checksum.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "tracker/decision_forest.h"

namespace handloop::tracker {
namespace {

constexpr char kMagic[8] = {'H', 'L', 'F', 'O', 'R', 'E', 'S', 'T'};
// 2: unary_fraction and hand_fraction in the config, features rounded as internal/forest_feature.h.
// 3: part_balance, offset_power and hole_mm in the config.
// 4: far_clamp_mm in the config.
// 5: second-stage trees (auto-context): context_fraction in the config, a stage per
//    tree, a part per node.
constexpr std::uint32_t kVersion = 5;

std::uint64_t Fnv1a(const std::string& bytes, size_t size) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(bytes[i]);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

template <typename T>
void Put(std::string* out, const T& value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof value);
}

class Reader {
 public:
  Reader(const std::string& bytes, size_t size) : bytes_(bytes), size_(size) {}
  template <typename T>
  T Get(const char* what) {
    if (offset_ + sizeof(T) > size_) {
      throw std::invalid_argument(std::string("forest model: truncated (") + what + ")");
    }
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof value);
    offset_ += sizeof value;
    return value;
  }
  size_t offset() const { return offset_; }

 private:
  const std::string& bytes_;
  size_t size_;
  size_t offset_ = 0;
};

}  // namespace

// Little-endian fields (x86-64 and AArch64 are both); leaves as 16-bit fixed-point
// probabilities: 26 bytes a leaf instead of 52.
std::string DecisionForest::Serialize() const {
  std::string out(kMagic, sizeof kMagic);
  Put(&out, kVersion);
  const ForestTrainingConfig& c = config_;
  for (const std::int32_t value : {c.max_depth, c.pixels_per_image, c.offsets_per_node,
                                   c.thresholds_per_offset, c.min_samples_per_leaf}) {
    Put(&out, value);
  }
  for (const float value :
       {c.max_offset, c.unary_fraction, c.hand_fraction, c.min_depth_mm, c.max_depth_mm,
        c.part_balance, c.offset_power, c.hole_mm, c.far_clamp_mm, c.context_fraction}) {
    Put(&out, value);
  }
  Put(&out, c.seed);
  Put(&out, static_cast<std::uint32_t>(trees_.size()));
  for (const DecisionTree& tree : trees_) {
    Put(&out, tree.index);
    Put(&out, tree.stage);
    Put(&out, static_cast<std::uint32_t>(tree.nodes.size()));
    for (const ForestNode& node : tree.nodes) {
      for (const float value : {node.u[0], node.u[1], node.v[0], node.v[1], node.threshold}) {
        Put(&out, value);
      }
      Put(&out, node.left);
      Put(&out, node.leaf);
      Put(&out, node.part);
    }
    Put(&out, static_cast<std::uint32_t>(tree.leaves.size()));
    for (const auto& leaf : tree.leaves) {
      for (const float p : leaf) {
        Put(&out, static_cast<std::uint16_t>(std::lround(std::clamp(p, 0.0f, 1.0f) * 65535.0f)));
      }
    }
  }
  Put(&out, Fnv1a(out, out.size()));
  return out;
}

DecisionForest DecisionForest::Deserialize(const std::string& bytes) {
  if (bytes.size() < sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw std::invalid_argument("forest model: not a handloop forest (bad magic)");
  }
  const size_t body = bytes.size() - sizeof(std::uint64_t);
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + body, sizeof stored);
  Reader reader(bytes, body);
  for (size_t i = 0; i < sizeof kMagic; ++i) reader.Get<char>("magic");
  const std::uint32_t version = reader.Get<std::uint32_t>("version");
  if (version != kVersion) {
    throw std::invalid_argument("forest model: version " + std::to_string(version) +
                                ", this handloop reads " + std::to_string(kVersion));
  }
  if (Fnv1a(bytes, body) != stored) {
    throw std::invalid_argument("forest model: checksum mismatch (damaged or truncated)");
  }
  ForestTrainingConfig c;
  c.max_depth = reader.Get<std::int32_t>("config");
  c.pixels_per_image = reader.Get<std::int32_t>("config");
  c.offsets_per_node = reader.Get<std::int32_t>("config");
  c.thresholds_per_offset = reader.Get<std::int32_t>("config");
  c.min_samples_per_leaf = reader.Get<std::int32_t>("config");
  c.max_offset = reader.Get<float>("config");
  c.unary_fraction = reader.Get<float>("config");
  c.hand_fraction = reader.Get<float>("config");
  c.min_depth_mm = reader.Get<float>("config");
  c.max_depth_mm = reader.Get<float>("config");
  c.part_balance = reader.Get<float>("config");
  c.offset_power = reader.Get<float>("config");
  c.hole_mm = reader.Get<float>("config");
  c.far_clamp_mm = reader.Get<float>("config");
  c.context_fraction = reader.Get<float>("config");
  c.seed = reader.Get<std::uint64_t>("config");
  // Inference takes 1 / d for a depth d in the volume: d >= 1 mm keeps offsets of at
  // most kMaxForestOffset within int (AddTree checks those).
  if (!(c.min_depth_mm >= 1.0f && c.max_depth_mm > c.min_depth_mm &&
        std::isfinite(c.max_depth_mm))) {
    throw std::invalid_argument("forest model: working volume [" + std::to_string(c.min_depth_mm) +
                                ", " + std::to_string(c.max_depth_mm) +
                                "] mm is not 1 <= min < max");
  }
  // What a hole reads is a depth the fast walk stores as uint16 (found by forest_fuzzer).
  if (!(c.hole_mm >= 0.0f && c.hole_mm <= kForestBackgroundMm)) {
    throw std::invalid_argument("forest model: hole value " + std::to_string(c.hole_mm) +
                                " mm is not within [0, " +
                                std::to_string(static_cast<int>(kForestBackgroundMm)) + "]");
  }
  if (!(c.far_clamp_mm >= 0.0f && std::isfinite(c.far_clamp_mm))) {
    throw std::invalid_argument("forest model: far clamp " + std::to_string(c.far_clamp_mm) +
                                " mm is not a finite value >= 0");
  }
  DecisionForest forest(c);
  const std::uint32_t trees = reader.Get<std::uint32_t>("tree count");
  for (std::uint32_t t = 0; t < trees; ++t) {
    DecisionTree tree;
    tree.index = reader.Get<std::int32_t>("tree index");
    tree.stage = reader.Get<std::int32_t>("tree stage");
    const std::uint32_t nodes = reader.Get<std::uint32_t>("node count");
    if (nodes == 0 || nodes > body) throw std::invalid_argument("forest model: bad node count");
    tree.nodes.resize(nodes);
    for (ForestNode& node : tree.nodes) {
      node.u[0] = reader.Get<float>("node");
      node.u[1] = reader.Get<float>("node");
      node.v[0] = reader.Get<float>("node");
      node.v[1] = reader.Get<float>("node");
      node.threshold = reader.Get<float>("node");
      node.left = reader.Get<std::int32_t>("node");
      node.leaf = reader.Get<std::int32_t>("node");
      node.part = reader.Get<std::int32_t>("node");
    }
    const std::uint32_t leaves = reader.Get<std::uint32_t>("leaf count");
    if (leaves > nodes) throw std::invalid_argument("forest model: bad leaf count");
    tree.leaves.resize(leaves);
    for (auto& leaf : tree.leaves) {
      for (float& p : leaf) p = reader.Get<std::uint16_t>("leaf") / 65535.0f;
    }
    forest.AddTree(std::move(tree));  // refuses a tree that cannot be walked safely
  }
  if (reader.offset() != body) throw std::invalid_argument("forest model: trailing bytes");
  return forest;
}

}  // namespace handloop::tracker
