#pragma once
// Fits the medial mesh to one frame: alternating local and global steps,
// stage 1 (centres) then stage 2 (centres and radii), METHOD.md "Global step";
// then, in rounds, the footprints updated on the fitted mesh and both stages
// again (FitParameters::footprintUpdates).
#include "dmat/ArapModel.h"
#include "dmat/Cancellation.h"
#include "dmat/FitParameters.h"
#include "dmat/GlobalStep.h"
#include "dmat/LocalStep.h"

#include <functional>
#include <memory>
#include <vector>

namespace dmat
{
struct FrameFit
{
  std::vector<Vec3> centers;
  std::vector<double> radii;
  RigidMotions motions;
  /// The footprints of the frame's vertices on the fitted mesh (u_ij in the
  /// primitives' reference orientation): the next frame's start.
  std::vector<Correspondence> correspondences;
  /// Per vertex: distance to the envelope of the fitted mesh.
  std::vector<double> vertexErrors;
  /// Rounds run (1 + footprint updates that were tried), the round kept (the
  /// one with the lowest mean error; -1: a measured start, see fit()) and
  /// each round's mean error (model units).
  int rounds = 0;
  int keptRound = 0;
  std::vector<double> roundErrors;
  int stage1Iterations = 0; ///< over all rounds
  int stage2Iterations = 0; ///< over all rounds
  double energy = 0.0; ///< E after the last step of the kept round
  /// E after every local and every global step, in order; non-increasing
  /// within each stage of each round (E changes with the footprints between
  /// rounds). stageStarts: the index in energyHistory where each stage run
  /// begins.
  std::vector<double> energyHistory;
  std::vector<int> stageStarts;
  /// Global steps of stage 2 in which the positivity bound of the radii was
  /// active (a radius held at the bound or the step shortened).
  int boundedSteps = 0;
  /// Radii at the bound (within 1e-12 relative) in the final result.
  int radiiAtBound = 0;
  /// Stage 2 let the envelope run away (envelopeRanAway, or 1.5 times stage
  /// 1's sampledEnvelopeError) in some round and that round kept its stage-1
  /// result; stage2Drops counts such rounds.
  bool stage2Rejected = false;
  int stage2Drops = 0;
  /// Stage-2 runs that ran away and were repeated with more damping (every
  /// repetition, over every round, and over both fits of a strong-prior
  /// refit, like the iteration counts).
  int dampingRetries = 0;
  /// The fit with updateArapWeight was not clean (its kept round dropped
  /// stage 2, or a sphere left the frame, see envelopeRanAway) and the frame
  /// was fitted again with arapWeight throughout: this is that fit.
  bool strongPriorRefit = false;
};

/// The mean distance to the envelope of every k-th vertex (at most 1000 of
/// them): a cheap check that a stage did not make the fit worse. `hints`
/// (empty, or a primitive per vertex likely to be near it, e.g. its
/// footprint's) only speed the queries up.
double sampledEnvelopeError(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Primitive>& primitives,
  const std::vector<int>& hints = {});

/// True when a sphere (centre +- radius, per axis) leaves the vertices'
/// bounding box grown by a tenth of its diagonal on every side: no medial
/// sphere of the frame can, so the fit has run along a direction E does not
/// constrain. Spheres at their positivity bound (radiusBounds, when given)
/// are not counted: they are as small as they may be.
bool envelopeRanAway(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<double>& radiusBounds = {});
/// The spheres that do so, ascending.
std::vector<int> spheresOutsideFrame(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::vector<double>& radiusBounds = {});

class FrameFitter
{
public:
  /// `reference`: the reference medial mesh (validated by the caller);
  /// `primitives`, `correspondences`: from the reference frame.
  FrameFitter(const MedialMesh& reference, std::vector<Primitive> primitives,
    std::vector<Correspondence> correspondences, const FitParameters& parameters);
  ~FrameFitter();

