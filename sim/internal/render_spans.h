// The depth renderer's span kernels (sim/render.h): analytic planes against a run
// of rays, and depths written to the output images, four or eight at a time in SSE2
// with scalar steps that give the same bits. Internal to the renderer, not public API.
#ifndef HANDLOOP_SIM_INTERNAL_RENDER_SPANS_H_
#define HANDLOOP_SIM_INTERNAL_RENDER_SPANS_H_

#include <cstdint>
#include <vector>

#include "sim/internal/analytic_primitives.h"

namespace handloop::sim::internal {

// What a pixel or ray hit, besides a primitive's index (>= 0): also its rank for ties.
inline constexpr int kHitMesh = -1;
inline constexpr int kHitNothing = -2;

// cos of the incidence angle at a hit of a sphere, box or capsule, t along
// (ray_x, ray_y, 1): as the normals image's.
float PrimitiveCosIncidence(const PreparedPrimitive& primitive, double t, double ray_x,
                            double ray_y);

// 1 / |(ray_x[i], ray_y[i], 1)| for plane cosines; Render tabulates it per pixel,
// TraceRays computes it per ray.
void InverseRayNorms(const double* ray_x, const double* ray_y, int count, float* inverse_norms);

// round(z) half up for 0 <= z < 65535, else 0: as static_cast<std::uint16_t>(double(z) +
// 0.5), but in float steps that SSE2 has (z - trunc(z) is exact).
std::uint16_t Depth16(float z);

// depth_mm (0 for +inf) and depth_16u (Depth16) of a span of depths; either may be
// null.
void WriteDepths(const float* depth, int count, float* depth_mm, std::uint16_t* depth_16u);

// The planes primitives[planes[k]], in that (index) order, against the rays
// (ray_x[i], ray_y[0], 1) of an image row or, with kRayYPerRay, (ray_x[i], ray_y[i], 1):
// the first plane sets depth, which (its index), ids and (when not null) cosines
// (from inverse_norms, per ray); later ones replace them where strictly nearer, so
// earlier planes win ties. Misses leave +inf depth.
template <bool kRayYPerRay>
void PlanesSpan(const std::vector<PreparedPrimitive>& primitives, const std::vector<int>& planes,
                const double* ray_x, const double* ray_y, const float* inverse_norms, int count,
                float* depth, int* which, std::uint8_t* ids, float* cosines);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_RENDER_SPANS_H_
