#include "sim/mesh_generator.h"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "sim/input_error.h"
#include "sim/signed_distance_hand.h"

namespace handloop::sim {
namespace {

struct ShapeKey {
  std::string_view name;
  double min;
  double max;
  std::string_view meaning;
  double& (*field)(HandShape&);
};

// The ranges keep every shape a plausible hand that the isosurface resolves with an
// acceptable triangle count; voxel_mm spans coarse previews to fine meshes.
constexpr std::array<ShapeKey, 10> kShapeKeys = {{
    {"length_mm", 120.0, 260.0, "wrist joint to middle fingertip surface",
     [](HandShape& s) -> double& { return s.length_mm; }},
    {"palm_width_mm", 55.0, 120.0, "across the index and pinky knuckles, surface to surface",
     [](HandShape& s) -> double& { return s.palm_width_mm; }},
    {"finger_thickness", 0.6, 1.6, "scale of every finger and thumb radius",
     [](HandShape& s) -> double& { return s.finger_thickness; }},
    {"thumb_length_ratio", 0.7, 1.3, "scale of the thumb's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kThumb]; }},
    {"index_length_ratio", 0.7, 1.3, "scale of the index finger's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kIndex]; }},
    {"middle_length_ratio", 0.7, 1.3, "scale of the middle finger's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kMiddle]; }},
    {"ring_length_ratio", 0.7, 1.3, "scale of the ring finger's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kRing]; }},
    {"pinky_length_ratio", 0.7, 1.3, "scale of the pinky's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kPinky]; }},
    {"forearm_length_mm", 20.0, 150.0, "forearm stub beyond the wrist joint",
     [](HandShape& s) -> double& { return s.forearm_length_mm; }},
    {"voxel_mm", 0.8, 4.0, "isosurface grid spacing; smaller gives more triangles",
     [](HandShape& s) -> double& { return s.voxel_mm; }},
}};

std::string FormatNumber(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string OutsideRangeMessage(const ShapeKey& key, std::string_view value) {
  return "shape key '" + std::string(key.name) + "': value " + std::string(value) +
         " is outside [" + FormatNumber(key.min) + ", " + FormatNumber(key.max) + "]";
}

void ValidateShape(const HandShape& shape) {
  HandShape copy = shape;  // the key table reads through mutable references
  for (const ShapeKey& key : kShapeKeys) {
    const double value = key.field(copy);
    // Written so that NaN fails too.
    if (!(value >= key.min && value <= key.max)) {
      throw InputError(OutsideRangeMessage(key, FormatNumber(value)));
    }
  }
}

// ---------------------------------------------------------------------------------
// Isosurface.

struct Surface {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

Surface ExtractSurface(const SignedDistanceHand& hand, double voxel) {
  // Two empty voxels around the surface keep the grid boundary outside it, so the
  // isosurface closes.
  Eigen::AlignedBox3d bounds = hand.Bounds();
  const Eigen::Vector3d origin = bounds.min().array() - 2.0 * voxel;
  const Eigen::Array3i dimensions =
      ((bounds.max() - origin).array() / voxel).ceil().cast<int>() + 3;

  vtkNew<vtkFloatArray> samples;
  samples->SetName("signed_distance");
  samples->SetNumberOfTuples(static_cast<vtkIdType>(dimensions.prod()));
  float* sample = samples->GetPointer(0);
  // A sample exactly on the surface would put several contour points on one grid
  // point and leave zero-area triangles; moving it off by a hundredth of a voxel
  // shifts the surface by no more than that.
  const float keep_off_surface = static_cast<float>(0.01 * voxel);
  for (int k = 0; k < dimensions.z(); ++k) {
    for (int j = 0; j < dimensions.y(); ++j) {
      for (int i = 0; i < dimensions.x(); ++i) {
        const Eigen::Vector3d point = origin + voxel * Eigen::Vector3d(i, j, k);
        float distance = static_cast<float>(hand.Distance(point));
        if (std::abs(distance) < keep_off_surface) {
          distance = distance < 0.f ? -keep_off_surface : keep_off_surface;
        }
        *sample++ = distance;
      }
    }
  }

  vtkNew<vtkImageData> grid;
  grid->SetDimensions(dimensions.x(), dimensions.y(), dimensions.z());
  grid->SetOrigin(origin.x(), origin.y(), origin.z());
  grid->SetSpacing(voxel, voxel, voxel);
  grid->GetPointData()->SetScalars(samples);

  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(grid);
  contour->SetValue(0, 0.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->InterpolateAttributesOff();
  // One sequential thread: the output order then cannot depend on scheduling. The
  // scope restores VTK's global backend afterwards.
  vtkSMPTools::LocalScope(vtkSMPTools::Config{1, "Sequential", false},
                          [&contour] { contour->Update(); });

  vtkPolyData* output = contour->GetOutput();
  Surface surface;
  surface.vertices.resize(static_cast<size_t>(output->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < output->GetNumberOfPoints(); ++i) {
    double point[3];
    output->GetPoint(i, point);
    surface.vertices[i] = Eigen::Vector3d(point[0], point[1], point[2]).cast<float>();
  }
  vtkCellArray* polygons = output->GetPolys();
  vtkNew<vtkIdList> corners;
  surface.triangles.reserve(static_cast<size_t>(polygons->GetNumberOfCells()));
  for (vtkIdType cell = 0; cell < polygons->GetNumberOfCells(); ++cell) {
    polygons->GetCellAtId(cell, corners);
    if (corners->GetNumberOfIds() != 3) {
      throw std::logic_error("flying edges returned a polygon that is not a triangle");
    }
    surface.triangles.emplace_back(static_cast<int>(corners->GetId(0)),
                                   static_cast<int>(corners->GetId(1)),
                                   static_cast<int>(corners->GetId(2)));
  }
  return surface;
}

// Every directed edge once and its reverse once: a closed, consistently oriented
// 2-manifold. Flying edges on a padded grid without on-surface samples gives one; a
// failure here is a bug in this file, not bad input.
void CheckClosedManifold(const Surface& surface) {
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * surface.triangles.size());
  const auto key = [](int from, int to) {
    return (static_cast<std::uint64_t>(from) << 32) | static_cast<std::uint32_t>(to);
  };
  for (const Eigen::Vector3i& triangle : surface.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      const int from = triangle[corner];
      const int to = triangle[(corner + 1) % 3];
      if (from == to) throw std::logic_error("hand mesh has a degenerate triangle");
      edges.push_back(key(from, to));
    }
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) {
    throw std::logic_error("hand mesh is not a consistently oriented 2-manifold");
  }
  for (const std::uint64_t edge : edges) {
    const int from = static_cast<int>(edge >> 32);
    const int to = static_cast<int>(edge & 0xffffffffu);
    if (!std::binary_search(edges.begin(), edges.end(), key(to, from))) {
      throw std::logic_error("hand mesh has a boundary edge");
    }
  }
}

double SignedVolume(const Surface& surface) {
  double six_volumes = 0.0;
  for (const Eigen::Vector3i& triangle : surface.triangles) {
    const Eigen::Vector3d a = surface.vertices[triangle[0]].cast<double>();
    const Eigen::Vector3d b = surface.vertices[triangle[1]].cast<double>();
    const Eigen::Vector3d c = surface.vertices[triangle[2]].cast<double>();
    six_volumes += a.dot(b.cross(c));
  }
  return six_volumes / 6.0;
}

// ---------------------------------------------------------------------------------
// Skin weights.

double SmoothStep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

class SkinWeigher {
 public:
  explicit SkinWeigher(const SignedDistanceHand& hand) : hand_(hand) {}

  SkinInfluences Weigh(const Eigen::Vector3d& point) const {
    std::array<double, SignedDistanceHand::kNumPrimitives> distances;
    for (int i = 0; i < SignedDistanceHand::kNumPrimitives; ++i) {
      distances[i] = hand_.PrimitiveDistance(i, point);
    }
    const int owner = static_cast<int>(
        std::min_element(distances.begin(), distances.end()) - distances.begin());
    const int finger = SignedDistanceHand::PrimitiveFinger(owner);

    std::vector<std::pair<int, double>> weights;
    if (finger < 0) {
      // Palm or forearm: the body, bending at the wrist and following the nearest
      // finger near its knuckle. One finger only, so fingers never pull on each other.
      int nearest = 0;
      for (int f = 1; f < kNumFingers; ++f) {
        if (FirstDistance(distances, f) < FirstDistance(distances, nearest)) nearest = f;
      }
      AddBody(point, 1.0 - FingerShare(point, distances, nearest), &weights);
      weights.emplace_back(FingerFirstJoint(nearest),
                           FingerShare(point, distances, nearest));
    } else {
      // A finger bone blends with its parent near its start and its child near its end.
      const int segment = JointChainIndex(SignedDistanceHand::PrimitiveBone(owner));
      const int bone = SignedDistanceHand::PrimitiveBone(owner);
      const double past_start =
          segment == 0 ? FingerShare(point, distances, finger) : PastJoint(bone, point);
      const double past_end = segment < 2 ? PastJoint(bone + 1, point) : 0.0;
      if (segment == 0) {
        AddBody(point, 1.0 - past_start, &weights);
      } else {
        weights.emplace_back(bone - 1, 1.0 - past_start);
      }
      weights.emplace_back(bone, past_start * (1.0 - past_end));
      if (segment < 2) weights.emplace_back(bone + 1, past_start * past_end);
    }
    return ToInfluences(std::move(weights));
  }

 private:
  static double FirstDistance(
      const std::array<double, SignedDistanceHand::kNumPrimitives>& distances, int finger) {
    return distances[SignedDistanceHand::FingerPrimitive(finger, 0)];
  }

  // 0 on the parent's side of a joint, 1 on its own bone's side, smooth over a band of
  // about the radius there.
  double PastJoint(int joint, const Eigen::Vector3d& point) const {
    const auto& joints = hand_.joints();
    const Eigen::Vector3d direction = (joints[JointChild(joint)] - joints[joint]).normalized();
    const double band = hand_.JointBlendBand(joint);
    return SmoothStep(-band, band, (point - joints[joint]).dot(direction));
  }

  // How much a point near a finger's first joint follows that finger rather than the
  // palm. In the web between two fingers, where both are about equally near, the skin
  // stays with the palm, so weights stay continuous where the nearest finger changes.
  double FingerShare(const Eigen::Vector3d& point,
                     const std::array<double, SignedDistanceHand::kNumPrimitives>& distances,
                     int finger) const {
    const int first = FingerFirstJoint(finger);
    double other = std::numeric_limits<double>::infinity();
    for (int f = 0; f < kNumFingers; ++f) {
      if (f != finger) other = std::min(other, FirstDistance(distances, f));
    }
    const double band = hand_.JointBlendBand(first);
    const double separated = SmoothStep(0.0, 0.5 * band, other - FirstDistance(distances, finger));
    // Only near the knuckle: further out the finger is the finger, however close another.
    const auto& joints = hand_.joints();
    const Eigen::Vector3d direction = (joints[first + 1] - joints[first]).normalized();
    const double along = (point - joints[first]).dot(direction);
    const double web = separated + (1.0 - separated) * SmoothStep(0.0, band, along);
    return PastJoint(first, point) * web;
  }

  // Splits share between the palm and the forearm across the wrist.
  void AddBody(const Eigen::Vector3d& point, double share,
               std::vector<std::pair<int, double>>* weights) const {
    const double palm = PastJoint(kWrist, point);
    weights->emplace_back(kWrist, share * palm);
    weights->emplace_back(kForearm, share * (1.0 - palm));
  }

  static SkinInfluences ToInfluences(std::vector<std::pair<int, double>> weights) {
    // Influences below a thousandth are noise from the smooth steps' tails.
    weights.erase(std::remove_if(weights.begin(), weights.end(),
                                 [](const auto& w) { return w.second < 1e-3; }),
                  weights.end());
    std::sort(weights.begin(), weights.end(), [](const auto& a, const auto& b) {
      return a.second != b.second ? a.second > b.second : a.first < b.first;
    });
    if (weights.size() > 4) throw std::logic_error("more than four skin influences");
    double total = 0.0;
    for (const auto& w : weights) total += w.second;
    SkinInfluences influences;
    float rest = 0.f;
    for (size_t i = 1; i < weights.size(); ++i) {
      influences.joints[i] = weights[i].first;
      influences.weights[i] = static_cast<float>(weights[i].second / total);
      rest += influences.weights[i];
    }
    // The dominant weight absorbs the rounding so the floats sum to 1.
    influences.joints[0] = weights[0].first;
    influences.weights[0] = 1.f - rest;
    return influences;
  }

  const SignedDistanceHand& hand_;
};

}  // namespace

void SetShapeKey(std::string_view key, std::string_view value, HandShape* shape) {
  const auto spec = std::find_if(kShapeKeys.begin(), kShapeKeys.end(),
                                 [key](const ShapeKey& k) { return k.name == key; });
  if (spec == kShapeKeys.end()) {
    std::string valid;
    for (const ShapeKey& k : kShapeKeys) valid += (valid.empty() ? "" : ", ") + std::string(k.name);
    throw InputError("unknown shape key '" + std::string(key) + "' (valid: " + valid + ")");
  }
  double number = 0.0;
  const char* end = value.data() + value.size();
  const auto [parsed_end, error] = std::from_chars(value.data(), end, number);
  if (error == std::errc::result_out_of_range) {
    throw InputError(OutsideRangeMessage(*spec, value));
  }
  if (error != std::errc() || parsed_end != end) {
    throw InputError("shape key '" + std::string(key) + "': value '" + std::string(value) +
                     "' is not a number");
  }
  if (!(number >= spec->min && number <= spec->max)) {
    throw InputError(OutsideRangeMessage(*spec, value));
  }
  spec->field(*shape) = number;
}

std::string ShapeKeysHelp() {
  HandShape defaults;
  std::string help;
  for (const ShapeKey& key : kShapeKeys) {
    std::string line = std::string(key.name) + " [" + FormatNumber(key.min) + ", " +
                       FormatNumber(key.max) + "]";
    line.resize(std::max<size_t>(line.size() + 1, 34), ' ');
    help += line + "default " + FormatNumber(key.field(defaults)) + ": " +
            std::string(key.meaning) + "\n";
  }
  return help;
}

HandMesh GenerateHandMesh(const HandShape& shape, Side side) {
  ValidateShape(shape);
  const SignedDistanceHand hand(shape);
  Surface surface = ExtractSurface(hand, shape.voxel_mm);
  CheckClosedManifold(surface);
  if (SignedVolume(surface) < 0.0) {
    for (Eigen::Vector3i& triangle : surface.triangles) std::swap(triangle[1], triangle[2]);
  }

  HandMesh mesh;
  mesh.joints = hand.joints();
  const SkinWeigher weigher(hand);
  mesh.skin.reserve(surface.vertices.size());
  for (const Eigen::Vector3f& vertex : surface.vertices) {
    mesh.skin.push_back(weigher.Weigh(vertex.cast<double>()));
  }
  mesh.vertices = std::move(surface.vertices);
  mesh.triangles = std::move(surface.triangles);

  if (side == Side::kLeft) {
    // The exact mirror in x; mirroring turns winding inside out, so flip it back.
    for (Eigen::Vector3f& vertex : mesh.vertices) vertex.x() = -vertex.x();
    for (Eigen::Vector3d& joint : mesh.joints) joint.x() = -joint.x();
    for (Eigen::Vector3i& triangle : mesh.triangles) std::swap(triangle[1], triangle[2]);
  }
  return mesh;
}

}  // namespace handloop::sim
