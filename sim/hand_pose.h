// The 26 pose degrees of freedom, their limits, and the library of named poses.
//
// DOFs 0-2 place the hand frame's origin (the wrist joint) in millimetres; DOFs 3-5
// rotate the hand frame by Euler angles applied about the fixed x, then y, then z axis
// (R = Rz * Ry * Rx). The remaining 20 are joint angles in radians. Sign conventions,
// the same for every mesh because the rig derives its axes from the geometry:
// - flexion > 0 curls the finger toward the palm;
// - a finger's abduction > 0 turns it toward the thumb side;
// - thumb CMC flexion > 0 swings the thumb across the palm toward the pinky; thumb CMC
//   abduction > 0 lifts it away from the palm plane, out in front of the palm (palmar
//   abduction); thumb MCP and IP flexion > 0 curl the thumb toward the palm.
// At zero pose the hand is the rig's rest pose with straight fingers: fingers along -y,
// palm facing -z (towards a camera at the origin looking down +z).
#ifndef HANDLOOP_SIM_HAND_POSE_H_
#define HANDLOOP_SIM_HAND_POSE_H_

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace handloop::sim {

inline constexpr int kNumDofs = 26;
inline constexpr int kNumGlobalDofs = 6;

enum class DofKind { kTranslation, kGlobalRotation, kFlexion, kAbduction };

struct DofInfo {
  std::string_view name;  // stable, e.g. "index_mcp_flex"
  DofKind kind;
  int joint;     // JointId the angle acts at; -1 for global DOFs
  double lower;  // limit, mm or rad; -inf/+inf for global DOFs
  double upper;
};

const DofInfo& GetDofInfo(int dof);
std::optional<int> FindDof(std::string_view name);

// Index of the flexion / abduction DOF of a joint, or -1 if the joint has none.
int FlexionDof(int joint);
int AbductionDof(int joint);

struct HandPose {
  std::array<double, kNumDofs> dofs{};

  // Transform from the hand frame to the frame the pose is expressed in.
  Eigen::Isometry3d GlobalTransform() const;
  void SetGlobalTransform(const Eigen::Isometry3d& transform);
};

// Rotation matrix of the Euler convention above.
Eigen::Matrix3d EulerXyzToMatrix(double rx, double ry, double rz);
Eigen::Vector3d MatrixToEulerXyz(const Eigen::Matrix3d& rotation);

// Named articulations: open, fist, point, pinch, v_sign, count_1 .. count_5,
// tiger_grasp, relaxed. Global DOFs are zero.
const std::vector<std::string>& NamedPoseNames();
std::optional<HandPose> FindNamedPose(std::string_view name);
// Like FindNamedPose; throws InputError listing the valid names.
HandPose NamedPoseOrThrow(std::string_view name);

// Sets one DOF by name from text: joint angles and rotations in degrees, translations in
// mm. A joint angle outside its limits is refused (InputError naming the DOF, the value
// and the limits), never silently clamped.
void SetDofFromText(std::string_view name, std::string_view degrees_or_mm, HandPose* pose);

// Throws InputError naming the first joint-angle DOF outside its limits.
void CheckWithinLimits(const HandPose& pose, std::string_view context);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HAND_POSE_H_
