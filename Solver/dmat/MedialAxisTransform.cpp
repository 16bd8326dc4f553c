#include "dmat/MedialAxisTransform.h"

#include "dmat/Correspondence.h"
#include "dmat/Footprint.h"
#include "dmat/FrameFitter.h"
#include "dmat/ReconstructionError.h"
#include "dmat/SequenceFitter.h"
#include "dmat/VoronoiMedialMesh.h"
#include "dmat/WindingNumber.h"

#include <chrono>
#include <random>
#include <stdexcept>

namespace dmat
{
namespace
{
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The vertices, then `extra` points uniform in area on the triangles.
std::vector<Vec3> surfaceSamples(const TriangleSurface& s, int extra, unsigned seed)
{
  std::vector<Vec3> samples = s.vertices;
  if (extra <= 0)
  {
    return samples;
  }
  std::vector<double> cumulative(s.triangles.size());
  double total = 0.0;
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
  {
    const Triangle& tri = s.triangles[t];
    total += 0.5 * (s.vertices[tri[1]] - s.vertices[tri[0]])
                     .cross(s.vertices[tri[2]] - s.vertices[tri[0]])
                     .norm();
    cumulative[t] = total;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < extra; ++k)
  {
    const double pick = unit(rng) * total;
    const std::size_t t = std::min<std::size_t>(
      std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
      cumulative.size() - 1);
    double a = unit(rng), b = unit(rng);
    if (a + b > 1.0)
    {
      a = 1.0 - a;
      b = 1.0 - b;
    }
    const Triangle& tri = s.triangles[t];
    samples.push_back(s.vertices[tri[0]] + a * (s.vertices[tri[1]] - s.vertices[tri[0]]) +
      b * (s.vertices[tri[2]] - s.vertices[tri[0]]));
  }
  return samples;
}
} // namespace

std::vector<SphereQuadric> slabTangentQuadrics(const MedialMesh& mesh)
{
  std::vector<SphereQuadric> quadrics(mesh.centers.size());
  for (const Triangle& t : mesh.triangles)
  {
    Vec3 plus, minus;
    if (!slabTangentNormals(mesh.centers[t[0]], mesh.radii[t[0]], mesh.centers[t[1]],
          mesh.radii[t[1]], mesh.centers[t[2]], mesh.radii[t[2]], plus, minus))
    {
      continue; // no tangent planes
    }
    for (const Vec3& n : {plus, minus})
    {
      for (int k : t)
      {
        quadrics[k].addTangentPlane(mesh.centers[k] + mesh.radii[k] * n, n);
      }
    }
  }
  return quadrics;
}

MedialAxisResult medialAxisTransform(const TriangleSurface& surface,
  const MedialAxisParameters& parameters, const std::function<bool()>& cancelled)
{
  validateTriangleSurface(surface, "the surface");
  if (parameters.targetSpheres < 2)
  {
    throw std::invalid_argument("the medial axis needs at least 2 spheres");
  }
  if (!(parameters.extraSampleRatio >= 0.0) || parameters.extraSampleRatio > 100.0)
  {
    throw std::invalid_argument("the extra sample ratio must be in [0, 100]");
  }
  MedialAxisResult result;
  const auto start = Clock::now();
  const std::vector<Vec3> samples = surfaceSamples(surface,
    static_cast<int>(parameters.extraSampleRatio * surface.vertices.size()), parameters.seed);
  result.sampleCount = static_cast<int>(samples.size());
  const WindingNumber winding(surface);
  const MedialMesh initial = innerVoronoiMedialMesh(
    samples, [&](const std::vector<Vec3>& points) { return insideMask(winding, points); });
  result.initialSpheres = initial.sphereCount();
  result.initialEdges = static_cast<int>(allEdges(initial).size());
  result.initialTriangles = static_cast<int>(initial.triangles.size());
  result.voronoiSeconds = secondsSince(start);

  const auto simplifyStart = Clock::now();
  const double diagonal = boundingBoxDiagonal(surface.vertices);
  SimplificationParameters simplification;
  simplification.targetSpheres = parameters.targetSpheres;
  simplification.stabilityOffset = parameters.relativeStabilityOffset * diagonal * diagonal;
  SimplificationResult simplified =
    simplifyMedialMesh(initial, slabTangentQuadrics(initial), simplification, cancelled);
  result.forcedCollapses = simplified.forcedCollapses;
  result.mesh = std::move(simplified.mesh);
  result.simplifySeconds = secondsSince(simplifyStart);

  if (parameters.refine)
  {
    // The simplified spheres only keep their slabs' tangent planes; fitting
    // them to the surface (the reference frame's own fit) pulls the envelope
    // onto it.
    const auto refineStart = Clock::now();
    const std::vector<Primitive> primitives = medialPrimitives(result.mesh);
    FitParameters fit;
    FrameFitter fitter(result.mesh, primitives,
      computeCorrespondences(surface.vertices, result.mesh, primitives, fit.correspondenceRule), fit);
    const FrameFit refined =
      fitter.fit(surface.vertices, result.mesh.centers, result.mesh.radii, cancelled);
    const auto meanError = [&](const std::vector<Vec3>& c, const std::vector<double>& r) {
      return relativeErrorStats(envelopeDistances(surface.vertices, c, r, primitives), diagonal).mean;
    };
    if (meanError(refined.centers, refined.radii) < meanError(result.mesh.centers, result.mesh.radii))
    {
      result.mesh.centers = refined.centers;
      result.mesh.radii = refined.radii;
      result.refined = true;
    }
    result.refineSeconds = secondsSince(refineStart);
  }
  return result;
}
} // namespace dmat
