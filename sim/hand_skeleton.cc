#include "sim/hand_skeleton.h"

#include <algorithm>

namespace handloop::sim {
namespace {

constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "forearm",    "wrist",      "thumb_cmc", "thumb_mcp", "thumb_ip",   "thumb_tip",
    "index_mcp",  "index_pip",  "index_dip", "index_tip", "middle_mcp", "middle_pip",
    "middle_dip", "middle_tip", "ring_mcp",  "ring_pip",  "ring_dip",   "ring_tip",
    "pinky_mcp",  "pinky_pip",  "pinky_dip", "pinky_tip"};

constexpr std::array<std::string_view, kNumPartLabels + 1> kPartNames = {
    "not_hand",       "palm",           "wrist_forearm",   "thumb_proximal", "thumb_distal",
    "index_proximal", "index_distal",   "middle_proximal", "middle_distal",  "ring_proximal",
    "ring_distal",    "pinky_proximal", "pinky_distal"};

// Proximal parts are light, distal parts saturated, so a preview shows the split.
constexpr std::array<std::array<std::uint8_t, 3>, kNumPartLabels + 1> kPartColorsBgr = {{
    {0, 0, 0},        // not hand
    {170, 170, 170},  // palm: grey
    {90, 60, 40},     // wrist/forearm: dark blue-grey
    {140, 140, 255},  // thumb proximal: light red
    {0, 0, 200},      // thumb distal: red
    {140, 255, 140},  // index proximal: light green
    {0, 170, 0},      // index distal: green
    {255, 170, 120},  // middle proximal: light blue
    {200, 60, 0},     // middle distal: blue
    {120, 240, 255},  // ring proximal: light yellow
    {0, 190, 230},    // ring distal: yellow
    {255, 140, 255},  // pinky proximal: light magenta
    {170, 0, 170},    // pinky distal: magenta
}};

}  // namespace

std::string_view JointName(int joint) {
  return (joint >= 0 && joint < kNumJoints) ? kJointNames[joint] : std::string_view();
}

std::optional<int> FindJoint(std::string_view name) {
  const auto it = std::find(kJointNames.begin(), kJointNames.end(), name);
  if (it == kJointNames.end()) return std::nullopt;
  return static_cast<int>(it - kJointNames.begin());
}

int JointFinger(int joint) { return joint >= kThumbCmc ? (joint - kThumbCmc) / 4 : -1; }

int JointChainIndex(int joint) { return joint >= kThumbCmc ? (joint - kThumbCmc) % 4 : -1; }

int FingerFirstJoint(int finger) { return kThumbCmc + 4 * finger; }

bool IsTipJoint(int joint) { return JointChainIndex(joint) == 3; }

int JointParent(int joint) {
  if (joint == kForearm) return -1;
  if (joint == kWrist) return kForearm;
  return JointChainIndex(joint) == 0 ? kWrist : joint - 1;
}

int JointChild(int joint) {
  if (joint == kForearm) return kWrist;
  if (joint == kWrist) return kMiddleMcp;
  return IsTipJoint(joint) ? -1 : joint + 1;
}

PartLabel JointPart(int joint) {
  if (joint == kForearm) return kWristForearm;
  if (joint == kWrist) return kPalm;
  const int finger = JointFinger(joint);
  const int chain = JointChainIndex(joint);
  // The thumb's proximal part is its metacarpal and proximal phalanx (chain 0, 1);
  // a finger's is its proximal phalanx only (chain 0).
  const int last_proximal = finger == kThumb ? 1 : 0;
  const int proximal = kThumbProximal + 2 * finger;
  return static_cast<PartLabel>(chain <= last_proximal ? proximal : proximal + 1);
}

std::string_view PartName(int label) {
  return (label >= 0 && label <= kNumPartLabels) ? kPartNames[label] : std::string_view();
}

std::array<std::uint8_t, 3> PartColorBgr(int label) {
  return (label >= 0 && label <= kNumPartLabels) ? kPartColorsBgr[label]
                                                 : std::array<std::uint8_t, 3>{0, 0, 0};
}

}  // namespace handloop::sim
