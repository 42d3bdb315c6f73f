#include "sim/internal/tof_returns.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/random.h"

namespace handloop::sim::internal {
namespace {

constexpr double kSpeedOfLightMmPerSecond = 299792458.0e3;

// Object and depth of a pixel in one integer: the object id above bit 20, z in
// 1/8 mm below it. Two keys differ by more than 8 * step_mm exactly when the pixels
// lie on different objects or (to 1/8 mm) more than step_mm apart, so the edge test
// is one integer comparison that vectorizes.
constexpr float kKeyUnitsPerMm = 8.f;
constexpr std::int32_t kKeyDepthLimit = (1 << 20) - 1;

void DepthKeys(const float* depth, const std::uint8_t* ids, int width, std::int32_t* keys) {
  for (int x = 0; x < width; ++x) {
    const std::int32_t z = static_cast<std::int32_t>(
        std::min(depth[x] * kKeyUnitsPerMm, static_cast<float>(kKeyDepthLimit)));
    keys[x] = (static_cast<std::int32_t>(ids[x]) << 20) | z;
  }
}

// 1 where key of row y differs from a neighbour's by more than the threshold.
std::uint8_t Differs(std::int32_t key, std::int32_t other, std::int32_t threshold) {
  const std::int32_t difference = key - other;
  return static_cast<std::uint8_t>((difference > threshold) | (difference < -threshold));
}

// Marks row y from the keys of rows y - 1 .. y + 1 (null outside the image) over
// [begin, end); edge_row is zero outside it.
int MarkFromKeys(const std::int32_t* const rows[3], int width, int begin, int end, float step_mm,
                 std::uint8_t* edge_row) {
  const std::int32_t threshold = static_cast<std::int32_t>(step_mm * kKeyUnitsPerMm);
  std::fill(edge_row, edge_row + width, std::uint8_t{0});
  // A row outside the image compares as row y itself: that adds only row y's own
  // horizontal comparisons (and one of a key with itself), so no marks.
  const std::int32_t* row = rows[1];
  const std::int32_t* above = rows[0] != nullptr ? rows[0] : row;
  const std::int32_t* below = rows[2] != nullptr ? rows[2] : row;
  const auto mark_one = [&](int x) {  // with the image's left and right bounds
    std::uint8_t edge = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      if (x + dx < 0 || x + dx >= width) continue;
      edge |= Differs(row[x], row[x + dx], threshold) | Differs(row[x], above[x + dx], threshold) |
              Differs(row[x], below[x + dx], threshold);
    }
    edge_row[x] = edge;
    return edge;
  };
  // One pass over the interior, all eight neighbours at once (this vectorizes).
  const int inner_begin = std::max(begin, 1), inner_end = std::min(end, width - 1);
  int marked = begin < inner_begin ? mark_one(begin) : 0;
  for (int x = inner_begin; x < inner_end; ++x) {
    const std::int32_t key = row[x];
    const std::uint8_t edge =
        Differs(key, row[x - 1], threshold) | Differs(key, row[x + 1], threshold) |
        Differs(key, above[x - 1], threshold) | Differs(key, above[x], threshold) |
        Differs(key, above[x + 1], threshold) | Differs(key, below[x - 1], threshold) |
        Differs(key, below[x], threshold) | Differs(key, below[x + 1], threshold);
    edge_row[x] = edge;
    marked += edge;
  }
  if (inner_end < end && inner_end >= inner_begin) marked += mark_one(inner_end);
  return marked;
}

}  // namespace

ReturnModel::ReturnModel(const CameraIntrinsics& intrinsics, const SensorParameters& parameters)
    : intrinsics_(intrinsics),
      phase_per_mm_(4.0 * M_PI * parameters.modulation_mhz * 1e6 / kSpeedOfLightMmPerSecond) {
  albedo_.fill(static_cast<float>(parameters.albedo_occluder));
  albedo_[kObjectNone] = 0.f;
  albedo_[kObjectHand] = static_cast<float>(parameters.albedo_hand);
  albedo_[kObjectBackground] = static_cast<float>(parameters.albedo_background);
}

double ReturnModel::Range(double px, double py, double z) const {
  const double dx = (px - intrinsics_.cx) / intrinsics_.fx;
  const double dy = (py - intrinsics_.cy) / intrinsics_.fy;
  return z * std::sqrt(dx * dx + dy * dy + 1.0);
}

double ReturnModel::RangeOfPhase(double phase) const {
  double wrapped = std::fmod(phase, 2.0 * M_PI);
  if (wrapped < 0.0) wrapped += 2.0 * M_PI;
  return wrapped / phase_per_mm_;
}

void AddReturn(const ReturnModel& model, double range_mm, double amplitude, Phasor* phasor) {
  const double phase = model.Phase(range_mm);
  phasor->re += amplitude * std::cos(phase);
  phasor->im += amplitude * std::sin(phase);
}

