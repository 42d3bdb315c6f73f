#include "sim/render.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "sim/render_primitives.h"

namespace handloop::sim {
namespace {

using internal::PixelRect;
using internal::PreparedPrimitive;

// One rtcIntersect8 packet traces a kTileWidth x kTileHeight block of pixels.
constexpr int kTileWidth = 8;
constexpr int kTileHeight = 1;
static_assert(kTileWidth * kTileHeight == 8, "a packet holds 8 rays");

// Embree's own thread count is fixed so that BVH builds and refits are the same
// whatever the render thread count.
constexpr char kDeviceConfig[] = "threads=1,set_affinity=0";

constexpr unsigned kMeshGeometryId = 0;
constexpr float kNoHit = std::numeric_limits<float>::infinity();

// Embree traverses much slower on denormals; every tracing thread flushes them.
void FlushDenormals() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

// Flushes denormals on the calling thread for one scope, then restores its mode.
class ScopedFlushDenormals {
 public:
  ScopedFlushDenormals() : saved_csr_(_mm_getcsr()) { FlushDenormals(); }
  ~ScopedFlushDenormals() { _mm_setcsr(saved_csr_); }
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

 private:
  unsigned saved_csr_;
};

const char* EmbreeErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "unrecognised error";
}

// Collects Embree's errors. Its callback must not throw through the C API, so the
// first error is kept and thrown after the call that raised it.
class EmbreeErrors {
 public:
  static void Callback(void* user, RTCError code, const char* message) {
    auto* self = static_cast<EmbreeErrors*>(user);
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (!self->first_.empty()) return;
    self->first_ = std::string(EmbreeErrorName(code)) + (message ? std::string(": ") + message : "");
  }

  void ThrowIfAny(const char* during) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (first_.empty()) return;
    const std::string message = "Embree failed while " + std::string(during) + ": " + first_;
    first_.clear();
    throw std::runtime_error(message);
  }

 private:
  std::mutex mutex_;
  std::string first_;
};

struct DeviceDeleter {
  void operator()(RTCDeviceTy* device) const { rtcReleaseDevice(device); }
};
struct SceneDeleter {
  void operator()(RTCSceneTy* scene) const { rtcReleaseScene(scene); }
};
struct GeometryDeleter {
  void operator()(RTCGeometryTy* geometry) const { rtcReleaseGeometry(geometry); }
};

// Persistent render threads. Run() calls job(k) for every k in [0, size), job(0) on
// the calling thread, and returns when all have finished; a job's exception is
// rethrown by Run().
class RenderThreadPool {
 public:
  RenderThreadPool(int size, std::function<void(int)> job) : job_(std::move(job)) {
    try {
      for (int worker = 1; worker < size; ++worker) {
        threads_.emplace_back([this, worker] { WorkerLoop(worker); });
      }
    } catch (...) {
      Stop();
      throw;
    }
  }
  ~RenderThreadPool() { Stop(); }
  RenderThreadPool(const RenderThreadPool&) = delete;
  RenderThreadPool& operator=(const RenderThreadPool&) = delete;

  void Run() {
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

 private:
  void WorkerLoop(int worker) {
    FlushDenormals();  // our own thread: set once for its lifetime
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

  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    start_.notify_all();
    for (std::thread& thread : threads_) thread.join();
    threads_.clear();
  }

  std::function<void(int)> job_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;
  int running_ = 0;
  bool stopping_ = false;
  std::exception_ptr worker_error_;
};

// Embree's answer for one pixel of the mesh's bounds.
struct MeshHit {
  float t = kNoHit;  // z depth
  unsigned triangle = 0;
  float u = 0.f;  // barycentric weights of vertices 1 and 2
  float v = 0.f;
  float normal[3] = {0.f, 0.f, 0.f};  // unnormalized geometric normal
};

// Row pointers of the requested images; null when not requested.
struct RowTargets {
  float* depth_mm = nullptr;
  std::uint16_t* depth_16u = nullptr;
  std::uint8_t* labels = nullptr;
  std::uint8_t* object_ids = nullptr;
  float* normals = nullptr;  // x y z per pixel
  float* incidence = nullptr;
};

template <typename T>
void ClearSpan(T* row, int x0, int x1) {
  if (row != nullptr && x1 > x0) std::memset(row + x0, 0, sizeof(T) * (x1 - x0));
}

void ClearSpan(const RowTargets& row, int x0, int x1) {
  ClearSpan(row.depth_mm, x0, x1);
  ClearSpan(row.depth_16u, x0, x1);
  ClearSpan(row.labels, x0, x1);
  ClearSpan(row.object_ids, x0, x1);
  ClearSpan(row.normals, 3 * x0, 3 * x1);
  ClearSpan(row.incidence, x0, x1);
}

// Allocates `image` unless it already has the size and type; releases it when not
// wanted. Returns it when wanted, else null.
cv::Mat* Target(bool wanted, int rows, int cols, int type, cv::Mat* image) {
  if (!wanted) {
    image->release();
    return nullptr;
  }
  image->create(rows, cols, type);
  return image;
}

}  // namespace

