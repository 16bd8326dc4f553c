#include "dmat/SequenceFitter.h"

#include "dmat/Correspondence.h"
#include "dmat/SphereTransfer.h"
#include "dmat/Timing.h"
#include "dmat/UnreferencedVertices.h"

#include <cmath>
#include <limits>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

namespace dmat
{
namespace
{
/// The reference frame's diagonals the fit accepts (see the constructor).
constexpr double kSmallestFittedExtent = 1e-100;
constexpr double kLargestFittedExtent = 1e100;
std::string frameName(int k) { return "frame " + std::to_string(k); }
} // namespace

FrameSource framesInMemory(const std::vector<TriangleSurface>& frames)
{
  FrameSource source;
  source.frameCount = static_cast<int>(frames.size());
  source.load = [&frames](int k) { return frames.at(k); };
  return source;
}

MedialMesh fittedMedialMesh(const MedialMesh& reference, const FrameResult& frame)
{
  MedialMesh mesh = reference;
  mesh.centers = frame.centers;
  mesh.radii = frame.radii;
  return mesh;
}

std::string SequenceFit::frameName(int k) const
{
  if (k >= 0 && static_cast<std::size_t>(k) < frameNames_.size() && !frameNames_[k].empty())
  {
    return dmat::frameName(k) + " (" + frameNames_[k] + ")";
  }
  return dmat::frameName(k);
}

SequenceFit::SequenceFit(const MedialMesh& reference, const TriangleSurface& referenceSurface,
  int referenceFrame, int frameCount, const FitParameters& parameters,
  std::vector<std::string> frameNames)
  : frameNames_(std::move(frameNames))
  , reference_(reference)
  , parameters_(parameters)
  , vertexCount_(referenceSurface.vertices.size())
  , referenceTriangles_(referenceSurface.triangles)
{
  parameters.validate();
  validateMedialMesh(reference_);
  if (frameCount < 1)
  {
    throw std::invalid_argument("the sequence has no frames");
  }
  if (referenceFrame < 0 || referenceFrame >= frameCount)
  {
    throw std::invalid_argument("reference frame " + std::to_string(referenceFrame) +
      " is out of range (the sequence has " + std::to_string(frameCount) + " frames)");
  }
  validateTriangleSurface(referenceSurface, frameName(referenceFrame));
  referenced_ = referencedVertices(referenceSurface.triangles, vertexCount_);
  result_.unreferencedVertices = static_cast<int>(vertexCount_ - referenced_.size());
  if (result_.unreferencedVertices == 0)
  {
    referenced_.clear();
  }
  referenceVertices_ = referenced_.empty() ? referenceSurface.vertices
                                           : selectedPoints(referenceSurface.vertices, referenced_);
  result_.referenceFrame = referenceFrame;
  result_.referenceDiagonal = boundingBoxDiagonal(referenceVertices_);
  if (!(result_.referenceDiagonal > 0.0))
  {
    throw std::invalid_argument("the reference frame's bounding box is a point");
  }
  // The fit's energies are sums of squared distances: beyond these extents
  // they overflow or underflow doubles (at 1e-160 the RMS error came out 0),
  // so such input is refused rather than fitted badly.
  if (result_.referenceDiagonal < kSmallestFittedExtent ||
    result_.referenceDiagonal > kLargestFittedExtent)
  {
    char extent[32];
    std::snprintf(extent, sizeof(extent), "%.3g", result_.referenceDiagonal);
    throw std::invalid_argument(frameName(referenceFrame) + "'s bounding-box diagonal is " +
      extent + ": the fit works with diagonals from 1e-100 to 1e100; rescale the input "
      "(e.g. to metres or millimetres)");
  }

  const auto correspondenceStart = Clock::now();
  result_.primitives = medialPrimitives(reference_);
  correspondences_ = computeCorrespondences(
    referenceVertices_, reference_, result_.primitives, parameters.correspondenceRule);
  result_.correspondences = onFrameVertices(correspondences_, Correspondence{});
  result_.correspondenceSeconds = secondsSince(correspondenceStart);
  // The correspondence of each vertex is a good first guess of the primitive
  // nearest to it in every frame, which speeds the envelope queries up.
  hints_.resize(correspondences_.size());
  for (std::size_t i = 0; i < hints_.size(); ++i)
  {
    hints_[i] = correspondences_[i].primitive;
  }
  // The unfitted reference mesh on its own frame, reported beside the fit.
  result_.unfittedReferenceErrors = relativeErrorStats(
    envelopeDistances(referenceVertices_, reference_.centers, reference_.radii,
      result_.primitives, hints_),
    result_.referenceDiagonal);
  fitter_ = std::make_unique<FrameFitter>(
    reference_, result_.primitives, correspondences_, parameters);
  result_.frames.resize(frameCount);
}

SequenceFit::~SequenceFit() = default;

std::vector<int> fitOrder(int referenceFrame, int frameCount)
{
  std::vector<int> order;
  for (int k = referenceFrame; k < frameCount; ++k)
  {
    order.push_back(k);
  }
  for (int k = referenceFrame - 1; k >= 0; --k)
  {
    order.push_back(k);
  }
  return order;
}

std::vector<int> SequenceFit::frameOrder() const
{
  return fitOrder(result_.referenceFrame, static_cast<int>(result_.frames.size()));
}

void SequenceFit::checkFrame(int k, const TriangleSurface& surface) const
{
  const int count = static_cast<int>(result_.frames.size());
  if (k < 0 || k >= count)
  {
    throw std::invalid_argument(frameName(k) + " is out of range");
  }
  if (surface.vertices.size() != vertexCount_)
  {
    throw std::invalid_argument(frameName(k) + " has " + std::to_string(surface.vertices.size()) +
      " vertices, the reference frame " + std::to_string(vertexCount_));
  }
  if (surface.triangles != referenceTriangles_)
  {
    throw std::invalid_argument(frameName(k) + " has different triangles from the reference frame");
  }
  validateTriangleSurface(surface, frameName(k));
}

const std::vector<Vec3>& SequenceFit::fittedVertices(
  const TriangleSurface& surface, std::vector<Vec3>& storage) const
{
  if (referenced_.empty())
  {
    return surface.vertices;
  }
  storage = selectedPoints(surface.vertices, referenced_);
  return storage;
}

template <typename T>
std::vector<T> SequenceFit::onFrameVertices(const std::vector<T>& fitted, const T& unreferenced) const
{
  if (referenced_.empty())
  {
    return fitted;
  }
  std::vector<T> all(vertexCount_, unreferenced);
  for (std::size_t n = 0; n < referenced_.size(); ++n)
  {
    all[static_cast<std::size_t>(referenced_[n])] = fitted[n];
  }
  return all;
}

FrameFit SequenceFit::fitFromNeighbour(int k, const std::vector<Vec3>& vertices,
  const std::function<bool()>& cancelled, FrameResult& out)
{
  FrameStart& taken = out.start;
  // Its neighbour towards the reference frame, or the reference mesh carried
  // to this frame. With footprint updates the neighbour's fit is carried too
  // (by the surface's motion from the neighbour's frame), with the
  // footprints it ended with; without them (the appendix's fit) it starts as
  // it is, with the reference frame's correspondences.
  const int neighbour = k > result_.referenceFrame ? k - 1 : k + 1;
  if (!isFitted(neighbour))
  {
    throw std::logic_error(frameName(k) + " is fitted before " + frameName(neighbour));
  }
  const FrameResult& near = result_.frames[neighbour];
  const bool updates = parameters_.footprintUpdates > 0;
  const std::vector<Correspondence>& nearFootprints =
    neighbour == lastFrame_ ? lastCorrespondences_ : referenceFitCorrespondences_;
  const std::vector<Vec3>& nearVertices =
    neighbour == lastFrame_ ? lastVertices_ : referenceVertices_;
  const std::vector<Primitive>& primitives = result_.primitives;
  // The appendix's fit (no footprint updates) starts from the neighbour.
  FrameStart start = updates ? parameters_.frameStart : FrameStart::Neighbour;
  std::vector<Vec3> transferred, carried;
  if (start != FrameStart::Neighbour)
  {
    transferred = transferredCenters(
      primitives, correspondences_, referenceVertices_, vertices, reference_.centers);
  }
  if (start != FrameStart::Transferred)
  {
    carried = updates
      ? transferredCenters(primitives, nearFootprints, nearVertices, vertices, near.centers)
      : near.centers;
  }
  if (start == FrameStart::Better)
  {
    std::vector<int> nearHints(nearFootprints.size());
    for (std::size_t i = 0; i < nearHints.size(); ++i)
    {
      nearHints[i] = nearFootprints[i].primitive;
    }
    start = sampledEnvelopeError(vertices, transferred, reference_.radii, primitives, hints_) <
        sampledEnvelopeError(vertices, carried, near.radii, primitives, nearHints)
      ? FrameStart::Transferred
      : FrameStart::Neighbour;
  }
  taken = start;
  if (!updates)
  {
    return fitter_->fit(vertices, carried, near.radii, cancelled);
  }
  const auto fitFrom = [&](FrameStart from) {
    if (from == FrameStart::Transferred)
    {
      if (transferred.empty())
      {
        transferred = transferredCenters(
          primitives, correspondences_, referenceVertices_, vertices, reference_.centers);
      }
      return fitter_->fit(vertices, transferred, reference_.radii, cancelled);
    }
    if (carried.empty())
    {
      carried = transferredCenters(primitives, nearFootprints, nearVertices, vertices, near.centers);
    }
    return fitter_->fit(vertices, carried, near.radii, nearFootprints, cancelled);
  };
  FrameFit fit = fitFrom(start);
  if (!fitter_->isClean(vertices, fit))
  {
    // Stage 2 ran away even after its retries, or a sphere ended outside the
    // frame (a start can carry a drift the frame cannot hold; measured: the
    // cat from pose 0, pose 4 from the carried reference mesh with one ARAP
    // weight, and poses from the neighbour's fit with updateArapWeight 0.003
    // or 0.02): the frame is fitted from the other start as well, and that
    // fit kept if it is clean.
    const FrameStart other =
      start == FrameStart::Transferred ? FrameStart::Neighbour : FrameStart::Transferred;
    FrameFit second = fitFrom(other);
    if (fitter_->isClean(vertices, second))
    {
      taken = other;
      out.otherStartTaken = true;
      second.stage1Iterations += fit.stage1Iterations;
      second.stage2Iterations += fit.stage2Iterations;
      second.dampingRetries += fit.dampingRetries;
      return second;
    }
  }
  return fit;
}

const FrameResult& SequenceFit::fitFrame(
  int k, const TriangleSurface& surface, const std::function<bool()>& cancelled)
{
  checkFrame(k, surface);
  std::vector<Vec3> storage;
  const std::vector<Vec3>& vertices = fittedVertices(surface, storage);
  FrameResult out;
  out.frame = k;
  const auto fitStart = Clock::now();
  FrameFit fit;
  if (k == result_.referenceFrame)
  {
    // The reference frame starts from the reference medial mesh itself.
    fit = fitter_->fit(vertices, reference_.centers, reference_.radii, cancelled);
    out.start = FrameStart::Transferred;
  }
  else
  {
    fit = fitFromNeighbour(k, vertices, cancelled, out);
  }
  out.fitSeconds = secondsSince(fitStart);
  return record(k, vertices, std::move(fit), std::move(out));
}

const FrameResult& SequenceFit::fitFrameIndependently(
  int k, const TriangleSurface& surface, const std::function<bool()>& cancelled)
{
  if (k == result_.referenceFrame)
  {
    return fitFrame(k, surface, cancelled);
  }
  checkFrame(k, surface);
  std::vector<Vec3> storage;
  const std::vector<Vec3>& vertices = fittedVertices(surface, storage);
  FrameResult out;
  out.frame = k;
  out.start = FrameStart::Transferred;
  const auto fitStart = Clock::now();
  const std::vector<Vec3> transferred = transferredCenters(
    result_.primitives, correspondences_, referenceVertices_, vertices, reference_.centers);
  FrameFit fit = fitter_->fit(vertices, transferred, reference_.radii, cancelled);
  out.fitSeconds = secondsSince(fitStart);
  return record(k, vertices, std::move(fit), std::move(out));
}

const FrameResult& SequenceFit::fitFrameFrom(int k, const TriangleSurface& surface,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::function<bool()>& cancelled)
{
  checkGivenSpheres(k, surface, centers, radii, "the start");
  std::vector<Vec3> storage;
  const std::vector<Vec3>& vertices = fittedVertices(surface, storage);
  FrameResult out;
  out.frame = k;
  out.start = FrameStart::Given;
  const auto fitStart = Clock::now();
  FrameFit fit;
  if (parameters_.footprintUpdates == 0)
  {
    fit = fitter_->fit(vertices, centers, radii, cancelled);
  }
  else
  {
    // The footprints of the start itself: a start near the fit, e.g. the
    // same frame's fit before a refinement, is then already an update round.
    fit = fitter_->fit(vertices, centers, radii,
      footprintsOf(vertices, centers, radii, parameters_.updateRule), cancelled, true);
  }
  out.fitSeconds = secondsSince(fitStart);
  return record(k, vertices, std::move(fit), std::move(out));
}

const FrameResult& SequenceFit::keepFrameAsIs(int k, const TriangleSurface& surface,
  const std::vector<Vec3>& centers, const std::vector<double>& radii, double energy)
{
  checkGivenSpheres(k, surface, centers, radii, "the spheres kept");
  std::vector<Vec3> storage;
  const std::vector<Vec3>& vertices = fittedVertices(surface, storage);
  FrameResult out;
  out.frame = k;
  out.start = FrameStart::Given;
  out.notRefitted = true;
  const auto start = Clock::now();
  FrameFit kept;
  kept.centers = centers;
  kept.radii = radii;
  kept.energy = energy;
  kept.keptRound = -1;
  // Signed: the smallest signed distance is the distance to the envelope.
  kept.correspondences =
    footprintsOf(vertices, centers, radii, CorrespondenceRule::SignedDistance);
  kept.vertexErrors.resize(kept.correspondences.size());
  for (std::size_t i = 0; i < kept.vertexErrors.size(); ++i)
  {
    kept.vertexErrors[i] = std::abs(kept.correspondences[i].signedDistance);
  }
  kept.radiiAtBound = fitter_->radiiAtBound(radii);
  out.fitSeconds = secondsSince(start);
  return record(k, vertices, std::move(kept), std::move(out));
}

void SequenceFit::checkGivenSpheres(int k, const TriangleSurface& surface,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::string& what) const
{
  checkFrame(k, surface);
  if (static_cast<int>(centers.size()) != reference_.sphereCount() ||
    static_cast<int>(radii.size()) != reference_.sphereCount())
  {
    throw std::invalid_argument(
      frameName(k) + ": " + what + " does not have the reference medial mesh's spheres");
  }
}

std::vector<Correspondence> SequenceFit::footprintsOf(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  CorrespondenceRule rule) const
{
  const std::vector<Mat3> identity(result_.primitives.size(), Mat3::Identity());
  return frameCorrespondences(
    vertices, centers, radii, result_.primitives, identity, rule, hints_);
}

const FrameResult& SequenceFit::record(
  int k, const std::vector<Vec3>& vertices, FrameFit fit, FrameResult out)
{
  const auto errorStart = Clock::now();
  out.errors = relativeErrorStats(fit.vertexErrors, result_.referenceDiagonal);
  out.vertexErrors =
    onFrameVertices(fit.vertexErrors, std::numeric_limits<double>::quiet_NaN());
  std::vector<int> primitives(fit.correspondences.size());
  for (std::size_t i = 0; i < fit.correspondences.size(); ++i)
  {
    primitives[i] = fit.correspondences[i].primitive;
  }
  out.vertexPrimitives = onFrameVertices(primitives, -1);
  out.errorSeconds = secondsSince(errorStart);
  out.centers = std::move(fit.centers);
  out.radii = std::move(fit.radii);
  out.stage1Iterations = fit.stage1Iterations;
  out.stage2Iterations = fit.stage2Iterations;
  out.iterations = fit.stage1Iterations + fit.stage2Iterations;
  out.energy = fit.energy;
  out.boundedSteps = fit.boundedSteps;
  out.radiiAtBound = fit.radiiAtBound;
  out.stage2Rejected = fit.stage2Rejected;
  out.strongPriorRefit = fit.strongPriorRefit;
  out.rounds = fit.rounds;
  out.keptRound = fit.keptRound;
  out.dampingRetries = fit.dampingRetries;
  if (k == result_.referenceFrame)
  {
    referenceFitCorrespondences_ = fit.correspondences;
  }
  lastCorrespondences_ = std::move(fit.correspondences);
  lastVertices_ = vertices;
  lastFrame_ = k;
  result_.frames[k] = std::move(out);
  return result_.frames[k];
}

SequenceResult fitSequence(const FrameSource& frames, const MedialMesh& reference,
  int referenceFrame, const FitParameters& parameters, const SequenceCallbacks& callbacks)
{
  const auto start = Clock::now();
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
  progress(0.0, "correspondences");
  const TriangleSurface referenceSurface = frames.load(referenceFrame);
  SequenceFit fit(
    reference, referenceSurface, referenceFrame, frames.frameCount, parameters, frames.names);
  const std::vector<int> order = fit.frameOrder();
  for (std::size_t n = 0; n < order.size(); ++n)
  {
    const int k = order[n];
    // The reference frame's surface was loaded for the correspondences.
    if (k == referenceFrame)
    {
      fit.fitFrame(k, referenceSurface, cancelled);
    }
    else
    {
      fit.fitFrame(k, frames.load(k), cancelled);
    }
    progress(static_cast<double>(n + 1) / order.size(), frameName(k) + " fitted");
    if (cancelled())
    {
      throw FitCancelled();
    }
  }
  SequenceResult result = fit.takeResult();
  result.totalSeconds = secondsSince(start);
  return result;
}
} // namespace dmat
