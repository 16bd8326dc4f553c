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
#include <string>
#include <vector>

namespace dmat
{
/// The sphere counts the transform takes: one rule for both tools and both
/// filters (above it the transform returns the initial Voronoi medial mesh
/// of any surface of up to about 30,000 vertices anyway).
constexpr int kMinTargetSpheres = 2;
constexpr int kMaxTargetSpheres = 100000;
/// "" for a sphere count the transform takes, else why not ("at least 2
/// and at most 100000 spheres, got 0"): the message of every front end.
std::string targetSpheresError(int targetSpheres);

struct MedialAxisParameters
{
  int targetSpheres = 200;
  /// Area-weighted random samples added to the vertices, as a multiple of
  /// the vertex count (0: the vertices alone).
  double extraSampleRatio = 0.0;
  /// At most this many vertices are the Voronoi step's samples, spread
  /// evenly over the surface (one per cell of the finest grid with at most
  /// this many occupied cells); 0: every vertex. The fit of the simplified
  /// mesh and its errors still use every vertex. A fixed budget keeps the
  /// transform's time and its result independent of the mesh's resolution:
  /// horse-gallop frame 0001 (8431 vertices, mean 1.33e-3 of the diagonal
  /// at 200 spheres) Loop-subdivided to 33.7k and 134.8k vertices gets mean
  /// 1.16e-3 and 1.23e-3 with 12000 (every vertex: 1.56e-3 in 5.7 s and
  /// 9.3e-4 in 23.6 s, with 118 and 491 forced collapses; 12000: none, 2.7 s
  /// and 5.8 s). Meshes of at most 12000 vertices are unchanged.
  int maxSamples = 12000;
  unsigned seed = 1;
  /// k of the collapse cost, relative to the squared bounding-box diagonal
  /// (1e-7 gave the lowest error on horse-gallop frame 0 of 1e-7 .. 1e-3).
  double relativeStabilityOffset = 1e-7;
  /// Fit the simplified mesh to the surface itself with the deformable fit's
  /// local/global steps (stage 2), and keep the fit when its mean error is
  /// lower.
  bool refine = true;
  /// The initial quadrics: the slabs' tangent planes (Q-MAT's) plus, with a
  /// weight per plane, the tangent planes at the samples each Voronoi sphere
  /// touches. One simplification runs per weight (in parallel) and the one of
  /// lowest mean surface-to-envelope error is kept. {0.1, 0}: measured on
  /// horse-gallop frame 0, the rest horse and the cat at 200 spheres.
  /// More flat tetrahedra than this share of the Delaunay tetrahedra (samples
  /// in degenerate position) makes the transform also try the samples
  /// jittered by 1e-6 of the diagonal, keeping the better result
  /// (horse-gallop frame 0: 24 flat of 57k).
  double maxFlatFraction = 1e-3;
  bool slabQuadrics = true;
  std::vector<double> contactWeights = {0.1, 0.0};
  /// When the simplification leaves L lone spheres (see LoneSpheres.h),
  /// simplify again to targetSpheres + L and drop the L lone spheres that add
  /// least, keeping that mesh when its mean error is lower.
  bool reuseLoneSphereBudget = true;

  /// Throws std::invalid_argument naming the first parameter out of range
  /// (targetSpheres outside kMinTargetSpheres..kMaxTargetSpheres, ...).
  void validate() const;
};

struct MedialAxisResult
{
  MedialMesh mesh;
  int sampleCount = 0;
  int initialSpheres = 0;
  int initialEdges = 0;
  int initialTriangles = 0;
  int forcedCollapses = 0;
  /// Vertices of the input that no triangle uses: left out (not samples,
  /// not in the box the transform is scaled to).
  int unreferencedVertices = 0;
  bool refined = false;             ///< the refinement was kept
  bool jittered = false;            ///< the kept result is of jittered samples (maxFlatFraction)
  double contactWeight = 0.0;       ///< the kept candidate's
  double meanError = 0.0;           ///< its mean surface-to-envelope error / diagonal
  int loneSpheresReplaced = 0;      ///< lone spheres whose budget went to the rest (reuseLoneSphereBudget)
  double voronoiSeconds = 0.0;      ///< samples, Delaunay, inside test
  double simplifySeconds = 0.0;     ///< simplifications and refinements
};

/// The medial mesh of a closed (or nearly closed) triangle surface with
/// `targetSpheres` spheres; fewer when the initial Voronoi medial mesh has
/// fewer (a sphere's samples give one sphere) or when no edge is left to
/// collapse (separate parts): a best effort, reported by the sphere count.
/// Holes and self-intersections are handled by the winding-number inside
/// test (what the winding number calls inside gets spheres); non-manifold and
/// degenerate triangles are accepted. Throws std::invalid_argument for bad
/// input (an empty or invalid surface, NaNs, targetSpheres < 2, bad
/// parameters), std::runtime_error when the surface encloses no volume (an
/// open sheet, samples all coplanar), and FitCancelled when `cancelled`
/// returns true (polled between stages and every 1000 collapses).
/// `progress` gets fractions in [0, 1], on the calling thread.
MedialAxisResult medialAxisTransform(const TriangleSurface& surface,
  const MedialAxisParameters& parameters, const std::function<bool()>& cancelled = {},
  const std::function<void(double)>& progress = {});

/// The transforms of one surface at several sphere counts (each as
/// medialAxisTransform gives it, with parameters.targetSpheres replaced by
/// that count; parameters.targetSpheres itself is not used), sharing the
/// samples and the Voronoi step, with their simplifications side by side on
/// the threads. Throws std::invalid_argument for no count or a count out of
/// range, else as medialAxisTransform.
std::vector<MedialAxisResult> medialAxisTransforms(const TriangleSurface& surface,
  const MedialAxisParameters& parameters, const std::vector<int>& sphereCounts,
  const std::function<bool()>& cancelled = {}, const std::function<void(double)>& progress = {});

/// Q-MAT's initial quadrics: every sphere gets the two tangent planes of each
/// slab it belongs to, through its own point of tangency, so a collapse keeps
/// the slabs' boundary surfaces where they are.
std::vector<SphereQuadric> slabTangentQuadrics(const MedialMesh& mesh);

/// The tangent planes where each sphere touches the surface: for sphere k,
/// the plane through every sample contacts[k][i] normal to the sphere there
/// (so the initial sphere has zero error), each of weight `weight`. Without
/// them a sphere in no slab (on a tube's axis) has no quadric, and its
/// collapses cannot tell where its end caps are.
std::vector<SphereQuadric> contactQuadrics(const MedialMesh& mesh,
  const std::vector<Vec3>& samples, const std::vector<std::vector<int>>& contacts, double weight);
} // namespace dmat
