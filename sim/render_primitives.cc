#include "sim/render_primitives.h"

#include <emmintrin.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace handloop::sim::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Pixels within this distance of a projected box or patch still count as inside: it
// absorbs the rounding of the float ray directions Embree traces (a few extra rays).
constexpr double kBoundsMarginPixels = 0.01;

// Boxes reaching closer than this to the camera plane project to the whole image.
constexpr double kMinProjectableDepth = 1e-6;

// The closed ray parameter range [enter, exit] inside a convex shape; empty when
// enter > exit.
struct Interval {
  double enter = kInfinity;
  double exit = -kInfinity;

  bool Empty() const { return enter > exit; }
};

constexpr Interval kEverything{-kInfinity, kInfinity};

Interval Intersection(const Interval& a, const Interval& b) {
  return {std::max(a.enter, b.enter), std::min(a.exit, b.exit)};
}

// Roots of a t^2 + 2 b t + c = 0 (a > 0) as an interval, in the cancellation-free
// form (Numerical Recipes 5.6).
Interval QuadraticRoots(double a, double b, double c) {
  const double discriminant = b * b - a * c;
  if (discriminant < 0.0) return {};
  const double q = -(b + std::copysign(std::sqrt(discriminant), b));
  if (q == 0.0) return {0.0, 0.0};  // b = c = 0: a double root at the origin
  const double t1 = q / a;
  const double t2 = c / q;
  return {std::min(t1, t2), std::max(t1, t2)};
}

// Ray from the origin against the ball |p - center|^2 <= radius^2, with
// center_offset = |center|^2 - radius^2.
Interval BallInterval(const Eigen::Vector3d& center, double center_offset,
                      const Eigen::Vector3d& direction) {
  return QuadraticRoots(direction.squaredNorm(), -direction.dot(center), center_offset);
}

// The visible point of a convex shape: its entry, or its exit when the camera is
// inside.
double FirstPositive(const Interval& interval) {
  if (interval.Empty()) return kInfinity;
  if (interval.enter > 0.0) return interval.enter;
  if (interval.exit > 0.0) return interval.exit;
  return kInfinity;
}

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

int Log2(int power_of_two) {
  int shift = 0;
  while ((1 << shift) < power_of_two) ++shift;
  if ((1 << shift) != power_of_two) throw std::invalid_argument("tile size must be a power of 2");
  return shift;
}

[[noreturn]] void ThrowBadPrimitive(int index, const std::string& problem) {
  std::ostringstream message;
  message << "render primitive " << index << ": " << problem;
  throw std::invalid_argument(message.str());
}

}  // namespace

PixelRect WholeImage(const CameraIntrinsics& intrinsics) {
  return {0, 0, intrinsics.width, intrinsics.height};
}

