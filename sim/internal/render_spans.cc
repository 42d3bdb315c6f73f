#include "sim/internal/render_spans.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace handloop::sim::internal {

// cos of the incidence angle at a hit of a sphere, box or capsule, t along
// (ray_x, ray_y, 1): as the normals image's.
float PrimitiveCosIncidence(const PreparedPrimitive& primitive, double t, double ray_x,
                            double ray_y) {
  const Eigen::Vector3d direction(ray_x, ray_y, 1.0);
  const Eigen::Vector3d normal = primitive.Normal(t * direction, direction);
  return static_cast<float>(std::min(1.0, -normal.dot(direction) / direction.norm()));
}

// Two at a time (std::sqrt does not vectorize).
void InverseRayNorms(const double* ray_x, const double* ray_y, int count, float* inverse_norms) {
  const __m128d one = _mm_set1_pd(1.0);
  int i = 0;
  for (; i + 2 <= count; i += 2) {
    const __m128d x = _mm_loadu_pd(ray_x + i), y = _mm_loadu_pd(ray_y + i);
    const __m128d norm2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(x, x), _mm_mul_pd(y, y)), one);
    const __m128 inverse = _mm_cvtpd_ps(_mm_div_pd(one, _mm_sqrt_pd(norm2)));
    _mm_storel_pi(reinterpret_cast<__m64*>(inverse_norms + i), inverse);
  }
  for (; i < count; ++i) {
    inverse_norms[i] =
        static_cast<float>(1.0 / std::sqrt(ray_x[i] * ray_x[i] + ray_y[i] * ray_y[i] + 1.0));
  }
}

std::uint16_t Depth16(float z) {
  const float kept = z < 65535.f ? z : 0.f;
  const int whole = static_cast<int>(kept);
  return static_cast<std::uint16_t>(whole + (kept - static_cast<float>(whole) >= 0.5f ? 1 : 0));
}

namespace {

__m128 Select(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}
__m128i Select(__m128i mask, __m128i a, __m128i b) {
  return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
}

// One plane against the rays (ray_x[i], ray_y[0], 1) of an image row or, with
// kRayYPerRay, (ray_x[i], ray_y[i], 1): the nearest-so-far depth, which, ids and
// (kCos) cosines take the plane where it is strictly nearer; kFirst overwrites them
// instead (the first plane). Planes go in index order, so earlier ones win ties.
// This is where a background costs, so four rays at a time in SSE2, with the
// scalar steps of PreparedPrimitive's plane functions (same bits) and a scalar tail.
template <bool kFirst, bool kCos, bool kRayYPerRay>
void PlaneSpan(const PreparedPrimitive& plane, int index, const double* ray_x, const double* ray_y,
               const float* inverse_norms, int count, float* depth, int* which, std::uint8_t* ids,
               float* cosines) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  const double row_term = plane.PlaneRowTerm(ray_y[0]);
  const std::uint8_t id = plane.object_id();
  const Eigen::Vector3d& normal = plane.plane_normal();
  const __m128d nx = _mm_set1_pd(normal.x()), ny = _mm_set1_pd(normal.y());
  const __m128d nz = _mm_set1_pd(normal.z()), row = _mm_set1_pd(row_term);
  const __m128 offset = _mm_set1_ps(plane.plane_offset());
  const __m128 zero = _mm_setzero_ps(), infinity = _mm_set1_ps(kInfinity);
  const __m128 one = _mm_set1_ps(1.f);
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128i index4 = _mm_set1_epi32(index), nothing4 = _mm_set1_epi32(kHitNothing);
  const __m128i id16 = _mm_set1_epi8(static_cast<char>(id));
  // Four lanes from their denominators.
  const auto lanes = [&](int i, __m128 denominator) {
    __m128 t = _mm_div_ps(offset, denominator);
    const __m128 valid = _mm_and_ps(_mm_cmpgt_ps(t, zero), _mm_cmplt_ps(t, infinity));
    t = Select(valid, t, infinity);
    const __m128 old_depth = kFirst ? infinity : _mm_loadu_ps(depth + i);
    const __m128 hit = kFirst ? valid : _mm_cmplt_ps(t, old_depth);
    _mm_storeu_ps(depth + i, Select(hit, t, old_depth));
    const __m128i hit32 = _mm_castps_si128(hit);
    auto* which4 = reinterpret_cast<__m128i*>(which + i);
    _mm_storeu_si128(which4, Select(hit32, index4, kFirst ? nothing4 : _mm_loadu_si128(which4)));
    // The four lanes' masks as bytes.
    const __m128i hit8 = _mm_packs_epi16(_mm_packs_epi32(hit32, hit32), _mm_setzero_si128());
    std::int32_t id_bytes = 0;
    if (!kFirst) std::memcpy(&id_bytes, ids + i, sizeof id_bytes);
    id_bytes = _mm_cvtsi128_si32(Select(hit8, id16, _mm_cvtsi32_si128(id_bytes)));
    std::memcpy(ids + i, &id_bytes, sizeof id_bytes);
    if (kCos) {
      const __m128 cosine = _mm_min_ps(
          _mm_mul_ps(_mm_and_ps(denominator, abs_mask), _mm_loadu_ps(inverse_norms + i)), one);
      _mm_storeu_ps(cosines + i, Select(hit, cosine, kFirst ? zero : _mm_loadu_ps(cosines + i)));
    }
  };
  int i = 0;
  if (!kRayYPerRay && normal.x() == 0.0) {
    // A plane parallel to the x axis (a wall facing the camera, say): the
    // denominator is the same along the row (bar the sign of a zero, which misses
    // either way).
    const __m128 denominator = _mm_set1_ps(plane.PlaneDenominator(ray_x[0], row_term));
    for (; i + 4 <= count; i += 4) lanes(i, denominator);
  }
  for (; i + 4 <= count; i += 4) {
    __m128d row_low = row, row_high = row;
    if (kRayYPerRay) {
      row_low = _mm_add_pd(_mm_mul_pd(ny, _mm_loadu_pd(ray_y + i)), nz);
      row_high = _mm_add_pd(_mm_mul_pd(ny, _mm_loadu_pd(ray_y + i + 2)), nz);
    }
    lanes(i, _mm_movelh_ps(
                 _mm_cvtpd_ps(_mm_add_pd(_mm_mul_pd(nx, _mm_loadu_pd(ray_x + i)), row_low)),
                 _mm_cvtpd_ps(_mm_add_pd(_mm_mul_pd(nx, _mm_loadu_pd(ray_x + i + 2)), row_high))));
  }
  for (; i < count; ++i) {
    const float denominator =
        plane.PlaneDenominator(ray_x[i], kRayYPerRay ? plane.PlaneRowTerm(ray_y[i]) : row_term);
    const float t = plane.PlaneDepth(denominator);
    const bool hit = t < (kFirst ? kInfinity : depth[i]);
    depth[i] = hit ? t : (kFirst ? kInfinity : depth[i]);
    which[i] = hit ? index : (kFirst ? kHitNothing : which[i]);
    ids[i] = hit ? id : (kFirst ? std::uint8_t{kObjectNone} : ids[i]);
    if (kCos) {
      const float cosine = PreparedPrimitive::PlaneCosIncidence(denominator, inverse_norms[i]);
      cosines[i] = hit ? cosine : (kFirst ? 0.f : cosines[i]);
    }
  }
}

}  // namespace

