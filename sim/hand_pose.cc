#include "sim/hand_pose.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <map>

#include "sim/hand_skeleton.h"
#include "sim/input_error.h"

namespace handloop::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

// Anatomical ranges of motion in degrees (active range of an adult hand, slightly
// widened so that natural poses of any hand shape fit).
struct JointRange {
  double lower_deg;
  double upper_deg;
};
constexpr JointRange kThumbCmcFlex{-25, 55};
constexpr JointRange kThumbCmcAbd{-20, 70};
constexpr JointRange kThumbMcpFlex{-15, 70};
constexpr JointRange kThumbIpFlex{-20, 90};
constexpr JointRange kFingerMcpFlex{-30, 95};
constexpr JointRange kFingerMcpAbd{-30, 30};
constexpr JointRange kFingerPipFlex{-5, 115};
constexpr JointRange kFingerDipFlex{-15, 95};

DofInfo Angle(std::string_view name, DofKind kind, int joint, JointRange range) {
  return {name, kind, joint, range.lower_deg * kDeg, range.upper_deg * kDeg};
}

std::array<DofInfo, kNumDofs> MakeDofTable() {
  std::array<DofInfo, kNumDofs> table = {
      DofInfo{"global_tx", DofKind::kTranslation, -1, -kInf, kInf},
      DofInfo{"global_ty", DofKind::kTranslation, -1, -kInf, kInf},
      DofInfo{"global_tz", DofKind::kTranslation, -1, -kInf, kInf},
      DofInfo{"global_rx", DofKind::kGlobalRotation, -1, -kInf, kInf},
      DofInfo{"global_ry", DofKind::kGlobalRotation, -1, -kInf, kInf},
      DofInfo{"global_rz", DofKind::kGlobalRotation, -1, -kInf, kInf},
      Angle("thumb_cmc_flex", DofKind::kFlexion, kThumbCmc, kThumbCmcFlex),
      Angle("thumb_cmc_abd", DofKind::kAbduction, kThumbCmc, kThumbCmcAbd),
      Angle("thumb_mcp_flex", DofKind::kFlexion, kThumbMcp, kThumbMcpFlex),
      Angle("thumb_ip_flex", DofKind::kFlexion, kThumbIp, kThumbIpFlex),
  };
  static constexpr std::array<std::array<std::string_view, 4>, 4> kFingerDofNames = {{
      {"index_mcp_flex", "index_mcp_abd", "index_pip_flex", "index_dip_flex"},
      {"middle_mcp_flex", "middle_mcp_abd", "middle_pip_flex", "middle_dip_flex"},
      {"ring_mcp_flex", "ring_mcp_abd", "ring_pip_flex", "ring_dip_flex"},
      {"pinky_mcp_flex", "pinky_mcp_abd", "pinky_pip_flex", "pinky_dip_flex"},
  }};
  for (int finger = kIndex; finger <= kPinky; ++finger) {
    const auto& names = kFingerDofNames[finger - 1];
    const int mcp = FingerFirstJoint(finger);
    const int first = 10 + 4 * (finger - 1);
    table[first + 0] = Angle(names[0], DofKind::kFlexion, mcp, kFingerMcpFlex);
    table[first + 1] = Angle(names[1], DofKind::kAbduction, mcp, kFingerMcpAbd);
    table[first + 2] = Angle(names[2], DofKind::kFlexion, mcp + 1, kFingerPipFlex);
    table[first + 3] = Angle(names[3], DofKind::kFlexion, mcp + 2, kFingerDipFlex);
  }
  return table;
}

const std::array<DofInfo, kNumDofs>& DofTable() {
  static const std::array<DofInfo, kNumDofs> table = MakeDofTable();
  return table;
}

double ParseNumber(std::string_view text, std::string_view what) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (text.empty() || result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
    throw InputError(std::string(what) + ": value '" + std::string(text) + "' is not a number");
  }
  return value;
}

// A named pose as joint angles in degrees, listed per DOF name; unlisted DOFs are 0.
using PoseDegrees = std::map<std::string_view, double>;

// Fingers curled into the palm, used by several poses.
void AddCurledFinger(std::string_view finger, PoseDegrees* pose) {
  static const std::map<std::string_view, std::array<std::string_view, 3>> kNames = {
      {"index", {"index_mcp_flex", "index_pip_flex", "index_dip_flex"}},
      {"middle", {"middle_mcp_flex", "middle_pip_flex", "middle_dip_flex"}},
      {"ring", {"ring_mcp_flex", "ring_pip_flex", "ring_dip_flex"}},
      {"pinky", {"pinky_mcp_flex", "pinky_pip_flex", "pinky_dip_flex"}},
  };
  const auto& names = kNames.at(finger);
  (*pose)[names[0]] = 85;
  (*pose)[names[1]] = 100;
  (*pose)[names[2]] = 65;
}

