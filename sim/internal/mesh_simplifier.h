// Simplification of closed triangle meshes by quadric error edge collapse (Garland and
// Heckbert 1997) that keeps them closed.
//
// A uniform isosurface grid spends as many triangles on a flat palm as on a fingertip,
// many of them slivers; collapsing the edges that change the shape least keeps it to a
// fraction of a millimetre with far fewer and better triangles. Written here rather
// than taken from VTK because vtkQuadricDecimation does not check the link condition and
// now and then joins two nearly touching sheets (such as two thick fingers) into a
// surface that is no longer a manifold.
#ifndef HANDLOOP_SIM_INTERNAL_MESH_SIMPLIFIER_H_
#define HANDLOOP_SIM_INTERNAL_MESH_SIMPLIFIER_H_

#include <Eigen/Core>
#include <vector>

namespace handloop::sim::internal {

// Positions and triangles, nothing else. Nothing here depends on the length unit.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices
};

// True if every triangle has three distinct vertices that exist and every directed edge
// occurs exactly once and its reverse exactly once: a closed, consistently oriented
// surface in which each edge joins exactly two triangles.
bool IsClosedOrientedManifold(const TriangleMesh& mesh);

// Collapses edges, the one that changes the shape least first (quadric error, plus a
// slight preference for short edges that keeps flat regions evenly meshed), until at
// most max_triangles triangles remain.
//
// Input: a mesh for which IsClosedOrientedManifold holds, with finite vertices; it may
// have several pieces. Anything else throws std::invalid_argument.
//
// Output:
// - Closed and consistently oriented like the input, wound the same way, with the same
//   topology (pieces and holes): every collapse passes the link condition.
// - No triangle repeats a vertex. A collapse turns no triangle it changes by more than
//   about 70 degrees and leaves none of them smaller than a thousandth of the input's
//   mean triangle area, so it creates no fold-overs and no degenerate triangles.
// - At most max_triangles triangles (one fewer for an odd max_triangles, since every
//   collapse removes two), or, when no allowed collapse is left, as few as the link
//   condition and the checks above allow; a closed piece keeps at least four.
// - Vertices: the surviving input vertices in their input order, moved: a collapse
//   puts its vertex at whichever of the edge's ends, its midpoint and the point
//   nearest to the planes of the input triangles merged into it (sum of squared
//   distances) is nearest to them. Vertices that no triangle uses are dropped.
// - An input that already has at most max_triangles triangles comes back unchanged.
// - Deterministic: the output is a function of the input and max_triangles only; equal
//   costs are ordered by vertex index, so it does not depend on the heap implementation.
//
// Per-vertex data (normals, colours, skin weights) is not carried along: evaluate it
// at the output positions, as the hand generator does with its signed-distance field.
TriangleMesh SimplifyMesh(const TriangleMesh& mesh, int max_triangles);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_MESH_SIMPLIFIER_H_
