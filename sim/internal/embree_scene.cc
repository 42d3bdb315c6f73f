#include "sim/internal/embree_scene.h"

#include <emmintrin.h>

#include <algorithm>
#include <stdexcept>

namespace handloop::sim::internal {
namespace {

constexpr int kPacketSize = kTileWidth * kTileHeight;
static_assert(kPacketSize == 16, "a packet holds 16 rays");

// Rays from the camera centre with direction z = 1; only the direction, tfar and
// geomID change from packet to packet.
void InitializePacket(RTCRayHit16* packet) {
  for (int lane = 0; lane < kPacketSize; ++lane) {
    packet->ray.org_x[lane] = 0.f;
    packet->ray.org_y[lane] = 0.f;
    packet->ray.org_z[lane] = 0.f;
    packet->ray.dir_z[lane] = 1.f;
    packet->ray.tnear[lane] = 0.f;
    packet->ray.time[lane] = 0.f;
    packet->ray.mask[lane] = 0xFFFFFFFFu;  // Debian's Embree has ray masks enabled
    packet->ray.id[lane] = lane;
    packet->ray.flags[lane] = 0;
    packet->hit.primID[lane] = RTC_INVALID_GEOMETRY_ID;
    packet->hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
    // Misses leave the normals alone: keep them defined for PacketCosines.
    packet->hit.Ng_x[lane] = 0.f;
    packet->hit.Ng_y[lane] = 0.f;
    packet->hit.Ng_z[lane] = 0.f;
  }
}

// |cos| of the angle between each lane's normal and ray, four lanes at a time
// (std::sqrt would not vectorize); garbage on misses, which StoreHit drops.
void PacketCosines(const RTCRayHit16& packet, float* cosines) {
  const __m128 one = _mm_set1_ps(1.f), zero = _mm_setzero_ps();
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  for (int lane = 0; lane < kPacketSize; lane += 4) {
    const __m128 nx = _mm_load_ps(&packet.hit.Ng_x[lane]);
    const __m128 ny = _mm_load_ps(&packet.hit.Ng_y[lane]);
    const __m128 nz = _mm_load_ps(&packet.hit.Ng_z[lane]);
    const __m128 dx = _mm_load_ps(&packet.ray.dir_x[lane]);
    const __m128 dy = _mm_load_ps(&packet.ray.dir_y[lane]);
    const __m128 dot =
        _mm_and_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, dx), _mm_mul_ps(ny, dy)), nz), abs_mask);
    const __m128 normal_norm2 =
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, nx), _mm_mul_ps(ny, ny)), _mm_mul_ps(nz, nz));
    const __m128 ray_norm2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), one);
    const __m128 norms = _mm_sqrt_ps(_mm_mul_ps(normal_norm2, ray_norm2));
    // min(1, dot / norms), and 0 without a normal (0 / 0).
    const __m128 cosine = _mm_min_ps(_mm_div_ps(dot, norms), one);
    _mm_store_ps(&cosines[lane], _mm_and_ps(_mm_cmpgt_ps(norms, zero), cosine));
  }
}

void StoreHit(const RTCRayHit16& packet, int lane, float cosine, MeshHit* hit) {
  if (packet.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) {
    hit->t = kNoMeshHit;
    return;
  }
  hit->t = packet.ray.tfar[lane];
  hit->triangle = packet.hit.primID[lane];
  hit->u = packet.hit.u[lane];
  hit->v = packet.hit.v[lane];
  hit->normal[0] = packet.hit.Ng_x[lane];
  hit->normal[1] = packet.hit.Ng_y[lane];
  hit->normal[2] = packet.hit.Ng_z[lane];
  hit->cos_incidence = cosine;
}

// Embree's own thread count is fixed so that BVH builds and refits are the same
// whatever the render thread count. (With TBB this caps TBB's process-wide
// parallelism at 1 while the device lives; see render.h.)
constexpr char kDeviceConfig[] = "threads=1,set_affinity=0";

constexpr unsigned kMeshGeometryId = 0;

const char* EmbreeErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised error";
}

}  // namespace

void EmbreeErrors::Callback(void* user, RTCError code, const char* message) {
  auto* self = static_cast<EmbreeErrors*>(user);
  std::lock_guard<std::mutex> lock(self->mutex_);
  if (!self->first_.empty()) return;
  self->first_ = std::string(EmbreeErrorName(code)) + (message ? std::string(": ") + message : "");
}

void EmbreeErrors::ThrowIfAny(const char* during) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (first_.empty()) return;
  const std::string message = "Embree failed while " + std::string(during) + ": " + first_;
  first_.clear();
  throw std::runtime_error(message);
}