// Thumb folded over the curled fingers (fist-like).
void AddFoldedThumb(PoseDegrees* pose) {
  (*pose)["thumb_cmc_flex"] = 40;
  (*pose)["thumb_cmc_abd"] = 25;
  (*pose)["thumb_mcp_flex"] = 45;
  (*pose)["thumb_ip_flex"] = 35;
}

std::map<std::string, PoseDegrees, std::less<>> MakeNamedPoses() {
  std::map<std::string, PoseDegrees, std::less<>> poses;
  poses["open"] = {};
  poses["relaxed"] = {{"thumb_cmc_abd", 10},   {"thumb_mcp_flex", 10},  {"thumb_ip_flex", 10},
                      {"index_mcp_flex", 12},  {"index_pip_flex", 18},  {"index_dip_flex", 8},
                      {"middle_mcp_flex", 15}, {"middle_pip_flex", 22}, {"middle_dip_flex", 10},
                      {"ring_mcp_flex", 18},   {"ring_pip_flex", 26},   {"ring_dip_flex", 12},
                      {"pinky_mcp_flex", 22},  {"pinky_pip_flex", 30},  {"pinky_dip_flex", 14}};
  PoseDegrees fist;
  for (const char* finger : {"index", "middle", "ring", "pinky"}) AddCurledFinger(finger, &fist);
  // The thumb across the middle phalanges, resting on them: the folded thumb of the
  // other poses (40, 25, 45 degrees) sinks its proximal phalanx 6.4 mm into the
  // curled middle finger's skin (hand_pose_test.cc; count_1 too); raised out of the palm 10 degrees
  // more, 5 less flexed at the CMC and 5 more at the MCP it touches them (within 0.1 mm).
  AddFoldedThumb(&fist);
  fist["thumb_cmc_flex"] = 35;
  fist["thumb_cmc_abd"] = 35;
  fist["thumb_mcp_flex"] = 50;
  poses["fist"] = fist;

  // Pointing: the index out, the thumb relaxed beside the hand (count_1 folds it).
  PoseDegrees point;
  for (const char* finger : {"middle", "ring", "pinky"}) AddCurledFinger(finger, &point);
  point["index_mcp_flex"] = 5;
  point["thumb_cmc_flex"] = 15;
  point["thumb_cmc_abd"] = 15;
  point["thumb_mcp_flex"] = 10;
  point["thumb_ip_flex"] = 10;
  poses["point"] = point;

  // Thumb tip meets index tip (tip joints 8 mm apart on the default hand: the pads
  // touch; found by a small search over these seven angles); the other fingers relax.
  poses["pinch"] = {{"thumb_cmc_flex", 30}, {"thumb_cmc_abd", 18},   {"thumb_mcp_flex", 13},
                    {"thumb_ip_flex", 5},   {"index_mcp_flex", 50},  {"index_pip_flex", 40},
                    {"index_dip_flex", 22}, {"middle_mcp_flex", 20}, {"middle_pip_flex", 25},
                    {"ring_mcp_flex", 22},  {"ring_pip_flex", 28},   {"pinky_mcp_flex", 25},
                    {"pinky_pip_flex", 30}};

  PoseDegrees v_sign;
  for (const char* finger : {"ring", "pinky"}) AddCurledFinger(finger, &v_sign);
  AddFoldedThumb(&v_sign);
  v_sign["index_mcp_abd"] = 12;
  v_sign["middle_mcp_abd"] = -12;
  poses["v_sign"] = v_sign;

  // Counting: count_n extends the first n of index, middle, ring, pinky, and count_5
  // adds the thumb, spread.
  const std::array<const char*, 4> fingers = {"index", "middle", "ring", "pinky"};
  for (int count = 1; count <= 4; ++count) {
    PoseDegrees pose;
    for (int i = count; i < 4; ++i) AddCurledFinger(fingers[i], &pose);
    AddFoldedThumb(&pose);
    if (count == 4) pose["thumb_cmc_flex"] = 50, pose["thumb_mcp_flex"] = 55;
    // count_1 curls the middle finger as the fist does: the fist's thumb (see there).
    if (count == 1)
      pose["thumb_cmc_flex"] = 35, pose["thumb_cmc_abd"] = 35, pose["thumb_mcp_flex"] = 50;
    poses["count_" + std::to_string(count)] = pose;
  }
  poses["count_5"] = {
      {"thumb_cmc_flex", -10}, {"index_mcp_abd", 8}, {"ring_mcp_abd", -6}, {"pinky_mcp_abd", -14}};

  // Dexter1's tigergrasp: a claw, knuckles and middle joints bent, as around a ball.
  poses["tiger_grasp"] = {{"thumb_cmc_flex", 10},  {"thumb_cmc_abd", 45},   {"thumb_mcp_flex", 20},
                          {"thumb_ip_flex", 30},   {"index_mcp_flex", 40},  {"index_pip_flex", 70},
                          {"index_dip_flex", 45},  {"middle_mcp_flex", 40}, {"middle_pip_flex", 70},
                          {"middle_dip_flex", 45}, {"ring_mcp_flex", 40},   {"ring_pip_flex", 70},
                          {"ring_dip_flex", 45},   {"pinky_mcp_flex", 40},  {"pinky_pip_flex", 70},
                          {"pinky_dip_flex", 45},  {"index_mcp_abd", 8},    {"ring_mcp_abd", -6},
                          {"pinky_mcp_abd", -12}};
  return poses;
}

