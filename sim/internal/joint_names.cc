#include "sim/internal/joint_names.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace handloop::sim::internal {
namespace {

bool StartsWith(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && text.substr(0, prefix.size()) == prefix;
}

bool EndsWith(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

// Side markers, in normalised form, tried in this order.
struct SideMarker {
  std::string_view text;
  bool prefix;
  Side side;
};
constexpr SideMarker kSideMarkers[] = {
    {"left_", true, Side::kLeft},    {"right_", true, Side::kRight}, {"_left", false, Side::kLeft},
    {"_right", false, Side::kRight}, {"l_", true, Side::kLeft},      {"r_", true, Side::kRight},
    {"_l", false, Side::kLeft},      {"_r", false, Side::kRight},
};

std::string_view StripSide(std::string_view name) {
  for (const SideMarker& marker : kSideMarkers) {
    if (marker.prefix && StartsWith(name, marker.text)) return name.substr(marker.text.size());
    if (!marker.prefix && EndsWith(name, marker.text)) {
      return name.substr(0, name.size() - marker.text.size());
    }
  }
  return name;
}

std::map<std::string, int, std::less<>> MakeBuiltInNames() {
  std::map<std::string, int, std::less<>> names;
  for (int joint = 0; joint < kNumJoints; ++joint) names[std::string(JointName(joint))] = joint;
  // WebXR (normalised: '-' became '_') and OpenXR XR_HAND_JOINT_*_EXT names.
  names["palm"] = kRigidToWrist;
  names["thumb_metacarpal"] = kThumbCmc;
  names["thumb_phalanx_proximal"] = kThumbMcp;
  names["thumb_phalanx_distal"] = kThumbIp;
  names["thumb_proximal"] = kThumbMcp;
  names["thumb_distal"] = kThumbIp;
  const std::vector<std::pair<std::vector<std::string>, int>> fingers = {
      {{"index_finger", "index"}, kIndex},
      {{"middle_finger", "middle"}, kMiddle},
      {{"ring_finger", "ring"}, kRing},
      {{"pinky_finger", "pinky", "little_finger", "little"}, kPinky},
  };
  for (const auto& [prefixes, finger] : fingers) {
    const int mcp = FingerFirstJoint(finger);
    for (const std::string& prefix : prefixes) {
      names[prefix + "_metacarpal"] = kRigidToWrist;
      names[prefix + "_phalanx_proximal"] = mcp;
      names[prefix + "_phalanx_intermediate"] = mcp + 1;
      names[prefix + "_phalanx_distal"] = mcp + 2;
      names[prefix + "_proximal"] = mcp;
      names[prefix + "_intermediate"] = mcp + 1;
      names[prefix + "_distal"] = mcp + 2;
      names[prefix + "_tip"] = mcp + 3;
    }
  }
  for (std::string_view name : {"thumb_tip", "wrist"}) names[std::string(name)] = *FindJoint(name);
  return names;
}

}  // namespace

std::string NormalizeBoneName(std::string_view name) {
  const size_t cut = name.find_last_of(":|");
  if (cut != std::string_view::npos) name = name.substr(cut + 1);
  std::string normalized;
  normalized.reserve(name.size());
  for (char c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    normalized.push_back((c == '-' || c == '.' || c == ' ') ? '_'
                                                            : static_cast<char>(std::tolower(u)));
  }
  return normalized;
}

std::optional<Side> SideFromName(std::string_view raw_name) {
  const std::string name = NormalizeBoneName(raw_name);
  if (name.find("left") != std::string::npos) return Side::kLeft;
  if (name.find("right") != std::string::npos) return Side::kRight;
  for (const SideMarker& marker : kSideMarkers) {
    if (marker.prefix ? StartsWith(name, marker.text) : EndsWith(name, marker.text)) {
      return marker.side;
    }
  }
  return std::nullopt;
}

std::optional<int> BuiltInJointForBone(std::string_view bone_name) {
  static const auto names = MakeBuiltInNames();
  const std::string normalized = NormalizeBoneName(bone_name);
  for (std::string_view candidate : {std::string_view(normalized), StripSide(normalized)}) {
    const auto it = names.find(candidate);
    if (it != names.end()) return it->second;
  }
  return std::nullopt;
}

}  // namespace handloop::sim::internal
