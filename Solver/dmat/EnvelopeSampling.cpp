#include "dmat/EnvelopeSampling.h"

#include "dmat/EnvelopeQuery.h"
#include "dmat/Footprint.h"
#include "dmat/SurfaceDistance.h"
#include "dmat/WindingNumber.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dmat
{
namespace
{
const double kPi = 3.14159265358979323846;

int clampedCount(double count, int minimum, int maximum)
{
  return static_cast<int>(std::clamp(std::ceil(count), static_cast<double>(minimum),
    static_cast<double>(maximum)));
}

/// A Fibonacci lattice: n nearly even points on the sphere.
void sampleSphere(const Vec3& c, double r, double spacing, int cap, std::vector<Vec3>& out)
{
  const int n = clampedCount(4.0 * kPi * r * r / (spacing * spacing), 12, cap);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k)
  {
    const double z = 1.0 - (2.0 * k + 1.0) / n;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * k;
    out.push_back(c + r * Vec3(rho * std::cos(phi), rho * std::sin(phi), z));
  }
}

/// The side of the cone tangent to both spheres: the points
/// (1 - t)(c0 + r0 m) + t (c1 + r1 m) with m = sin(a) d + cos(a) u(theta),
/// sin(a) = (r0 - r1) / L, u around the axis d: m is the unit normal there.
void sampleCone(const Vec3& c0, double r0, const Vec3& c1, double r1, double spacing, int cap,
  std::vector<Vec3>& out)
{
  const Vec3 axis = c1 - c0;
  const double length = axis.norm();
  if (!(length > std::abs(r0 - r1)))
  {
    return; // one sphere contains the other: no side
  }
  const Vec3 d = axis / length;
  const double sinA = (r0 - r1) / length;
  const double cosA = std::sqrt(1.0 - sinA * sinA);
  const Vec3 e1 = d.unitOrthogonal();
  const Vec3 e2 = d.cross(e1);
  const double slant = std::sqrt(length * length - (r0 - r1) * (r0 - r1));
  const double circumference = 2.0 * kPi * std::max(r0, r1) * cosA;
  int along = clampedCount(slant / spacing + 1.0, 2, cap);
  int around = clampedCount(circumference / spacing, 8, cap);
  if (along * around > cap)
  {
    const double shrink = std::sqrt(static_cast<double>(cap) / (along * around));
    along = std::max(2, static_cast<int>(along * shrink));
    around = std::max(8, static_cast<int>(around * shrink));
  }
  for (int j = 0; j < around; ++j)
  {
    const double theta = 2.0 * kPi * j / around;
    const Vec3 m = sinA * d + cosA * (std::cos(theta) * e1 + std::sin(theta) * e2);
    const Vec3 p0 = c0 + r0 * m;
    const Vec3 p1 = c1 + r1 * m;
    for (int i = 0; i < along; ++i)
    {
      const double t = static_cast<double>(i) / (along - 1);
      out.push_back((1.0 - t) * p0 + t * p1);
    }
  }
}

/// A barycentric grid on triangle abc.
void sampleTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double spacing, int cap,
  std::vector<Vec3>& out)
{
  const double longest =
    std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  int m = clampedCount(longest / spacing, 1, cap);
  while (m > 1 && (m + 1) * (m + 2) / 2 > cap)
  {
    --m;
  }
  for (int i = 0; i <= m; ++i)
  {
    for (int j = 0; i + j <= m; ++j)
    {
      const double u = static_cast<double>(i) / m;
      const double v = static_cast<double>(j) / m;
      out.push_back(a + u * (b - a) + v * (c - a));
    }
  }
}
} // namespace

