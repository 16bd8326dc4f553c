#pragma once
// 3D Delaunay tetrahedralization of a point set, computed by Qhull (the lower
// convex hull of the points lifted onto a paraboloid). The input of the
// Voronoi medial mesh (METHOD.md "Reference medial mesh").
#include "dmat/Types.h"

#include <array>
#include <vector>

namespace dmat
{
/// Tetrahedra over indices into the input points, each positively oriented
/// ((b - a) . ((c - a) x (d - a)) >= 0), and their adjacency.
struct Tetrahedralization
{
  std::vector<std::array<int, 4>> tetrahedra;
  /// neighbors[t][k]: the tetrahedron sharing the face of t opposite its
  /// vertex k, or -1 when that face is on the convex hull.
  std::vector<std::array<int, 4>> neighbors;
};

/// The Delaunay tetrahedralization of `points` (Qhull "d Qbb Qt Qz Q5 Q8").
/// Deterministic: the same input gives the same output. Single-threaded.
///
/// Speed: about 40 us per point on random points (50k points: 1.5-2.5 s on
/// the development machine). Many coplanar points on the convex hull (samples
/// of a box's faces) are far slower, since Qhull merges each hull plane into
/// one facet one point at a time (12k box samples: 7 s); surrounding such
/// input with a few far points avoids it (innerVoronoiMedialMesh does).
///
/// Degenerate input:
/// - Exact duplicates are removed before Qhull sees them: only the first
///   occurrence of a point appears in tetrahedra, later copies in none.
///   Points that differ but that Qhull finds coincident within its precision
///   (about 1e-15 relative) may likewise be left out of every tetrahedron.
/// - Cospherical points (Delaunay not unique, e.g. samples of a sphere or grid
///   points) are triangulated by Qhull's 'Qt' (Qz adds a point at infinity so
///   that even all-cospherical input works); such a triangulation can contain
///   flat tetrahedra (volume 0 up to round-off), whose circumcentre is
///   undefined: consumers must cope (see innerVoronoiMedialMesh).
/// Throws std::invalid_argument for a non-finite coordinate or fewer than 4
/// distinct points, and std::runtime_error carrying Qhull's message when Qhull
/// fails (e.g. all points coplanar: "initial simplex is flat").
Tetrahedralization delaunayTetrahedralization(const std::vector<Vec3>& points);

/// Six times the signed volume of tetrahedron abcd: (b - a) . ((c - a) x (d - a)).
double orientedVolume6(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
} // namespace dmat
