#pragma once
// A static medial axis transform with slabs and cones, of the Q-MAT kind
// (METHOD.md "Reference medial mesh"): dense surface samples, the inner
// Voronoi medial mesh of their Delaunay tetrahedralization (inside = the
// generalised winding number >= 1/2, which survives holes and
// self-intersections), then edge collapses ordered by the spherical quadric
// error and the stability ratio down to the target sphere count.
#include "dmat/MedialMesh.h"
#include "dmat/MedialSimplification.h"

#include <functional>

namespace dmat
{
struct MedialAxisParameters
{
  int targetSpheres = 200;
  /// Area-weighted random samples added to the vertices, as a multiple of
  /// the vertex count (0: the vertices alone).
  double extraSampleRatio = 0.0;
  unsigned seed = 1;
  /// k of the collapse cost, relative to the squared bounding-box diagonal
  /// (1e-7 gave the lowest error on horse-gallop frame 0 of 1e-7 .. 1e-3).
  double relativeStabilityOffset = 1e-7;
  /// Fit the simplified mesh to the surface itself with the deformable fit's
  /// local/global steps (stage 2), and keep the fit when its mean error is
  /// lower.
  bool refine = true;
};

struct MedialAxisResult
{
  MedialMesh mesh;
  int sampleCount = 0;
  int initialSpheres = 0;
  int initialEdges = 0;
  int initialTriangles = 0;
  int forcedCollapses = 0;
  bool refined = false;             ///< the refinement was kept
  double voronoiSeconds = 0.0;      ///< samples, Delaunay, inside test
  double simplifySeconds = 0.0;
  double refineSeconds = 0.0;
};

/// The medial mesh of a closed (or nearly closed) triangle surface with
/// `targetSpheres` spheres. Throws std::invalid_argument for bad input (an
/// empty or invalid surface, targetSpheres < 2, a negative sample ratio) and
/// std::runtime_error when the surface encloses no volume.
MedialAxisResult medialAxisTransform(const TriangleSurface& surface,
  const MedialAxisParameters& parameters, const std::function<bool()>& cancelled = {});

/// Q-MAT's initial quadrics: every sphere gets the two tangent planes of each
/// slab it belongs to, through its own point of tangency, so a collapse keeps
/// the slabs' boundary surfaces where they are.
std::vector<SphereQuadric> slabTangentQuadrics(const MedialMesh& mesh);
} // namespace dmat