const std::map<std::string, PoseDegrees, std::less<>>& NamedPoses() {
  static const auto poses = MakeNamedPoses();
  return poses;
}

}  // namespace

const DofInfo& GetDofInfo(int dof) { return DofTable().at(dof); }

std::optional<int> FindDof(std::string_view name) {
  const auto& table = DofTable();
  for (int dof = 0; dof < kNumDofs; ++dof) {
    if (table[dof].name == name) return dof;
  }
  return std::nullopt;
}

int FlexionDof(int joint) {
  for (int dof = kNumGlobalDofs; dof < kNumDofs; ++dof) {
    if (DofTable()[dof].joint == joint && DofTable()[dof].kind == DofKind::kFlexion) return dof;
  }
  return -1;
}

int AbductionDof(int joint) {
  for (int dof = kNumGlobalDofs; dof < kNumDofs; ++dof) {
    if (DofTable()[dof].joint == joint && DofTable()[dof].kind == DofKind::kAbduction) return dof;
  }
  return -1;
}

Eigen::Matrix3d EulerXyzToMatrix(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d MatrixToEulerXyz(const Eigen::Matrix3d& rotation) {
  // Eigen's eulerAngles(2, 1, 0) returns (rz, ry, rx) for R = Rz * Ry * Rx.
  const Eigen::Vector3d zyx = rotation.eulerAngles(2, 1, 0);
  return {zyx[2], zyx[1], zyx[0]};
}

Eigen::Isometry3d HandPose::GlobalTransform() const {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = EulerXyzToMatrix(dofs[3], dofs[4], dofs[5]);
  transform.translation() = Eigen::Vector3d(dofs[0], dofs[1], dofs[2]);
  return transform;
}

void HandPose::SetGlobalTransform(const Eigen::Isometry3d& transform) {
  const Eigen::Vector3d euler = MatrixToEulerXyz(transform.linear());
  for (int i = 0; i < 3; ++i) {
    dofs[i] = transform.translation()[i];
    dofs[3 + i] = euler[i];
  }
}

const std::vector<std::string>& NamedPoseNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const auto& [name, angles] : NamedPoses()) result.push_back(name);
    return result;
  }();
  return names;
}

std::optional<HandPose> FindNamedPose(std::string_view name) {
  const auto it = NamedPoses().find(name);
  if (it == NamedPoses().end()) return std::nullopt;
  HandPose pose;
  for (const auto& [dof_name, degrees] : it->second) {
    pose.dofs[*FindDof(dof_name)] = degrees * kDeg;
  }
  return pose;
}

HandPose NamedPoseOrThrow(std::string_view name) {
  if (auto pose = FindNamedPose(name)) return *pose;
  std::string valid;
  for (const auto& known : NamedPoseNames()) valid += (valid.empty() ? "" : ", ") + known;
  throw InputError("unknown pose '" + std::string(name) + "' (valid: " + valid + ")");
}

void SetDofFromText(std::string_view name, std::string_view degrees_or_mm, HandPose* pose) {
  const std::optional<int> dof = FindDof(name);
  if (!dof) {
    std::string valid;
    for (const auto& info : DofTable())
      valid += (valid.empty() ? "" : ", ") + std::string(info.name);
    throw InputError("unknown DOF '" + std::string(name) + "' (valid: " + valid + ")");
  }
  const DofInfo& info = DofTable()[*dof];
  const double value = ParseNumber(degrees_or_mm, "DOF '" + std::string(name) + "'");
  const double internal = info.kind == DofKind::kTranslation ? value : value * kDeg;
  if (internal < info.lower - 1e-12 || internal > info.upper + 1e-12) {
    throw InputError("DOF '" + std::string(name) + "': " + std::string(degrees_or_mm) +
                     " degrees is outside its limits [" + std::to_string(info.lower / kDeg) + ", " +
                     std::to_string(info.upper / kDeg) + "]");
  }
  pose->dofs[*dof] = internal;
}

void CheckWithinLimits(const HandPose& pose, std::string_view context) {
  for (int dof = 0; dof < kNumDofs; ++dof) {
    const DofInfo& info = DofTable()[dof];
    const double value = pose.dofs[dof];
    if (!std::isfinite(value)) {
      throw InputError(std::string(context) + ": DOF '" + std::string(info.name) +
                       "' is not a finite number");
    }
    if (value < info.lower - 1e-9 || value > info.upper + 1e-9) {
      throw InputError(std::string(context) + ": DOF '" + std::string(info.name) +
                       "' = " + std::to_string(value / kDeg) + " degrees is outside its limits [" +
                       std::to_string(info.lower / kDeg) + ", " +
                       std::to_string(info.upper / kDeg) + "]");
    }
  }
}

}  // namespace handloop::sim
