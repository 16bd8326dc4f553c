#pragma once
// The reference medial mesh of a fit whose last spheres are placed by the
// sequence (RefinementTarget::sequencePlacedSpheres): the reference frame's
// medial axis transform with N - K spheres, where that keeps the shape the
// N-sphere transform has.
#include "dmat/Cancellation.h"
#include "dmat/MedialAxisTransform.h"

#include <functional>

namespace dmat
{
/// The N - K sphere transform counts as having lost a part of the shape (a
/// leg, an ear: a branch its last collapses merged) when its mean error is
/// above this times the N-sphere transform's. Measured at N = 200, K = 20:
/// 0.998 to 1.08 on horse-gallop frame 0, the cat's compact poses, the
/// creatures and the tube; horse frame 0 at N = 100, K = 10: 1.70, where the
/// fit from 90 spheres was 23 % worse than from the 100-sphere transform.
constexpr double kLostPartRatio = 1.25;

struct PlacementReference
{
  MedialMesh mesh;          ///< the reference medial mesh to fit
  int placedSpheres = 0;    ///< K, the spheres the sequence places
  /// Refined mean errors (fractions of the diagonal) of the N - K and the N
  /// sphere transforms; 0 where not computed (K = 0 from the start).
  double reducedError = 0.0, fullError = 0.0;
  int reducedSpheres = 0;   ///< N - K of the transform compared; 0 where not computed
  bool lostPart = false;    ///< the N - K transform lost a part: K = 0
};

/// The reference medial mesh of `parameters.targetSpheres` (N) spheres of
/// which round(fraction N) (K, sequencePlacedSpheres) are to be placed by
/// the sequence: the N - K sphere transform of `surface`, or, when it lost a
/// part of the shape (kLostPartRatio), the N-sphere transform with K = 0.
/// K = 0 from the start (fraction 0, N below 20) computes the N-sphere
/// transform only. Throws like medialAxisTransform, and
/// std::invalid_argument for a fraction outside [0, 0.5].
PlacementReference placementReference(const TriangleSurface& surface,
  const MedialAxisParameters& parameters, double fraction,
  const std::function<bool()>& cancelled = {});
} // namespace dmat