  /// Fits `vertices` (one frame, the correspondences' vertex order) starting
  /// from the spheres (centers, radii) and the reference frame's
  /// correspondences. `cancelled` is polled every iteration.
  FrameFit fit(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
    const std::vector<double>& radii, const std::function<bool()>& cancelled = {});
  /// The same starting from given correspondences (e.g. the neighbouring
  /// frame's FrameFit::correspondences). `startMeasured`: they are the
  /// footprints of `vertices` on the start spheres themselves, with rotations
  /// the identity (frameCorrespondences by the update rule), so the start is
  /// a candidate too: it is kept (keptRound -1) when no round beats it.
  FrameFit fit(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
    const std::vector<double>& radii, const std::vector<Correspondence>& correspondences,
    const std::function<bool()>& cancelled = {}, bool startMeasured = false);

  /// The model of the reference frame's correspondences.
  const ArapModel& model() const;
  const FitParameters& parameters() const { return parameters_; }
  /// The positivity bound of each radius.
  const std::vector<double>& radiusBounds() const { return radiusBounds_; }
  /// How many of `radii` are at their positivity bound (within 1e-12 relative).
  int radiiAtBound(const std::vector<double>& radii) const;
  /// `fit` kept its stage 2 and no sphere of it left the frame
  /// (spheresOutsideFrame with these bounds).
  bool isClean(const std::vector<Vec3>& vertices, const FrameFit& fit) const;

private:
  struct Solvers;
  FrameFit fitFrom(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
    const std::vector<double>& radii, const std::vector<Correspondence>* correspondences,
    const std::function<bool()>& cancelled, bool startMeasured);
  /// One fit of the frame, with w = `updateWeight` once its footprints are
  /// its own.
  FrameFit fitWithUpdateWeight(const std::vector<Vec3>& vertices,
    const std::vector<Vec3>& centers, const std::vector<double>& radii,
    const std::vector<Correspondence>* correspondences, const std::function<bool()>& cancelled,
    bool startMeasured, double updateWeight);
  struct Footprints;
  /// One stage (stage 1: withRadii false) of local and global steps from
  /// `state`, up to maxIterations; returns the iterations run.
  int runStage(const ArapModel& model, const FrameMoments& moments,
    const std::vector<Vec3>& vertices, bool withRadii, int maxIterations, double damping,
    FrameFit& state, const std::function<void()>& checkCancel);
  /// Stage 2 of one round from stage 1's result in `state`, rerun with more
  /// damping while the envelope runs away from the frame (past the bounds,
  /// or kRunAwayErrorRatio times `before`, the error before it), and kept at
  /// stage 1's result (stage2Rejected) when it still does; returns the
  /// footprints of what `state` ends with.
  Footprints runRadiiStage(const ArapModel& model, const FrameMoments& moments,
    const std::vector<Vec3>& vertices, int maxIterations, bool appendixFit, bool firstRound,
    double before, const std::vector<int>& hints, FrameFit& state,
    const std::function<void()>& checkCancel);
  /// Throws std::invalid_argument for a frame or start that does not match
  /// the reference's vertices and spheres.
  void checkStart(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
    const std::vector<double>& radii) const;
  /// The spheres, motions, energy and stage-2 outcome of `from` into `to`,
  /// as the result of `round` (-1: the start).
  static void keepSpheres(const FrameFit& from, int round, FrameFit& to);
  bool radiusGlobalStep(const ArapModel& model, const FrameMoments& moments,
    const std::vector<Vec3>& vertices, double energyBefore, double damping, FrameFit& state);
  Footprints measure(const std::vector<Vec3>& vertices, const FrameFit& state,
    const std::vector<int>& hints) const;
  /// The model of footprints on the frame itself, with `weight`.
  ArapModel buildUpdateModel(std::vector<Primitive> primitives,
    std::vector<Correspondence> correspondences, double weight) const;

  FitParameters parameters_;
  MedialMesh reference_;
  ArapModel referenceModel_;
  std::unique_ptr<Solvers> solvers_;
  std::vector<double> radiusBounds_;
};
} // namespace dmat