// Eight at a time in SSE2, with Depth16's steps.
void WriteDepths(const float* depth, int count, float* depth_mm, std::uint16_t* depth_16u) {
  const __m128 infinity = _mm_set1_ps(std::numeric_limits<float>::infinity());
  const __m128 limit = _mm_set1_ps(65535.f), half = _mm_set1_ps(0.5f);
  const __m128i bias32 = _mm_set1_epi32(32768), bias16 = _mm_set1_epi16(-32768);
  const auto round = [&](__m128 z) {
    const __m128 kept = _mm_and_ps(_mm_cmplt_ps(z, limit), z);
    const __m128i whole = _mm_cvttps_epi32(kept);
    const __m128 up = _mm_cmpge_ps(_mm_sub_ps(kept, _mm_cvtepi32_ps(whole)), half);
    // Biased so that SSE2's signed pack keeps 0..65535.
    return _mm_sub_epi32(_mm_sub_epi32(whole, _mm_castps_si128(up)), bias32);
  };
  int i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m128 low = _mm_loadu_ps(depth + i), high = _mm_loadu_ps(depth + i + 4);
    if (depth_mm != nullptr) {
      _mm_storeu_ps(depth_mm + i, _mm_and_ps(_mm_cmplt_ps(low, infinity), low));
      _mm_storeu_ps(depth_mm + i + 4, _mm_and_ps(_mm_cmplt_ps(high, infinity), high));
    }
    if (depth_16u != nullptr) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(depth_16u + i),
                       _mm_add_epi16(_mm_packs_epi32(round(low), round(high)), bias16));
    }
  }
  for (; i < count; ++i) {
    if (depth_mm != nullptr) {
      depth_mm[i] = depth[i] < std::numeric_limits<float>::infinity() ? depth[i] : 0.f;
    }
    if (depth_16u != nullptr) depth_16u[i] = Depth16(depth[i]);
  }
}

template <bool kRayYPerRay>
void PlanesSpan(const std::vector<PreparedPrimitive>& primitives, const std::vector<int>& planes,
                const double* ray_x, const double* ray_y, const float* inverse_norms, int count,
                float* depth, int* which, std::uint8_t* ids, float* cosines) {
  for (size_t k = 0; k < planes.size(); ++k) {
    const PreparedPrimitive& plane = primitives[planes[k]];
    if (k == 0 && cosines != nullptr) {
      PlaneSpan<true, true, kRayYPerRay>(plane, planes[k], ray_x, ray_y, inverse_norms, count,
                                         depth, which, ids, cosines);
    } else if (k == 0) {
      PlaneSpan<true, false, kRayYPerRay>(plane, planes[k], ray_x, ray_y, inverse_norms, count,
                                          depth, which, ids, cosines);
    } else if (cosines != nullptr) {
      PlaneSpan<false, true, kRayYPerRay>(plane, planes[k], ray_x, ray_y, inverse_norms, count,
                                          depth, which, ids, cosines);
    } else {
      PlaneSpan<false, false, kRayYPerRay>(plane, planes[k], ray_x, ray_y, inverse_norms, count,
                                           depth, which, ids, cosines);
    }
  }
}

template void PlanesSpan<false>(const std::vector<PreparedPrimitive>&, const std::vector<int>&,
                                const double*, const double*, const float*, int, float*, int*,
                                std::uint8_t*, float*);
template void PlanesSpan<true>(const std::vector<PreparedPrimitive>&, const std::vector<int>&,
                               const double*, const double*, const float*, int, float*, int*,
                               std::uint8_t*, float*);

}  // namespace handloop::sim::internal
