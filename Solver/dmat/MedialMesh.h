#pragma once
// The medial mesh: spheres joined by edges and triangles (METHOD.md, "Objects").
#include "dmat/Types.h"

#include <cstdint>
#include <vector>

namespace dmat
{
/// Spheres (centre, radius) plus edges and triangles over them, 0-based.
/// The edge list may or may not contain the edges of the triangles (Q-MAT's
/// files list every edge); the primitive list below does not depend on it.
struct MedialMesh
{
  std::vector<Vec3> centers;
  std::vector<double> radii;
  std::vector<Edge> edges;
  std::vector<Triangle> triangles;

  int sphereCount() const { return static_cast<int>(centers.size()); }
};

/// A primitive P_j: a slab (3 spheres), a cone (2 spheres: an edge that is in
/// no triangle) or a lone sphere (1 sphere in no edge and no triangle).
struct Primitive
{
  int size = 0;                       ///< 1, 2 or 3
  std::array<int, 3> spheres{-1, -1, -1}; ///< the first `size` entries are used
};

/// Throws std::invalid_argument naming the first problem: radii count not
/// matching centres, non-finite centre or radius, non-positive radius, an
/// index out of range, an edge or triangle repeating a sphere, or the same
/// edge or triangle listed twice. An empty mesh (no spheres) is invalid.
/// Geometrically degenerate primitives (coincident or collinear centres, one
/// sphere containing another) are valid: the footprints handle them.
void validateMedialMesh(const MedialMesh& mesh);

/// The primitives of a valid medial mesh, in this order: every triangle (a
/// slab) in triangle order, then every edge that belongs to no triangle (a
/// cone) in edge order, then every sphere in no edge and no triangle (a lone
/// sphere primitive) in sphere order.
std::vector<Primitive> medialPrimitives(const MedialMesh& mesh);

/// The edges of the mesh together with every triangle edge missing from its
/// edge list, each once as (min, max), in first-seen order (edges first).
std::vector<Edge> allEdges(const MedialMesh& mesh);

/// A hash key of the edge between spheres a and b (either order; indices >= 0).
std::uint64_t edgeKey(int a, int b);
} // namespace dmat