std::vector<Vec3> envelopeSamples(const MedialMesh& mesh, double spacing, int maxPerPrimitive)
{
  validateMedialMesh(mesh);
  if (!(spacing > 0.0) || !std::isfinite(spacing))
  {
    throw std::invalid_argument("envelopeSamples: the spacing must be positive and finite");
  }
  if (maxPerPrimitive < 12)
  {
    throw std::invalid_argument("envelopeSamples: at least 12 samples per primitive are needed");
  }
  const std::vector<Primitive> primitives = medialPrimitives(mesh);
  std::vector<Vec3> candidates;
  for (int k = 0; k < mesh.sphereCount(); ++k)
  {
    sampleSphere(mesh.centers[k], mesh.radii[k], spacing, maxPerPrimitive, candidates);
  }
  for (const Edge& e : allEdges(mesh))
  {
    sampleCone(mesh.centers[e[0]], mesh.radii[e[0]], mesh.centers[e[1]], mesh.radii[e[1]], spacing,
      maxPerPrimitive, candidates);
  }
  for (const Triangle& t : mesh.triangles)
  {
    Vec3 plus, minus;
    if (!slabTangentNormals(mesh.centers[t[0]], mesh.radii[t[0]], mesh.centers[t[1]],
          mesh.radii[t[1]], mesh.centers[t[2]], mesh.radii[t[2]], plus, minus))
    {
      continue; // no tangent planes: its spheres and cones bound it
    }
    for (const Vec3& n : {plus, minus})
    {
      sampleTriangle(mesh.centers[t[0]] + mesh.radii[t[0]] * n,
        mesh.centers[t[1]] + mesh.radii[t[1]] * n, mesh.centers[t[2]] + mesh.radii[t[2]] * n,
        spacing, maxPerPrimitive, candidates);
    }
  }
  // Keep the samples on the union's boundary.
  Vec3 lo = mesh.centers.front(), hi = lo;
  for (int k = 0; k < mesh.sphereCount(); ++k)
  {
    lo = lo.cwiseMin(mesh.centers[k] - Vec3::Constant(mesh.radii[k]));
    hi = hi.cwiseMax(mesh.centers[k] + Vec3::Constant(mesh.radii[k]));
  }
  const double tolerance = 1e-9 * (hi - lo).norm();
  const EnvelopeQuery query(mesh.centers, mesh.radii, primitives);
  std::vector<char> keep(candidates.size());
  const long n = static_cast<long>(candidates.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i)
  {
    keep[i] = query.minSignedDistance(candidates[i]).footprint.signedDistance >= -tolerance;
  }
  std::vector<Vec3> samples;
  for (long i = 0; i < n; ++i)
  {
    if (keep[i])
    {
      samples.push_back(candidates[i]);
    }
  }
  return samples;
}

EnvelopeToSurfaceErrors envelopeToSurfaceErrors(
  const TriangleSurface& surface, const MedialMesh& mesh, double samplesPerDiagonal)
{
  if (!(samplesPerDiagonal > 0.0) || !std::isfinite(samplesPerDiagonal))
  {
    throw std::invalid_argument("envelopeToSurfaceErrors: samples per diagonal must be positive");
  }
  const double diagonal = boundingBoxDiagonal(surface.vertices);
  if (!(diagonal > 0.0))
  {
    throw std::invalid_argument("envelopeToSurfaceErrors: the surface has no extent");
  }
  const std::vector<Vec3> samples = envelopeSamples(mesh, diagonal / samplesPerDiagonal);
  EnvelopeToSurfaceErrors e;
  e.samples = static_cast<int>(samples.size());
  if (samples.empty())
  {
    return e;
  }
  const std::vector<double> distance = SurfaceDistance(surface).distances(samples);
  const std::vector<double> winding = WindingNumber(surface).evaluate(samples);
  double sum = 0.0, sum2 = 0.0;
  int outside = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    sum += distance[i];
    sum2 += distance[i] * distance[i];
    e.max = std::max(e.max, distance[i]);
    if (winding[i] < 0.5)
    {
      ++outside;
      e.outsideMax = std::max(e.outsideMax, distance[i]);
    }
  }
  const double count = static_cast<double>(samples.size());
  e.mean = sum / count / diagonal;
  e.rms = std::sqrt(sum2 / count) / diagonal;
  e.max /= diagonal;
  e.outsideMax /= diagonal;
  e.outsideFraction = outside / count;
  return e;
}
} // namespace dmat
