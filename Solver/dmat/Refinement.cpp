#include "dmat/Refinement.h"

#include "dmat/Footprint.h"
#include "dmat/ParallelLoop.h"
#include "dmat/Timing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <unordered_set>

namespace dmat
{
namespace
{
bool sameEdge(const Edge& e, int a, int b)
{
  return (e[0] == a && e[1] == b) || (e[0] == b && e[1] == a);
}

bool hasEdge(const std::vector<Edge>& edges, int a, int b)
{
  return std::any_of(edges.begin(), edges.end(), [&](const Edge& e) { return sameEdge(e, a, b); });
}

bool triangleHas(const Triangle& t, int a, int b)
{
  const auto has = [&](int v) { return t[0] == v || t[1] == v || t[2] == v; };
  return has(a) && has(b);
}

RefinementStep stepOf(const SequenceResult& fit, int spheres, double seconds)
{
  RefinementStep step;
  step.spheres = spheres;
  step.seconds = seconds;
  for (const FrameResult& f : fit.frames)
  {
    step.averageMean += f.errors.mean / fit.frames.size();
    step.averageMax += f.errors.max / fit.frames.size();
    step.worstMean = std::max(step.worstMean, f.errors.mean);
    step.worstMax = std::max(step.worstMax, f.errors.max);
  }
  return step;
}

/// The frames whose mean or max misses the target.
std::vector<int> framesAboveTarget(const SequenceResult& fit, const RefinementTarget& target)
{
  std::vector<int> frames;
  for (const FrameResult& f : fit.frames)
  {
    if ((target.maxError > 0.0 && f.errors.max > target.maxError) ||
      (target.meanError > 0.0 && f.errors.mean > target.meanError))
    {
      frames.push_back(f.frame);
    }
  }
  return frames;
}
} // namespace

void RefinementTarget::validate() const
{
  if (!(maxError >= 0.0) || !std::isfinite(maxError) || !(meanError >= 0.0) ||
    !std::isfinite(meanError))
  {
    throw std::invalid_argument("the target errors must be finite and >= 0");
  }
  if (maxSpheres < 0)
  {
    throw std::invalid_argument(
      "the sphere budget must be >= 0 (got " + std::to_string(maxSpheres) + ")");
  }
  if (sequencePlacedSpheres < 0)
  {
    throw std::invalid_argument("the spheres placed by the sequence must be >= 0 (got " +
      std::to_string(sequencePlacedSpheres) + ")");
  }
  if (placementRounds < 1)
  {
    throw std::invalid_argument("the placement rounds must be >= 1 (got " +
      std::to_string(placementRounds) + ")");
  }
  if (!(batchFraction > 0.0) || !(batchFraction <= 1.0))
  {
    throw std::invalid_argument("the refinement batch fraction must be in (0, 1]");
  }
}

int sequencePlacedSpheres(int spheres, double fraction)
{
  if (!(fraction >= 0.0) || !(fraction <= 0.5))
  {
    throw std::invalid_argument(
      "the fraction of spheres placed by the sequence must be in [0, 0.5] (got " +
      std::to_string(fraction) + ")");
  }
  return spheres < 20 ? 0 : static_cast<int>(std::lround(fraction * spheres));
}

MedialMesh splitEdges(const MedialMesh& mesh, const std::vector<EdgeSplit>& splits)
{
  MedialMesh m = mesh;
  const bool listsTriangleEdges = !mesh.triangles.empty() && [&]() {
    for (const Triangle& t : mesh.triangles)
    {
      if (!hasEdge(mesh.edges, t[0], t[1]))
      {
        return false;
      }
    }
    return true;
  }();
  for (const EdgeSplit& split : splits)
  {
    const int a = split.a, b = split.b;
    const int n = m.sphereCount();
    const std::string name = "(" + std::to_string(a) + ", " + std::to_string(b) + ")";
    if (a < 0 || b < 0 || a >= n || b >= n || a == b)
    {
      throw std::invalid_argument("splitEdges: " + name + " is not an edge of the medial mesh");
    }
    if (!(split.t > 0.0) || !(split.t < 1.0))
    {
      throw std::invalid_argument("splitEdges: the split of " + name + " is not inside it");
    }
    std::vector<std::size_t> over;
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
    {
      if (triangleHas(m.triangles[t], a, b))
      {
        over.push_back(t);
      }
    }
    const auto listed = std::find_if(
      m.edges.begin(), m.edges.end(), [&](const Edge& e) { return sameEdge(e, a, b); });
    if (over.empty() && listed == m.edges.end())
    {
      throw std::invalid_argument("splitEdges: " + name + " is not an edge of the medial mesh");
    }
    const int x = n;
    m.centers.push_back((1.0 - split.t) * m.centers[a] + split.t * m.centers[b]);
    m.radii.push_back((1.0 - split.t) * m.radii[a] + split.t * m.radii[b]);
    if (listed != m.edges.end())
    {
      *listed = Edge{a, x};
      m.edges.push_back(Edge{x, b});
    }
    for (std::size_t t : over)
    {
      Triangle first = m.triangles[t];
      Triangle second = first;
      int c = -1;
      for (int k = 0; k < 3; ++k)
      {
        if (first[k] != a && first[k] != b)
        {
          c = first[k];
        }
        if (first[k] == b)
        {
          first[k] = x;
        }
        if (second[k] == a)
        {
          second[k] = x;
        }
      }
      m.triangles[t] = first;
      m.triangles.push_back(second);
      if (listsTriangleEdges)
      {
        m.edges.push_back(Edge{x, c});
      }
    }
  }
  return m;
}

void addSplitSpheres(
  const std::vector<EdgeSplit>& splits, std::vector<Vec3>& centers, std::vector<double>& radii)
{
  for (const EdgeSplit& split : splits)
  {
    centers.push_back((1.0 - split.t) * centers[split.a] + split.t * centers[split.b]);
    radii.push_back((1.0 - split.t) * radii[split.a] + split.t * radii[split.b]);
  }
}

std::vector<ErrorCarrier> primitivesCarryingTheError(
  const SequenceResult& fit, const RefinementTarget& target, int count)
{
  const std::vector<Primitive>& primitives = fit.primitives;
  std::vector<ErrorCarrier> carriers(primitives.size());
  std::vector<double> worst(primitives.size(), 0.0);
  const double maxAbsolute = target.maxError * fit.referenceDiagonal;
  for (const FrameResult& f : fit.frames)
  {
    const bool meanMissed = target.meanError > 0.0 && f.errors.mean > target.meanError;
    for (std::size_t i = 0; i < f.vertexErrors.size() && i < f.vertexPrimitives.size(); ++i)
    {
      const double e = f.vertexErrors[i];
      double excess = 0.0;
      if (target.maxError > 0.0 && e > maxAbsolute)
      {
        excess = (e - maxAbsolute) * (e - maxAbsolute);
      }
      if (meanMissed)
      {
        excess += e * e;
      }
      const int j = f.vertexPrimitives[i];
      if (excess > 0.0 && j >= 0 && j < static_cast<int>(carriers.size()))
      {
        carriers[j].score += excess;
        if (excess > worst[j])
        {
          worst[j] = excess;
          carriers[j].frame = f.frame;
          carriers[j].vertex = static_cast<int>(i);
        }
      }
    }
  }
  for (std::size_t j = 0; j < carriers.size(); ++j)
  {
    carriers[j].primitive = static_cast<int>(j);
  }
  std::vector<ErrorCarrier> ranked;
  for (const ErrorCarrier& c : carriers)
  {
    if (c.score > 0.0 && primitives[c.primitive].size >= 2)
    {
      ranked.push_back(c);
    }
  }
  std::stable_sort(ranked.begin(), ranked.end(),
    [](const ErrorCarrier& p, const ErrorCarrier& q) { return p.score > q.score; });
  if (static_cast<int>(ranked.size()) > count)
  {
    ranked.resize(count);
  }
  return ranked;
}

EdgeSplit splitNearFootprint(const Primitive& primitive, const Vec3& barycentric)
{
  EdgeSplit split;
  if (primitive.size == 2)
  {
    split.a = primitive.spheres[0];
    split.b = primitive.spheres[1];
    split.t = barycentric[1];
  }
  else if (primitive.size == 3)
  {
    // The side opposite the smallest coordinate: the one the footprint is
    // nearest; the footprint's coordinates on it, renormalised.
    int smallest = 0;
    for (int k = 1; k < 3; ++k)
    {
      if (barycentric[k] < barycentric[smallest])
      {
        smallest = k;
      }
    }
    const int u = (smallest + 1) % 3, v = (smallest + 2) % 3;
    split.a = primitive.spheres[u];
    split.b = primitive.spheres[v];
    const double sum = barycentric[u] + barycentric[v];
    split.t = sum > 0.0 ? barycentric[v] / sum : 0.5;
  }
  else
  {
    throw std::invalid_argument("splitNearFootprint: a lone sphere has no edge to split");
  }
  split.t = std::min(0.9, std::max(0.1, split.t));
  return split;
}

namespace
{
/// Each carrier's primitive split near the footprint of its worst vertex, in
/// the frame of that vertex (one split per edge).
std::vector<EdgeSplit> splitsNearWorstVertices(
  const FrameSource& frames, const SequenceResult& fit, const std::vector<ErrorCarrier>& carriers)
{
  std::vector<EdgeSplit> splits;
  std::unordered_set<std::uint64_t> taken;
  std::vector<int> needed;
  for (const ErrorCarrier& c : carriers)
  {
    needed.push_back(c.frame);
  }
  std::sort(needed.begin(), needed.end());
  needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
  for (int k : needed)
  {
    const TriangleSurface surface = frames.load(k);
    const FrameResult& f = fit.frames[k];
    for (const ErrorCarrier& c : carriers)
    {
      if (c.frame != k)
      {
        continue;
      }
      const Primitive& p = fit.primitives[c.primitive];
      const Footprint footprint =
        primitiveFootprint(surface.vertices[c.vertex], p, f.centers, f.radii);
      const EdgeSplit split = splitNearFootprint(p, footprint.barycentric);
      if (taken.insert(edgeKey(split.a, split.b)).second)
      {
        splits.push_back(split);
      }
    }
  }
  return splits;
}
} // namespace

RefinedSequence fitSequenceToTarget(const FrameSource& frames, const MedialMesh& reference,
  int referenceFrame, const FitParameters& parameters, const RefinementTarget& target,
  const SequenceCallbacks& callbacks)
{
  target.validate();
  validateMedialMesh(reference);
  const int budget = target.maxSpheres > 0
    ? target.maxSpheres
    : 2 * (reference.sphereCount() + target.sequencePlacedSpheres);
  if (budget < reference.sphereCount())
  {
    throw std::invalid_argument("the sphere budget " + std::to_string(budget) +
      " is below the reference medial mesh's " + std::to_string(reference.sphereCount()) +
      " spheres");
  }
  const auto progress = [&](double fraction, const std::string& message) {
    if (callbacks.progress)
    {
      callbacks.progress(fraction, message);
    }
  };
  const auto cancelled = [&]() { return callbacks.cancelled && callbacks.cancelled(); };

  RefinedSequence out;
  out.reference = reference;
  MedialMesh base = reference; // what the next refinement splits
  auto start = Clock::now();
  out.fit = fitSequence(frames, reference, referenceFrame, parameters, callbacks);
  // A refit starts from a converged fit whose envelope the new spheres do not
  // change: its first round rarely gains 1 %, and a new sphere needs a few
  // rounds to move into the error (measured on the tube from its 3-sphere
  // mesh to 12 spheres: worst max 1.5e-2 with no patience, 4.7e-3 with 2).
  FitParameters refitParameters = parameters;
  refitParameters.updatePatience = std::max(parameters.updatePatience, 2);
  out.steps.push_back(stepOf(out.fit, reference.sphereCount(), secondsSince(start)));
  // The spheres placed by the sequence come first, in placementRounds
  // rounds, whatever the target: they are the reference mesh's last spheres
  // (see RefinementTarget::sequencePlacedSpheres).
  bool placing = target.sequencePlacedSpheres > 0;
  int toPlace = target.sequencePlacedSpheres, placementRoundsLeft = target.placementRounds;
  while (true)
  {
    if (!placing && !target.any())
    {
      out.targetMet = true;
      out.message = "no target";
      return out;
    }
    std::vector<int> above;
    std::vector<ErrorCarrier> carriers;
    const int spheres = out.reference.sphereCount();
    if (placing)
    {
      // Every vertex's squared error in every frame counts: a target mean
      // below any frame's mean (primitivesCarryingTheError).
      RefinementTarget everyError;
      everyError.meanError = std::numeric_limits<double>::min();
      // In rounds: a round's spheres go where the error is after the
      // previous round's refit.
      const int place = std::min(budget - spheres,
        (toPlace + placementRoundsLeft - 1) / placementRoundsLeft);
      if (place > 0)
      {
        carriers = primitivesCarryingTheError(out.fit, everyError, place);
      }
    }
    else
    {
      above = framesAboveTarget(out.fit, target);
      if (above.empty())
      {
        out.targetMet = true;
        out.message = "target met on every frame with " + std::to_string(spheres) + " spheres";
        return out;
      }
      if (spheres >= budget)
      {
        out.message = "the sphere budget (" + std::to_string(budget) + ") is reached with " +
          std::to_string(above.size()) + " of " + std::to_string(out.fit.frames.size()) +
          " frames above the target (worst mean " + std::to_string(out.steps.back().worstMean) +
          ", worst max " + std::to_string(out.steps.back().worstMax) + ")";
        return out;
      }
      const int add = std::min(budget - spheres,
        std::max(1, static_cast<int>(std::lround(target.batchFraction * spheres))));
      carriers = primitivesCarryingTheError(out.fit, target, add);
    }
    const std::vector<EdgeSplit> splits = splitsNearWorstVertices(frames, out.fit, carriers);
    if (splits.empty())
    {
      if (placing)
      {
        // Nothing to split (lone spheres only): the target, if any, next.
        placing = false;
        continue;
      }
      out.message = "no cone or slab carries the error above the target: not refined further";
      return out;
    }
    const MedialMesh refined = splitEdges(base, splits);
    progress(0.0, "refining: " + std::to_string(refined.sphereCount()) + " spheres");

    // Every frame from its previous fit, the new spheres on their edges
    // (the same envelope, so the same errors): the frames do not depend on
    // each other. A frame within the target is kept so, not refitted (a
    // refit only lowers its errors, and the target does not ask for that):
    // measured on horse-gallop with a target max of 1e-2, 9 refinements
    // took 33 s refitting every frame.
    start = Clock::now();
    const TriangleSurface referenceSurface = frames.load(referenceFrame);
    // The placement round refits every frame (there is no target to be
    // within yet).
    std::vector<char> refit(out.fit.frames.size(), placing || target.refitEveryFrame ? 1 : 0);
    for (int k : above)
    {
      refit[k] = 1;
    }
    // The frames side by side, each thread with a fit of its own (a fitter
    // keeps its factorisation between frames); the results are the same
    // whatever the thread count. The caller's code (frames.load, which may
    // make VTK objects, and the callbacks) runs on one thread at a time.
    const std::vector<int> order = fitOrder(referenceFrame, frames.frameCount);
    std::vector<std::unique_ptr<SequenceFit>> fits(parallelLoopThreads(order.size()));
    for (auto& fit : fits)
    {
      fit = std::make_unique<SequenceFit>(refined, referenceSurface, referenceFrame,
        frames.frameCount, refitParameters, frames.names);
    }
    std::mutex callerCode;
    parallelLoop(
      order.size(),
      [&](int thread, std::size_t n, const std::function<bool()>& stop) {
        const int k = order[n];
        const FrameResult& previous = out.fit.frames[k];
        std::vector<Vec3> centers = previous.centers;
        std::vector<double> radii = previous.radii;
        addSplitSpheres(splits, centers, radii);
        TriangleSurface surface;
        if (k == referenceFrame)
        {
          surface = referenceSurface;
        }
        else
        {
          const std::lock_guard<std::mutex> lock(callerCode);
          surface = frames.load(k);
        }
        SequenceFit& fit = *fits[thread];
        if (refit[k])
        {
          fit.fitFrameFrom(k, surface, centers, radii, stop);
        }
        else
        {
          fit.keepFrameAsIs(k, surface, centers, radii, previous.energy);
        }
      },
      [&](std::size_t done) {
        const std::lock_guard<std::mutex> lock(callerCode);
        progress(static_cast<double>(done) / order.size(),
          std::to_string(refined.sphereCount()) + " spheres: " + std::to_string(done) + " of " +
            std::to_string(order.size()) + " frames");
      },
      [&]() {
        const std::lock_guard<std::mutex> lock(callerCode);
        return cancelled();
      });
    std::vector<SequenceResult> results;
    for (auto& fit : fits)
    {
      results.push_back(fit->takeResult());
    }
    // Each frame is in the result of the thread that fitted it (the others
    // leave it unfitted, frame -1).
    SequenceResult result = std::move(results[0]);
    for (std::size_t t = 1; t < results.size(); ++t)
    {
      for (std::size_t k = 0; k < result.frames.size(); ++k)
      {
        if (results[t].frames[k].frame >= 0)
        {
          result.frames[k] = std::move(results[t].frames[k]);
        }
      }
    }
    out.reference = refined;
    out.fit = std::move(result);
    // The reference frame's fit is the next refinement's reference mesh: the
    // new spheres' rest positions are where the fit put them.
    base = fittedMedialMesh(refined, out.fit.frames[referenceFrame]);
    out.steps.push_back(stepOf(out.fit, refined.sphereCount(), secondsSince(start)));
    if (placing)
    {
      toPlace -= refined.sphereCount() - spheres;
      out.placedSpheres += refined.sphereCount() - spheres;
      placing = --placementRoundsLeft > 0 && toPlace > 0;
    }
  }
}
} // namespace dmat
