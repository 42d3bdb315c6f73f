#include "tracker/hand_model.h"

#include <stdexcept>
#include <string>

namespace handloop::tracker {
namespace {

// Rest joints of the default right hand, hand frame, mm: the joints of the
// simulator's default mesh (sim::GenerateHandMesh(sim::HandShape(), kRight) through
// sim::BuildRig: hand length 185 mm, palm width 85 mm, average-adult proportions),
// rounded to 0.1 mm. Kept as constants because the tracker may not include sim/;
// hand_model_test checks them against the simulator.
const std::array<Eigen::Vector3d, kNumJoints> kDefaultRightRestPositions = {{
    {7.1, 69.6, 0.0},      // forearm root: the far end of the forearm stub
    {0.0, 0.0, 0.0},       // wrist
    {18.7, -26.1, -6.0},   // thumb CMC
    {48.1, -59.6, -15.4},  // thumb MCP
    {71.1, -81.8, -18.8},  // thumb IP
    {89.7, -99.6, -21.5},  // thumb tip
    {21.9, -98.9, 0.0},    // index MCP
    {22.7, -137.9, 0.0},   // index PIP
    {23.2, -159.8, 0.0},   // index DIP
    {23.5, -177.0, 0.0},   // index tip
    {0.0, -100.4, 0.0},    // middle MCP
    {-4.3, -142.6, 0.0},   // middle PIP
    {-6.8, -167.1, 0.0},   // middle DIP
    {-8.6, -184.8, 0.0},   // middle tip
    {-21.1, -93.6, 0.0},   // ring MCP
    {-29.9, -132.1, 0.0},  // ring PIP
    {-35.1, -154.9, 0.0},  // ring DIP
    {-39.0, -172.2, 0.0},  // ring tip
    {-42.0, -85.0, 0.0},   // pinky MCP
    {-53.4, -114.8, 0.0},  // pinky PIP
    {-59.9, -131.9, 0.0},  // pinky DIP
    {-66.1, -148.4, 0.0},  // pinky tip
}};

constexpr int kForearm = kForearmJoint;
constexpr int kWrist = kWristJoint;

// Palm and forearm Gaussians at fixed hand-frame positions (z = 0: both are
// symmetric about the palm plane).
struct PlacedGaussian {
  int joint;  // the frame it rides on
  double x, y;
  double sigma;
};

// Finger Gaussians on the bone from `joint` to the next joint, at fraction `along`.
struct BoneGaussian {
  int joint;
  double along;
  double sigma;
};

// The layout was found by a small coordinate search on the simulator's default mesh
// (minimising the mean distance of its vertices to the union of the 1-sigma spheres
// plus the mesh volume left uncovered and the union volume outside the mesh), then
// rounded. Finger sigmas were held to at most 1 mm above the finger's radius so
// fingertips stay slim; fractions along a bone to [0.15, 0.85] so each Gaussian stays
// on its own part. The palm spheres are larger than half the palm's thickness (22-31
// mm): spheres cannot be flat, and a few large ones that bulge some millimetres out of
// the palm's faces leave no gaps between them (as in the paper's figure 3).
constexpr PlacedGaussian kPalmAndForearm[] = {
    // Forearm stub: two columns, since it is wider (about 55 mm) than thick (35 mm).
    {kForearm, -4.0, 55.5, 20.5},
    {kForearm, 14.0, 53.5, 21.0},
    {kForearm, -5.5, 21.5, 20.0},
    {kForearm, 9.0, 21.5, 20.5},
    // Palm: base, middle and knuckle rows.
    {kWrist, -12.0, -9.0, 19.5},
    {kWrist, 11.0, -8.5, 18.5},
    {kWrist, -20.0, -48.0, 21.0},
    {kWrist, 13.0, -29.5, 19.5},
    {kWrist, 12.5, -60.5, 18.5},
    {kWrist, -32.5, -80.0, 17.0},
    {kWrist, -9.5, -87.0, 16.0},
    {kWrist, 15.5, -88.0, 15.5},
};

constexpr BoneGaussian kFingers[] = {
    // Thumb: metacarpal (2), proximal (3) and distal (4) phalanx.
    {2, 0.33, 12.9},
    {2, 0.70, 11.5},
    {3, 0.15, 11.6},
    {3, 0.67, 10.2},
    {4, 0.15, 9.9},
    {4, 0.66, 8.6},
    // Index: proximal (6), middle (7) and distal (8) phalanx.
    {6, 0.16, 10.5},
    {6, 0.61, 9.6},
    {7, 0.15, 9.2},
    {8, 0.15, 8.7},
    {8, 0.58, 7.2},
    // Middle.
    {10, 0.24, 10.8},
    {10, 0.70, 9.9},
    {11, 0.16, 9.4},
    {12, 0.15, 8.9},
    {12, 0.58, 7.4},
    // Ring.
    {14, 0.35, 10.0},
    {14, 0.81, 9.3},
    {15, 0.30, 8.8},
    {16, 0.15, 8.2},
    {16, 0.61, 6.9},
    // Pinky.
    {18, 0.37, 8.7},
    {18, 0.82, 8.3},
    {19, 0.42, 7.9},
    {20, 0.15, 7.2},
    {20, 0.65, 6.1},
};

// DESIGN.md's part of the bone that starts at a joint, as the simulator's JointPart:
// the thumb's proximal part is its metacarpal and proximal phalanx, a finger's its
// proximal phalanx.
std::uint8_t JointPart(int joint) {
  constexpr std::uint8_t kPalmLabel = 1;
  constexpr std::uint8_t kWristForearmLabel = 2;
  constexpr int kThumbProximalLabel = 3;  // then distal, then the index's two, ...
  if (joint == kForearm) return kWristForearmLabel;
  if (joint == kWrist) return kPalmLabel;
  const int finger = JointFinger(joint);
  const int last_proximal = finger == 0 ? 1 : 0;
  const int proximal = kThumbProximalLabel + 2 * finger;
  return static_cast<std::uint8_t>(JointChainIndex(joint) <= last_proximal ? proximal
                                                                           : proximal + 1);
}

ModelGaussian MakeGaussian(int joint, const Eigen::Vector3d& rest_position, double sigma) {
  ModelGaussian gaussian;
  gaussian.joint = joint;
  gaussian.offset = rest_position - kDefaultRightRestPositions[joint];
  gaussian.sigma = sigma;
  gaussian.label = JointPart(joint);
  return gaussian;
}

HandModel DefaultRightHandModel() {
  HandModel model;
  model.skeleton = MakeSkeleton(Side::kRight, kDefaultRightRestPositions);
  const auto& rest = kDefaultRightRestPositions;
  for (const PlacedGaussian& spec : kPalmAndForearm) {
    model.gaussians.push_back(
        MakeGaussian(spec.joint, Eigen::Vector3d(spec.x, spec.y, 0.0), spec.sigma));
  }
  for (const BoneGaussian& spec : kFingers) {
    const Eigen::Vector3d position =
        rest[spec.joint] + spec.along * (rest[spec.joint + 1] - rest[spec.joint]);
    model.gaussians.push_back(MakeGaussian(spec.joint, position, spec.sigma));
  }
  return model;
}

// The mirror image of a model in x. Rest joints and Gaussian offsets are hand-frame
// vectors at rest, so they mirror alike; the axes are derived anew, which mirrors them
// as the pseudo-vectors they are.
HandModel MirroredModel(const HandModel& model, Side side) {
  const Eigen::Vector3d mirror(-1.0, 1.0, 1.0);
  std::array<Eigen::Vector3d, kNumJoints> rest;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    rest[joint] = model.skeleton.rest_positions[joint].cwiseProduct(mirror);
  }
  HandModel result;
  result.skeleton = MakeSkeleton(side, rest);
  result.gaussians = model.gaussians;
  for (ModelGaussian& gaussian : result.gaussians) {
    gaussian.offset = gaussian.offset.cwiseProduct(mirror);
  }
  return result;
}

// Whether a joint is one of the palm's: the forearm root, the wrist and each finger's
// first joint (thumb CMC, finger MCPs), whose bones hold the palm together.
bool IsPalmJoint(int joint) { return JointChainIndex(joint) <= 0; }

}  // namespace

