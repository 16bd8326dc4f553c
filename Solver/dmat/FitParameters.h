#pragma once
// Parameters of the local/global fit (METHOD.md "Local step", "Global step").
#include "dmat/CorrespondenceRule.h"

#include <string>

namespace dmat
{
/// Where the fit of a frame other than the reference frame starts.
enum class FrameStart
{
  /// Its neighbour's fit, towards the reference frame (METHOD.md: the warm
  /// start of a smooth animation).
  Neighbour,
  /// The reference medial mesh carried to the frame by the surface's motion
  /// around each sphere (transferredCenters): a start that does not depend
  /// on the other frames (pose sets, large deformations).
  Transferred,
  /// The one of the two whose envelope is nearer the frame (mean distance
  /// of at most 1000 vertices).
  Better,
  /// Spheres given by the caller (SequenceFit::fitFrameFrom); reported only.
  Given,
};

/// "neighbour" / "transferred" / "better"; throws std::invalid_argument on
/// anything else.
FrameStart parseFrameStart(const std::string& name);
const char* frameStartName(FrameStart start);

struct FitParameters
{
  /// w in Eq. (8) while a frame is fitted to the reference frame's
  /// correspondences (the first round of the reference frame and of a start
  /// carried from it, and the appendix's fit throughout). Must be positive:
  /// primitives without correspondences get their rotation, and untouched
  /// spheres their position, from W_j alone. Those footprints are stale far
  /// from the reference frame, and the fit must lean on the rigidity of the
  /// primitives: one w for every round, 0.1 was the lowest mean error on
  /// horse-gallop, cat-poses, Data/creature and Data/bending-tube alike
  /// (0.03 let spheres no vertex holds drift); the appendix's fit
  /// (footprintUpdates 0) was measured best at 1 (METHOD.md).
  double arapWeight = 0.1;
  /// w in the rounds after a footprint update (and from a neighbour's fit,
  /// which brings its own): the footprints are then the frame's own, the
  /// data term says where each vertex's footprint is, and a weaker prior
  /// lets the primitives bend and stretch with the surface. 0.01 against one
  /// w of 0.1 (200 spheres, reference frame 0, sequence mean): horse-gallop
  /// 1.110e-3 (1.160e-3), cat-poses 2.183e-3 (2.896e-3), Data/creature,
  /// Data/creature-curl and Data/bending-tube 3.71e-5 (6.41e-5) all lower, and
  /// so is the mean of the per-frame max; one w of 0.01 in every round
  /// doubles the tube's error (1.16e-4), 0.003 after updates multiplies it by
  /// 11 (README "Filters and properties"). FrameFitter falls back to
  /// arapWeight where the weaker prior lets a sphere leave the frame.
  double updateArapWeight = 0.01;
  /// Levenberg-Marquardt damping lambda of the stage-2 solves
  /// (CenterRadiusSolver::solve) with footprint updates: steps along
  /// directions E hardly constrains stay short.
  double radiusDamping = 0.1;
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
  /// Footprint updates of a frame (METHOD.md keeps the reference frame's
  /// correspondences for the whole sequence; far from the reference frame
  /// their fixed barycentric coordinates no longer say where a vertex's
  /// footprint is). After stages 1 and 2, every vertex takes its footprint on
  /// the fitted mesh (its primitive by `updateRule`), and both stages run
  /// again, as long as the frame's mean error drops by more than
  /// `updateTolerance` (relative); the best round is kept. 0: the appendix's
  /// fit exactly (METHOD.md): the reference frame's correspondences for the
  /// whole sequence, every frame started from its neighbour's fit, stage 2
  /// undamped; frameStart and radiusDamping then do not apply.
  int footprintUpdates = 10;
  double updateTolerance = 1e-2;
  /// Rounds in a row without that decrease that are still tried.
  int updatePatience = 0;
  /// Iteration cap of each stage in the rounds after a footprint update (the
  /// first round runs to maxIterations): with the footprints moving, more
  /// iterations between updates only polish a stale target.
  int iterationsPerUpdate = 3;
  CorrespondenceRule updateRule = CorrespondenceRule::SignedDistance;
  FrameStart frameStart = FrameStart::Better;

  /// Throws std::invalid_argument naming the offending parameter.
  void validate() const;
};
} // namespace dmat
