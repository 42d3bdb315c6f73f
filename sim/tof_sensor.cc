#include "sim/tof_sensor.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/internal/render_threads.h"
#include "sim/internal/sensor_readout.h"
#include "sim/internal/tof_returns.h"
#include "sim/random.h"

namespace handloop::sim {
namespace {

using internal::Phasor;
using internal::ReturnModel;

bool HasImage(const cv::Mat& image, const CameraIntrinsics& intrinsics, int type) {
  return image.type() == type && image.rows == intrinsics.height && image.cols == intrinsics.width;
}

// measured_z += sigma * depth_normal with sigma = depth_noise / amplitude (0 without
// amplitude), measured_amplitude += amplitude_noise * amplitude_normal, over [begin, end):
// four pixels at a time in SSE, the scalar loop's bits.
void AddNoise(float depth_noise, float amplitude_noise, const float* amplitude,
              const float* depth_normal, const float* amplitude_normal, int begin, int end,
              float* measured_z, float* measured_amplitude) {
  const __m128 depth4 = _mm_set1_ps(depth_noise), amplitude4 = _mm_set1_ps(amplitude_noise);
  const __m128 zero = _mm_setzero_ps();
  int x = begin;
  for (; x + 4 <= end; x += 4) {
    const __m128 a = _mm_loadu_ps(amplitude + x);
    // The division's inf or NaN where amplitude <= 0 is masked to the scalar's 0.
    const __m128 sigma = _mm_and_ps(_mm_cmpgt_ps(a, zero), _mm_div_ps(depth4, a));
    _mm_storeu_ps(measured_z + x, _mm_add_ps(_mm_loadu_ps(measured_z + x),
                                             _mm_mul_ps(sigma, _mm_loadu_ps(depth_normal + x))));
    _mm_storeu_ps(measured_amplitude + x,
                  _mm_add_ps(_mm_loadu_ps(measured_amplitude + x),
                             _mm_mul_ps(amplitude4, _mm_loadu_ps(amplitude_normal + x))));
  }
  for (; x < end; ++x) {
    const float sigma = amplitude[x] > 0.f ? depth_noise / amplitude[x] : 0.f;
    measured_z[x] += sigma * depth_normal[x];
    measured_amplitude[x] += amplitude_noise * amplitude_normal[x];
  }
}

}  // namespace

class TimeOfFlightSensor::Impl {
 public:
  Impl(const CameraIntrinsics& intrinsics, const SensorParameters& parameters, std::uint64_t seed,
       int threads);

  std::vector<double> ExposureOffsets() const;
  void BeginFrame(std::uint32_t frame_index);
  void AddExposure(const RenderedFrame& ideal, const DepthRenderer& renderer);
  void FinishFrame(double timestamp, SensorFrame* frame);

  const SensorParameters& parameters() const { return parameters_; }
  const SensorStats& stats() const { return stats_; }

 private:
  // Per render thread, reused across frames.
  struct WorkerState {
    internal::EdgeMarker edges;  // over this exposure's ideal render
    std::vector<std::uint8_t> edge_row;
    std::vector<int> edge_x;
    std::vector<float> points;
    std::vector<RayHit> hits;
    std::vector<float> measured_z, measured_amplitude;  // one row
    std::vector<float> depth_normal, amplitude_normal;  // one row of standard normals
    std::vector<std::uint32_t> words;                   // random bits of one row
    SensorStats stats;
  };
  enum class Stage { kExposure, kFinish };

  void RunRows(int worker);
  void ExposeRow(int y, WorkerState* state);
  void MixEdgeRow(int y, WorkerState* state);
  void FinishRow(int y, WorkerState* state);
  void RunStage(Stage stage);
  // The random words of row y's pixels begin .. end - 1 (word x - begin for pixel x):
  // RandomBits of the pixel index / 4, word pixel index % 4.
  const std::uint32_t* RowWords(RandomStream stream, std::uint32_t frame, int y, int begin, int end,
                                WorkerState* state) const;
  bool EdgesNeeded() const {
    return parameters_.supersample > 1 || parameters_.edge_jitter_px > 0.0;
  }
  bool Noisy() const {
    return parameters_.depth_noise_mm_at_300mm > 0.0 || parameters_.amplitude_noise > 0.0;
  }