HandModel DefaultHandModel(Side side) {
  const HandModel right = DefaultRightHandModel();
  if (side == Side::kRight) return right;
  return MirroredModel(right, Side::kLeft);
}

HandModel ScaledHandModel(const HandModel& model, double length_scale, double width_scale,
                          double sigma_scale) {
  // Written so that NaN fails too.
  if (!(length_scale > 0.0 && width_scale > 0.0 && sigma_scale > 0.0)) {
    throw std::invalid_argument(
        "ScaledHandModel: scales must be positive (length " + std::to_string(length_scale) +
        ", width " + std::to_string(width_scale) + ", sigma " + std::to_string(sigma_scale) + ")");
  }
  // The palm stretches along y with the length and across x with the width; z goes
  // with the width, as every cross-section does in the simulator's generator. Finger
  // bones keep their directions and grow with the length, so a longer hand does not
  // turn its thumb or splay its fingers differently.
  const Eigen::Vector3d palm_scale(width_scale, length_scale, width_scale);
  const auto& rest = model.skeleton.rest_positions;
  std::array<Eigen::Vector3d, kNumJoints> scaled_rest;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    const int parent = JointParent(joint);
    scaled_rest[joint] =
        IsPalmJoint(joint)
            ? Eigen::Vector3d(rest[joint].cwiseProduct(palm_scale))
            : Eigen::Vector3d(scaled_rest[parent] + length_scale * (rest[joint] - rest[parent]));
  }
  HandModel scaled;
  scaled.skeleton = MakeSkeleton(model.skeleton.side, scaled_rest);
  scaled.gaussians = model.gaussians;
  for (ModelGaussian& gaussian : scaled.gaussians) {
    // Palm and forearm Gaussians ride on the wrist and forearm frames.
    if (gaussian.joint <= kWrist) {
      gaussian.offset = gaussian.offset.cwiseProduct(palm_scale);
    } else {
      gaussian.offset *= length_scale;
    }
    gaussian.sigma *= sigma_scale;
  }
  return scaled;
}

void PoseGaussians(const HandModel& model, const PosedSkeleton& posed,
                   std::vector<PosedGaussian>* posed_gaussians) {
  posed_gaussians->resize(model.gaussians.size());
  for (size_t i = 0; i < model.gaussians.size(); ++i) {
    const ModelGaussian& gaussian = model.gaussians[i];
    PosedGaussian& out = (*posed_gaussians)[i];
    out.center = posed.joint_frames[gaussian.joint] * gaussian.offset;
    out.sigma = gaussian.sigma;
    out.joint = gaussian.joint;
    out.label = gaussian.label;
  }
}

std::vector<PosedGaussian> PoseGaussians(const HandModel& model, const PosedSkeleton& posed) {
  std::vector<PosedGaussian> posed_gaussians;
  PoseGaussians(model, posed, &posed_gaussians);
  return posed_gaussians;
}

}  // namespace handloop::tracker
