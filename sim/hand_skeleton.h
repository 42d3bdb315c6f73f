// The anatomical hand skeleton shared by every mesh, pose and label image.
//
// 22 joints: a forearm root plus the 21 keypoints in the common (MediaPipe /
// FreiHAND) order, so keypoint k is joint k + 1. The bone of joint j is the
// segment from joint j to its child; it carries the vertices weighted to j. Tip
// joints have no bone. The hierarchy is fixed here, never read from a file.
#ifndef HANDLOOP_SIM_HAND_SKELETON_H_
#define HANDLOOP_SIM_HAND_SKELETON_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace handloop::sim {

inline constexpr int kNumJoints = 22;
inline constexpr int kNumKeypoints = 21;
inline constexpr int kNumFingers = 5;
inline constexpr int kNumPartLabels = 12;  // labels 1..12; 0 = not hand

enum JointId : int {
  kForearm = 0,
  kWrist = 1,
  kThumbCmc = 2,
  kThumbMcp = 3,
  kThumbIp = 4,
  kThumbTip = 5,
  kIndexMcp = 6,
  kIndexPip = 7,
  kIndexDip = 8,
  kIndexTip = 9,
  kMiddleMcp = 10,
  kMiddlePip = 11,
  kMiddleDip = 12,
  kMiddleTip = 13,
  kRingMcp = 14,
  kRingPip = 15,
  kRingDip = 16,
  kRingTip = 17,
  kPinkyMcp = 18,
  kPinkyPip = 19,
  kPinkyDip = 20,
  kPinkyTip = 21,
};

enum class Side { kRight, kLeft };

enum Finger : int { kThumb = 0, kIndex = 1, kMiddle = 2, kRing = 3, kPinky = 4 };

// Part labels (DESIGN.md): per finger a proximal part (the proximal phalanx; for the
// thumb the metacarpal and proximal phalanx) and a distal part (the remaining
// phalanges), the palm (with the four finger metacarpals) and the wrist/forearm.
enum PartLabel : std::uint8_t {
  kNotHand = 0,
  kPalm = 1,
  kWristForearm = 2,
  kThumbProximal = 3,
  kThumbDistal = 4,
  kIndexProximal = 5,
  kIndexDistal = 6,
  kMiddleProximal = 7,
  kMiddleDistal = 8,
  kRingProximal = 9,
  kRingDistal = 10,
  kPinkyProximal = 11,
  kPinkyDistal = 12,
};

// Our joint names, snake case: "forearm", "wrist", "thumb_cmc", ..., "pinky_tip".
std::string_view JointName(int joint);
std::optional<int> FindJoint(std::string_view name);

// Parent joint, or -1 for the forearm root.
int JointParent(int joint);

// The child that ends joint's bone, or -1 for tips. The wrist's bone ends at the
// middle MCP (the palm); the forearm's at the wrist.
int JointChild(int joint);

// Finger of a finger joint (CMC/MCP through tip), or -1 for forearm and wrist.
int JointFinger(int joint);

// Index of joint within its finger's chain: 0 = CMC/MCP, 1 = MCP/PIP, 2 = IP/DIP,
// 3 = tip; -1 for forearm and wrist.
int JointChainIndex(int joint);

// First joint (CMC for the thumb, MCP otherwise) of a finger; its tip is first + 3.
int FingerFirstJoint(int finger);

bool IsTipJoint(int joint);

// Part label of the bone that starts at joint. Tip joints have no bone; they return
// the distal part of their finger (used when a rig weights vertices to a tip).
PartLabel JointPart(int joint);

std::string_view PartName(int label);  // "palm", "thumb_proximal", ... ; "not_hand"

// Display colour of each label for previews, BGR, 0 = black.
std::array<std::uint8_t, 3> PartColorBgr(int label);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HAND_SKELETON_H_