EmbreeScene::EmbreeScene(int num_vertices, const std::vector<unsigned>& indices)
    : vertices_(3 * static_cast<size_t>(num_vertices) + 1, 0.f) {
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
  if (indices.empty()) return;
  const size_t num_triangles = indices.size() / 3;
  mesh_.reset(rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
  errors_.ThrowIfAny("creating the mesh");
  rtcSetGeometryBuildQuality(mesh_.get(), RTC_BUILD_QUALITY_REFIT);
  rtcSetSharedGeometryBuffer(mesh_.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                             vertices_.data(), 0, 3 * sizeof(float), num_vertices);
  auto* mesh_indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(mesh_.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), num_triangles));
  errors_.ThrowIfAny("allocating the mesh's index buffer");
  std::copy(indices.begin(), indices.end(), mesh_indices);
  rtcAttachGeometryByID(scene_.get(), mesh_.get(), kMeshGeometryId);
  errors_.ThrowIfAny("attaching the mesh");
}

EmbreeScene::~EmbreeScene() = default;

void EmbreeScene::Commit() {
  rtcUpdateGeometryBuffer(mesh_.get(), RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(mesh_.get());
  rtcCommitScene(scene_.get());  // a refit after the first build
  errors_.ThrowIfAny("committing the mesh vertices");
}

void EmbreeScene::Bounds(Eigen::Vector3d* lower, Eigen::Vector3d* upper) const {
  RTCBounds bounds;
  rtcGetSceneBounds(scene_.get(), &bounds);
  *lower = Eigen::Vector3d(bounds.lower_x, bounds.lower_y, bounds.lower_z);
  *upper = Eigen::Vector3d(bounds.upper_x, bounds.upper_y, bounds.upper_z);
}

std::int64_t EmbreeScene::TraceTileRow(const TileCoverage& coverage, int y0, int y_end, int width,
                                       const float* ray_x, const float* ray_y, bool cosines,
                                       MeshHit* hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const int tile_y = y0 / kTileHeight;
  const PixelRect& bounds = coverage.bounds();
  std::int64_t rays_cast = 0;
  alignas(64) RTCRayHit16 packet;
  InitializePacket(&packet);
  for (int tile_x = bounds.x0 / kTileWidth; tile_x * kTileWidth < bounds.x1; ++tile_x) {
    const int x0 = tile_x * kTileWidth;
    const int x_end = std::min(x0 + kTileWidth, width);
    if (!coverage.Covered(tile_x, tile_y)) {
      for (int y = y0; y < y_end; ++y) {
        for (int x = x0; x < x_end; ++x) hits[(y - y0) * width + x].t = kNoMeshHit;
      }
      continue;
    }
    alignas(64) int valid[kPacketSize];
    // Only what Embree overwrites, and the direction, changes from tile to tile.
    if (x_end - x0 == kTileWidth && y_end - y0 == kTileHeight) {
      // Within the image: no per-lane tests (most tiles).
      for (int lane = 0; lane < kPacketSize; ++lane) {
        valid[lane] = -1;
        packet.ray.dir_x[lane] = ray_x[x0 + lane % kTileWidth];
        packet.ray.dir_y[lane] = ray_y[y0 + lane / kTileWidth];
        packet.ray.tfar[lane] = kNoMeshHit;
        packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
      }
      rays_cast += kPacketSize;
    } else {
      for (int lane = 0; lane < kPacketSize; ++lane) {
        const int x = x0 + lane % kTileWidth;
        const int y = y0 + lane / kTileWidth;
        const bool inside = x < x_end && y < y_end;  // tiles may overhang the image
        valid[lane] = inside ? -1 : 0;
        packet.ray.dir_x[lane] = inside ? ray_x[x] : 0.f;
        packet.ray.dir_y[lane] = inside ? ray_y[y] : 0.f;
        packet.ray.tfar[lane] = kNoMeshHit;
        packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
        rays_cast += inside ? 1 : 0;
      }
    }
    rtcIntersect16(valid, scene_.get(), &context, &packet);
    alignas(64) float packet_cosines[kPacketSize] = {};
    if (cosines) PacketCosines(packet, packet_cosines);
    for (int lane = 0; lane < kPacketSize; ++lane) {
      if (valid[lane] == 0) continue;
      const int x = x0 + lane % kTileWidth;
      const int y = y0 + lane / kTileWidth;
      StoreHit(packet, lane, packet_cosines[lane], &hits[(y - y0) * width + x]);
    }
  }
  return rays_cast;
}

void EmbreeScene::TraceDirections(const float* directions_xy, int count, MeshHit* hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  InitializePacket(&packet);
  for (int first = 0; first < count; first += kPacketSize) {
    alignas(64) int valid[kPacketSize];
    for (int lane = 0; lane < kPacketSize; ++lane) {
      const bool inside = first + lane < count;
      valid[lane] = inside ? -1 : 0;
      packet.ray.dir_x[lane] = inside ? directions_xy[2 * (first + lane)] : 0.f;
      packet.ray.dir_y[lane] = inside ? directions_xy[2 * (first + lane) + 1] : 0.f;
      packet.ray.tfar[lane] = kNoMeshHit;
      packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene_.get(), &context, &packet);
    alignas(64) float cosines[kPacketSize];
    PacketCosines(packet, cosines);
    for (int lane = 0; lane < kPacketSize && first + lane < count; ++lane) {
      StoreHit(packet, lane, cosines[lane], &hits[first + lane]);
    }
  }
}

}  // namespace handloop::sim::internal
