#include "dmat/FrameFitter.h"

#include "dmat/ReconstructionError.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dmat
{
FrameFitter::FrameFitter(const MedialMesh& reference, std::vector<Primitive> primitives,
  std::vector<Correspondence> correspondences, const FitParameters& parameters)
  : parameters_(parameters)
{
  parameters_.validate();
  model_ = buildArapModel(
    reference, std::move(primitives), std::move(correspondences), parameters_.arapWeight);
  centerSolver_ = std::make_unique<CenterSolver>(model_);
  radiusSolver_ = std::make_unique<CenterRadiusSolver>();
  radiusBounds_.resize(reference.radii.size());
  for (std::size_t l = 0; l < reference.radii.size(); ++l)
  {
    radiusBounds_[l] = parameters_.minRadiusRatio * reference.radii[l];
  }
}

FrameFitter::~FrameFitter() = default;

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
} // namespace

double sampledEnvelopeError(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Primitive>& primitives)
{
  const std::size_t step = std::max<std::size_t>(1, vertices.size() / 1000);
  std::vector<Vec3> sample;
  for (std::size_t i = 0; i < vertices.size(); i += step)
  {
    sample.push_back(vertices[i]);
  }
  const std::vector<double> d = envelopeDistances(sample, centers, radii, primitives);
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
  Vec3 lo = vertices.front(), hi = lo;
  for (const Vec3& v : vertices)
  {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 margin = Vec3::Constant(0.1 * (hi - lo).norm());
  lo -= margin;
  hi += margin;
  for (std::size_t l = 0; l < centers.size(); ++l)
  {
    if (l < radiusBounds.size() && radii[l] <= radiusBounds[l] * (1.0 + 1e-9))
    {
      continue; // held at its positivity bound: as small as it may be
    }
    const Vec3 r = Vec3::Constant(radii[l]);
    if (!((centers[l] - r).cwiseMax(lo) == centers[l] - r) ||
      !((centers[l] + r).cwiseMin(hi) == centers[l] + r))
    {
      return true;
    }
  }
  return false;
}

bool FrameFitter::radiusGlobalStep(const FrameMoments& moments,
  const std::vector<Vec3>& vertices, double energyBefore, FrameFit& state)
{
  const int n = model_.sphereCount;
  // Untouched radii are not unknowns (Eq. 26 remark) and keep their value.
  std::vector<char> fixed(n);
  for (int l = 0; l < n; ++l)
  {
    fixed[l] = model_.radiusTouched[l] ? 0 : 1;
  }
  std::vector<Vec3> centers = state.centers;
  std::vector<double> radii = state.radii;
  if (!radiusSolver_->solve(model_, moments, state.motions, fixed, centers, radii))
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
    if (!radiusSolver_->solve(model_, moments, state.motions, fixed, centers, radii))
    {
      solvedHeld = false;
      break;
    }
  }
  if (solvedHeld && arapEnergy(model_, vertices, centers, radii, state.motions) <= energyBefore)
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

FrameFit FrameFitter::fit(const std::vector<Vec3>& vertices, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::function<bool()>& cancelled)
{
  if (vertices.size() != model_.correspondences.size())
  {
    throw std::invalid_argument("the frame has " + std::to_string(vertices.size()) +
      " vertices, the reference frame " + std::to_string(model_.correspondences.size()));
  }
  if (static_cast<int>(centers.size()) != model_.sphereCount ||
    static_cast<int>(radii.size()) != model_.sphereCount)
  {
    throw std::invalid_argument("starting spheres do not match the reference medial mesh");
  }
  FrameFit state;
  state.centers = centers;
  state.radii = radii;
  state.motions = identityMotions(model_);
  const FrameMoments moments = computeFrameMoments(model_, vertices);

  const auto energy = [&]() {
    return arapEnergy(model_, vertices, state.centers, state.radii, state.motions);
  };
  const auto checkCancel = [&]() {
    if (cancelled && cancelled())
    {
      throw FitCancelled();
    }
  };

  // One stage: iterate local + global until E's relative decrease over an
  // iteration is within the tolerance, or the cap.
  const auto runStage = [&](bool withRadii, int& iterations) {
    for (iterations = 0; iterations < parameters_.maxIterations;)
    {
      checkCancel();
      localStep(model_, moments, state.centers, state.radii, state.motions);
      const double afterLocal = energy();
      state.energyHistory.push_back(afterLocal);
      // E exists once rotations do: the first iteration measures its decrease
      // from the first local step, later ones from the previous iteration.
      const double before = iterations == 0 ? afterLocal : state.energy;
      if (withRadii)
      {
        if (radiusGlobalStep(moments, vertices, afterLocal, state))
        {
          ++state.boundedSteps;
        }
      }
      else
      {
        state.centers = centerSolver_->solve(model_, moments, state.radii, state.motions);
      }
      state.energy = energy();
      state.energyHistory.push_back(state.energy);
      ++iterations;
      if (converged(before, state.energy, parameters_.tolerance))
      {
        break;
      }
    }
  };
  runStage(false, state.stage1Iterations);
  if (parameters_.optimizeRadii)
  {
    const FrameFit afterStage1 = state;
    runStage(true, state.stage2Iterations);
    if (envelopeRanAway(vertices, state.centers, state.radii, radiusBounds_) ||
      sampledEnvelopeError(vertices, state.centers, state.radii, model_.primitives) >
        1.5 * sampledEnvelopeError(vertices, afterStage1.centers, afterStage1.radii, model_.primitives))
    {
      // E does not see every direction of stage 2 (a slab's spheres can
      // inflate along its tangent planes at no cost where few vertices
      // correspond, e.g. 200 spheres on a 626-vertex tube), so the envelope
      // can run away from the frame: outside it, or to 1.5 times stage 1's
      // error (measured on at most 1000 vertices). Then the frame keeps
      // stage 1's result. On horse-gallop stage 2 stays within 0.3% of
      // stage 1's error and is never dropped.
      // energyHistory keeps stage 2's steps (what was tried); energy is the
      // kept state's.
      const int iterations = state.stage2Iterations;
      std::vector<double> history = std::move(state.energyHistory);
      state = afterStage1;
      state.energyHistory = std::move(history);
      state.stage2Iterations = iterations;
      state.stage2Rejected = true;
    }
  }
  for (int l = 0; l < model_.sphereCount; ++l)
  {
    if (state.radii[l] <= radiusBounds_[l] * (1.0 + 1e-12))
    {
      ++state.radiiAtBound;
    }
  }
  return state;
}
} // namespace dmat
