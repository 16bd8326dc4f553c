#pragma once
// Error-targeted refinement with one connectivity: after a fit, where a
// frame's error exceeds a target, spheres are added to the shared medial mesh
// (in the reference frame, so every frame gets the same new spheres), the
// sequence is refitted, and so on until every frame meets the target or the
// sphere budget is spent.
//
// A new sphere splits an edge of the medial mesh at its midpoint (centre and
// radius interpolated), with every slab over the edge split in two: the
// envelope is unchanged by the split (the new primitives' interpolated
// spheres are the old ones'), so a refit can only lower the error, and the
// new sphere gives the fit room where the error was.
#include "dmat/FitParameters.h"
#include "dmat/MedialMesh.h"
#include "dmat/SequenceFitter.h"

#include <string>
#include <vector>

namespace dmat
{
struct RefinementTarget
{
  /// Every frame's max error at most this (a fraction of the reference
  /// frame's bounding-box diagonal); 0: no target on the max.
  double maxError = 0.0;
  /// Every frame's mean error at most this; 0: no target on the mean.
  double meanError = 0.0;
  /// The sphere budget (0: twice the reference mesh's count).
  int maxSpheres = 0;
  /// Spheres added per refinement, as a fraction of the current count (at
  /// least one): fewer refits against a few spheres more than needed.
  double batchFraction = 0.05;
  /// Refit every frame after each refinement; by default only the frames
  /// above the target are refitted, the others keep their fit with the new
  /// spheres on their edges (the same envelope and errors).
  bool refitEveryFrame = false;
  /// Spheres placed by the sequence, before any target (0: none): the first
  /// refinements split this many of the primitives carrying the most squared
  /// error over every frame, in placementRounds rounds, each a refit of every
  /// frame. With a
  /// reference medial mesh of N - K spheres from the reference frame alone,
  /// K placed so make the N spheres cover the sequence, not one frame (see
  /// sequencePlacedSpheres()). Within the budget.
  int sequencePlacedSpheres = 0;
  /// In this many rounds (each a refit of every frame), each round's
  /// spheres where the error is after the previous round.
  int placementRounds = 2;

  /// Throws std::invalid_argument naming the offending value.
  void validate() const;
  bool any() const { return maxError > 0.0 || meanError > 0.0; }
};

/// The spheres of a reference medial mesh of `spheres` to place by the
/// sequence (RefinementTarget::sequencePlacedSpheres): round(fraction *
/// spheres), 0 below 20 spheres (a coarse mesh's spheres are its shape).
/// Throws std::invalid_argument for a fraction outside [0, 0.5].
int sequencePlacedSpheres(int spheres, double fraction);

/// One line of the spheres-against-error table.
struct RefinementStep
{
  int spheres = 0;
  double averageMean = 0.0, worstMean = 0.0; ///< over the frames
  double averageMax = 0.0, worstMax = 0.0;
  double seconds = 0.0; ///< of this step's fit
};

struct RefinedSequence
{
  MedialMesh reference; ///< the refined reference medial mesh
  SequenceResult fit;   ///< the fit of `reference`
  std::vector<RefinementStep> steps; ///< the first is the unrefined fit
  int placedSpheres = 0; ///< of RefinementTarget::sequencePlacedSpheres, those placed
  bool targetMet = false;
  /// Why the refinement stopped ("target met", or the budget and the
  /// frames still above the target).
  std::string message;
};

/// Where to split an edge (a, b): the new sphere is (1 - t) m_a + t m_b
/// (centre and radius), 0 < t < 1.
struct EdgeSplit
{
  int a = -1, b = -1;
  double t = 0.5;
};

/// Splits each edge of `splits` (each must be an edge of a primitive: a cone,
/// or a slab's side): a new sphere x, the edge list's (a, b) becomes (a, x),
/// (x, b), every triangle (a, b, c) becomes (a, x, c) and (x, b, c), with the
/// edge (x, c) where the edge list holds the triangles' edges. Edges are
/// split one after the other (so an edge of a sphere added by an earlier
/// split can be split too). Throws std::invalid_argument for an edge of no
/// primitive or t outside (0, 1).
MedialMesh splitEdges(const MedialMesh& mesh, const std::vector<EdgeSplit>& splits);

/// The same spheres moved to a frame: the split spheres interpolated from
/// that frame's spheres (the envelope is unchanged).
void addSplitSpheres(
  const std::vector<EdgeSplit>& splits, std::vector<Vec3>& centers, std::vector<double>& radii);

/// The primitives carrying the error, highest first, at most `count`: ranked
/// by the excess error of the vertices nearest them over every frame (sum of
/// (e - maxError)^2 over the vertices above maxError, and of e^2 in the
/// frames whose mean is above meanError), each with its worst vertex and the
/// frame of it. Lone spheres are left out (there is no edge to split).
struct ErrorCarrier
{
  int primitive = -1;
  int frame = -1;
  int vertex = -1;
  double score = 0.0;
};
std::vector<ErrorCarrier> primitivesCarryingTheError(
  const SequenceResult& fit, const RefinementTarget& target, int count);

/// The split of a primitive nearest a vertex's footprint on it (barycentric
/// `barycentric` over its spheres): a cone at the footprint, a slab on the
/// side opposite its smallest barycentric coordinate, at the footprint's
/// projection onto that side (t clamped to [0.1, 0.9]).
EdgeSplit splitNearFootprint(const Primitive& primitive, const Vec3& barycentric);

/// Fits the sequence with `reference`, then refines as above while a frame
/// misses the target and the budget allows: each primitive carrying the
/// error is split near the footprint of its worst vertex (in the frame of
/// that vertex). Each refit starts every frame from its previous fit with the
/// new spheres interpolated (the same envelope, kept when the refit does not
/// beat it), and after each refit the refined reference mesh is the
/// reference frame's fit (the new spheres' rest positions in the ARAP term
/// are where the fit moved them, not on the old edges). The refits of the
/// frames run side by side on the solver's threads (ParallelLoop.h), with
/// the same results on any count; frames.load and the callbacks are called
/// on one thread at a time, the callbacks on the calling thread only.
/// Throws like fitSequence.
RefinedSequence fitSequenceToTarget(const FrameSource& frames, const MedialMesh& reference,
  int referenceFrame, const FitParameters& parameters, const RefinementTarget& target,
  const SequenceCallbacks& callbacks = {});
} // namespace dmat
