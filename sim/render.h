// Embree depth renderer: z-depth, part labels, object ids, normals and incidence.
//
// One DepthRenderer holds one dynamic triangle mesh (the hand; its topology is fixed
// at construction, its vertices change every frame and the BVH is refitted, not
// rebuilt) and any number of analytic primitives (background planes, occluders).
// All geometry is given in the camera frame, millimetres.
//
// Output is a pure function of the inputs: bitwise identical for any thread count.
// The mesh is ray cast with Embree in 16-ray packets over 4 x 4 pixel tiles, only in
// tiles its projection can cover; primitives are intersected analytically, spheres,
// boxes and capsules in double precision, planes in float (a double denominator
// and a float division: depth within 1.5 float ulps, 1e-4 mm at 1 m). CommitVertices,
// Render and TraceRays set flush-to-zero / denormals-are-zero on the calling thread
// while they run and restore the caller's mode afterwards.
//
// Embree runs on one internal thread, so BVH builds and refits never depend on the
// thread count. Embree 3 built with TBB (Debian's) implements that by limiting TBB's
// process-wide parallelism to 1 while any DepthRenderer exists: other TBB users in
// the process (e.g. VTK's SMP tools) run single-threaded meanwhile.
#ifndef HANDLOOP_SIM_RENDER_H_
#define HANDLOOP_SIM_RENDER_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/camera.h"

namespace handloop::sim {

// Object ids written to RenderedFrame::object_ids.
enum ObjectId : std::uint8_t {
  kObjectNone = 0,
  kObjectHand = 1,
  kObjectBackground = 2,  // planes
  kObjectOccluder = 3,    // spheres, boxes, capsules (first; scenes may use 3 + i)
};

// An analytic shape in the camera frame. Planes are infinite; a plane whose normal
// faces away from the camera is still hit (both sides are opaque).
struct Primitive {
  enum class Type { kPlane, kSphere, kBox, kCapsule };
  Type type = Type::kSphere;
  // kPlane: a point on the plane and its normal. kSphere: centre and radius.
  // kBox: centre, half extents and rotation (box axes in the camera frame).
  // kCapsule: segment from centre to end, radius.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double radius = 1.0;
  std::uint8_t object_id = kObjectOccluder;
};

// Which images Render fills; the rest are left empty (cheaper).
struct RenderOutputs {
  bool depth = true;           // depth_mm and depth_16u
  bool labels = true;          // labels
  bool object_ids = false;     // object_ids
  bool normals = false;        // normals and incidence
  bool cos_incidence = false;  // cos_incidence (cheaper than normals)
};

struct RenderedFrame {
  cv::Mat depth_mm;       // CV_32F, z depth in mm, 0 = no hit
  cv::Mat depth_16u;      // CV_16U, round(z) in mm (half up), 0 = no hit or z >= 65535
  cv::Mat labels;         // CV_8U, hand part label of the hit, 0 = not hand
  cv::Mat object_ids;     // CV_8U, ObjectId of the hit, 0 = no hit
  cv::Mat normals;        // CV_32FC3, unit surface normal (camera frame) facing the camera,
                          // (0, 0, 0) = no hit; the mesh's is its flat triangle normal
  cv::Mat incidence;      // CV_32F, angle between the reversed ray and the normal, radians
                          // in [0, pi/2]; 0 = no hit (indistinguishable from head-on:
                          // use depth or object_ids to tell misses)
  cv::Mat cos_incidence;  // CV_32F, cosine of that angle in [0, 1]; 0 = no hit
};

// What one ray of DepthRenderer::TraceRays hit.
struct RayHit {
  float z = 0.f;              // z depth of the hit, mm; 0 = no hit
  float cos_incidence = 0.f;  // cosine of the angle between the reversed ray and the normal
  std::uint8_t object_id = kObjectNone;
};

// Work counters of the last Render, deterministic.
struct RenderStats {
  std::int64_t rays_cast = 0;       // rays sent to Embree (primitives are not ray cast)
  std::int64_t hand_hits = 0;       // pixels whose nearest hit is the hand mesh
  std::int64_t primitive_hits = 0;  // pixels whose nearest hit is a primitive
};

class DepthRenderer {
 public:
  // triangles index vertices [0, num_vertices); vertex_labels gives the part label
  // of each vertex (one entry per vertex, or empty for an unlabelled mesh); a hit
  // pixel takes the label of its triangle's vertex with the largest barycentric
  // weight. threads >= 1 render threads (1: everything on the calling thread); the
  // output does not depend on it. An empty mesh (no triangles) is allowed: only
  // primitives are drawn. Throws std::invalid_argument on bad arguments and
  // std::runtime_error when Embree fails.
  DepthRenderer(const CameraIntrinsics& intrinsics, const std::vector<Eigen::Vector3i>& triangles,
                int num_vertices, const std::vector<std::uint8_t>& vertex_labels, int threads = 1);
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  // The mesh's vertex buffer, x y z per vertex (stride 3 floats), camera frame, mm;
  // it starts zeroed. Write the frame's vertices here, then call CommitVertices
  // before Render. Every call marks the vertices as written (uncommitted), so call
  // it each frame rather than keeping the pointer.
  float* MutableVertices();
  // Refits the BVH to the vertices written since the last commit (the first commit
  // builds it; later ones keep its tree and only update bounds, over 10x cheaper
  // than a rebuild). Throws std::runtime_error when Embree fails.
  void CommitVertices();

  // Replaces the primitives. Throws std::invalid_argument naming the first bad one
  // (non-finite or degenerate parameters, object_id kObjectNone).
  void SetPrimitives(std::vector<Primitive> primitives);

  // Renders every pixel; only rays that can hit the mesh's or a primitive's
  // projected bounds are traced or intersected, the rest are written as misses.
  // Only surfaces in front of the camera (z > 0) are seen; on equal depth the mesh
  // wins over primitives and earlier primitives over later ones. The requested
  // images are (re)allocated only when their size or type is wrong, so they reuse
  // the frame's buffers: clone an image to keep it past the next Render into the
  // same frame. Images not requested are released. Throws std::logic_error if the
  // mesh's vertices were never committed or were written (MutableVertices) since
  // the last commit, std::runtime_error when Embree fails.
  void Render(const RenderOutputs& outputs, RenderedFrame* frame);

  // Traces rays through arbitrary image points (pixel coordinates as in
  // CameraIntrinsics::Project, also beyond the image), with the nearest-hit rules of
  // Render: the sensor model's sub-pixel rays. A pixel centre's ray gives Render's
  // depth, object id and cosine (bar exact ties between mesh triangles) bitwise.
  // points_xy holds count x y pairs; give the rays of one pixel together, they are
  // traced in packets in that order. Reads the state of the last CommitVertices and
  // SetPrimitives; safe to call from several threads at once but not during those
  // calls. Throws std::logic_error like Render, and std::runtime_error when Embree
  // fails.
  void TraceRays(const float* points_xy, int count, RayHit* hits) const;

  const RenderStats& stats() const;
  const CameraIntrinsics& intrinsics() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_RENDER_H_