class DepthRenderer::Impl {
 public:
  Impl(const CameraIntrinsics& intrinsics, const std::vector<Eigen::Vector3i>& triangles,
       int num_vertices, const std::vector<std::uint8_t>& vertex_labels, int threads);

  float* MutableVertices() {
    vertices_written_ = true;
    return vertices_.data();
  }
  void CommitVertices();
  void SetPrimitives(std::vector<Primitive> primitives);
  void Render(const RenderOutputs& outputs, RenderedFrame* frame);

  const RenderStats& stats() const { return stats_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  // Scratch and counters of one render thread, reused across frames.
  struct WorkerState {
    std::vector<MeshHit> mesh_hits;  // kTileHeight rows of the image width
    std::vector<int> row_primitives;
    RenderStats stats;
  };

  RowTargets RowsAt(int y) const;
  void RenderRows(int worker);
  void TraceMeshTiles(int y0, int y_end, WorkerState* state) const;
  void ResolveRow(int y, const MeshHit* mesh_hits, WorkerState* state) const;
  void WritePixel(const RowTargets& row, int x, const Eigen::Vector3d& direction, double t,
                  int hit_primitive, const MeshHit* mesh_hit, RenderStats* stats) const;

  static constexpr int kHitMesh = -1;
  static constexpr int kHitNothing = -2;

  const CameraIntrinsics intrinsics_;
  const int num_threads_;
  // Ray directions per column and row, as in CameraIntrinsics::RayDirection; the
  // float copies are what Embree traces.
  std::vector<double> ray_x_, ray_y_;
  std::vector<float> ray_x_float_, ray_y_float_;

  EmbreeErrors errors_;  // outlives the device, which reports into it
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device_;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene_;
  std::unique_ptr<RTCGeometryTy, GeometryDeleter> mesh_;  // null for an empty mesh
  // x y z per vertex plus one float: Embree loads vertices 16 bytes at a time.
  std::vector<float> vertices_;
  std::vector<std::uint8_t> corner_labels_;  // 3 per triangle
  bool vertices_written_ = false;
  bool committed_ = false;
  PixelRect mesh_bounds_;

  std::vector<PreparedPrimitive> primitives_;
  std::vector<PixelRect> primitive_bounds_;

  // Per frame, set before the render threads start and read-only while they run.
  PixelRect frame_bounds_;  // union of the mesh's and the visible primitives' bounds
  std::vector<int> frame_primitives_;  // primitives with non-empty bounds
  cv::Mat* targets_[6] = {};  // depth_mm, depth_16u, labels, object_ids, normals, incidence

  std::vector<WorkerState> workers_;
  RenderStats stats_;
  std::unique_ptr<RenderThreadPool> pool_;  // only for threads > 1; stopped first
};

DepthRenderer::Impl::Impl(const CameraIntrinsics& intrinsics,
                          const std::vector<Eigen::Vector3i>& triangles, int num_vertices,
                          const std::vector<std::uint8_t>& vertex_labels, int threads)
    : intrinsics_(intrinsics), num_threads_(threads) {
  if (intrinsics.width <= 0 || intrinsics.height <= 0 || !(intrinsics.fx > 0.0) ||
      !(intrinsics.fy > 0.0) || !std::isfinite(intrinsics.fx) || !std::isfinite(intrinsics.fy) ||
      !std::isfinite(intrinsics.cx) || !std::isfinite(intrinsics.cy)) {
    throw std::invalid_argument("DepthRenderer: intrinsics need width, height, fx, fy > 0");
  }
  if (threads < 1) throw std::invalid_argument("DepthRenderer: threads must be >= 1");
  if (num_vertices < 0) throw std::invalid_argument("DepthRenderer: num_vertices < 0");
  if (!vertex_labels.empty() && static_cast<int>(vertex_labels.size()) != num_vertices) {
    throw std::invalid_argument("DepthRenderer: vertex_labels has " +
                                std::to_string(vertex_labels.size()) + " entries for " +
                                std::to_string(num_vertices) + " vertices");
  }
  corner_labels_.assign(3 * triangles.size(), 0);
  for (size_t i = 0; i < triangles.size(); ++i) {
    for (int corner = 0; corner < 3; ++corner) {
      const int vertex = triangles[i][corner];
      if (vertex < 0 || vertex >= num_vertices) {
        throw std::invalid_argument("DepthRenderer: triangle " + std::to_string(i) +
                                    " indexes vertex " + std::to_string(vertex) + " of " +
                                    std::to_string(num_vertices));
      }
      if (!vertex_labels.empty()) corner_labels_[3 * i + corner] = vertex_labels[vertex];
    }
  }
  vertices_.assign(3 * static_cast<size_t>(num_vertices) + 1, 0.f);

  for (int x = 0; x < intrinsics.width; ++x) {
    ray_x_.push_back((x - intrinsics.cx) / intrinsics.fx);
    ray_x_float_.push_back(static_cast<float>(ray_x_.back()));
  }
  for (int y = 0; y < intrinsics.height; ++y) {
    ray_y_.push_back((y - intrinsics.cy) / intrinsics.fy);
    ray_y_float_.push_back(static_cast<float>(ray_y_.back()));
  }

  device_.reset(rtcNewDevice(kDeviceConfig));
  if (!device_) {
    throw std::runtime_error(std::string("DepthRenderer: cannot create the Embree device: ") +
                             EmbreeErrorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device_.get(), &EmbreeErrors::Callback, &errors_);
  scene_.reset(rtcNewScene(device_.get()));
  errors_.ThrowIfAny("creating the scene");
  // A deforming mesh: refit the BVH every frame instead of rebuilding it.
  rtcSetSceneFlags(scene_.get(), RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(scene_.get(), RTC_BUILD_QUALITY_LOW);
  if (!triangles.empty()) {
    mesh_.reset(rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
    errors_.ThrowIfAny("creating the mesh");
    rtcSetGeometryBuildQuality(mesh_.get(), RTC_BUILD_QUALITY_REFIT);
    rtcSetSharedGeometryBuffer(mesh_.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               vertices_.data(), 0, 3 * sizeof(float), num_vertices);
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        mesh_.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
        triangles.size()));
    errors_.ThrowIfAny("allocating the mesh's index buffer");
    for (size_t i = 0; i < triangles.size(); ++i) {
      for (int corner = 0; corner < 3; ++corner) {
        indices[3 * i + corner] = static_cast<unsigned>(triangles[i][corner]);
      }
    }
    rtcAttachGeometryByID(scene_.get(), mesh_.get(), kMeshGeometryId);
    errors_.ThrowIfAny("attaching the mesh");
  }

  workers_.resize(threads);
  for (WorkerState& worker : workers_) {
    worker.mesh_hits.resize(static_cast<size_t>(kTileHeight) * intrinsics.width);
  }
  if (threads > 1) {
    pool_ = std::make_unique<RenderThreadPool>(threads, [this](int worker) { RenderRows(worker); });
  }
}

void DepthRenderer::Impl::CommitVertices() {
  if (mesh_) {
    ScopedFlushDenormals flush_denormals;
    rtcUpdateGeometryBuffer(mesh_.get(), RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(mesh_.get());
    rtcCommitScene(scene_.get());  // a refit after the first build
    errors_.ThrowIfAny("committing the mesh vertices");
    RTCBounds bounds;
    rtcGetSceneBounds(scene_.get(), &bounds);
    mesh_bounds_ = internal::ProjectedBounds(intrinsics_,
                                             {bounds.lower_x, bounds.lower_y, bounds.lower_z},
                                             {bounds.upper_x, bounds.upper_y, bounds.upper_z});
  }
  committed_ = true;
  vertices_written_ = false;
}

void DepthRenderer::Impl::SetPrimitives(std::vector<Primitive> primitives) {
  for (size_t i = 0; i < primitives.size(); ++i) {
    internal::ValidatePrimitive(primitives[i], static_cast<int>(i));
  }
  primitives_.clear();
  primitive_bounds_.clear();
  for (const Primitive& primitive : primitives) {
    primitives_.emplace_back(primitive);
    primitive_bounds_.push_back(primitives_.back().Bounds(intrinsics_));
  }
  frame_primitives_.reserve(primitives_.size());
  for (WorkerState& worker : workers_) worker.row_primitives.reserve(primitives_.size());
}

void DepthRenderer::Impl::Render(const RenderOutputs& outputs, RenderedFrame* frame) {
  if (frame == nullptr) throw std::invalid_argument("DepthRenderer::Render: frame is null");
  if (mesh_ && !committed_) {
    throw std::logic_error(
        "DepthRenderer::Render: the mesh vertices were never committed; call CommitVertices "
        "after writing MutableVertices()");
  }
  if (vertices_written_) {
    throw std::logic_error(
        "DepthRenderer::Render: vertices were written (MutableVertices) but not committed; "
        "call CommitVertices first");
  }
  ScopedFlushDenormals flush_denormals;
  const int rows = intrinsics_.height, cols = intrinsics_.width;
  targets_[0] = Target(outputs.depth, rows, cols, CV_32F, &frame->depth_mm);
  targets_[1] = Target(outputs.depth, rows, cols, CV_16U, &frame->depth_16u);
  targets_[2] = Target(outputs.labels, rows, cols, CV_8U, &frame->labels);
  targets_[3] = Target(outputs.object_ids, rows, cols, CV_8U, &frame->object_ids);
  targets_[4] = Target(outputs.normals, rows, cols, CV_32FC3, &frame->normals);
  targets_[5] = Target(outputs.normals, rows, cols, CV_32F, &frame->incidence);

  frame_bounds_ = mesh_ ? mesh_bounds_ : PixelRect{};
  frame_primitives_.clear();
  for (size_t i = 0; i < primitives_.size(); ++i) {
    if (primitive_bounds_[i].Empty()) continue;
    frame_primitives_.push_back(static_cast<int>(i));
    frame_bounds_ = internal::Union(frame_bounds_, primitive_bounds_[i]);
  }

  if (pool_) {
    pool_->Run();
  } else {
    RenderRows(0);
  }
  errors_.ThrowIfAny("tracing rays");

  // Integer sums in worker order: deterministic.
  stats_ = RenderStats{};
  for (const WorkerState& worker : workers_) {
    stats_.rays_cast += worker.stats.rays_cast;
    stats_.hand_hits += worker.stats.hand_hits;
    stats_.primitive_hits += worker.stats.primitive_hits;
  }
}

RowTargets DepthRenderer::Impl::RowsAt(int y) const {
  RowTargets row;
  if (targets_[0]) row.depth_mm = targets_[0]->ptr<float>(y);
  if (targets_[1]) row.depth_16u = targets_[1]->ptr<std::uint16_t>(y);
  if (targets_[2]) row.labels = targets_[2]->ptr<std::uint8_t>(y);
  if (targets_[3]) row.object_ids = targets_[3]->ptr<std::uint8_t>(y);
  if (targets_[4]) row.normals = targets_[4]->ptr<float>(y);
  if (targets_[5]) row.incidence = targets_[5]->ptr<float>(y);
  return row;
}

void DepthRenderer::Impl::RenderRows(int worker) {
  // Fixed interleaved row groups: balanced, and independent of timing.
  WorkerState& state = workers_[worker];
  state.stats = RenderStats{};
  const int num_groups = (intrinsics_.height + kTileHeight - 1) / kTileHeight;
  for (int group = worker; group < num_groups; group += num_threads_) {
    const int y0 = group * kTileHeight;
    const int y_end = std::min(y0 + kTileHeight, intrinsics_.height);
    const bool traces_mesh = mesh_ && !mesh_bounds_.Empty() && y0 < mesh_bounds_.y1 &&
                             y_end > mesh_bounds_.y0;
    if (traces_mesh) TraceMeshTiles(y0, y_end, &state);
    for (int y = y0; y < y_end; ++y) {
      const bool row_has_mesh = traces_mesh && mesh_bounds_.ContainsRow(y);
      ResolveRow(y, row_has_mesh ? &state.mesh_hits[(y - y0) * intrinsics_.width] : nullptr,
                 &state);
    }
  }
}

void DepthRenderer::Impl::TraceMeshTiles(int y0, int y_end, WorkerState* state) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const PixelRect& bounds = mesh_bounds_;
  for (int x0 = bounds.x0; x0 < bounds.x1; x0 += kTileWidth) {
    alignas(32) RTCRayHit8 packet;
    alignas(32) int valid[8];
    for (int lane = 0; lane < 8; ++lane) {
      const int x = x0 + lane % kTileWidth;
      const int y = y0 + lane / kTileWidth;
      const bool inside = x < bounds.x1 && y < y_end && bounds.ContainsRow(y);
      valid[lane] = inside ? -1 : 0;
      packet.ray.org_x[lane] = 0.f;
      packet.ray.org_y[lane] = 0.f;
      packet.ray.org_z[lane] = 0.f;
      packet.ray.dir_x[lane] = inside ? ray_x_float_[x] : 0.f;
      packet.ray.dir_y[lane] = inside ? ray_y_float_[y] : 0.f;
      packet.ray.dir_z[lane] = 1.f;
      packet.ray.tnear[lane] = 0.f;
      packet.ray.tfar[lane] = kNoHit;
      packet.ray.time[lane] = 0.f;
      packet.ray.mask[lane] = 0xFFFFFFFFu;  // Debian's Embree has ray masks enabled
      packet.ray.id[lane] = lane;
      packet.ray.flags[lane] = 0;
      packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.primID[lane] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
      state->stats.rays_cast += inside ? 1 : 0;
    }
    rtcIntersect8(valid, scene_.get(), &context, &packet);
    for (int lane = 0; lane < 8; ++lane) {
      if (valid[lane] == 0) continue;
      const int x = x0 + lane % kTileWidth;
      const int y = y0 + lane / kTileWidth;
      MeshHit& hit = state->mesh_hits[(y - y0) * intrinsics_.width + x];
      if (packet.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) {
        hit.t = kNoHit;
        continue;
      }
      hit.t = packet.ray.tfar[lane];
      hit.triangle = packet.hit.primID[lane];
      hit.u = packet.hit.u[lane];
      hit.v = packet.hit.v[lane];
      hit.normal[0] = packet.hit.Ng_x[lane];
      hit.normal[1] = packet.hit.Ng_y[lane];
      hit.normal[2] = packet.hit.Ng_z[lane];
    }
  }
}

void DepthRenderer::Impl::ResolveRow(int y, const MeshHit* mesh_hits, WorkerState* state) const {
  const RowTargets row = RowsAt(y);
  const int width = intrinsics_.width;
  if (!frame_bounds_.ContainsRow(y)) {
    ClearSpan(row, 0, width);
    return;
  }
  ClearSpan(row, 0, frame_bounds_.x0);
  ClearSpan(row, frame_bounds_.x1, width);
  std::vector<int>& row_primitives = state->row_primitives;  // capacity reserved
  row_primitives.clear();
  for (int index : frame_primitives_) {
    if (primitive_bounds_[index].ContainsRow(y)) row_primitives.push_back(index);
  }
  if (mesh_hits == nullptr && row_primitives.empty()) {
    ClearSpan(row, frame_bounds_.x0, frame_bounds_.x1);
    return;
  }
  for (int x = frame_bounds_.x0; x < frame_bounds_.x1; ++x) {
    const Eigen::Vector3d direction(ray_x_[x], ray_y_[y], 1.0);
    const MeshHit* mesh_hit = nullptr;
    double nearest = std::numeric_limits<double>::infinity();
    int hit = kHitNothing;
    if (mesh_hits != nullptr && x >= mesh_bounds_.x0 && x < mesh_bounds_.x1 &&
        mesh_hits[x].t != kNoHit) {
      mesh_hit = &mesh_hits[x];
      nearest = mesh_hit->t;
      hit = kHitMesh;
    }
    for (int index : row_primitives) {
      const PixelRect& bounds = primitive_bounds_[index];
      if (x < bounds.x0 || x >= bounds.x1) continue;
      const double t = primitives_[index].Intersect(direction);
      if (t < nearest) {  // strict: ties keep the mesh or the earlier primitive
        nearest = t;
        hit = index;
      }
    }
    WritePixel(row, x, direction, nearest, hit, mesh_hit, &state->stats);
  }
}

void DepthRenderer::Impl::WritePixel(const RowTargets& row, int x,
                                     const Eigen::Vector3d& direction, double t,
                                     int hit_primitive, const MeshHit* mesh_hit,
                                     RenderStats* stats) const {
  if (hit_primitive == kHitNothing) {
    ClearSpan(row, x, x + 1);
    return;
  }
  const bool on_mesh = hit_primitive == kHitMesh;
  ++(on_mesh ? stats->hand_hits : stats->primitive_hits);
  const float z = static_cast<float>(t);
  if (row.depth_mm) row.depth_mm[x] = z;
  if (row.depth_16u) {
    // Round half up; depths beyond the format read as "no measurement".
    row.depth_16u[x] =
        z < 65535.f ? static_cast<std::uint16_t>(std::floor(static_cast<double>(z) + 0.5)) : 0;
  }
  if (row.labels) {
    std::uint8_t label = 0;
    if (on_mesh) {
      // The corner with the largest barycentric weight; ties go to the lower corner.
      const float weights[3] = {1.f - mesh_hit->u - mesh_hit->v, mesh_hit->u, mesh_hit->v};
      int corner = 0;
      if (weights[1] > weights[corner]) corner = 1;
      if (weights[2] > weights[corner]) corner = 2;
      label = corner_labels_[3 * static_cast<size_t>(mesh_hit->triangle) + corner];
    }
    row.labels[x] = label;
  }
  if (row.object_ids) {
    row.object_ids[x] = on_mesh ? std::uint8_t{kObjectHand} : primitives_[hit_primitive].object_id();
  }
  if (row.normals) {
    Eigen::Vector3d normal;
    if (on_mesh) {
      normal = Eigen::Vector3d(mesh_hit->normal[0], mesh_hit->normal[1], mesh_hit->normal[2])
                   .normalized();
      if (normal.dot(direction) > 0.0) normal = -normal;
    } else {
      normal = primitives_[hit_primitive].Normal(t * direction, direction);
    }
    for (int axis = 0; axis < 3; ++axis) {
      row.normals[3 * x + axis] = static_cast<float>(normal[axis]);
    }
    const double cosine = std::min(1.0, -normal.dot(direction) / direction.norm());
    row.incidence[x] = static_cast<float>(std::acos(cosine));
  }
}

DepthRenderer::DepthRenderer(const CameraIntrinsics& intrinsics,
                             const std::vector<Eigen::Vector3i>& triangles, int num_vertices,
                             const std::vector<std::uint8_t>& vertex_labels, int threads)
    : impl_(std::make_unique<Impl>(intrinsics, triangles, num_vertices, vertex_labels, threads)) {}

DepthRenderer::~DepthRenderer() = default;

float* DepthRenderer::MutableVertices() { return impl_->MutableVertices(); }
void DepthRenderer::CommitVertices() { impl_->CommitVertices(); }
void DepthRenderer::SetPrimitives(std::vector<Primitive> primitives) {
  impl_->SetPrimitives(std::move(primitives));
}
void DepthRenderer::Render(const RenderOutputs& outputs, RenderedFrame* frame) {
  impl_->Render(outputs, frame);
}
const RenderStats& DepthRenderer::stats() const { return impl_->stats(); }
const CameraIntrinsics& DepthRenderer::intrinsics() const { return impl_->intrinsics(); }

}  // namespace handloop::sim
