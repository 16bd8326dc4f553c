#pragma once
// Parameters of the local/global fit (METHOD.md "Local step", "Global step").
#include "dmat/Correspondence.h"

namespace dmat
{
struct FitParameters
{
  /// w in Eq. (8). Must be positive: primitives without correspondences get
  /// their rotation, and untouched spheres their position, from W_j alone.
  double arapWeight = 1.0;
  /// Iteration cap of each stage (one iteration = a local and a global step).
  int maxIterations = 50;
  /// Stop a stage when the relative decrease of E over an iteration falls to
  /// or below this.
  double tolerance = 1e-6;
  /// Run stage 2 (centres and radii) after stage 1 (centres only).
  bool optimizeRadii = true;
  /// Radii are kept >= minRadiusRatio * (the sphere's reference radius).
  double minRadiusRatio = 1e-2;
  /// How a reference vertex picks its primitive.
  CorrespondenceRule correspondenceRule = CorrespondenceRule::SquaredDistance;

  /// Throws std::invalid_argument naming the offending parameter.
  void validate() const;
};
} // namespace dmat
