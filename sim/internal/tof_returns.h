// What one pixel of the time-of-flight sensor (sim/tof_sensor.h) receives: the
// amplitude of a surface, the phasor sum of a footprint's sub-rays, and which pixels
// straddle a depth edge. Internal to the sensor model, not public API.
#ifndef HANDLOOP_SIM_INTERNAL_TOF_RETURNS_H_
#define HANDLOOP_SIM_INTERNAL_TOF_RETURNS_H_

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/camera.h"
#include "sim/render.h"
#include "sim/sensor_parameters.h"

namespace handloop::sim::internal {

// Amplitude of a return: albedo * cos(incidence) * (300 mm / range)^2, so 1 is a
// frontal albedo-1 surface at 300 mm.
class ReturnModel {
 public:
  ReturnModel(const CameraIntrinsics& intrinsics, const SensorParameters& parameters);

  float Albedo(std::uint8_t object_id) const { return albedo_[object_id]; }
  float Amplitude(std::uint8_t object_id, float cos_incidence, float range_squared_mm) const {
    return albedo_[object_id] * cos_incidence * (kReferenceRangeMm * kReferenceRangeMm) /
           range_squared_mm;
  }
  // Range of a hit at z along the ray through image point (px, py).
  double Range(double px, double py, double z) const;
  // Phase of a path to a surface at this range and back, radians.
  double Phase(double range_mm) const { return range_mm * phase_per_mm_; }
  // Range of a phase, wrapped into [0, unambiguous range).
  double RangeOfPhase(double phase) const;

  static constexpr float kReferenceRangeMm = 300.f;

 private:
  CameraIntrinsics intrinsics_;
  std::array<float, 256> albedo_{};  // by ObjectId; 0 for none
  double phase_per_mm_;
};

// A pixel's phasor: the sum over its returns of amplitude * exp(i phase).
struct Phasor {
  double re = 0.0;
  double im = 0.0;
};

// Adds the returns of the hits of one footprint's sub-rays (at points_xy), each
// weighted by 1 / count (a sub-ray that hits nothing returns nothing).
Phasor MixSubRays(const ReturnModel& model, const float* points_xy, const RayHit* hits, int count);

// Adds a single return of amplitude at range.
void AddReturn(const ReturnModel& model, double range_mm, double amplitude, Phasor* phasor);

// The n x n stratified sub-ray points of pixel (x, y)'s square footprint of side
// footprint_px centred at (x + shift_x, y + shift_y): one point per cell, uniformly
// placed inside it by the 16-bit uniforms from RandomStream::kSensorSubpixelJitter
// for (seed, frame, pixel, exposure sample). Writes 2 n^2 floats.
void FootprintPoints(int x, int y, int n, double footprint_px, double shift_x, double shift_y,
                     std::uint64_t seed, std::uint32_t frame, std::uint32_t pixel,
                     std::uint32_t sample, float* points_xy);

// Marks in edge_row (one byte per pixel of row y) the pixels with an 8-neighbour on
// another object (or a miss) or whose depth differs by more than step_mm: the pixels
// whose footprint may straddle a depth edge (any footprint up to 2 pixels wide).
// Depths are compared to 1/8 mm.
// depth_mm is CV_32F (0 = miss), object_ids CV_8U. Returns the number marked. The
// reference for EdgeMarker (its test): every key computed afresh, every pixel compared.
int MarkEdgePixels(const cv::Mat& depth_mm, const cv::Mat& object_ids, int y, float step_mm,
                   std::uint8_t* edge_row);

// MarkEdgePixels over the rows of one render, each row's keys computed once (not
// once per neighbouring row) and compared only where some key of the three rows
// is non-zero: a pixel whose 3 x 3 neighbourhood is all misses is never an edge.
class EdgeMarker {
 public:
  // A new render: forgets the keys of the last one.
  void Reset(const cv::Mat* depth_mm, const cv::Mat* object_ids);
  // As MarkEdgePixels(*depth_mm, *object_ids, y, step_mm, edge_row).
  int MarkRow(int y, float step_mm, std::uint8_t* edge_row);

 private:
  struct KeyRow {
    int y = -1;
    int x0 = 0, x1 = 0;  // the non-zero keys lie in [x0, x1)
    std::vector<std::int32_t> keys;
  };
  const KeyRow& Keys(int y);

  const cv::Mat* depth_mm_ = nullptr;
  const cv::Mat* object_ids_ = nullptr;
  std::array<KeyRow, 3> rows_;  // row y in slot y % 3: rows y - 1 .. y + 1 never collide
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_TOF_RETURNS_H_
