#pragma once
// The initial medial mesh of a Q-MAT style medial axis transform (METHOD.md
// "Reference medial mesh"): the inner part of the Voronoi diagram of dense
// surface samples, read off the dual Delaunay tetrahedralization.
#include "dmat/MedialMesh.h"
#include "dmat/Types.h"

#include <functional>
#include <optional>
#include <vector>

namespace dmat
{
/// inside(points)[i] != 0 when points[i] is inside the shape; called once,
/// on all candidate sphere centres, so that it can batch its work.
using InsideTest = std::function<std::vector<char>(const std::vector<Vec3>&)>;

struct VoronoiMedialMeshOptions
{
  /// A tetrahedron whose circumradius exceeds this times the samples'
  /// bounding-box diagonal gives no sphere: a nearly flat tetrahedron (four
  /// nearly coplanar samples) has a huge circumsphere that is no medial ball.
  double maxRadiusFactor = 1.0;
  /// A tetrahedron with 6 |volume| <= minShape * (longest edge)^3 gives no
  /// sphere: its vertices are (nearly) coplanar and cocircular, so its
  /// circumcentre is undefined or dominated by round-off.
  double minShape = 1e-10;
  /// Circumcentres closer than this times the diagonal are one sphere: the
  /// Voronoi vertices of cospherical samples (a sphere, a box) coincide.
  /// Only tetrahedra sharing a face, or both next to one region of flat
  /// (minShape) tetrahedra, are compared: the tetrahedra of cospherical
  /// samples triangulate one Delaunay cell, which such steps connect.
  double mergeTolerance = 1e-12;
};

/// What innerVoronoiMedialMesh can report besides the mesh.
struct VoronoiMedialMeshInfo
{
  /// For each sphere, the sorted indices of the samples on it (its
  /// tetrahedra's vertices): where it touches the surface.
  std::vector<std::vector<int>> contactSamples;
  int tetrahedra = 0;     ///< of the Delaunay tetrahedralization, far points included
  int flatTetrahedra = 0; ///< skipped by minShape (cocircular samples)
};

/// A tetrahedron's circumsphere.
struct Circumsphere
{
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

/// The circumsphere of tetrahedron abcd under the rules of the options above
/// (minShape; the radius bound is the caller's): centre by the cross-product
/// formula relative to a, radius the smallest distance from the centre to the
/// four vertices (so no vertex is strictly inside it). Empty when flat.
std::optional<Circumsphere> tetrahedronCircumsphere(
  const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double minShape);

/// The inner Voronoi medial mesh of the samples:
/// - Delaunay: of the samples plus 8 far points (corners of their bounding box
///   grown by 2 maxRadiusFactor + 1 diagonals, the factor clamped to [1, 10]),
///   which keep Qhull fast on coplanar samples of flat faces and change no
///   tetrahedron of circumradius <= maxRadiusFactor diagonals; tetrahedra with
///   a far point give no sphere.
/// - spheres: the circumspheres of the Delaunay tetrahedra (skipping those the
///   options rule out), merged when their centres coincide within
///   mergeTolerance (the cluster keeps the sphere of its lowest-index
///   tetrahedron), kept when `inside` says their centre is inside. Every inner
///   sphere is kept, also one in no edge and no triangle (a lone sphere: its
///   Voronoi neighbours are all outer or skipped). Ordered by their lowest
///   tetrahedron index.
/// - edges: the Voronoi edges (dual of an inner Delaunay triangle) joining two
///   distinct inner spheres, each once as (min, max), first-seen order; then
///   the edges through regions of flat tetrahedra: cocircular samples (the
///   rings of a surface of revolution) make flat tetrahedra whose dual is a
///   segment of the circle's axis, so the distinct inner spheres next to one
///   connected flat region (and through all its samples) are joined when
///   there are 2 to 4 of them and the edge joins two unconnected parts or
///   continues a curve (an end has fewer than 2 edges).
/// - triangles: every bounded Voronoi face (dual of a Delaunay edge: the cycle
///   of tetrahedra around it) whose vertices are all inner spheres, with
///   consecutive repeats removed, fan-triangulated from its first vertex when
///   it still has 3 or more spheres; triangles repeating a sphere or listed
///   before are dropped. The fan's diagonals are in no edge (allEdges() adds
///   them).
/// Skipped tetrahedra leave holes: a Voronoi face through one is not
/// triangulated, and an edge to one is missing (flat ones are rare outside
/// grid-like input: 117 of 347k tetrahedra for 50k samples of the horse).
/// `info`, when given, receives the contact samples and the counts above.
/// Deterministic. The result passes validateMedialMesh. Throws
/// std::invalid_argument for fewer than 4 samples or when `inside` returns the
/// wrong count, std::runtime_error when no tetrahedron has a usable
/// circumsphere (coplanar samples) or no sphere is inner, and as
/// delaunayTetrahedralization does.
MedialMesh innerVoronoiMedialMesh(const std::vector<Vec3>& samples, const InsideTest& inside,
  const VoronoiMedialMeshOptions& options = VoronoiMedialMeshOptions(),
  VoronoiMedialMeshInfo* info = nullptr);
} // namespace dmat