Phasor MixSubRays(const ReturnModel& model, const float* points_xy, const RayHit* hits, int count) {
  Phasor sum;
  const double weight = 1.0 / count;
  for (int i = 0; i < count; ++i) {
    const RayHit& hit = hits[i];
    if (hit.object_id == kObjectNone) continue;
    const double range = model.Range(points_xy[2 * i], points_xy[2 * i + 1], hit.z);
    const double amplitude =
        model.Amplitude(hit.object_id, hit.cos_incidence, static_cast<float>(range * range));
    AddReturn(model, range, weight * amplitude, &sum);
  }
  return sum;
}

void FootprintPoints(int x, int y, int n, double footprint_px, double shift_x, double shift_y,
                     std::uint64_t seed, std::uint32_t frame, std::uint32_t pixel,
                     std::uint32_t sample, float* points_xy) {
  const double cell = footprint_px / n;
  const double left = x + shift_x - 0.5 * footprint_px;
  const double top = y + shift_y - 0.5 * footprint_px;
  std::array<std::uint32_t, 4> bits{};
  for (int c = 0; c < n * n; ++c) {
    // Four cells per draw: 16 bits each for x and y within the cell.
    if (c % 4 == 0) {
      bits = RandomBits(seed, RandomStream::kSensorSubpixelJitter, frame, pixel,
                        sample * 16u + static_cast<std::uint32_t>(c / 4));
    }
    const std::uint32_t word = bits[c % 4];
    const double u = ((word & 0xFFFFu) + 0.5) / 65536.0;
    const double v = ((word >> 16) + 0.5) / 65536.0;
    points_xy[2 * c] = static_cast<float>(left + (c % n + u) * cell);
    points_xy[2 * c + 1] = static_cast<float>(top + (c / n + v) * cell);
  }
}

int MarkEdgePixels(const cv::Mat& depth_mm, const cv::Mat& object_ids, int y, float step_mm,
                   std::uint8_t* edge_row) {
  const int width = depth_mm.cols;
  thread_local std::vector<std::int32_t> keys;
  keys.resize(3 * static_cast<size_t>(width));
  const std::int32_t* rows[3] = {nullptr, keys.data() + width, nullptr};
  for (int k = 0; k < 3; ++k) {
    const int row = y - 1 + k;
    if (row < 0 || row >= depth_mm.rows) continue;
    std::int32_t* row_keys = keys.data() + static_cast<size_t>(k) * width;
    DepthKeys(depth_mm.ptr<float>(row), object_ids.ptr<std::uint8_t>(row), width, row_keys);
    rows[k] = row_keys;
  }
  return MarkFromKeys(rows, width, 0, width, step_mm, edge_row);
}

void EdgeMarker::Reset(const cv::Mat* depth_mm, const cv::Mat* object_ids) {
  depth_mm_ = depth_mm;
  object_ids_ = object_ids;
  for (KeyRow& row : rows_) row.y = -1;
}

const EdgeMarker::KeyRow& EdgeMarker::Keys(int y) {
  KeyRow& row = rows_[y % 3];
  if (row.y == y) return row;
  const int width = depth_mm_->cols;
  row.y = y;
  row.keys.resize(width);
  std::int32_t* keys = row.keys.data();
  DepthKeys(depth_mm_->ptr<float>(y), object_ids_->ptr<std::uint8_t>(y), width, keys);
  // The non-zero keys' span, four keys per SSE2 compare, then key by key.
  const auto zero4 = [keys](int x) {
    const __m128i four = _mm_loadu_si128(reinterpret_cast<const __m128i*>(keys + x));
    return _mm_movemask_epi8(_mm_cmpeq_epi32(four, _mm_setzero_si128())) == 0xFFFF;
  };
  int x0 = 0, x1 = width;
  while (x0 + 4 <= x1 && zero4(x0)) x0 += 4;
  while (x0 < x1 && keys[x0] == 0) ++x0;
  while (x1 - 4 >= x0 && zero4(x1 - 4)) x1 -= 4;
  while (x1 > x0 && keys[x1 - 1] == 0) --x1;
  row.x0 = x0;
  row.x1 = x1;
  return row;
}

int EdgeMarker::MarkRow(int y, float step_mm, std::uint8_t* edge_row) {
  const int width = depth_mm_->cols;
  const std::int32_t* rows[3] = {nullptr, nullptr, nullptr};
  int begin = width, end = 0;  // the union of the rows' non-zero spans
  for (int k = 0; k < 3; ++k) {
    const int row = y - 1 + k;
    if (row < 0 || row >= depth_mm_->rows) continue;
    const KeyRow& keys = Keys(row);
    rows[k] = keys.keys.data();
    if (keys.x0 < keys.x1) {
      begin = std::min(begin, keys.x0);
      end = std::max(end, keys.x1);
    }
  }
  if (begin >= end) {
    std::fill(edge_row, edge_row + width, std::uint8_t{0});
    return 0;
  }
  // Beyond one pixel of the span every key in reach is zero: no differences.
  return MarkFromKeys(rows, width, std::max(0, begin - 1), std::min(width, end + 1), step_mm,
                      edge_row);
}

}  // namespace handloop::sim::internal
