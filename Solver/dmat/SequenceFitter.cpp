#include "dmat/SequenceFitter.h"

#include "dmat/Correspondence.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace dmat
{
namespace
{
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string frameName(int k) { return "frame " + std::to_string(k); }
} // namespace

FrameSource framesInMemory(const std::vector<TriangleSurface>& frames)
{
  FrameSource source;
  source.frameCount = static_cast<int>(frames.size());
  source.load = [&frames](int k) { return frames.at(k); };
  return source;
}

void validateTriangleSurface(const TriangleSurface& surface, const std::string& what)
{
  if (surface.vertices.empty())
  {
    throw std::invalid_argument(what + " has no vertices");
  }
  if (surface.triangles.empty())
  {
    throw std::invalid_argument(what + " has no triangles");
  }
  const int n = static_cast<int>(surface.vertices.size());
  for (int i = 0; i < n; ++i)
  {
    if (!surface.vertices[i].allFinite())
    {
      throw std::invalid_argument(what + ": vertex " + std::to_string(i) + " is not finite");
    }
  }
  for (std::size_t t = 0; t < surface.triangles.size(); ++t)
  {
    for (int index : surface.triangles[t])
    {
      if (index < 0 || index >= n)
      {
        throw std::invalid_argument(what + ": triangle " + std::to_string(t) +
          " refers to vertex " + std::to_string(index) + " of " + std::to_string(n));
      }
    }
  }
}

MedialMesh fittedMedialMesh(const MedialMesh& reference, const FrameResult& frame)
{
  MedialMesh mesh = reference;
  mesh.centers = frame.centers;
  mesh.radii = frame.radii;
  return mesh;
}

SequenceResult fitSequence(const FrameSource& frames, const MedialMesh& reference,
  int referenceFrame, const FitParameters& parameters, const SequenceCallbacks& callbacks)
{
  const auto start = Clock::now();
  parameters.validate();
  validateMedialMesh(reference);
  if (frames.frameCount < 1 || !frames.load)
  {
    throw std::invalid_argument("the sequence has no frames");
  }
  if (referenceFrame < 0 || referenceFrame >= frames.frameCount)
  {
    throw std::invalid_argument("reference frame " + std::to_string(referenceFrame) +
      " is out of range (the sequence has " + std::to_string(frames.frameCount) + " frames)");
  }
  const auto cancelled = [&]() { return callbacks.cancelled && callbacks.cancelled(); };
  const auto progress = [&](double fraction, const std::string& message) {
    if (callbacks.progress)
    {
      callbacks.progress(fraction, message);
    }
  };

  SequenceResult result;
  result.referenceFrame = referenceFrame;
  const TriangleSurface referenceSurface = frames.load(referenceFrame);
  validateTriangleSurface(referenceSurface, frameName(referenceFrame));
  result.referenceDiagonal = boundingBoxDiagonal(referenceSurface.vertices);
  if (!(result.referenceDiagonal > 0.0))
  {
    throw std::invalid_argument("the reference frame's bounding box is a point");
  }

  progress(0.0, "correspondences");
  const auto correspondenceStart = Clock::now();
  result.primitives = medialPrimitives(reference);
  result.correspondences = computeCorrespondences(
    referenceSurface.vertices, reference, result.primitives, parameters.correspondenceRule);
  result.correspondenceSeconds = secondsSince(correspondenceStart);
  // The correspondence of each vertex is a good first guess of the primitive
  // nearest to it in every frame, which speeds the envelope queries up.
  std::vector<int> hints(result.correspondences.size());
  for (std::size_t i = 0; i < hints.size(); ++i)
  {
    hints[i] = result.correspondences[i].primitive;
  }
  // The unfitted reference mesh on its own frame, reported beside the fit.
  result.unfittedReferenceErrors = relativeErrorStats(
    envelopeDistances(referenceSurface.vertices, reference.centers, reference.radii,
      result.primitives, hints),
    result.referenceDiagonal);

  FrameFitter fitter(reference, result.primitives, result.correspondences, parameters);

  result.frames.resize(frames.frameCount);
  int done = 0;
  const auto fitOne = [&](int k, const TriangleSurface& surface, const std::vector<Vec3>& centers,
                        const std::vector<double>& radii) {
    if (surface.vertices.size() != referenceSurface.vertices.size())
    {
      throw std::invalid_argument(frameName(k) + " has " +
        std::to_string(surface.vertices.size()) + " vertices, the reference frame " +
        std::to_string(referenceSurface.vertices.size()));
    }
    if (surface.triangles != referenceSurface.triangles)
    {
      throw std::invalid_argument(
        frameName(k) + " has different triangles from the reference frame");
    }
    validateTriangleSurface(surface, frameName(k));
    FrameResult& out = result.frames[k];
    out.frame = k;
    const auto fitStart = Clock::now();
    FrameFit fit = fitter.fit(surface.vertices, centers, radii, cancelled);
    out.fitSeconds = secondsSince(fitStart);
    const auto errorStart = Clock::now();
    out.vertexErrors =
      envelopeDistances(surface.vertices, fit.centers, fit.radii, result.primitives, hints);
    out.errors = relativeErrorStats(out.vertexErrors, result.referenceDiagonal);
    out.errorSeconds = secondsSince(errorStart);
    out.centers = std::move(fit.centers);
    out.radii = std::move(fit.radii);
    out.stage1Iterations = fit.stage1Iterations;
    out.stage2Iterations = fit.stage2Iterations;
    out.iterations = fit.stage1Iterations + fit.stage2Iterations;
    out.energy = fit.energy;
    out.boundedSteps = fit.boundedSteps;
    out.radiiAtBound = fit.radiiAtBound;
    ++done;
    progress(static_cast<double>(done) / frames.frameCount, frameName(k) + " fitted");
    if (cancelled())
    {
      throw FitCancelled();
    }
  };

  // The reference frame starts from the reference medial mesh itself; every
  // other frame from its neighbour towards the reference frame.
  fitOne(referenceFrame, referenceSurface, reference.centers, reference.radii);
  for (int k = referenceFrame + 1; k < frames.frameCount; ++k)
  {
    fitOne(k, frames.load(k), result.frames[k - 1].centers, result.frames[k - 1].radii);
  }
  for (int k = referenceFrame - 1; k >= 0; --k)
  {
    fitOne(k, frames.load(k), result.frames[k + 1].centers, result.frames[k + 1].radii);
  }
  result.totalSeconds = secondsSince(start);
  return result;
}
} // namespace dmat
