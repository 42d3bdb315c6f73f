#include "sim/mesh_generator.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "sim/input_error.h"
#include "sim/internal/hand_skin_weights.h"
#include "sim/internal/mesh_simplifier.h"
#include "sim/internal/number_text.h"
#include "sim/internal/signed_distance_hand.h"

namespace handloop::sim {
namespace {

using namespace internal;  // the generator's own units

// A shape key reads and writes its field through one of the two accessors, the one
// that matches the field's type.
struct ShapeKey {
  std::string_view name;
  double min;
  double max;
  std::string_view meaning;
  double& (*real_field)(HandShape&);
  int& (*integer_field)(HandShape&);
};

// The ranges keep every shape a hand and its mesh affordable to generate and render.
constexpr std::array<ShapeKey, 11> kShapeKeys = {{
    {"length_mm", 120.0, 260.0, "wrist joint to middle fingertip surface",
     [](HandShape& s) -> double& { return s.length_mm; }, nullptr},
    {"palm_width_mm", 55.0, 120.0, "across the index and pinky knuckles, surface to surface",
     [](HandShape& s) -> double& { return s.palm_width_mm; }, nullptr},
    {"finger_thickness", 0.6, 1.6, "scale of every finger and thumb radius",
     [](HandShape& s) -> double& { return s.finger_thickness; }, nullptr},
    {"thumb_length_ratio", 0.7, 1.3, "scale of the thumb's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kThumb]; }, nullptr},
    {"index_length_ratio", 0.7, 1.3, "scale of the index finger's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kIndex]; }, nullptr},
    {"middle_length_ratio", 0.7, 1.3, "scale of the middle finger's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kMiddle]; }, nullptr},
    {"ring_length_ratio", 0.7, 1.3, "scale of the ring finger's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kRing]; }, nullptr},
    {"pinky_length_ratio", 0.7, 1.3, "scale of the pinky's length",
     [](HandShape& s) -> double& { return s.finger_length_ratio[kPinky]; }, nullptr},
    {"forearm_length_mm", 20.0, 150.0, "forearm stub beyond the wrist joint",
     [](HandShape& s) -> double& { return s.forearm_length_mm; }, nullptr},
    {"voxel_mm", 0.8, 4.0, "isosurface grid spacing: accuracy and generation time",
     [](HandShape& s) -> double& { return s.voxel_mm; }, nullptr},
    {"triangles", 5000.0, 30000.0, "triangle count of the mesh (integer)", nullptr,
     [](HandShape& s) -> int& { return s.triangles; }},
}};

// Takes a copy, since the accessors give mutable references.
double Value(const ShapeKey& key, HandShape shape) {
  return key.real_field ? key.real_field(shape) : key.integer_field(shape);
}

std::string KeyName(const ShapeKey& key) { return "shape key '" + std::string(key.name) + "'"; }

void ValidateShape(const HandShape& shape) {
  for (const ShapeKey& key : kShapeKeys) {
    const double value = Value(key, shape);
    // Written so that NaN fails too.
    if (!(value >= key.min && value <= key.max)) {
      throw InputError(OutsideRangeMessage(KeyName(key), FormatNumber(value), key.min, key.max));
    }
  }
}

// Parses all of text as a T, or throws InputError naming the key.
template <typename T>
T ParseNumber(const ShapeKey& key, std::string_view text) {
  return ParseNumberInRange<T>(KeyName(key), text, key.min, key.max);
}

// ---------------------------------------------------------------------------------
// Isosurface.

// The grid spacing never exceeds this fraction of the thinnest finger radius, so a
// coarse voxel_mm cannot cut off a thin fingertip.
constexpr double kMaxVoxelPerRadius = 0.5;

// A grid refined for a triangle count aims this much above it, so the simplifier has
// some choice.
constexpr double kRefinedTriangleMargin = 1.25;

// Samples the field on the grid, x fastest. Far from the surface only the sign matters
// to the contour, so a block whose centre is farther from the surface than the block
// reaches takes the centre's value for all its samples: one evaluation, not 64.
void SampleField(const SignedDistanceHand& hand, const Eigen::Vector3d& origin, double voxel,
                 const Eigen::Array3i& dimensions, float* samples) {
  constexpr int kBlock = 4;
  // The field is close to a distance but may overstate it (the tapered palm, the
  // approximate ellipse: by up to about 1.4 times deep inside a wide forearm), hence
  // the safety factor; signed_distance_hand_test checks it.
  constexpr double kLipschitzSafety = 1.5;
  const double block_reach = kLipschitzSafety * 0.5 * std::sqrt(3.0) * kBlock * voxel;
  // A sample exactly on the surface would put several contour points on one grid
  // point and leave zero-area triangles; moving it off by a hundredth of a voxel
  // shifts the surface by no more than that.
  const float keep_off_surface = static_cast<float>(0.01 * voxel);
  for (int block_z = 0; block_z < dimensions.z(); block_z += kBlock) {
    for (int block_y = 0; block_y < dimensions.y(); block_y += kBlock) {
      for (int block_x = 0; block_x < dimensions.x(); block_x += kBlock) {
        const Eigen::Array3i first(block_x, block_y, block_z);
        const Eigen::Array3i end = (first + kBlock).min(dimensions);
        const Eigen::Vector3d centre =
            origin + voxel * 0.5 * (first + end - 1).cast<double>().matrix();
        const double centre_distance = hand.Distance(centre);
        const bool far = std::abs(centre_distance) > block_reach;
        for (int k = first.z(); k < end.z(); ++k) {
          for (int j = first.y(); j < end.y(); ++j) {
            for (int i = first.x(); i < end.x(); ++i) {
              float distance = static_cast<float>(centre_distance);
              if (!far) {
                distance =
                    static_cast<float>(hand.Distance(origin + voxel * Eigen::Vector3d(i, j, k)));
                if (std::abs(distance) < keep_off_surface) {
                  distance = distance < 0.f ? -keep_off_surface : keep_off_surface;
                }
              }
              samples[i + dimensions.x() * (j + static_cast<size_t>(dimensions.y()) * k)] =
                  distance;
            }
          }
        }
      }
    }
  }
}

TriangleMesh ToTriangleMesh(vtkPolyData* mesh) {
  TriangleMesh surface;
  surface.vertices.resize(static_cast<size_t>(mesh->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) {
    double point[3];
    mesh->GetPoint(i, point);
    surface.vertices[i] = Eigen::Vector3d(point[0], point[1], point[2]).cast<float>();
  }
  vtkCellArray* polygons = mesh->GetPolys();
  vtkNew<vtkIdList> corners;
  surface.triangles.reserve(static_cast<size_t>(polygons->GetNumberOfCells()));
  for (vtkIdType cell = 0; cell < polygons->GetNumberOfCells(); ++cell) {
    polygons->GetCellAtId(cell, corners);
    if (corners->GetNumberOfIds() != 3) {
      throw std::logic_error("hand surface has a polygon that is not a triangle");
    }
    surface.triangles.emplace_back(static_cast<int>(corners->GetId(0)),
                                   static_cast<int>(corners->GetId(1)),
                                   static_cast<int>(corners->GetId(2)));
  }
  return surface;
}

// The zero isosurface of the field on a grid of the given spacing.
TriangleMesh Isosurface(const SignedDistanceHand& hand, double voxel) {
  // Two empty voxels around the surface keep the grid boundary outside it, so the
  // isosurface closes.
  const Eigen::AlignedBox3d bounds = hand.Bounds();
  const Eigen::Vector3d origin = bounds.min().array() - 2.0 * voxel;
  const Eigen::Array3i dimensions =
      ((bounds.max() - origin).array() / voxel).ceil().cast<int>() + 3;

  vtkNew<vtkFloatArray> samples;
  samples->SetName("signed_distance");
  samples->SetNumberOfTuples(static_cast<vtkIdType>(dimensions.prod()));
  SampleField(hand, origin, voxel, dimensions, samples->GetPointer(0));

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
  // One sequential thread, so the output order cannot depend on scheduling. The scope
  // switches VTK's process-wide backend and back, which is not thread-safe: hands
  // generated on several threads take turns here.
  static std::mutex vtk_backend_mutex;
  {
    const std::lock_guard<std::mutex> lock(vtk_backend_mutex);
    vtkSMPTools::LocalScope(vtkSMPTools::Config{1, "Sequential", false},
                            [&contour] { contour->Update(); });
  }
  return ToTriangleMesh(contour->GetOutput());
}

// The isosurface on the grid of voxel_mm, or on a finer one where that loses a
// fingertip or gives the simplifier no more than the triangles asked for.
TriangleMesh HandIsosurface(const SignedDistanceHand& hand, const HandShape& shape) {
  double voxel = std::min(shape.voxel_mm, kMaxVoxelPerRadius * hand.ThinnestRadius());
  TriangleMesh surface = Isosurface(hand, voxel);
  // Triangle counts go with the inverse square of the spacing, closely enough that one
  // refinement almost always suffices.
  for (int refinement = 0;
       refinement < 3 && static_cast<int>(surface.triangles.size()) <= shape.triangles;
       ++refinement) {
    voxel *= std::sqrt(static_cast<double>(surface.triangles.size()) /
                       (kRefinedTriangleMargin * shape.triangles));
    surface = Isosurface(hand, voxel);
  }
  return surface;
}

double SignedVolume(const TriangleMesh& surface) {
  double six_volumes = 0.0;
  for (const Eigen::Vector3i& triangle : surface.triangles) {
    const Eigen::Vector3d a = surface.vertices[triangle[0]].cast<double>();
    const Eigen::Vector3d b = surface.vertices[triangle[1]].cast<double>();
    const Eigen::Vector3d c = surface.vertices[triangle[2]].cast<double>();
    six_volumes += a.dot(b.cross(c));
  }
  return six_volumes / 6.0;
}

}  // namespace

void SetShapeKey(std::string_view key, std::string_view value, HandShape* shape) {
  const auto spec = std::find_if(kShapeKeys.begin(), kShapeKeys.end(),
                                 [key](const ShapeKey& k) { return k.name == key; });
  if (spec == kShapeKeys.end()) {
    std::string valid;
    for (const ShapeKey& k : kShapeKeys) valid += (valid.empty() ? "" : ", ") + std::string(k.name);
    throw InputError("unknown shape key '" + std::string(key) + "' (valid: " + valid + ")");
  }
  if (spec->real_field) {
    spec->real_field(*shape) = ParseNumber<double>(*spec, value);
  } else {
    spec->integer_field(*shape) = ParseNumber<int>(*spec, value);
  }
}

std::string ShapeKeysHelp() {
  const HandShape defaults;
  std::string help;
  for (const ShapeKey& key : kShapeKeys) {
    std::string line =
        std::string(key.name) + " [" + FormatNumber(key.min) + ", " + FormatNumber(key.max) + "]";
    line.resize(std::max<size_t>(line.size() + 1, 34), ' ');
    help += line + "default " + FormatNumber(Value(key, defaults)) + ": " +
            std::string(key.meaning) + "\n";
  }
  return help;
}

HandMesh GenerateHandMesh(const HandShape& shape, Side side) {
  ValidateShape(shape);
  const SignedDistanceHand hand(shape);
  // Flying edges on a padded grid without on-surface samples gives a closed manifold,
  // which SimplifyMesh checks (a failure is a bug, not bad input) and keeps closed.
  TriangleMesh surface = SimplifyMesh(HandIsosurface(hand, shape), shape.triangles);
  if (SignedVolume(surface) < 0.0) {
    for (Eigen::Vector3i& triangle : surface.triangles) std::swap(triangle[1], triangle[2]);
  }

  HandMesh mesh;
  mesh.joints = hand.joints();
  mesh.skin.reserve(surface.vertices.size());
  for (const Eigen::Vector3f& vertex : surface.vertices) {
    mesh.skin.push_back(SkinInfluencesAt(hand, vertex.cast<double>()));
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
