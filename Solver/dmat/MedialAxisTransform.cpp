#include "dmat/MedialAxisTransform.h"

#include "dmat/Correspondence.h"
#include "dmat/Footprint.h"
#include "dmat/LoneSpheres.h"
#include "dmat/FrameFitter.h"
#include "dmat/ReconstructionError.h"
#include "dmat/SurfaceValidation.h"
#include "dmat/Threads.h"
#include "dmat/Timing.h"
#include "dmat/UnreferencedVertices.h"
#include "dmat/VoronoiMedialMesh.h"
#include "dmat/WindingNumber.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <unordered_map>
#include <stdexcept>
#include <string>

namespace dmat
{
namespace
{
/// The vertices whose cells are occupied in a grid of cell size h: the one
/// nearest each occupied cell's centre (lower index on ties), in index order.
std::vector<int> vertexPerCell(const std::vector<Vec3>& vertices, const Vec3& origin, double h)
{
  std::unordered_map<long long, int> chosen;
  chosen.reserve(vertices.size());
  const auto key = [&](const Vec3& p, Vec3& centre) {
    const Vec3 c = ((p - origin) / h).array().floor();
    centre = origin + h * (c.array() + 0.5).matrix();
    return (static_cast<long long>(c.x()) * 2097152LL + static_cast<long long>(c.y())) *
      2097152LL + static_cast<long long>(c.z());
  };
  for (int i = 0; i < static_cast<int>(vertices.size()); ++i)
  {
    Vec3 centre;
    const long long k = key(vertices[i], centre);
    const auto found = chosen.find(k);
    if (found == chosen.end())
    {
      chosen.emplace(k, i);
    }
    else if ((vertices[i] - centre).squaredNorm() < (vertices[found->second] - centre).squaredNorm())
    {
      found->second = i;
    }
  }
  std::vector<int> result;
  result.reserve(chosen.size());
  for (const auto& entry : chosen)
  {
    result.push_back(entry.second);
  }
  std::sort(result.begin(), result.end());
  return result;
}

/// At most `budget` of the vertices, spread evenly in space (one per cell of
/// the finest grid that has at most `budget` occupied cells): a dense mesh's
/// samples for the Voronoi step, independent of its resolution.
std::vector<Vec3> evenVertexSubset(const std::vector<Vec3>& vertices, int budget)
{
  Vec3 low = vertices.front(), high = vertices.front();
  for (const Vec3& p : vertices)
  {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const double diagonal = (high - low).norm();
  const Vec3 origin = low - 1e-9 * diagonal * Vec3::Ones();
  double fine = 1e-6 * diagonal, coarse = diagonal;
  for (int step = 0; step < 40; ++step)
  {
    const double h = std::sqrt(fine * coarse);
    (static_cast<int>(vertexPerCell(vertices, origin, h).size()) > budget ? fine : coarse) = h;
  }
  std::vector<Vec3> subset;
  for (int i : vertexPerCell(vertices, origin, coarse))
  {
    subset.push_back(vertices[i]);
  }
  return subset;
}

/// The vertices (at most `maxSamples` of them, spread evenly, when it is
/// positive), then `extra` points uniform in area on the triangles.
std::vector<Vec3> surfaceSamples(const TriangleSurface& s, int maxSamples, int extra, unsigned seed)
{
  std::vector<Vec3> samples = maxSamples > 0 && static_cast<int>(s.vertices.size()) > maxSamples
    ? evenVertexSubset(s.vertices, maxSamples)
    : s.vertices;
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

std::string targetSpheresError(int targetSpheres)
{
  if (targetSpheres >= kMinTargetSpheres && targetSpheres <= kMaxTargetSpheres)
  {
    return {};
  }
  return "at least " + std::to_string(kMinTargetSpheres) + " and at most " +
    std::to_string(kMaxTargetSpheres) + " spheres, got " + std::to_string(targetSpheres);
}

void MedialAxisParameters::validate() const
{
  const std::string spheres = targetSpheresError(targetSpheres);
  if (!spheres.empty())
  {
    throw std::invalid_argument("the medial axis needs " + spheres);
  }
  if (!(extraSampleRatio >= 0.0) || extraSampleRatio > 100.0)
  {
    throw std::invalid_argument("the extra sample ratio must be in [0, 100]");
  }
  if (maxSamples < 0 || (maxSamples > 0 && maxSamples < 4))
  {
    throw std::invalid_argument(
      "the maximum number of samples must be 0 (every vertex) or at least 4, got " +
      std::to_string(maxSamples));
  }
  if (!(relativeStabilityOffset >= 0.0) || !std::isfinite(relativeStabilityOffset))
  {
    throw std::invalid_argument("the stability offset must be finite and >= 0");
  }
  if (contactWeights.empty() || contactWeights.size() > 8)
  {
    throw std::invalid_argument("the medial axis needs 1 to 8 contact weights");
  }
  for (double w : contactWeights)
  {
    if (!(w >= 0.0) || !std::isfinite(w))
    {
      throw std::invalid_argument("contact weights must be finite and >= 0");
    }
  }
  if (!(maxFlatFraction >= 0.0) || maxFlatFraction > 1.0)
  {
    throw std::invalid_argument("the flat tetrahedra fraction must be in [0, 1]");
  }
}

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

std::vector<SphereQuadric> contactQuadrics(const MedialMesh& mesh,
  const std::vector<Vec3>& samples, const std::vector<std::vector<int>>& contacts, double weight)
{
  if (contacts.size() != mesh.centers.size())
  {
    throw std::invalid_argument("contactQuadrics: one contact list per sphere is needed");
  }
  std::vector<SphereQuadric> quadrics(mesh.centers.size());
  for (std::size_t k = 0; k < contacts.size(); ++k)
  {
    for (int i : contacts[k])
    {
      const Vec3 out = samples.at(i) - mesh.centers[k];
      const double length = out.norm();
      if (length > 0.0)
      {
        quadrics[k].addTangentPlane(samples[i], out / length, weight);
      }
    }
  }
  return quadrics;
}

namespace
{
/// One simplification (with its refinement) of the initial mesh.
struct Candidate
{
  MedialMesh mesh;
  int forcedCollapses = 0;
  bool refined = false;
  double meanError = 0.0;
  int loneSpheresReplaced = 0;
};

/// The mean distance of the surface's vertices to the envelope of the
/// primitives with the given spheres, over `diagonal`.
double meanEnvelopeError(const TriangleSurface& surface, const std::vector<Primitive>& primitives,
  const std::vector<Vec3>& centers, const std::vector<double>& radii, double diagonal)
{
  return relativeErrorStats(envelopeDistances(surface.vertices, centers, radii, primitives), diagonal)
    .mean;
}

/// The candidate's spheres fitted to the surface itself (see below); kept
/// only when that lowers its mean error.
void refineCandidate(const TriangleSurface& surface, double diagonal, Candidate& c,
  const std::function<bool()>& cancelled)
{
  const std::vector<Primitive> primitives = medialPrimitives(c.mesh);
  // The simplified spheres only keep their quadrics' tangent planes;
  // fitting them to the surface (the reference frame's own fit, stage 2)
  // pulls the envelope onto it. Kept only when it lowers the mean error.
  // A fit that fails (a singular system on a degenerate mesh) leaves the
  // simplified mesh as it is; cancelling still cancels.
  // One ARAP weight in every round, as before the fit's weaker prior after
  // footprint updates (FitParameters::updateArapWeight): with it this
  // refinement lowered the per-frame medial meshes' mean error by 2-6 % on
  // horse-gallop, cat-poses, Data/creature and Data/creature-curl but raised
  // the 626-vertex tube's 2.7-fold (1.40e-5 against 5.25e-6, 200 spheres),
  // so the transform keeps its measured behaviour.
  FitParameters fit;
  fit.updateArapWeight = fit.arapWeight;
  FrameFit refined;
  bool fitted = false;
  try
  {
    FrameFitter fitter(c.mesh, primitives,
      computeCorrespondences(surface.vertices, c.mesh, primitives, fit.correspondenceRule), fit);
    refined = fitter.fit(surface.vertices, c.mesh.centers, c.mesh.radii, cancelled);
    fitted = true;
  }
  catch (const FitCancelled&)
  {
    throw;
  }
  catch (const std::runtime_error&)
  {
  }
  // The fit's vertex errors are its spheres' distances to the envelope
  // (its footprint rule is the signed distance), the values meanError
  // would compute again.
  const double refinedError = !fitted ? c.meanError
    : fit.updateRule == CorrespondenceRule::SignedDistance &&
        refined.vertexErrors.size() == surface.vertices.size()
    ? relativeErrorStats(refined.vertexErrors, diagonal).mean
    : meanEnvelopeError(surface, primitives, refined.centers, refined.radii, diagonal);
  if (fitted && refinedError < c.meanError)
  {
    c.mesh.centers = refined.centers;
    c.mesh.radii = refined.radii;
    c.meanError = refinedError;
    c.refined = true;
  }
}

/// The collapse quadrics: the slabs' tangent quadrics plus the contact
/// quadrics times `contactWeight`.
std::vector<SphereQuadric> weightedQuadrics(const std::vector<SphereQuadric>& slabQuadrics,
  const std::vector<SphereQuadric>& touching, double contactWeight)
{
  std::vector<SphereQuadric> quadrics = slabQuadrics;
  for (std::size_t k = 0; k < quadrics.size() && contactWeight > 0.0; ++k)
  {
    SphereQuadric weighted = touching[k];
    weighted.A *= contactWeight;
    weighted.b *= contactWeight;
    weighted.c *= contactWeight;
    quadrics[k] += weighted;
  }
  return quadrics;
}

SimplificationParameters simplificationParameters(
  const MedialAxisParameters& parameters, double diagonal)
{
  SimplificationParameters simplification;
  simplification.targetSpheres = parameters.targetSpheres;
  simplification.stabilityOffset = parameters.relativeStabilityOffset * diagonal * diagonal;
  return simplification;
}

/// The candidate of parameters.targetSpheres spheres from `simplified`, the
/// collapses of `initial` with `quadrics` to that count.
Candidate refinedCandidate(const TriangleSurface& surface, const MedialMesh& initial,
  const std::vector<SphereQuadric>& quadrics, const SimplificationResult& simplified,
  const MedialAxisParameters& parameters, double diagonal, const std::function<bool()>& cancelled)
{
  SimplificationParameters simplification = simplificationParameters(parameters, diagonal);
  const auto simplifiedCandidate = [&](const SimplificationResult& simplified) {
    Candidate c;
    c.mesh = simplified.mesh;
    c.forcedCollapses = simplified.forcedCollapses;
    c.meanError =
      meanEnvelopeError(surface, medialPrimitives(c.mesh), c.mesh.centers, c.mesh.radii, diagonal);
    if (parameters.refine)
    {
      refineCandidate(surface, diagonal, c, cancelled);
    }
    return c;
  };
  Candidate c = simplifiedCandidate(simplified);
  const std::vector<int> lone = loneSpheres(c.mesh);
  if (parameters.reuseLoneSphereBudget && !lone.empty() && c.mesh.sphereCount() > 1)
  {
    // Most lone spheres (small components of the initial mesh, collapsed to
    // one sphere each) add little: simplify to the target plus their number,
    // then drop that many lone spheres, those whose loss raises the error
    // least, so that the budget goes to the connected medial mesh. Kept when
    // its mean error (after the refinement, which decides) is lower.
    simplification.targetSpheres = parameters.targetSpheres + static_cast<int>(lone.size());
    SimplificationResult wider = simplifyMedialMesh(initial, quadrics, simplification, cancelled);
    const std::vector<int> wideLone = loneSpheres(wider.mesh);
    if (wider.mesh.sphereCount() == simplification.targetSpheres && wideLone.size() >= lone.size())
    {
      const std::vector<double> gains = loneSphereGains(surface.vertices, wider.mesh, wideLone);
      std::vector<int> order(wideLone.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return gains[a] < gains[b]; });
      std::vector<int> drop;
      for (std::size_t k = 0; k < lone.size(); ++k)
      {
        drop.push_back(wideLone[order[k]]);
      }
      wider.mesh = withoutLoneSpheres(wider.mesh, drop);
      Candidate replaced = simplifiedCandidate(wider);
      if (replaced.meanError < c.meanError)
      {
        replaced.loneSpheresReplaced = static_cast<int>(lone.size());
        c = std::move(replaced);
      }
    }
  }
  return c;
}
} // namespace

namespace
{
std::vector<MedialAxisResult> transformsOfUnitSurface(const TriangleSurface& surface,
  const MedialAxisParameters& parameters, const std::vector<int>& sphereCounts,
  const std::function<bool()>& cancelled, const std::function<void(double)>& progress);
} // namespace

MedialAxisResult medialAxisTransform(const TriangleSurface& input,
  const MedialAxisParameters& parameters, const std::function<bool()>& cancelled,
  const std::function<void(double)>& progress)
{
  return std::move(
    medialAxisTransforms(input, parameters, {parameters.targetSpheres}, cancelled, progress)[0]);
}

std::vector<MedialAxisResult> medialAxisTransforms(const TriangleSurface& input,
  const MedialAxisParameters& parameters, const std::vector<int>& sphereCounts,
  const std::function<bool()>& cancelled, const std::function<void(double)>& progress)
{
  if (sphereCounts.empty())
  {
    throw std::invalid_argument("the medial axis transforms need at least one sphere count");
  }
  // parameters.targetSpheres is not used: the counts are checked below.
  MedialAxisParameters checked = parameters;
  checked.targetSpheres = sphereCounts.front();
  checked.validate();
  for (int count : sphereCounts)
  {
    const std::string error = targetSpheresError(count);
    if (!error.empty())
    {
      throw std::invalid_argument(error);
    }
  }
  validateTriangleSurface(input, "the surface");
  // Vertices no triangle uses are not surface (they would be samples).
  const TriangleSurface surface = withoutUnreferencedVertices(input);
  // The transform works on the surface moved and scaled to a box of size 1
  // about the origin, and its spheres are moved back: Qhull and the
  // quadrics' squared terms see coordinates of order 1 whatever the model's
  // units (at 1e130 Qhull crashed, at 1e39 and 1e-50 the result degraded).
  // Every threshold of the transform is relative to the diagonal, so for
  // ordinary coordinates this changes only the rounding. Halves avoid an
  // overflow of hi - lo near the largest doubles.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (const Triangle& t : surface.triangles)
  {
    for (int i = 0; i < 3; ++i)
    {
      lo = lo.cwiseMin(surface.vertices[t[i]]);
      hi = hi.cwiseMax(surface.vertices[t[i]]);
    }
  }
  const Vec3 centre = 0.5 * lo + 0.5 * hi;
  const double scale = 2.0 * (0.5 * hi - 0.5 * lo).maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale))
  {
    throw std::invalid_argument("the surface's extent (" + std::to_string(scale) +
      ") cannot be scaled to a unit box");
  }
  TriangleSurface unit;
  unit.triangles = surface.triangles;
  unit.vertices.reserve(surface.vertices.size());
  for (const Vec3& v : surface.vertices)
  {
    unit.vertices.push_back(v / scale - centre / scale);
  }
  std::vector<MedialAxisResult> results =
    transformsOfUnitSurface(unit, parameters, sphereCounts, cancelled, progress);
  for (MedialAxisResult& result : results)
  {
    result.unreferencedVertices = static_cast<int>(input.vertices.size() - surface.vertices.size());
    for (Vec3& c : result.mesh.centers)
    {
      c = centre + scale * c;
    }
    for (double& r : result.mesh.radii)
    {
      r *= scale;
    }
    for (std::size_t l = 0; l < result.mesh.radii.size(); ++l)
    {
      if (!result.mesh.centers[l].allFinite() || !std::isfinite(result.mesh.radii[l]) ||
        !(result.mesh.radii[l] > 0.0))
      {
        throw std::invalid_argument("the surface's coordinates (extent " + std::to_string(scale) +
          ") are too large or too small for its medial mesh in doubles");
      }
    }
  }
  return results;
}

namespace
{
std::vector<MedialAxisResult> transformsOfUnitSurface(const TriangleSurface& surface,
  const MedialAxisParameters& parameters, const std::vector<int>& sphereCounts,
  const std::function<bool()>& cancelled, const std::function<void(double)>& progress)
{
  const auto report = [&](double fraction) {
    if (progress)
    {
      progress(fraction);
    }
  };
  const auto checkCancelled = [&]() {
    if (cancelled && cancelled())
    {
      throw FitCancelled();
    }
  };
  report(0.0);
  const auto start = Clock::now();
  const std::vector<Vec3> samples = surfaceSamples(surface, parameters.maxSamples,
    static_cast<int>(parameters.extraSampleRatio * surface.vertices.size()), parameters.seed);
  // The winding numbers' hierarchy is built beside the first Delaunay
  // tetrahedralization (both serial; the inside test is their first
  // meeting point) when a second thread is allowed: on the 135k-vertex
  // horse that hides its 0.45 s. The values do not depend on where it is built.
  std::future<WindingNumber> windingBuild = std::async(
    currentThreadCount() > 1 ? std::launch::async : std::launch::deferred,
    [&surface]() { return WindingNumber(surface); });
  std::optional<WindingNumber> winding;
  const auto insideTest = [&](const std::vector<Vec3>& points) {
    if (!winding)
    {
      winding.emplace(windingBuild.get());
    }
    return insideMask(*winding, points);
  };
  checkCancelled();
  // The initial meshes: the Voronoi medial mesh of the samples and, when the
  // samples are in degenerate position (many flat tetrahedra: the exact grid
  // of a box's faces, a symmetric sphere mesh, whose Voronoi faces through
  // flat tetrahedra are lost, leaving holes in the slabs), also that of the
  // samples jittered by a millionth of the diagonal (deterministically). The
  // jitter cannot replace the original: on a surface of revolution it turns
  // the exact axis into spikes that the flat-region edges avoid.
  struct Initial
  {
    std::vector<Vec3> samples;
    MedialMesh mesh;
    VoronoiMedialMeshInfo info;
    bool jittered = false;
  };
  std::vector<Initial> initials(1);
  initials[0].samples = samples;
  initials[0].mesh =
    innerVoronoiMedialMesh(samples, insideTest, VoronoiMedialMeshOptions(), &initials[0].info);
  if (initials[0].info.flatTetrahedra > parameters.maxFlatFraction * initials[0].info.tetrahedra)
  {
    checkCancelled();
    Initial jittered;
    jittered.samples = samples;
    const double amount = 1e-6 * boundingBoxDiagonal(surface.vertices);
    std::mt19937 rng(parameters.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (Vec3& p : jittered.samples)
    {
      p += amount * Vec3(unit(rng), unit(rng), unit(rng));
    }
    jittered.mesh = innerVoronoiMedialMesh(
      jittered.samples, insideTest, VoronoiMedialMeshOptions(), &jittered.info);
    jittered.jittered = true;
    initials.push_back(std::move(jittered));
  }
  const double voronoiSeconds = secondsSince(start);
  report(0.5);
  checkCancelled();

  const auto simplifyStart = Clock::now();
  const double diagonal = boundingBoxDiagonal(surface.vertices);
  std::vector<std::vector<SphereQuadric>> slabQuadrics, touching;
  for (const Initial& initial : initials)
  {
    slabQuadrics.push_back(parameters.slabQuadrics
        ? slabTangentQuadrics(initial.mesh)
        : std::vector<SphereQuadric>(initial.mesh.centers.size()));
    touching.push_back(
      contactQuadrics(initial.mesh, initial.samples, initial.info.contactSamples, 1.0));
  }
  // One candidate per (sphere count, initial mesh, contact weight), in
  // parallel (the collapses are serial): the greedy collapse order is
  // sensitive to the weight (horse frame 0 at 200 spheres: mean 1.94e-3 ..
  // 2.14e-3 of the diagonal over weights 0 .. 1), so the lowest-error
  // candidate of each sphere count is kept.
  // One run of the collapses serves every sphere count (they pass through
  // the larger counts on the way to the smallest).
  const int weights = static_cast<int>(parameters.contactWeights.size());
  const int perCount = weights * static_cast<int>(initials.size());
  const int count = perCount * static_cast<int>(sphereCounts.size());
  std::vector<Candidate> candidates(count);
  std::vector<std::string> errors(count);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < perCount; ++k)
  {
    const int i = k / weights;
    try
    {
      const std::vector<SphereQuadric> quadrics =
        weightedQuadrics(slabQuadrics[i], touching[i], parameters.contactWeights[k % weights]);
      const std::vector<SimplificationResult> simplified = simplifyMedialMeshTo(initials[i].mesh,
        quadrics, simplificationParameters(parameters, diagonal), sphereCounts, cancelled);
      for (std::size_t t = 0; t < sphereCounts.size(); ++t)
      {
        MedialAxisParameters forCount = parameters;
        forCount.targetSpheres = sphereCounts[t];
        candidates[t * perCount + k] = refinedCandidate(
          surface, initials[i].mesh, quadrics, simplified[t], forCount, diagonal, cancelled);
      }
    }
    catch (const FitCancelled&)
    {
      errors[k] = "cancelled";
    }
    catch (const std::exception& e)
    {
      errors[k] = e.what();
    }
  }
  checkCancelled();
  for (const std::string& e : errors)
  {
    if (!e.empty())
    {
      throw std::runtime_error("the medial axis transform failed: " + e);
    }
  }
  std::vector<MedialAxisResult> results(sphereCounts.size());
  const double simplifySeconds = secondsSince(simplifyStart);
  for (std::size_t t = 0; t < sphereCounts.size(); ++t)
  {
    // The candidate nearest the target sphere count (one whose collapses
    // got stuck has more spheres, so a lower error that is no fair
    // comparison), then the lowest mean error; ties to the first.
    const auto excess = [&](const Candidate& c) {
      return std::max(0, c.mesh.sphereCount() - sphereCounts[t]);
    };
    const int first = static_cast<int>(t) * perCount;
    int best = first;
    for (int k = first + 1; k < first + perCount; ++k)
    {
      const int e = excess(candidates[k]), b = excess(candidates[best]);
      if (e < b || (e == b && candidates[k].meanError < candidates[best].meanError))
      {
        best = k;
      }
    }
    MedialAxisResult& result = results[t];
    const Initial& chosen = initials[(best - first) / weights];
    result.sampleCount = static_cast<int>(samples.size());
    result.jittered = chosen.jittered;
    result.initialSpheres = chosen.mesh.sphereCount();
    result.initialEdges = static_cast<int>(allEdges(chosen.mesh).size());
    result.initialTriangles = static_cast<int>(chosen.mesh.triangles.size());
    result.contactWeight = parameters.contactWeights[best % weights];
    result.mesh = std::move(candidates[best].mesh);
    result.forcedCollapses = candidates[best].forcedCollapses;
    result.refined = candidates[best].refined;
    result.meanError = candidates[best].meanError;
    result.loneSpheresReplaced = candidates[best].loneSpheresReplaced;
    result.voronoiSeconds = voronoiSeconds;
    result.simplifySeconds = simplifySeconds;
  }
  report(1.0);
  return results;
}
} // namespace
} // namespace dmat
