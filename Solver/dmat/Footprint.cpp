#include "dmat/Footprint.h"

#include <algorithm>
#include <cmath>

namespace dmat
{
namespace
{
// Relative thresholds for degeneracy. They only decide which closed form is
// used; every branch returns a finite, valid footprint.
constexpr double kDegenerateLength = 1e-12;
constexpr double kTangentSlack = 1e-12;

/// Any unit vector perpendicular to unit vector d (deterministic).
Vec3 anyPerpendicular(const Vec3& d)
{
  const Vec3 axis = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return d.cross(axis).normalized();
}

/// The footprint on the interpolated sphere (c, r) with the normal from Eq. (6);
/// `fallback` is the normal used when v coincides with c.
Footprint clampedFootprint(const Vec3& v, const Vec3& c, double r, const Vec3& barycentric,
  const Vec3& fallback)
{
  Footprint f;
  const Vec3 offset = v - c;
  const double distance = offset.norm();
  f.signedDistance = distance - r;
  f.barycentric = barycentric;
  f.center = c;
  f.radius = r;
  f.normal = distance > 0.0 ? Vec3(offset / distance) : fallback;
  f.inner = false;
  return f;
}

/// Scale of a set of spheres, for relative degeneracy tests.
double sphereScale(std::initializer_list<double> values)
{
  double scale = 0.0;
  for (double x : values)
  {
    scale = std::max(scale, std::abs(x));
  }
  return scale > 0.0 ? scale : 1.0;
}

/// Maps a cone footprint over spheres (a, b) into slab slots (ia, ib).
Footprint liftConeFootprint(Footprint f, int ia, int ib)
{
  const double wa = f.barycentric[0];
  const double wb = f.barycentric[1];
  f.barycentric = Vec3::Zero();
  f.barycentric[ia] = wa;
  f.barycentric[ib] = wb;
  return f;
}

/// Smallest signed distance; ties keep the earlier one (deterministic).
const Footprint& better(const Footprint& a, const Footprint& b)
{
  return b.signedDistance < a.signedDistance ? b : a;
}

Footprint bestBoundaryCone(const Vec3& v, const Vec3& c0, double r0, const Vec3& c1, double r1,
  const Vec3& c2, double r2)
{
  const Footprint f01 = liftConeFootprint(coneFootprint(v, c0, r0, c1, r1), 0, 1);
  const Footprint f12 = liftConeFootprint(coneFootprint(v, c1, r1, c2, r2), 1, 2);
  const Footprint f02 = liftConeFootprint(coneFootprint(v, c0, r0, c2, r2), 0, 2);
  // A boundary cone's footprint is never an inner footprint of the slab.
  Footprint best = better(better(f01, f12), f02);
  best.inner = false;
  return best;
}
} // namespace

Footprint sphereFootprint(const Vec3& v, const Vec3& c, double r)
{
  return clampedFootprint(v, c, r, Vec3(1.0, 0.0, 0.0), Vec3::UnitZ());
}

Footprint coneFootprint(const Vec3& v, const Vec3& c0, double r0, const Vec3& c1, double r1)
{
  const Vec3 axis = c1 - c0;
  const double length = axis.norm();
  const double scale = sphereScale({r0, r1, c0.x(), c0.y(), c0.z(), c1.x(), c1.y(), c1.z()});
  const auto endSphere = [&](int end) {
    return end == 0 ? clampedFootprint(v, c0, r0, Vec3(1, 0, 0), length > 0 ? Vec3(-axis / length) : Vec3::UnitZ())
                    : clampedFootprint(v, c1, r1, Vec3(0, 1, 0), length > 0 ? Vec3(axis / length) : Vec3::UnitZ());
  };
  if (length <= kDegenerateLength * scale)
  {
    return endSphere(r1 > r0 ? 1 : 0);
  }
  const Vec3 dc = axis / length;        // Eq. (1)
  const double dr = (r1 - r0) / length; // Eq. (2)
  if (dr * dr >= 1.0 - kTangentSlack)
  {
    // One sphere contains the other: the volume is the larger sphere.
    return endSphere(dr > 0.0 ? 1 : 0);
  }
  // v = c0 + s dc + h w, with w the outward radial unit (METHOD.md erratum of
  // Eq. (4)-(5): w points from the axis to v).
  const Vec3 rel = v - c0;
  const double s = rel.dot(dc);
  Vec3 radial = rel - s * dc;
  // Re-orthogonalise: near the axis the rounding error along dc would
  // otherwise dominate w, and n would be neither unit nor satisfy Eq. (3).
  radial -= radial.dot(dc) * dc;
  const double h = radial.norm();
  const Vec3 w = h > kDegenerateLength * scale ? Vec3(radial / h) : anyPerpendicular(dc);
  const double sqrtTerm = std::sqrt(1.0 - dr * dr);
  // Stationary point of f(t) = ||v - c(t)|| - r(t); f is convex in t, so the
  // clamped stationary point is the global minimiser.
  const double t = (s + h * dr / sqrtTerm) / length;
  if (t <= 0.0)
  {
    return endSphere(0);
  }
  if (t >= 1.0)
  {
    return endSphere(1);
  }
  Footprint f;
  f.barycentric = Vec3(1.0 - t, t, 0.0);
  f.center = c0 + t * axis;
  f.radius = r0 + t * (r1 - r0);
  f.normal = sqrtTerm * w - dr * dc; // Eq. (3)-(5): n . dc = -dr
  // v - c(t*) = (h / sqrt(1 - dr^2)) n, so the distance is known in closed form.
  f.signedDistance = (v - f.center).norm() - f.radius;
  f.inner = true;
  return f;
}

namespace
{
/// The centres' plane of a slab and the in-plane gradient of its radius;
/// false for collinear or coincident centres.
bool slabPlane(const Vec3& c0, double r0, const Vec3& c1, double r1, const Vec3& c2, double r2,
  Vec3& normal, Vec3& gradient, double& doubleArea)
{
  const Vec3 e1 = c1 - c0;
  const Vec3 e2 = c2 - c0;
  const Vec3 cross = e1.cross(e2);
  doubleArea = cross.norm();
  const double edgeScale = std::max(e1.squaredNorm(), e2.squaredNorm());
  if (!(doubleArea > kDegenerateLength * edgeScale) || edgeScale == 0.0)
  {
    return false;
  }
  normal = cross / doubleArea;
  // g.e1 = r1 - r0, g.e2 = r2 - r0, g.N = 0. Written with cross products
  // (dual basis) rather than the Gram determinant, which squares the
  // conditioning of thin triangles.
  gradient = ((r1 - r0) * e2.cross(normal) + (r2 - r0) * normal.cross(e1)) / doubleArea;
  return true;
}
} // namespace

bool slabTangentNormals(const Vec3& c0, double r0, const Vec3& c1, double r1, const Vec3& c2,
  double r2, Vec3& plus, Vec3& minus)
{
  Vec3 normal, g;
  double doubleArea = 0.0;
  if (!slabPlane(c0, r0, c1, r1, c2, r2, normal, g, doubleArea) ||
    g.squaredNorm() >= 1.0 - kTangentSlack)
  {
    return false;
  }
  const double s = std::sqrt(1.0 - g.squaredNorm());
  plus = -g + s * normal;
  minus = -g - s * normal;
  return true;
}

Footprint slabFootprint(const Vec3& v, const Vec3& c0, double r0, const Vec3& c1, double r1,
  const Vec3& c2, double r2)
{
  Vec3 normal, g;
  double area2 = 0.0;
  if (!slabPlane(c0, r0, c1, r1, c2, r2, normal, g, area2))
  {
    // Collinear or coincident centres: the slab is its boundary cones.
    return bestBoundaryCone(v, c0, r0, c1, r1, c2, r2);
  }
  const double g2 = g.squaredNorm();
  if (g2 >= 1.0 - kTangentSlack)
  {
    // No tangent planes: the slab's volume is the union of its boundary cones.
    return bestBoundaryCone(v, c0, r0, c1, r1, c2, r2);
  }
  const double sqrtTerm = std::sqrt(1.0 - g2);
  const Vec3 e1 = c1 - c0;
  const Vec3 e2 = c2 - c0;
  // v = q + z N; the stationary point of ||v - x|| - r(x) over the plane.
  const double z = (v - c0).dot(normal);
  const Vec3 q = v - z * normal;
  const Vec3 x = q + (std::abs(z) / sqrtTerm) * g;
  // Barycentric coordinates of x in the triangle (c0, c1, c2).
  const Vec3 rel = x - c0;
  const double b1 = rel.cross(e2).dot(normal) / area2;
  const double b2 = e1.cross(rel).dot(normal) / area2;
  const double b0 = 1.0 - b1 - b2;
  if (!(b0 > 0.0 && b1 > 0.0 && b2 > 0.0))
  {
    return bestBoundaryCone(v, c0, r0, c1, r1, c2, r2);
  }
  Footprint f;
  f.barycentric = Vec3(b0, b1, b2);
  f.center = b0 * c0 + b1 * c1 + b2 * c2;
  f.radius = b0 * r0 + b1 * r1 + b2 * r2;
  // The tangent triangle on v's side (METHOD.md's reading of Eq. (7)): of
  // n = -g +- sqrt(1 - |g|^2) N, the one with the sign of z. On the plane
  // (z = 0) both are equally near; +N is taken.
  f.normal = -g + (z >= 0.0 ? sqrtTerm : -sqrtTerm) * normal;
  f.signedDistance = (v - f.center).norm() - f.radius;
  f.inner = true;
  return f;
}

Footprint primitiveFootprint(const Vec3& v, const Primitive& p, const std::vector<Vec3>& centers,
  const std::vector<double>& radii)
{
  const auto& s = p.spheres;
  switch (p.size)
  {
    case 3:
      return slabFootprint(v, centers[s[0]], radii[s[0]], centers[s[1]], radii[s[1]],
        centers[s[2]], radii[s[2]]);
    case 2:
      return coneFootprint(v, centers[s[0]], radii[s[0]], centers[s[1]], radii[s[1]]);
    default:
      return sphereFootprint(v, centers[s[0]], radii[s[0]]);
  }
}
} // namespace dmat