  const CameraIntrinsics intrinsics_;
  const SensorParameters parameters_;
  const std::uint64_t seed_;
  const int num_threads_;
  const ReturnModel model_;
  std::vector<double> ray_x_, ray_y_;  // centre ray directions per column and row
  std::vector<float> ray_x_squared_;   // float(ray_x_^2), for range^2 = z^2 (that + ray_y^2 + 1)

  // This frame's state.
  std::uint32_t frame_index_ = 0;
  int samples_added_ = 0;
  bool frame_open_ = false;
  Stage stage_ = Stage::kExposure;
  const RenderedFrame* ideal_ = nullptr;
  const DepthRenderer* renderer_ = nullptr;
  SensorFrame* output_ = nullptr;
  bool burst_ = false;
  double burst_x_ = 0.0, burst_y_ = 0.0;
  // Per pixel: the return's z (along the centre ray) and amplitude before noise; with
  // motion blur the phasor sums of the exposure samples instead.
  std::vector<float> z_, amplitude_;
  std::vector<Phasor> phasors_;

  std::vector<WorkerState> workers_;
  SensorStats stats_;
  std::unique_ptr<internal::RenderThreadPool> pool_;  // only for threads > 1; stopped first
};

TimeOfFlightSensor::Impl::Impl(const CameraIntrinsics& intrinsics,
                               const SensorParameters& parameters, std::uint64_t seed, int threads)
    : intrinsics_(intrinsics),
      parameters_(parameters),
      seed_(seed),
      num_threads_(threads),
      model_(intrinsics, parameters) {
  ValidateSensorParameters(parameters);
  if (intrinsics.width <= 0 || intrinsics.height <= 0 || !(intrinsics.fx > 0.0) ||
      !(intrinsics.fy > 0.0)) {
    throw std::invalid_argument("TimeOfFlightSensor: intrinsics need width, height, fx, fy > 0");
  }
  if (threads < 1) throw std::invalid_argument("TimeOfFlightSensor: threads must be >= 1");
  for (int x = 0; x < intrinsics.width; ++x) {
    ray_x_.push_back((x - intrinsics.cx) / intrinsics.fx);
    ray_x_squared_.push_back(static_cast<float>(ray_x_.back() * ray_x_.back()));
  }
  for (int y = 0; y < intrinsics.height; ++y) ray_y_.push_back((y - intrinsics.cy) / intrinsics.fy);
  const size_t pixels = static_cast<size_t>(intrinsics.width) * intrinsics.height;
  z_.resize(pixels);
  amplitude_.resize(pixels);
  if (parameters.exposure_samples > 1) phasors_.resize(pixels);
  workers_.resize(threads);
  for (WorkerState& worker : workers_) {
    worker.edge_row.resize(intrinsics.width);
    worker.measured_z.resize(intrinsics.width);
    worker.measured_amplitude.resize(intrinsics.width);
    worker.depth_normal.resize(intrinsics.width);
    worker.amplitude_normal.resize(intrinsics.width);
    worker.words.resize(4 * (intrinsics.width / 4 + 2));
  }
  if (threads > 1) {
    pool_ = std::make_unique<internal::RenderThreadPool>(threads,
                                                         [this](int worker) { RunRows(worker); });
  }
}

std::vector<double> TimeOfFlightSensor::Impl::ExposureOffsets() const {
  const int samples = parameters_.exposure_samples;
  std::vector<double> offsets;
  for (int k = 0; k < samples; ++k) {
    offsets.push_back(samples == 1 ? 0.0
                                   : parameters_.exposure_ms * 1e-3 * ((k + 0.5) / samples - 0.5));
  }
  return offsets;
}

void TimeOfFlightSensor::Impl::BeginFrame(std::uint32_t frame_index) {
  frame_index_ = frame_index;
  samples_added_ = 0;
  frame_open_ = true;
  stats_ = SensorStats{};
  std::fill(phasors_.begin(), phasors_.end(), Phasor{});
}

void TimeOfFlightSensor::Impl::AddExposure(const RenderedFrame& ideal,
                                           const DepthRenderer& renderer) {
  if (!frame_open_ || samples_added_ >= parameters_.exposure_samples) {
    throw std::logic_error("TimeOfFlightSensor::AddExposure: call BeginFrame first, then " +
                           std::to_string(parameters_.exposure_samples) + " AddExposure calls");
  }
  if (!HasImage(ideal.depth_mm, intrinsics_, CV_32F) ||
      !HasImage(ideal.object_ids, intrinsics_, CV_8U) ||
      !HasImage(ideal.cos_incidence, intrinsics_, CV_32F)) {
    throw std::invalid_argument(
        "TimeOfFlightSensor::AddExposure: the render needs depth, object_ids and cos_incidence "
        "at the sensor's size (RequiredOutputs)");
  }
  ideal_ = &ideal;
  renderer_ = &renderer;
  RunStage(Stage::kExposure);
  ++samples_added_;
}

void TimeOfFlightSensor::Impl::FinishFrame(double timestamp, SensorFrame* frame) {
  if (frame == nullptr) throw std::invalid_argument("TimeOfFlightSensor::FinishFrame: no frame");
  if (!frame_open_ || samples_added_ != parameters_.exposure_samples) {
    throw std::logic_error("TimeOfFlightSensor::FinishFrame: expected " +
                           std::to_string(parameters_.exposure_samples) +
                           " AddExposure calls since BeginFrame");
  }
  frame_open_ = false;
  // Frame events: one draw per frame, so they do not depend on the pixels.
  const auto events = RandomBits(seed_, RandomStream::kSensorFrameEvents, frame_index_, 0);
  frame->timestamp =
      timestamp + parameters_.timestamp_jitter_ms * 1e-3 * StandardNormalFromBits(events[0]);
  frame->delivered = !(UniformFromBits(events[1]) < parameters_.frame_drop_probability);
  burst_ = UniformFromBits(events[2]) < parameters_.invalid_burst_probability;
  const auto place = RandomBits(seed_, RandomStream::kSensorFrameEvents, frame_index_, 1);
  burst_x_ = UniformFromBits(place[0]) * intrinsics_.width - 0.5;
  burst_y_ = UniformFromBits(place[1]) * intrinsics_.height - 0.5;
  if (!frame->delivered) {
    frame->depth.release();
    frame->amplitude.release();
    frame->status.release();
    return;
  }
  frame->depth.create(intrinsics_.height, intrinsics_.width, CV_16U);
  frame->amplitude.create(intrinsics_.height, intrinsics_.width, CV_32F);
  frame->status.create(intrinsics_.height, intrinsics_.width, CV_8U);
  output_ = frame;
  RunStage(Stage::kFinish);
  output_ = nullptr;
}

void TimeOfFlightSensor::Impl::RunStage(Stage stage) {
  stage_ = stage;
  for (WorkerState& worker : workers_) {
    worker.stats = SensorStats{};
    if (stage == Stage::kExposure) worker.edges.Reset(&ideal_->depth_mm, &ideal_->object_ids);
  }
  if (pool_) {
    pool_->Run();
  } else {
    RunRows(0);
  }
  // Integer sums in worker order: deterministic.
  for (const WorkerState& worker : workers_) {
    const SensorStats& s = worker.stats;
    stats_.edge_pixels += s.edge_pixels;
    stats_.sub_rays += s.sub_rays;
    stats_.valid += s.valid;
    stats_.no_return += s.no_return;
    stats_.low_confidence += s.low_confidence;
    stats_.saturated += s.saturated;
    stats_.out_of_range += s.out_of_range;
    stats_.burst += s.burst;
  }
}

void TimeOfFlightSensor::Impl::RunRows(int worker) {
  // Every pixel is a pure function of its inputs, so any fixed row split gives the
  // same images; interleaved rows balance the load.
  WorkerState& state = workers_[worker];
  for (int y = worker; y < intrinsics_.height; y += num_threads_) {
    if (stage_ == Stage::kExposure) {
      ExposeRow(y, &state);
    } else {
      FinishRow(y, &state);
    }
  }
}

void TimeOfFlightSensor::Impl::ExposeRow(int y, WorkerState* state) {
  const int width = intrinsics_.width;
  const float* depth = ideal_->depth_mm.ptr<float>(y);
  const std::uint8_t* ids = ideal_->object_ids.ptr<std::uint8_t>(y);
  const float* cosines = ideal_->cos_incidence.ptr<float>(y);
  float* z = &z_[static_cast<size_t>(y) * width];
  float* amplitude = &amplitude_[static_cast<size_t>(y) * width];
  const float row_norm = static_cast<float>(ray_y_[y] * ray_y_[y] + 1.0);
  std::copy(depth, depth + width, z);
  // ReturnModel::Amplitude four pixels at a time, in its order of operations; misses
  // (depth 0) are masked to 0.
  const __m128 row_norm4 = _mm_set1_ps(row_norm), zero = _mm_setzero_ps();
  const __m128 reference =
      _mm_set1_ps(ReturnModel::kReferenceRangeMm * ReturnModel::kReferenceRangeMm);
  int x = 0;
  for (; x + 4 <= width; x += 4) {
    const __m128 d = _mm_loadu_ps(depth + x);
    const __m128 range_squared =
        _mm_mul_ps(_mm_mul_ps(d, d), _mm_add_ps(_mm_loadu_ps(&ray_x_squared_[x]), row_norm4));
    const __m128 albedo = _mm_setr_ps(model_.Albedo(ids[x]), model_.Albedo(ids[x + 1]),
                                      model_.Albedo(ids[x + 2]), model_.Albedo(ids[x + 3]));
    const __m128 value = _mm_div_ps(
        _mm_mul_ps(_mm_mul_ps(albedo, _mm_loadu_ps(cosines + x)), reference), range_squared);
    _mm_storeu_ps(amplitude + x, _mm_and_ps(_mm_cmpgt_ps(d, zero), value));
  }
  for (; x < width; ++x) {
    const float range_squared = depth[x] * depth[x] * (ray_x_squared_[x] + row_norm);
    amplitude[x] = depth[x] > 0.f ? model_.Amplitude(ids[x], cosines[x], range_squared) : 0.f;
  }
  if (EdgesNeeded()) MixEdgeRow(y, state);
  if (phasors_.empty()) return;
  Phasor* phasors = &phasors_[static_cast<size_t>(y) * width];
  for (int x = 0; x < width; ++x) {
    if (amplitude[x] <= 0.f) continue;
    internal::AddReturn(model_, model_.Range(x, y, z[x]), amplitude[x], &phasors[x]);
  }
}

void TimeOfFlightSensor::Impl::MixEdgeRow(int y, WorkerState* state) {
  const int width = intrinsics_.width;
  const int marked = state->edges.MarkRow(y, static_cast<float>(parameters_.edge_depth_step_mm),
                                          state->edge_row.data());
  if (marked == 0) return;
  const int n = parameters_.supersample;
  const int rays_per_pixel = n * n;
  state->edge_x.clear();
  state->points.resize(static_cast<size_t>(2) * rays_per_pixel * marked);
  state->hits.resize(static_cast<size_t>(rays_per_pixel) * marked);
  const float* jitter_table = StandardNormal16BitTable();
  for (int x = 0; x < width; ++x) {
    if (!state->edge_row[x]) continue;
    const std::uint32_t pixel = static_cast<std::uint32_t>(y * width + x);
    double shift_x = 0.0, shift_y = 0.0;
    if (parameters_.edge_jitter_px > 0.0) {
      const auto bits = RandomBits(seed_, RandomStream::kSensorEdgeJitter, frame_index_, pixel,
                                   static_cast<std::uint32_t>(samples_added_));
      shift_x = parameters_.edge_jitter_px * jitter_table[bits[0] & 0xFFFFu];
      shift_y = parameters_.edge_jitter_px * jitter_table[bits[0] >> 16];
    }
    internal::FootprintPoints(x, y, n, parameters_.footprint_px, shift_x, shift_y, seed_,
                              frame_index_, pixel, static_cast<std::uint32_t>(samples_added_),
                              &state->points[2 * rays_per_pixel * state->edge_x.size()]);
    state->edge_x.push_back(x);
  }
  // Full packets of consecutive sub-rays: neighbouring edge pixels of a row are mostly
  // adjacent, and measured 4% faster than one packet per pixel.
  renderer_->TraceRays(state->points.data(), rays_per_pixel * marked, state->hits.data());
  state->stats.edge_pixels += marked;
  state->stats.sub_rays += static_cast<std::int64_t>(rays_per_pixel) * marked;

  float* z = &z_[static_cast<size_t>(y) * width];
  float* amplitude = &amplitude_[static_cast<size_t>(y) * width];
  for (int i = 0; i < marked; ++i) {
    const int x = state->edge_x[i];
    const Phasor sum = internal::MixSubRays(model_, &state->points[2 * rays_per_pixel * i],
                                            &state->hits[rays_per_pixel * i], rays_per_pixel);
    const double magnitude = std::hypot(sum.re, sum.im);
    amplitude[x] = static_cast<float>(magnitude);
    z[x] = magnitude > 0.0 ? static_cast<float>(model_.RangeOfPhase(std::atan2(sum.im, sum.re)) /
                                                model_.Range(x, y, 1.0))
                           : 0.f;
  }
}

const std::uint32_t* TimeOfFlightSensor::Impl::RowWords(RandomStream stream, std::uint32_t frame,
                                                        int y, int begin, int end,
                                                        WorkerState* state) const {
  const size_t span_start = static_cast<size_t>(y) * intrinsics_.width + begin;
  const std::uint32_t first = static_cast<std::uint32_t>(span_start / 4);
  const std::uint32_t last = static_cast<std::uint32_t>((span_start + (end - begin) - 1) / 4);
  RandomBitsRun(seed_, stream, frame, first, static_cast<int>(last - first + 1),
                state->words.data());
  return state->words.data() + (span_start - 4 * static_cast<size_t>(first));
}

void TimeOfFlightSensor::Impl::FinishRow(int y, WorkerState* state) {
  const int width = intrinsics_.width;
  const size_t row_start = static_cast<size_t>(y) * width;
  float* z = &z_[row_start];
  float* amplitude = &amplitude_[row_start];
  if (!phasors_.empty()) {
    // Motion blur: the mean of the exposure samples' phasors.
    const double inverse_samples = 1.0 / parameters_.exposure_samples;
    for (int x = 0; x < width; ++x) {
      const Phasor& sum = phasors_[row_start + x];
      const double magnitude = std::hypot(sum.re, sum.im) * inverse_samples;
      amplitude[x] = static_cast<float>(magnitude);
      z[x] = magnitude > 0.0 ? static_cast<float>(model_.RangeOfPhase(std::atan2(sum.im, sum.re)) /
                                                  model_.Range(x, y, 1.0))
                             : 0.f;
    }
  }
  const SensorParameters& p = parameters_;
  float* measured_z = state->measured_z.data();
  float* measured_amplitude = state->measured_amplitude.data();
  // A pixel without a return reads out as "no return" whatever its noise, so noise is
  // drawn and read out only over [begin, end), the row's span of returns (every
  // pixel's draw is its own: the same bits as drawing the whole row).
  int begin = 0, end = width;
  internal::ReturnSpan(z, amplitude, &begin, &end);
  std::copy(z + begin, z + end, measured_z + begin);
  std::copy(amplitude + begin, amplitude + end, measured_amplitude + begin);
  if (Noisy() && begin < end) {
    // One draw serves four pixels: 16 bits each of depth and amplitude noise. The
    // table lookups come first, so the arithmetic after them vectorizes.
    const std::uint32_t* words =
        RowWords(RandomStream::kSensorDepthNoise, frame_index_, y, begin, end, state);
    const float* normal = StandardNormal16BitTable();
    float* depth_normal = state->depth_normal.data();
    float* amplitude_normal = state->amplitude_normal.data();
    for (int x = begin; x < end; ++x) {
      depth_normal[x] = normal[words[x - begin] & 0xFFFFu];
      amplitude_normal[x] = normal[words[x - begin] >> 16];
    }
    AddNoise(static_cast<float>(p.depth_noise_mm_at_300mm), static_cast<float>(p.amplitude_noise),
             amplitude, depth_normal, amplitude_normal, begin, end, measured_z, measured_amplitude);
  }
  if (p.fixed_pattern_mm > 0.0 && begin < end) {
    // Frame 0 for every frame: the pattern is fixed.
    const std::uint32_t* words =
        RowWords(RandomStream::kSensorFixedPattern, 0, y, begin, end, state);
    const float* normal = StandardNormal16BitTable();
    const float sigma = static_cast<float>(p.fixed_pattern_mm);
    for (int x = begin; x < end; ++x) measured_z[x] += sigma * normal[words[x - begin] & 0xFFFFu];
  }

  internal::ReadoutRules rules;
  rules.min_amplitude = static_cast<float>(p.min_amplitude);
  rules.saturation_mm = static_cast<float>(p.saturation_mm);
  rules.far_limit_mm = static_cast<std::int32_t>(std::min(p.far_limit_mm, 65535.0));
  rules.step_mm = p.quantization_mm;
  rules.low_confidence_code = p.depthsense_codes ? kDepthSenseLowConfidence : 0;
  rules.saturated_code = p.depthsense_codes ? kDepthSenseSaturated : 0;
  std::uint16_t* depth_out = output_->depth.ptr<std::uint16_t>(y);
  std::uint8_t* status_out = output_->status.ptr<std::uint8_t>(y);
  float* amplitude_out = output_->amplitude.ptr<float>(y);
  internal::ReadOutRow(rules, z + begin, amplitude + begin, measured_z + begin,
                       measured_amplitude + begin, end - begin, depth_out + begin,
                       amplitude_out + begin, status_out + begin);
  // What ReadOutRow gives a pixel without a return.
  for (const auto& [from, to] : {std::pair{0, begin}, std::pair{end, width}}) {
    std::fill(depth_out + from, depth_out + to, rules.low_confidence_code);
    std::fill(amplitude_out + from, amplitude_out + to, 0.f);
    std::fill(status_out + from, status_out + to, kPixelNoReturn);
  }
  const bool burst_row = burst_ && std::abs(y - burst_y_) <= p.invalid_burst_radius_px;
  if (burst_row) {
    const double radius_squared = p.invalid_burst_radius_px * p.invalid_burst_radius_px;
    for (int x = 0; x < width; ++x) {
      const double dx = x - burst_x_, dy = y - burst_y_;
      if (dx * dx + dy * dy > radius_squared) continue;
      status_out[x] = kPixelBurst;
      depth_out[x] = rules.low_confidence_code;
    }
  }
  // One counting pass per status: a histogram's increments would chain through memory.
  // Outside [begin, end) every pixel is "no return", unless a burst covers it.
  const int count_begin = burst_row ? 0 : begin, count_end = burst_row ? width : end;
  const auto count = [status_out, count_begin, count_end](std::uint8_t status) {
    return static_cast<std::int64_t>(
        std::count(status_out + count_begin, status_out + count_end, status));
  };
  SensorStats& stats = state->stats;
  stats.valid += count(kPixelValid);
  stats.no_return += count(kPixelNoReturn) + (width - (count_end - count_begin));
  stats.low_confidence += count(kPixelLowConfidence);
  stats.saturated += count(kPixelSaturated);
  stats.out_of_range += count(kPixelOutOfRange);
  stats.burst += count(kPixelBurst);
}

TimeOfFlightSensor::TimeOfFlightSensor(const CameraIntrinsics& intrinsics,
                                       const SensorParameters& parameters, std::uint64_t seed,
                                       int threads)
    : impl_(std::make_unique<Impl>(intrinsics, parameters, seed, threads)) {}

TimeOfFlightSensor::~TimeOfFlightSensor() = default;

RenderOutputs TimeOfFlightSensor::RequiredOutputs() {
  RenderOutputs outputs;
  outputs.depth = true;
  outputs.labels = false;
  outputs.object_ids = true;
  outputs.cos_incidence = true;
  return outputs;
}

std::vector<double> TimeOfFlightSensor::ExposureOffsets() const { return impl_->ExposureOffsets(); }
void TimeOfFlightSensor::BeginFrame(std::uint32_t frame_index) { impl_->BeginFrame(frame_index); }
void TimeOfFlightSensor::AddExposure(const RenderedFrame& ideal, const DepthRenderer& renderer) {
  impl_->AddExposure(ideal, renderer);
}
void TimeOfFlightSensor::FinishFrame(double timestamp, SensorFrame* frame) {
  impl_->FinishFrame(timestamp, frame);
}
void TimeOfFlightSensor::Measure(const RenderedFrame& ideal, const DepthRenderer& renderer,
                                 std::uint32_t frame_index, double timestamp, SensorFrame* frame) {
  BeginFrame(frame_index);
  AddExposure(ideal, renderer);
  FinishFrame(timestamp, frame);
}
const SensorParameters& TimeOfFlightSensor::parameters() const { return impl_->parameters(); }
const SensorStats& TimeOfFlightSensor::stats() const { return impl_->stats(); }

}  // namespace handloop::sim
