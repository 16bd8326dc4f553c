#include "dmat/FrameFitter.h"

#include "dmat/Correspondence.h"
#include "dmat/ReconstructionError.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dmat
{
namespace
{
// The fit's safeguards, in one place (each is explained where it is used).
/// Vertices of the sampled envelope error, at most.
constexpr std::size_t kErrorSampleSize = 1000;
/// A sphere may reach this fraction of the frame's diagonal beyond its box.
constexpr double kBoxMargin = 0.1;
/// A stage 2 that raises the error to this multiple of the round's start ran away.
constexpr double kRunAwayErrorRatio = 1.5;
/// ... and above this fraction of the frame's diagonal: below it the errors
/// are rounding (an exact fit, e.g. a capsule: 4e-17 after 2e-17 is no run-away).
constexpr double kRunAwayErrorFloor = 1e-12;
/// Retries of a run-away stage 2, each with kDampingGrowth times the damping
/// (at least kRetryDamping), before it is dropped.
constexpr int kStage2Retries = 3;
constexpr double kDampingGrowth = 10.0;
constexpr double kRetryDamping = 1e-2;
/// Relative slack of "held at its positivity bound" (rounding of the bound).
constexpr double kAtBoundSlack = 1e-9;
constexpr double kReportedAtBoundSlack = 1e-12;
} // namespace

namespace
{
/// Relative decrease test of a stage; a vanishing energy has converged.
bool converged(double before, double after, double tolerance)
{
  if (!(before > std::numeric_limits<double>::min()))
  {
    return true;
  }
  return (before - after) <= tolerance * before;
}

double meanOf(const std::vector<double>& values)
{
  double sum = 0.0;
  for (double x : values)
  {
    sum += x;
  }
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}
} // namespace

/// The two global-step solvers, shared by every model of the fitter (their
/// patterns depend on the primitives only); the stage-1 matrix is factored
/// for one model at a time.
struct FrameFitter::Solvers
{
  explicit Solvers(const ArapModel& model) : center(model) {}
  CenterSolver center;
  CenterRadiusSolver radius;
  const ArapModel* factored = nullptr; ///< the model the stage-1 matrix is factored for
};

/// The footprints of a frame's vertices on a fitted mesh and the vertices'
/// distances to its envelope.
struct FrameFitter::Footprints
{
  std::vector<Correspondence> correspondences;
  std::vector<double> errors;
  double mean = 0.0;
};

FrameFitter::FrameFitter(const MedialMesh& reference, std::vector<Primitive> primitives,
  std::vector<Correspondence> correspondences, const FitParameters& parameters)
  : parameters_(parameters)
  , reference_(reference)
{
  parameters_.validate();
  referenceModel_ = buildArapModel(
    reference_, std::move(primitives), std::move(correspondences), parameters_.arapWeight);
  solvers_ = std::make_unique<Solvers>(referenceModel_);
  solvers_->factored = &referenceModel_;
  radiusBounds_.resize(reference.radii.size());
  for (std::size_t l = 0; l < reference.radii.size(); ++l)
  {
    radiusBounds_[l] = parameters_.minRadiusRatio * reference.radii[l];
  }
}

FrameFitter::~FrameFitter() = default;

const ArapModel& FrameFitter::model() const { return referenceModel_; }

ArapModel FrameFitter::buildUpdateModel(std::vector<Primitive> primitives,
  std::vector<Correspondence> correspondences, double weight) const
{
  return buildArapModel(reference_, std::move(primitives), std::move(correspondences), weight);
}

double sampledEnvelopeError(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Primitive>& primitives,
  const std::vector<int>& hints)
{
  if (!hints.empty() && hints.size() != vertices.size())
  {
    throw std::invalid_argument("sampledEnvelopeError: one hint per vertex expected");
  }
  const std::size_t step = std::max<std::size_t>(1, vertices.size() / kErrorSampleSize);
  std::vector<Vec3> sample;
  std::vector<int> sampleHints;
  for (std::size_t i = 0; i < vertices.size(); i += step)
  {
    sample.push_back(vertices[i]);
    if (!hints.empty())
    {
      sampleHints.push_back(hints[i]);
    }
  }
  // Without a hint a query starts from no candidate and prunes little:
  // measured, these samples took a third of the horse's query time.
  const std::vector<double> d = envelopeDistances(sample, centers, radii, primitives, sampleHints);
  double sum = 0.0;
  for (double x : d)
  {
    sum += x;
  }
  return d.empty() ? 0.0 : sum / static_cast<double>(d.size());
}

bool envelopeRanAway(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<double>& radiusBounds)
{
  return !spheresOutsideFrame(vertices, centers, radii, radiusBounds).empty();
}

std::vector<int> spheresOutsideFrame(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::vector<double>& radiusBounds)
{
  std::vector<int> outside;
  Vec3 lo = vertices.front(), hi = lo;
  for (const Vec3& v : vertices)
  {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 margin = Vec3::Constant(kBoxMargin * (hi - lo).norm());
  lo -= margin;
  hi += margin;
  for (std::size_t l = 0; l < centers.size(); ++l)
  {
    if (l < radiusBounds.size() && radii[l] <= radiusBounds[l] * (1.0 + kAtBoundSlack))
    {
      continue; // held at its positivity bound: as small as it may be
    }
    const Vec3 r = Vec3::Constant(radii[l]);
    if (!((centers[l] - r).cwiseMax(lo) == centers[l] - r) ||
      !((centers[l] + r).cwiseMin(hi) == centers[l] + r))
    {
      outside.push_back(static_cast<int>(l));
    }
  }
  return outside;
}

bool FrameFitter::radiusGlobalStep(const ArapModel& model, const FrameMoments& moments,
  const std::vector<Vec3>& vertices, double energyBefore, double damping, FrameFit& state)
{
  Solvers& solvers = *solvers_;
  const int n = model.sphereCount;
  // Untouched radii are not unknowns (Eq. (26) remark) and keep their value.
  std::vector<char> fixed(n);
  for (int l = 0; l < n; ++l)
  {
    fixed[l] = model.radiusTouched[l] ? 0 : 1;
  }
  std::vector<Vec3> centers = state.centers;
  std::vector<double> radii = state.radii;
  if (!solvers.radius.solve(model, moments, state.motions, fixed, centers, radii, damping))
  {
    throw std::runtime_error("stage 2 matrix could not be factored");
  }
  const auto violates = [&](int l) { return !fixed[l] && !(radii[l] >= radiusBounds_[l]); };
  bool anyViolation = false;
  for (int l = 0; l < n; ++l)
  {
    anyViolation = anyViolation || violates(l);
  }
  if (!anyViolation)
  {
    state.centers = std::move(centers);
    state.radii = std::move(radii);
    return false;
  }
  const std::vector<Vec3> freeCenters = centers;
  const std::vector<double> freeRadii = radii;

  // Hold each offending radius at its bound and re-solve the rest, until no
  // free radius violates (each pass fixes at least one more, so this ends).
  std::vector<double> heldRadii = state.radii;
  bool solvedHeld = true;
  while (true)
  {
    bool added = false;
    for (int l = 0; l < n; ++l)
    {
      if (violates(l))
      {
        fixed[l] = 1;
        heldRadii[l] = radiusBounds_[l];
        added = true;
      }
    }
    if (!added)
    {
      break;
    }
    centers = state.centers;
    radii = heldRadii;
    if (!solvers.radius.solve(model, moments, state.motions, fixed, centers, radii, damping))
    {
      solvedHeld = false;
      break;
    }
  }
  if (solvedHeld && arapEnergy(model, vertices, centers, radii, state.motions) <= energyBefore)
  {
    state.centers = std::move(centers);
    state.radii = std::move(radii);
    return true;
  }
  // Otherwise the largest step towards the unconstrained minimiser that keeps
  // every radius valid; E is convex along it, so it cannot rise.
  double step = 1.0;
  for (int l = 0; l < n; ++l)
  {
    if (freeRadii[l] < radiusBounds_[l])
    {
      const double room = state.radii[l] - radiusBounds_[l];
      const double drop = state.radii[l] - freeRadii[l];
      step = std::min(step, drop > 0.0 ? std::max(0.0, room / drop) : 0.0);
    }
  }
  for (int l = 0; l < n; ++l)
  {
    state.centers[l] += step * (freeCenters[l] - state.centers[l]);
    state.radii[l] = std::max(radiusBounds_[l], state.radii[l] + step * (freeRadii[l] - state.radii[l]));
  }
  return true;
}

int FrameFitter::runStage(const ArapModel& model, const FrameMoments& moments,
  const std::vector<Vec3>& vertices, bool withRadii, int maxIterations, double damping,
  FrameFit& state, const std::function<void()>& checkCancel)
{
  if (solvers_->factored != &model)
  {
    solvers_->center.factor(model);
    solvers_->factored = &model;
  }
  const auto energy = [&]() {
    return arapEnergy(model, vertices, state.centers, state.radii, state.motions);
  };
  // Iterate local + global until E's relative decrease over an iteration is
  // within the tolerance, or the cap. E never rises: each step minimises it
  // over its own block (the damped stage-2 solve included).
  state.stageStarts.push_back(static_cast<int>(state.energyHistory.size()));
  int iterations = 0;
  double previous = 0.0;
  while (iterations < maxIterations)
  {
    checkCancel();
    localStep(model, moments, state.centers, state.radii, state.motions);
    const double afterLocal = energy();
    state.energyHistory.push_back(afterLocal);
    // E exists once rotations do: the first iteration measures its decrease
    // from the first local step, later ones from the previous iteration.
    const double before = iterations == 0 ? afterLocal : previous;
    if (withRadii)
    {
      if (radiusGlobalStep(model, moments, vertices, afterLocal, damping, state))
      {
        ++state.boundedSteps;
      }
    }
    else
    {
      state.centers = solvers_->center.solve(model, moments, state.radii, state.motions);
    }
    state.energy = energy();
    previous = state.energy;
    state.energyHistory.push_back(state.energy);
    ++iterations;
    if (converged(before, state.energy, parameters_.tolerance))
    {
      break;
    }
  }
  return iterations;
}

FrameFitter::Footprints FrameFitter::measure(const std::vector<Vec3>& vertices,
  const FrameFit& state, const std::vector<int>& hints) const
{
  Footprints result;
  const std::vector<Primitive>& primitives = referenceModel_.primitives;
  result.correspondences = frameCorrespondences(vertices, state.centers, state.radii, primitives,
    state.motions.rotations, parameters_.updateRule, hints);
  if (parameters_.updateRule == CorrespondenceRule::SignedDistance)
  {
    // The smallest signed distance is the distance to the envelope.
    result.errors.resize(result.correspondences.size());
    for (std::size_t i = 0; i < result.errors.size(); ++i)
    {
      result.errors[i] = std::abs(result.correspondences[i].signedDistance);
    }
  }
  else
  {
    result.errors = envelopeDistances(vertices, state.centers, state.radii, primitives, hints);
  }
  result.mean = meanOf(result.errors);
  return result;
}

FrameFit FrameFitter::fit(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::function<bool()>& cancelled)
{
  return fitFrom(vertices, centers, radii, nullptr, cancelled, false);
}

FrameFit FrameFitter::fit(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Correspondence>& correspondences,
  const std::function<bool()>& cancelled, bool startMeasured)
{
  if (correspondences.size() != referenceModel_.correspondences.size())
  {
    throw std::invalid_argument("the start has " + std::to_string(correspondences.size()) +
      " correspondences, the reference frame " +
      std::to_string(referenceModel_.correspondences.size()));
  }
  return fitFrom(vertices, centers, radii, &correspondences, cancelled, startMeasured);
}

FrameFit FrameFitter::fitFrom(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::vector<Correspondence>* correspondences, const std::function<bool()>& cancelled,
  bool startMeasured)
{
  FrameFit fit = fitWithUpdateWeight(vertices, centers, radii, correspondences, cancelled,
    startMeasured, parameters_.updateArapWeight);
  if (parameters_.footprintUpdates == 0 || parameters_.updateArapWeight == parameters_.arapWeight)
  {
    return fit;
  }
  // The weaker prior of the frame's own footprints can let a sphere that the
  // data hardly holds (its vertices' coordinates on it near 0) drift out of
  // the frame, in stage 1 or in a stage 2 past its damping retries
  // (measured: the cat with Q-MAT's mesh of pose 1, poses 3, 4 and 7 dropped
  // stage 2 without this refit). Such a frame is fitted again with the
  // reference frame's w throughout, whose fit is kept.
  if (isClean(vertices, fit))
  {
    return fit;
  }
  FrameFit strong = fitWithUpdateWeight(
    vertices, centers, radii, correspondences, cancelled, startMeasured, parameters_.arapWeight);
  strong.strongPriorRefit = true;
  strong.stage1Iterations += fit.stage1Iterations;
  strong.stage2Iterations += fit.stage2Iterations;
  strong.dampingRetries += fit.dampingRetries;
  return strong;
}

bool FrameFitter::isClean(const std::vector<Vec3>& vertices, const FrameFit& fit) const
{
  return !fit.stage2Rejected &&
    spheresOutsideFrame(vertices, fit.centers, fit.radii, radiusBounds_).empty();
}

FrameFit FrameFitter::fitWithUpdateWeight(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::vector<Correspondence>* correspondences, const std::function<bool()>& cancelled,
  bool startMeasured, double updateWeight)
{
  checkStart(vertices, centers, radii);
  const auto checkCancel = [&]() {
    if (cancelled && cancelled())
    {
      throw FitCancelled();
    }
  };
  const std::vector<Primitive>& primitives = referenceModel_.primitives;
  FrameFit state;
  state.centers = centers;
  state.radii = radii;
  state.motions = identityMotions(referenceModel_);

  // The model of the current footprints: the reference frame's, unless the
  // start brings its own, then one per round (two slots, so that the
  // previous one stays valid while the next is built).
  ArapModel roundModels[2];
  int current = 0;
  const ArapModel* model = &referenceModel_;
  if (correspondences)
  {
    roundModels[current] = buildUpdateModel(primitives, *correspondences, updateWeight);
    model = &roundModels[current];
    solvers_->factored = nullptr; // the slot may hold an earlier fit's model
  }
  std::vector<int> hints(vertices.size());
  const auto setHints = [&](const std::vector<Correspondence>& from) {
    for (std::size_t i = 0; i < hints.size(); ++i)
    {
      hints[i] = from[i].primitive;
    }
  };
  setHints(model->correspondences);

  const int rounds = 1 + parameters_.footprintUpdates;
  FrameFit best;
  Footprints bestFootprints;
  bestFootprints.mean = std::numeric_limits<double>::infinity();
  if (correspondences && startMeasured &&
    parameters_.updateRule == CorrespondenceRule::SignedDistance)
  {
    // The start is a candidate: its footprints' signed distances are its
    // vertices' distances to the envelope.
    keepSpheres(state, -1, best);
    bestFootprints.correspondences = *correspondences;
    bestFootprints.errors.resize(correspondences->size());
    for (std::size_t i = 0; i < correspondences->size(); ++i)
    {
      bestFootprints.errors[i] = std::abs((*correspondences)[i].signedDistance);
    }
    bestFootprints.mean = meanOf(bestFootprints.errors);
  }
  // With footprint updates, a start that is a fit already (a neighbouring
  // frame's, carried here, or the reference mesh moved rigidly) is measured
  // too and kept if no round beats it: the rounds' local minima can be worse
  // than where they started (measured: a low ARAP weight on the 626-vertex
  // tube at 200 spheres, frame 8 from frame 7's fit, 1.2e-2 of the diagonal
  // after the rounds against ~1e-4 at the start). It takes no part in when
  // the rounds stop.
  FrameFit fallback;
  Footprints fallbackFootprints;
  fallbackFootprints.mean = std::numeric_limits<double>::infinity();
  if (rounds > 1 && best.keptRound != -1 &&
    parameters_.updateRule == CorrespondenceRule::SignedDistance)
  {
    checkCancel();
    keepSpheres(state, -1, fallback);
    fallback.energy = arapEnergy(*model, vertices, state.centers, state.radii, state.motions);
    fallbackFootprints = measure(vertices, state, hints);
  }
  int stale = 0; // rounds in a row without a decrease of the mean error
  for (int round = 0; round < rounds; ++round)
  {
    // The first round, from the start's footprints, runs stage 1 to
    // convergence; when footprint updates follow, stage 2 waits for current
    // footprints (with stale ones, far from the reference frame, it inflates
    // spheres into surface that belongs to other primitives).
    // A start that brings its own (current) footprints, a neighbouring
    // frame's fit, is already an update round.
    const bool updateRound = round > 0 || (correspondences && rounds > 1);
    const int maxIterations =
      updateRound ? parameters_.iterationsPerUpdate : parameters_.maxIterations;
    const FrameMoments moments = computeFrameMoments(*model, vertices);
    state.stage1Iterations +=
      runStage(*model, moments, vertices, false, maxIterations, 0.0, state, checkCancel);
    state.stage2Rejected = false;
    Footprints footprints;
    if (parameters_.optimizeRadii && (updateRound || rounds == 1))
    {
      const bool appendixFit = rounds == 1;
      const double before = appendixFit || round == 0
        ? sampledEnvelopeError(vertices, state.centers, state.radii, primitives, hints)
        : bestFootprints.mean;
      footprints = runRadiiStage(*model, moments, vertices, maxIterations, appendixFit,
        round == 0, before, hints, state, checkCancel);
    }
    else
    {
      checkCancel();
      footprints = measure(vertices, state, hints);
    }
    state.rounds = round + 1;
    state.roundErrors.push_back(footprints.mean);
    const bool improved = (round == 0 && best.keptRound != -1) ||
      footprints.mean < bestFootprints.mean * (1.0 - parameters_.updateTolerance);
    std::vector<Correspondence> next =
      round + 1 < rounds ? footprints.correspondences : std::vector<Correspondence>();
    if (footprints.mean < bestFootprints.mean)
    {
      keepSpheres(state, round, best);
      bestFootprints = std::move(footprints);
    }
    stale = improved ? 0 : stale + 1;
    if (stale > parameters_.updatePatience || round + 1 == rounds)
    {
      break;
    }
    setHints(next);
    current = 1 - current;
    roundModels[current] = buildUpdateModel(primitives, std::move(next), updateWeight);
    model = &roundModels[current];
    solvers_->factored = nullptr;
  }
  if (solvers_->factored != &referenceModel_)
  {
    solvers_->factored = nullptr; // the round models die here
  }
  if (fallbackFootprints.mean < bestFootprints.mean)
  {
    best = std::move(fallback);
    bestFootprints = std::move(fallbackFootprints);
  }
  // The totals of every round; the spheres of the best one.
  keepSpheres(best, best.keptRound, state);
  state.correspondences = std::move(bestFootprints.correspondences);
  state.vertexErrors = std::move(bestFootprints.errors);
  state.radiiAtBound = radiiAtBound(state.radii);
  return state;
}

void FrameFitter::checkStart(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii) const
{
  if (vertices.size() != referenceModel_.correspondences.size())
  {
    throw std::invalid_argument("the frame has " + std::to_string(vertices.size()) +
      " vertices, the reference frame " + std::to_string(referenceModel_.correspondences.size()));
  }
  if (static_cast<int>(centers.size()) != referenceModel_.sphereCount ||
    static_cast<int>(radii.size()) != referenceModel_.sphereCount)
  {
    throw std::invalid_argument("starting spheres do not match the reference medial mesh");
  }
}

int FrameFitter::radiiAtBound(const std::vector<double>& radii) const
{
  int count = 0;
  for (int l = 0; l < referenceModel_.sphereCount; ++l)
  {
    if (radii[l] <= radiusBounds_[l] * (1.0 + kReportedAtBoundSlack))
    {
      ++count;
    }
  }
  return count;
}

void FrameFitter::keepSpheres(const FrameFit& from, int round, FrameFit& to)
{
  to.centers = from.centers;
  to.radii = from.radii;
  to.motions = from.motions;
  to.energy = from.energy;
  to.stage2Rejected = from.stage2Rejected;
  to.keptRound = round;
}

FrameFitter::Footprints FrameFitter::runRadiiStage(const ArapModel& model,
  const FrameMoments& moments, const std::vector<Vec3>& vertices, int maxIterations,
  bool appendixFit, bool firstRound, double before, const std::vector<int>& hints,
  FrameFit& state, const std::function<void()>& checkCancel)
{
  // E does not see every direction of stage 2 (a slab's spheres can inflate
  // along its tangent planes at no cost where few vertices correspond, e.g.
  // 200 spheres on a 626-vertex tube; a sphere can swallow surface that
  // corresponds to other primitives), so the envelope can run away from the
  // frame: outside it, or to 1.5 times the error before (stage 1's on at
  // most 1000 vertices in the appendix's fit, else the previous round's).
  // Then stage 2 runs again from stage 1's result with ten times the damping
  // (a trust region), up to three times; if it still runs away the round
  // keeps stage 1's result (stage2Rejected). energyHistory keeps every try.
  const std::vector<Primitive>& primitives = referenceModel_.primitives;
  const FrameFit stage1 = state;
  // The appendix's fit (no footprint updates) takes the undamped step.
  double damping = appendixFit ? 0.0 : parameters_.radiusDamping;
  const double floor = kRunAwayErrorFloor * boundingBoxDiagonal(vertices);
  const auto raised = [&](double error) {
    return error > kRunAwayErrorRatio * before && error > floor;
  };
  for (int attempt = 0;; ++attempt)
  {
    state.stage2Iterations +=
      runStage(model, moments, vertices, true, maxIterations, damping, state, checkCancel);
    checkCancel();
    bool ranAway = envelopeRanAway(vertices, state.centers, state.radii, radiusBounds_);
    if (!ranAway && (appendixFit || firstRound))
    {
      ranAway = raised(sampledEnvelopeError(vertices, state.centers, state.radii, primitives, hints));
    }
    Footprints footprints;
    if (!ranAway)
    {
      footprints = measure(vertices, state, hints);
      ranAway = !appendixFit && !firstRound && raised(footprints.mean);
    }
    if (!ranAway)
    {
      return footprints;
    }
    // Back to stage 1's result, keeping the counts of the work done.
    const int s1 = state.stage1Iterations, s2 = state.stage2Iterations;
    const int bounded = state.boundedSteps, retries = state.dampingRetries;
    std::vector<double> history = std::move(state.energyHistory);
    std::vector<int> starts = std::move(state.stageStarts);
    state = stage1;
    state.stage1Iterations = s1;
    state.stage2Iterations = s2;
    state.boundedSteps = bounded;
    state.dampingRetries = retries;
    state.energyHistory = std::move(history);
    state.stageStarts = std::move(starts);
    if (attempt == kStage2Retries)
    {
      state.stage2Rejected = true;
      ++state.stage2Drops;
      return measure(vertices, state, hints);
    }
    ++state.dampingRetries;
    damping = std::max(kDampingGrowth * damping, kRetryDamping);
  }
}
} // namespace dmat