PixelRect Union(const PixelRect& a, const PixelRect& b) {
  if (a.Empty()) return b;
  if (b.Empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

PixelRect ProjectedBounds(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& lo,
                          const Eigen::Vector3d& hi) {
  // `!(lo <= hi)` also rejects NaN bounds.
  if (!(lo.x() <= hi.x() && lo.y() <= hi.y() && lo.z() <= hi.z())) return {};
  if (hi.z() <= 0.0) return {};  // hits need t = z > 0
  if (lo.z() < kMinProjectableDepth || !lo.allFinite() || !hi.allFinite()) {
    return WholeImage(intrinsics);
  }
  // A box in front of the camera projects into the hull of its projected corners.
  double u_min = kInfinity, u_max = -kInfinity, v_min = kInfinity, v_max = -kInfinity;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d point((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                                (corner & 4) ? hi.z() : lo.z());
    const Eigen::Vector2d pixel = intrinsics.Project(point);
    u_min = std::min(u_min, pixel.x());
    u_max = std::max(u_max, pixel.x());
    v_min = std::min(v_min, pixel.y());
    v_max = std::max(v_max, pixel.y());
  }
  // Pixel centres sit at integer coordinates; clamp in double before converting so
  // far off-screen boxes cannot overflow an int.
  const auto first = [](double coordinate, int size) {
    return static_cast<int>(
        std::clamp(std::ceil(coordinate - kBoundsMarginPixels), 0.0, static_cast<double>(size)));
  };
  const auto end = [](double coordinate, int size) {
    return static_cast<int>(std::clamp(std::floor(coordinate + kBoundsMarginPixels) + 1.0, 0.0,
                                       static_cast<double>(size)));
  };
  return {first(u_min, intrinsics.width), first(v_min, intrinsics.height),
          end(u_max, intrinsics.width), end(v_max, intrinsics.height)};
}

TileCoverage::TileCoverage(const CameraIntrinsics& intrinsics, int tile_width, int tile_height,
                           const std::vector<unsigned>& indices, int num_vertices)
    : intrinsics_(intrinsics),
      tile_width_shift_(Log2(tile_width)),
      tile_height_shift_(Log2(tile_height)),
      tiles_x_((intrinsics.width + tile_width - 1) / tile_width),
      tiles_y_((intrinsics.height + tile_height - 1) / tile_height),
      marked_(static_cast<size_t>(tiles_x_) * tiles_y_, 0),
      num_vertices_(num_vertices),
      projected_(4 * static_cast<size_t>(num_vertices)) {
  const int num_triangles = static_cast<int>(indices.size() / 3);
  // Triangles around each vertex (CSR).
  std::vector<int> first_around(num_vertices + 1, 0);
  for (unsigned vertex : indices) ++first_around[vertex + 1];
  for (int v = 0; v < num_vertices; ++v) first_around[v + 1] += first_around[v];
  std::vector<int> around(indices.size());
  std::vector<int> filled(first_around.begin(), first_around.end() - 1);
  for (size_t i = 0; i < indices.size(); ++i) {
    around[filled[indices[i]]++] = static_cast<int>(i / 3);
  }
  // Greedy breadth-first growth from the lowest unassigned triangle, through shared
  // vertices, up to kPatchTriangles: deterministic and topology-only.
  constexpr int kPatchTriangles = 16;
  std::vector<std::uint8_t> assigned(num_triangles, 0);
  std::vector<int> queue;
  std::vector<unsigned> patch;
  patch_starts_.push_back(0);
  for (int seed = 0; seed < num_triangles; ++seed) {
    if (assigned[seed]) continue;
    queue.assign(1, seed);
    patch.clear();
    int size = 0;
    for (size_t head = 0; head < queue.size() && size < kPatchTriangles; ++head) {
      const int triangle = queue[head];
      if (assigned[triangle]) continue;
      assigned[triangle] = 1;
      ++size;
      for (int corner = 0; corner < 3; ++corner) {
        const unsigned vertex = indices[3 * triangle + corner];
        patch.push_back(vertex);
        for (int k = first_around[vertex]; k < first_around[vertex + 1]; ++k) {
          if (!assigned[around[k]]) queue.push_back(around[k]);
        }
      }
    }
    std::sort(patch.begin(), patch.end());
    patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
    patch_vertices_.insert(patch_vertices_.end(), patch.begin(), patch.end());
    patch_starts_.push_back(static_cast<int>(patch_vertices_.size()));
  }
}

void TileCoverage::Clear() {
  std::fill(marked_.begin(), marked_.end(), 0);
  marked_x0_ = tiles_x_;
  marked_y0_ = tiles_y_;
  marked_x1_ = -1;
  marked_y1_ = -1;
  bounds_ = {};
}

void TileCoverage::MarkTiles(int tx0, int ty0, int tx1, int ty1) {
  for (int ty = ty0; ty <= ty1; ++ty) {
    std::uint8_t* row = &marked_[static_cast<size_t>(ty) * tiles_x_];
    std::fill(row + tx0, row + tx1 + 1, 1);
  }
  marked_x0_ = std::min(marked_x0_, tx0);
  marked_y0_ = std::min(marked_y0_, ty0);
  marked_x1_ = std::max(marked_x1_, tx1);
  marked_y1_ = std::max(marked_y1_, ty1);
  bounds_ = {marked_x0_ << tile_width_shift_, marked_y0_ << tile_height_shift_,
             std::min((marked_x1_ + 1) << tile_width_shift_, intrinsics_.width),
             std::min((marked_y1_ + 1) << tile_height_shift_, intrinsics_.height)};
}

void TileCoverage::MarkRect(const PixelRect& rect) {
  Clear();
  if (!rect.Empty()) {
    MarkTiles(rect.x0 >> tile_width_shift_, rect.y0 >> tile_height_shift_,
              (rect.x1 - 1) >> tile_width_shift_, (rect.y1 - 1) >> tile_height_shift_);
  }
}

bool TileCoverage::MarkMesh(const float* vertices) {
  Clear();
  const float fx = static_cast<float>(intrinsics_.fx), fy = static_cast<float>(intrinsics_.fy);
  const float cx = static_cast<float>(intrinsics_.cx), cy = static_cast<float>(intrinsics_.cy);
  const float margin = static_cast<float>(kBoundsMarginPixels);
  // Unreferenced vertices near the camera make this fail needlessly; acceptable.
  bool projectable = true;
  float* out = projected_.data();
  for (int i = 0; i < num_vertices_; ++i, out += 4) {
    const float* p = vertices + 3 * static_cast<size_t>(i);
    projectable &= !(p[2] < static_cast<float>(kMinProjectableDepth));  // NaN z passes
    const float inverse_z = 1.f / p[2];
    const float u = fx * p[0] * inverse_z + cx;
    const float v = fy * p[1] * inverse_z + cy;
    out[0] = u - margin;
    out[1] = v - margin;
    out[2] = -(u + margin);
    out[3] = -(v + margin);
  }
  if (!projectable) return false;

  const float width = static_cast<float>(intrinsics_.width);
  const float height = static_cast<float>(intrinsics_.height);
  // Clamp to just outside the image so the int conversions stay in range.
  const __m128 clamp_low = _mm_setr_ps(-1.f, -1.f, -width, -height);
  const __m128 clamp_high = _mm_setr_ps(width, height, 1.f, 1.f);
  const __m128 start = _mm_set1_ps(std::numeric_limits<float>::infinity());
  alignas(16) std::int32_t ceiling[4];
  for (size_t patch = 0; patch + 1 < patch_starts_.size(); ++patch) {
    // _mm_min_ps keeps its second operand when the first is NaN: a NaN vertex is
    // ignored, which is safe because Embree never hits its triangles either.
    __m128 box = start;
    for (int k = patch_starts_[patch]; k < patch_starts_[patch + 1]; ++k) {
      box = _mm_min_ps(_mm_loadu_ps(&projected_[4 * static_cast<size_t>(patch_vertices_[k])]), box);
    }
    box = _mm_min_ps(_mm_max_ps(box, clamp_low), clamp_high);
    // ceil of all four lanes; px1 = floor(u_max + margin) = -ceil(-(u_max + margin)).
    const __m128i truncated = _mm_cvttps_epi32(box);
    const __m128 below = _mm_cmplt_ps(_mm_cvtepi32_ps(truncated), box);
    _mm_store_si128(reinterpret_cast<__m128i*>(ceiling),
                    _mm_sub_epi32(truncated, _mm_castps_si128(below)));
    const int px0 = std::max(ceiling[0], 0), py0 = std::max(ceiling[1], 0);
    const int px1 = std::min(-ceiling[2], intrinsics_.width - 1);
    const int py1 = std::min(-ceiling[3], intrinsics_.height - 1);
    if (px0 > px1 || py0 > py1) continue;  // no pixel centre inside, or off the image
    MarkTiles(px0 >> tile_width_shift_, py0 >> tile_height_shift_, px1 >> tile_width_shift_,
              py1 >> tile_height_shift_);
  }
  return true;
}

void ValidatePrimitive(const Primitive& primitive, int index) {
  if (primitive.object_id == kObjectNone) {
    ThrowBadPrimitive(index, "object_id 0 is reserved for 'no hit'");
  }
  if (!AllFinite(primitive.center)) ThrowBadPrimitive(index, "center is not finite");
  switch (primitive.type) {
    case Primitive::Type::kPlane:
      if (!AllFinite(primitive.normal) || primitive.normal.norm() < 1e-12) {
        ThrowBadPrimitive(index, "plane normal must be finite and non-zero");
      }
      return;
    case Primitive::Type::kSphere:
      if (!(primitive.radius > 0.0) || !std::isfinite(primitive.radius)) {
        ThrowBadPrimitive(index, "sphere radius must be finite and > 0");
      }
      return;
    case Primitive::Type::kBox: {
      if (!AllFinite(primitive.half_extents) || !(primitive.half_extents.minCoeff() > 0.0)) {
        ThrowBadPrimitive(index, "box half extents must be finite and > 0");
      }
      const Eigen::Matrix3d& rotation = primitive.rotation;
      if (!rotation.allFinite() ||
          !(rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
        ThrowBadPrimitive(index, "box rotation must be orthonormal");
      }
      return;
    }
    case Primitive::Type::kCapsule:
      if (!AllFinite(primitive.end)) ThrowBadPrimitive(index, "capsule end is not finite");
      if (!(primitive.radius > 0.0) || !std::isfinite(primitive.radius)) {
        ThrowBadPrimitive(index, "capsule radius must be finite and > 0");
      }
      return;
  }
  ThrowBadPrimitive(index, "unknown type");
}

PreparedPrimitive::PreparedPrimitive(const Primitive& primitive) : primitive_(primitive) {
  switch (primitive_.type) {
    case Primitive::Type::kPlane:
      primitive_.normal.normalize();
      offset_ = primitive_.normal.dot(primitive_.center);
      break;
    case Primitive::Type::kSphere:
      offset_ = primitive_.center.squaredNorm() - primitive_.radius * primitive_.radius;
      break;
    case Primitive::Type::kBox:
      box_origin_ = -(primitive_.rotation.transpose() * primitive_.center);
      break;
    case Primitive::Type::kCapsule: {
      const Eigen::Vector3d segment = primitive_.end - primitive_.center;
      length_ = segment.norm();
      if (length_ > 0.0) axis_ = segment / length_;
      break;
    }
  }
}

double PreparedPrimitive::Intersect(const Eigen::Vector3d& direction) const {
  switch (primitive_.type) {
    case Primitive::Type::kPlane: {
      // Both sides are opaque, so only a ray parallel to the plane misses.
      const double denominator = primitive_.normal.dot(direction);
      if (denominator == 0.0) return kInfinity;
      const double t = offset_ / denominator;
      return t > 0.0 ? t : kInfinity;
    }
    case Primitive::Type::kSphere:
      return FirstPositive(BallInterval(primitive_.center, offset_, direction));
    case Primitive::Type::kBox:
      return IntersectBox(direction);
    case Primitive::Type::kCapsule:
      return IntersectCapsule(direction);
  }
  return kInfinity;
}

void PreparedPrimitive::IntersectSpan(const double* ray_x, double ray_y, int count, int id,
                                      double* nearest, int* which) const {
  if (primitive_.type == Primitive::Type::kPlane) {
    // Intersect's plane case with the row's constant part hoisted out of the loop.
    const Eigen::Vector3d& n = primitive_.normal;
    const double row_part = n.y() * ray_y + n.z();
    for (int i = 0; i < count; ++i) {
      const double denominator = n.x() * ray_x[i] + row_part;
      const double t = offset_ / denominator;
      if (denominator != 0.0 && t > 0.0 && t < nearest[i]) {
        nearest[i] = t;
        which[i] = id;
      }
    }
    return;
  }
  for (int i = 0; i < count; ++i) {
    const double t = Intersect(Eigen::Vector3d(ray_x[i], ray_y, 1.0));
    if (t < nearest[i]) {
      nearest[i] = t;
      which[i] = id;
    }
  }
}

double PreparedPrimitive::IntersectBox(const Eigen::Vector3d& direction) const {
  // Slabs in box coordinates, where the box is [-h, h]^3.
  const Eigen::Vector3d local_direction = primitive_.rotation.transpose() * direction;
  Interval inside = kEverything;
  for (int axis = 0; axis < 3; ++axis) {
    const double half = primitive_.half_extents[axis];
    const double origin = box_origin_[axis];
    const double d = local_direction[axis];
    if (d == 0.0) {
      // Parallel to this slab: inside it everywhere or nowhere (avoids 0 * inf).
      if (std::abs(origin) > half) return kInfinity;
      continue;
    }
    const double t_a = (-half - origin) / d;
    const double t_b = (half - origin) / d;
    inside = Intersection(inside, {std::min(t_a, t_b), std::max(t_a, t_b)});
  }
  return FirstPositive(inside);
}

double PreparedPrimitive::IntersectCapsule(const Eigen::Vector3d& direction) const {
  const double radius = primitive_.radius;
  const double end_offset = primitive_.center.squaredNorm() - radius * radius;
  const Interval start_ball = BallInterval(primitive_.center, end_offset, direction);
  if (length_ == 0.0) return FirstPositive(start_ball);
  const Interval end_ball =
      BallInterval(primitive_.end, primitive_.end.squaredNorm() - radius * radius, direction);

  // The body: the infinite cylinder around the axis cut by the slab between the end
  // caps. Its flat caps lie inside the balls, so the union is the capsule.
  const Eigen::Vector3d origin = -primitive_.center;  // camera centre relative to `center`
  const double direction_along = direction.dot(axis_);
  const double origin_along = origin.dot(axis_);
  const Eigen::Vector3d direction_across = direction - direction_along * axis_;
  const Eigen::Vector3d origin_across = origin - origin_along * axis_;
  const double a = direction_across.squaredNorm();
  const double c = origin_across.squaredNorm() - radius * radius;
  Interval body = kEverything;
  if (a > 0.0) {
    body = QuadraticRoots(a, direction_across.dot(origin_across), c);
  } else if (c > 0.0) {
    body = {};  // parallel to the axis, outside the cylinder
  }
  if (direction_along != 0.0) {
    const double t_a = -origin_along / direction_along;
    const double t_b = (length_ - origin_along) / direction_along;
    body = Intersection(body, {std::min(t_a, t_b), std::max(t_a, t_b)});
  } else if (origin_along < 0.0 || origin_along > length_) {
    body = {};
  }

  // The capsule is convex, so its ray interval is the hull of the parts' intervals.
  Interval capsule;
  for (const Interval& part : {start_ball, end_ball, body}) {
    if (part.Empty()) continue;
    capsule.enter = std::min(capsule.enter, part.enter);
    capsule.exit = std::max(capsule.exit, part.exit);
  }
  return FirstPositive(capsule);
}

Eigen::Vector3d PreparedPrimitive::Normal(const Eigen::Vector3d& point,
                                          const Eigen::Vector3d& direction) const {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  switch (primitive_.type) {
    case Primitive::Type::kPlane:
      normal = primitive_.normal;
      break;
    case Primitive::Type::kSphere:
      normal = (point - primitive_.center).normalized();
      break;
    case Primitive::Type::kBox: {
      // The face is the axis along which the point lies furthest out, relatively.
      const Eigen::Vector3d local = primitive_.rotation.transpose() * (point - primitive_.center);
      int face_axis = 0;
      double furthest = -1.0;
      for (int axis = 0; axis < 3; ++axis) {
        const double out = std::abs(local[axis]) / primitive_.half_extents[axis];
        if (out > furthest) {
          furthest = out;
          face_axis = axis;
        }
      }
      normal = primitive_.rotation.col(face_axis) * (local[face_axis] < 0.0 ? -1.0 : 1.0);
      break;
    }
    case Primitive::Type::kCapsule: {
      const double along = std::clamp((point - primitive_.center).dot(axis_), 0.0, length_);
      normal = (point - (primitive_.center + along * axis_)).normalized();
      break;
    }
  }
  return normal.dot(direction) > 0.0 ? Eigen::Vector3d(-normal) : normal;
}

PixelRect PreparedPrimitive::Bounds(const CameraIntrinsics& intrinsics) const {
  const Eigen::Vector3d radius = Eigen::Vector3d::Constant(primitive_.radius);
  switch (primitive_.type) {
    case Primitive::Type::kPlane:
      return WholeImage(intrinsics);
    case Primitive::Type::kSphere:
      return ProjectedBounds(intrinsics, primitive_.center - radius, primitive_.center + radius);
    case Primitive::Type::kBox: {
      const Eigen::Vector3d extent = primitive_.rotation.cwiseAbs() * primitive_.half_extents;
      return ProjectedBounds(intrinsics, primitive_.center - extent, primitive_.center + extent);
    }
    case Primitive::Type::kCapsule:
      return ProjectedBounds(intrinsics, primitive_.center.cwiseMin(primitive_.end) - radius,
                             primitive_.center.cwiseMax(primitive_.end) + radius);
  }
  return WholeImage(intrinsics);
}

ScopedFlushDenormals::ScopedFlushDenormals() : saved_csr_(_mm_getcsr()) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

ScopedFlushDenormals::~ScopedFlushDenormals() { _mm_setcsr(saved_csr_); }

RenderThreadPool::RenderThreadPool(int size, std::function<void(int)> job) : job_(std::move(job)) {
  try {
    for (int worker = 1; worker < size; ++worker) {
      threads_.emplace_back([this, worker] { WorkerLoop(worker); });
    }
  } catch (...) {
    Stop();
    throw;
  }
}

RenderThreadPool::~RenderThreadPool() { Stop(); }

void RenderThreadPool::Run() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++generation_;
    running_ = static_cast<int>(threads_.size());
    worker_error_ = nullptr;
  }
  start_.notify_all();
  std::exception_ptr caller_error;
  try {
    job_(0);
  } catch (...) {
    caller_error = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return running_ == 0; });
  if (caller_error) std::rethrow_exception(caller_error);
  if (worker_error_) std::rethrow_exception(worker_error_);
}

void RenderThreadPool::WorkerLoop(int worker) {
  const ScopedFlushDenormals flush_denormals;  // our own thread: for its lifetime
  std::uint64_t seen_generation = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen_generation; });
      if (stopping_) return;
      seen_generation = generation_;
    }
    std::exception_ptr error;
    try {
      job_(worker);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (error && !worker_error_) worker_error_ = error;
    if (--running_ == 0) done_.notify_one();
  }
}

void RenderThreadPool::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& thread : threads_) thread.join();
  threads_.clear();
}

}  // namespace handloop::sim::internal
