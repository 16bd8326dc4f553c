// Footprints on spheres, cones and slabs (Solver/dmat/Footprint.h) checked
// against brute-force minimisation of f(a) = ||v - c(a)|| - r(a) over the
// primitive, plus the geometric invariants the closed forms must satisfy
// (METHOD.md "Objects" and "Footprints (Sec. 1), closed form").
#include "dmat/Footprint.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using dmat::Footprint;
using dmat::Vec3;

using Rng = std::mt19937;

/// Up to three spheres of a primitive; only the first `count` are used.
struct Spheres
{
  int count = 0;
  std::array<Vec3, 3> c{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::array<double, 3> r{0.0, 0.0, 0.0};
};

Spheres makeCone(const Vec3& c0, double r0, const Vec3& c1, double r1)
{
  Spheres s;
  s.count = 2;
  s.c = {c0, c1, Vec3::Zero()};
  s.r = {r0, r1, 0.0};
  return s;
}

Spheres makeSlab(const Vec3& c0, double r0, const Vec3& c1, double r1, const Vec3& c2, double r2)
{
  Spheres s;
  s.count = 3;
  s.c = {c0, c1, c2};
  s.r = {r0, r1, r2};
  return s;
}

Footprint evaluate(const Vec3& v, const Spheres& s)
{
  if (s.count == 3)
  {
    return dmat::slabFootprint(v, s.c[0], s.r[0], s.c[1], s.r[1], s.c[2], s.r[2]);
  }
  return dmat::coneFootprint(v, s.c[0], s.r[0], s.c[1], s.r[1]);
}

/// Full-precision description of a case, so a failure can be reproduced.
std::string describe(const Vec3& v, const Spheres& s)
{
  std::ostringstream out;
  out << std::setprecision(17) << "v = (" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  for (int k = 0; k < s.count; ++k)
  {
    out << "; c" << k << " = (" << s.c[k].x() << ", " << s.c[k].y() << ", " << s.c[k].z()
        << "), r" << k << " = " << s.r[k];
  }
  return out.str();
}

/// Collects failures without flooding the log: thousands of cases share one
/// EXPECT, which reports the count and the first few reproducers.
struct FailureLog
{
  int count = 0;
  std::string first;

  void add(const std::string& message)
  {
    if (count < 4)
    {
      first += message + "\n";
    }
    ++count;
  }
};

double uniform(Rng& rng, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vec3 randomVec(Rng& rng, double half)
{
  return Vec3(uniform(rng, -half, half), uniform(rng, -half, half), uniform(rng, -half, half));
}

Vec3 randomUnit(Rng& rng)
{
  std::normal_distribution<double> normal(0.0, 1.0);
  Vec3 u(normal(rng), normal(rng), normal(rng));
  while (u.norm() < 1e-3)
  {
    u = Vec3(normal(rng), normal(rng), normal(rng));
  }
  return u.normalized();
}

/// 10^U(lo, hi): log-uniform magnitudes for degeneracy sweeps.
double logUniform(Rng& rng, double lo, double hi)
{
  return std::pow(10.0, uniform(rng, lo, hi));
}

/// Unit vector perpendicular to unit d (any one).
Vec3 perpendicular(Rng& rng, const Vec3& d)
{
  Vec3 p = randomUnit(rng);
  p -= p.dot(d) * d;
  while (p.norm() < 1e-3)
  {
    p = randomUnit(rng);
    p -= p.dot(d) * d;
  }
  return p.normalized();
}

/// f(a) for barycentric (a0, a1, a2) straight from the definition.
double objective(const Vec3& v, const Spheres& s, double a0, double a1, double a2)
{
  const Vec3 c = a0 * s.c[0] + a1 * s.c[1] + a2 * s.c[2];
  const double r = a0 * s.r[0] + a1 * s.r[1] + a2 * s.r[2];
  return (v - c).norm() - r;
}

/// Minimum of a convex function on [lo, hi] by golden-section search; returns
/// the smallest value seen (every evaluated point is feasible, so this is an
/// upper bound on the true minimum that converges to it). Ties are safe: for
/// convex f, f(x1) == f(x2) means the minimum is attained in [x1, x2].
template <typename F>
double goldenMinimum(const F& f, double lo, double hi, int iterations, double* argmin = nullptr)
{
  const double invPhi = 0.5 * (std::sqrt(5.0) - 1.0);
  double best = std::min(f(lo), f(hi));
  double a = lo;
  double b = hi;
  double x1 = b - invPhi * (b - a);
  double x2 = a + invPhi * (b - a);
  double f1 = f(x1);
  double f2 = f(x2);
  for (int i = 0; i < iterations; ++i)
  {
    best = std::min(best, std::min(f1, f2));
    if (f1 <= f2)
    {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - invPhi * (b - a);
      f1 = f(x1);
    }
    else
    {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + invPhi * (b - a);
      f2 = f(x2);
    }
  }
  if (argmin != nullptr)
  {
    *argmin = 0.5 * (a + b);
  }
  return std::min(best, std::min(f1, f2));
}

/// Brute-force cone minimum: a dense grid in t plus golden-section refinement
/// (f is convex in t, so the refinement finds the global minimum; the grid is
/// an independent guard against a broken refinement).
double bruteForceCone(const Vec3& v, const Spheres& s, int gridSamples)
{
  const auto f = [&](double t) { return objective(v, s, 1.0 - t, t, 0.0); };
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < gridSamples; ++i)
  {
    best = std::min(best, f(static_cast<double>(i) / (gridSamples - 1)));
  }
  return std::min(best, goldenMinimum(f, 0.0, 1.0, 80));
}

/// Brute-force slab minimum: nested golden-section search over (a1, a2) with
/// a0 = 1 - a1 - a2. Partial minimisation of a jointly convex function over a
/// convex set is convex, so the outer search is valid too.
double bruteForceSlab(const Vec3& v, const Spheres& s)
{
  const auto inner = [&](double a1) {
    const double top = std::max(0.0, 1.0 - a1);
    const auto f = [&](double a2) { return objective(v, s, std::max(0.0, 1.0 - a1 - a2), a1, a2); };
    return goldenMinimum(f, 0.0, top, 64);
  };
  return goldenMinimum(inner, 0.0, 1.0, 64);
}

/// Minimum over the barycentric grid with step 1/n (an independent, slow check
/// of bruteForceSlab: it can only be above the true minimum).
double gridSlab(const Vec3& v, const Spheres& s, int n)
{
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i)
  {
    for (int j = 0; i + j <= n; ++j)
    {
      const double a1 = static_cast<double>(i) / n;
      const double a2 = static_cast<double>(j) / n;
      best = std::min(best, objective(v, s, 1.0 - a1 - a2, a1, a2));
    }
  }
  return best;
}

/// Length scale of a case: rounding in any formula is relative to it. The
/// coordinates' magnitudes count too (a far translation costs digits).
double caseScale(const Vec3& v, const Spheres& s)
{
  double scale = v.norm();
  for (int k = 0; k < s.count; ++k)
  {
    scale = std::max({scale, (v - s.c[k]).norm(), s.c[k].norm(), std::abs(s.r[k])});
  }
  return scale > 0.0 ? scale : 1.0;
}

/// Conditioning of a slab's barycentric coordinates: (longest edge)^2 over
/// twice the area, ~1/sin of the thinnest angle (1 for cones and for exactly
/// degenerate triangles, which must reduce to their cones exactly).
double conditioning(const Spheres& s)
{
  if (s.count < 3)
  {
    return 1.0;
  }
  const double area2 = (s.c[1] - s.c[0]).cross(s.c[2] - s.c[0]).norm();
  const double edge2 = std::max({(s.c[1] - s.c[0]).squaredNorm(), (s.c[2] - s.c[1]).squaredNorm(),
    (s.c[2] - s.c[0]).squaredNorm()});
  return area2 > 0.0 ? std::max(1.0, edge2 / area2) : 1.0;
}

/// `base`, relaxed for thin triangles: a backward-stable closed form loses
/// about log10(conditioning) digits there (1e-13 * conditioning), but no more,
/// so the cancellation of a Gram determinant (conditioning^2) still fails.
/// Capped, since right above any "collinear" threshold nothing is accurate.
double relaxed(const Spheres& s, double base)
{
  return std::min(1e-3, std::max(base, 1e-13 * conditioning(s)));
}

bool allFinite(const Footprint& f)
{
  return std::isfinite(f.signedDistance) && f.barycentric.allFinite() && f.center.allFinite() &&
    std::isfinite(f.radius) && f.normal.allFinite();
}

/// Invariants every footprint must satisfy; returns "" or the first violation.
std::string checkInvariants(const Vec3& v, const Spheres& s, const Footprint& f)
{
  if (!allFinite(f))
  {
    return "non-finite field";
  }
  const double scale = caseScale(v, s);
  const Vec3& b = f.barycentric;
  double sum = 0.0;
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    if (k >= s.count && b[k] != 0.0)
    {
      return "unused barycentric slot not 0";
    }
    if (b[k] < 0.0)
    {
      return "negative barycentric";
    }
    sum += b[k];
    if (k < s.count)
    {
      center += b[k] * s.c[k];
      radius += b[k] * s.r[k];
    }
  }
  if (std::abs(sum - 1.0) > 1e-12)
  {
    return "barycentric does not sum to 1";
  }
  if ((center - f.center).norm() > 1e-12 * scale || std::abs(radius - f.radius) > 1e-12 * scale)
  {
    return "center/radius are not the interpolation of the barycentric";
  }
  const double distance = (v - f.center).norm();
  if (std::abs(distance - f.radius - f.signedDistance) > 1e-12 * scale)
  {
    return "signedDistance != ||v - center|| - radius";
  }
  std::ostringstream out;
  out << std::setprecision(3);
  const double unitError = std::abs(f.normal.norm() - 1.0);
  if (unitError > relaxed(s, 1e-12))
  {
    out << "normal not unit (|n| - 1 = " << unitError << ")";
    return out.str();
  }
  const double reconstruction = (v - (f.center + (f.radius + f.signedDistance) * f.normal)).norm();
  if (reconstruction > relaxed(s, 1e-9) * scale)
  {
    out << "v != center + (radius + signedDistance) * normal (off by " << reconstruction / scale
        << " of the scale)";
    return out.str();
  }
  // Outward (METHOD.md erratum of Eq. (4)-(5)): the normal points from the
  // interpolated centre towards v. Below 1e-9 of the scale the direction of
  // v - center is rounding noise.
  if (distance > relaxed(s, 1e-9) * scale && (f.normal - (v - f.center) / distance).norm() > relaxed(s, 1e-6))
  {
    return "normal does not point from center to v";
  }
  bool interior = true;
  for (int k = 0; k < s.count; ++k)
  {
    interior = interior && b[k] > 0.0;
  }
  if (f.inner != interior)
  {
    return "inner flag disagrees with the barycentric";
  }
  return "";
}

/// A query point for primitive s, of one of several kinds chosen by `kind`.
Vec3 randomQuery(Rng& rng, const Spheres& s, int kind)
{
  // A random interpolated sphere of the primitive.
  double a[3] = {uniform(rng, 0.0, 1.0), uniform(rng, 0.0, 1.0), s.count == 3 ? uniform(rng, 0.0, 1.0) : 0.0};
  const double total = a[0] + a[1] + a[2];
  Vec3 c = Vec3::Zero();
  double r = 0.0;
  for (int k = 0; k < s.count; ++k)
  {
    c += (a[k] / total) * s.c[k];
    r += (a[k] / total) * s.r[k];
  }
  switch (kind % 5)
  {
    case 0:
      return randomVec(rng, 3.0); // far or near, anywhere
    case 1:
      return c + uniform(rng, 0.0, 0.95) * r * randomUnit(rng); // inside the volume
    case 2:
      return c + uniform(rng, 0.9, 1.1) * r * randomUnit(rng); // near the surface
    case 3:
      return s.c[std::uniform_int_distribution<int>(0, s.count - 1)(rng)]; // at a centre
    default:
      return c; // at an interpolated centre (on the axis / in the plane)
  }
}

/// Compares one footprint with the brute force and the invariants; returns the
/// discrepancy relative to the case's scale. The tolerance is relaxed for thin
/// triangles only (see relaxed()).
double checkAgainstBruteForce(const Vec3& v, const Spheres& s, FailureLog& log, double tolerance = 1e-9,
  int coneGrid = 2001)
{
  const Footprint f = evaluate(v, s);
  const std::string problem = checkInvariants(v, s, f);
  if (!problem.empty())
  {
    log.add(problem + ": " + describe(v, s));
  }
  const double brute = s.count == 3 ? bruteForceSlab(v, s) : bruteForceCone(v, s, coneGrid);
  const double discrepancy = std::abs(f.signedDistance - brute) / caseScale(v, s);
  if (!(discrepancy <= relaxed(s, tolerance)))
  {
    std::ostringstream out;
    out << std::setprecision(17) << "signedDistance " << f.signedDistance << " vs brute force "
        << brute << ": " << describe(v, s);
    log.add(out.str());
  }
  return discrepancy;
}

/// Radius in [0.01, 1].
double randomRadius(Rng& rng)
{
  return uniform(rng, 0.01, 1.0);
}

/// A random cone of one of several kinds (generic and degenerate).
Spheres randomCone(Rng& rng, int kind)
{
  const Vec3 c0 = randomVec(rng, 1.0);
  Vec3 c1 = randomVec(rng, 1.0);
  double r0 = randomRadius(rng);
  double r1 = randomRadius(rng);
  const double length = (c1 - c0).norm();
  switch (kind % 7)
  {
    case 1: // one sphere contains the other: |r1 - r0| >= |c1 - c0|
      r1 = r0 + length * uniform(rng, 1.0, 2.0);
      break;
    case 2: // nearly tangent containment: d_r^2 just below or above 1
    {
      const double dr = 1.0 + (uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * logUniform(rng, -15.0, -2.0);
      r1 = r0 + length * dr;
      break;
    }
    case 3: // coincident centres
      c1 = c0;
      break;
    case 4: // tiny length
      c1 = c0 + logUniform(rng, -15.0, -5.0) * randomUnit(rng);
      break;
    case 5: // nearly equal spheres
      c1 = c0 + logUniform(rng, -9.0, -4.0) * randomUnit(rng);
      r1 = r0 * (1.0 + uniform(rng, -1e-6, 1e-6));
      break;
    case 6: // exactly axis-aligned, so that points can lie exactly on the axis
      c1 = c0 + Vec3(uniform(rng, 0.1, 2.0), 0.0, 0.0);
      break;
    default:
      break;
  }
  if (uniform(rng, 0.0, 1.0) < 0.5)
  {
    std::swap(r0, r1); // both orders of the larger sphere
  }
  return makeCone(c0, r0, c1, r1);
}

/// A random slab of one of several kinds (generic and degenerate).
Spheres randomSlab(Rng& rng, int kind)
{
  Vec3 c0 = randomVec(rng, 1.0);
  Vec3 c1 = randomVec(rng, 1.0);
  Vec3 c2 = randomVec(rng, 1.0);
  double r0 = randomRadius(rng);
  double r1 = randomRadius(rng);
  double r2 = randomRadius(rng);
  switch (kind % 9)
  {
    case 1: // small triangle, spread radii: ||grad r|| >= 1, no tangent planes
      c1 = c0 + 0.1 * randomVec(rng, 1.0);
      c2 = c0 + 0.1 * randomVec(rng, 1.0);
      break;
    case 2: // near-collinear, arbitrary radii
    case 3: // near-collinear, equal radii (tangent planes exist)
    {
      const Vec3 e = c1 - c0;
      const double height = logUniform(rng, -12.0, -2.0) * e.norm();
      c2 = c0 + uniform(rng, -0.5, 1.5) * e + height * perpendicular(rng, e.normalized());
      if (kind % 9 == 3)
      {
        r1 = r0;
        r2 = r0;
      }
      break;
    }
    case 4: // exactly collinear: dyadic coordinates make e1 x e2 exactly 0
    {
      const auto dyadic = [&]() { return std::round(uniform(rng, -8.0, 8.0)) / 8.0; };
      c0 = Vec3(dyadic(), dyadic(), dyadic());
      const Vec3 e(dyadic(), dyadic(), dyadic() + 0.25);
      const double lambdas[4] = {0.5, 2.0, -1.0, 0.25};
      c1 = c0 + e;
      c2 = c0 + lambdas[std::uniform_int_distribution<int>(0, 3)(rng)] * e;
      break;
    }
    case 5: // coincident centres (two or all three)
      c2 = c0;
      if (uniform(rng, 0.0, 1.0) < 0.3)
      {
        c1 = c0;
      }
      break;
    case 6: // one sphere contains the others
      r0 = std::max((c1 - c0).norm() + r1, (c2 - c0).norm() + r2) * uniform(rng, 1.0, 1.5);
      break;
    case 7: // equal radii (symmetric slab)
      r1 = r0;
      r2 = r0;
      break;
    case 8: // radii affine along a near-collinear triangle: moderate gradient
    {
      const Vec3 e = c1 - c0;
      const double lambda = uniform(rng, -0.5, 1.5);
      c2 = c0 + lambda * e + logUniform(rng, -12.0, -2.0) * e.norm() * perpendicular(rng, e.normalized());
      r1 = r0 + uniform(rng, -0.5, 0.5) * e.norm();
      r1 = std::max(r1, 0.01);
      r2 = r0 + lambda * (r1 - r0);
      r2 = std::max(r2, 0.01);
      break;
    }
    default:
      break;
  }
  return makeSlab(c0, r0, c1, r1, c2, r2);
}

/// In-plane gradient of the affine radius, solved in an orthonormal basis
/// (u1 along e1) of the plane: a triangular system, a different and better
/// conditioned route than Footprint.cpp's Gram system.
Vec3 radiusGradient(const Spheres& s, Vec3& planeNormal)
{
  const Vec3 e1 = s.c[1] - s.c[0];
  const Vec3 e2 = s.c[2] - s.c[0];
  planeNormal = e1.cross(e2).normalized();
  const Vec3 u1 = e1.normalized();
  const Vec3 u2 = planeNormal.cross(u1);
  // g = a u1 + b u2 with g.e1 = r1 - r0 (e1.u2 = 0) and g.e2 = r2 - r0.
  const double a = (s.r[1] - s.r[0]) / e1.norm();
  const double b = (s.r[2] - s.r[0] - a * e2.dot(u1)) / e2.dot(u2);
  return a * u1 + b * u2;
}

/// Largest brute-force discrepancies, kept apart for well-shaped primitives
/// and thin triangles (whose tolerance is relaxed).
struct DiscrepancyStats
{
  double wellShaped = 0.0;
  double thin = 0.0;

  void add(const Spheres& s, double discrepancy)
  {
    double& slot = conditioning(s) < 1e3 ? wellShaped : thin;
    slot = std::max(slot, discrepancy);
  }

  void report(const char* what) const
  {
    std::cout << "[ info     ] " << what << ": max |signedDistance - brute force| / scale = "
              << wellShaped << " (thin triangles: " << thin << ")\n";
  }
};

// ---------------------------------------------------------------------------

TEST(SphereFootprint, DistanceNormalAndCentre)
{
  const Vec3 c(0.5, -0.25, 2.0);
  const Footprint f = dmat::sphereFootprint(Vec3(0.5, 2.75, 2.0), c, 1.0);
  EXPECT_DOUBLE_EQ(f.signedDistance, 2.0);
  EXPECT_TRUE(f.normal.isApprox(Vec3::UnitY()));
  EXPECT_EQ(f.barycentric, Vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(f.center, c);
  EXPECT_EQ(f.radius, 1.0);
  EXPECT_FALSE(f.inner);
  // At the centre: -r and the documented +z fallback.
  const Footprint g = dmat::sphereFootprint(c, c, 0.75);
  EXPECT_EQ(g.signedDistance, -0.75);
  EXPECT_EQ(g.normal, Vec3::UnitZ());
}

TEST(ConeFootprint, MatchesBruteForceOnRandomCones)
{
  Rng rng(20240601);
  FailureLog log;
  DiscrepancyStats stats;
  int innerCount = 0;
  for (int i = 0; i < 2100; ++i)
  {
    const Spheres s = randomCone(rng, i);
    for (int kind = 0; kind < 5; ++kind)
    {
      const Vec3 v = randomQuery(rng, s, kind + i);
      // The 20001-sample grid on every tenth cone; golden refinement on all.
      stats.add(s, checkAgainstBruteForce(v, s, log, 1e-9, i % 10 == 0 ? 20001 : 2001));
      const Footprint f = evaluate(v, s);
      innerCount += f.inner ? 1 : 0;
      // Eq. (3): an inner cone footprint's normal satisfies n.d_c = -d_r.
      const double length = (s.c[1] - s.c[0]).norm();
      // Where the minimiser is clearly interior and f strictly convex (v off
      // the axis, no containment), the returned t must be it: this makes the
      // inner flag and barycentric checks more than self-consistency.
      const double dr2 = length > 0.0 ? std::pow((s.r[1] - s.r[0]) / length, 2) : 1.0;
      const Vec3 dcUnit = length > 0.0 ? Vec3((s.c[1] - s.c[0]) / length) : Vec3::UnitX();
      const double h = ((v - s.c[0]) - (v - s.c[0]).dot(dcUnit) * dcUnit).norm();
      if (length > 1e-3 && dr2 < 1.0 - 1e-3 && h > 1e-2)
      {
        double tBest = 0.0;
        goldenMinimum([&](double t) { return objective(v, s, 1.0 - t, t, 0.0); }, 0.0, 1.0, 80, &tBest);
        if (tBest > 1e-4 && tBest < 1.0 - 1e-4 && (!f.inner || std::abs(f.barycentric[1] - tBest) > 1e-5))
        {
          log.add("minimiser t differs from the brute force's: " + describe(v, s));
        }
      }
      if (f.inner)
      {
        const Vec3 dc = (s.c[1] - s.c[0]) / length;
        const double dr = (s.r[1] - s.r[0]) / length;
        // Achievable to rounding: w is perpendicular to d_c by construction.
        if (std::abs(f.normal.dot(dc) + dr) > 1e-12)
        {
          log.add("n.dc != -dr: " + describe(v, s));
        }
      }
    }
  }
  stats.report("cones");
  EXPECT_EQ(log.count, 0) << log.first;
  // The sample must exercise both branches, or the comparisons prove little.
  EXPECT_GT(innerCount, 1000);
}

TEST(ConeFootprint, PointsNearAndOnTheAxis)
{
  Rng rng(77);
  FailureLog log;
  DiscrepancyStats stats;
  for (int i = 0; i < 600; ++i)
  {
    Spheres s = randomCone(rng, 0);
    if (i % 2 == 0)
    {
      // Axis along x: v = (x, c0.y, c0.z) has a radial part of exactly 0.
      s.c[1] = s.c[0] + Vec3(uniform(rng, 0.2, 2.0), 0.0, 0.0);
      const Vec3 v(s.c[0].x() + uniform(rng, -1.0, 3.0), s.c[0].y(), s.c[0].z());
      stats.add(s, checkAgainstBruteForce(v, s, log));
      const Footprint f = evaluate(v, s);
      // v on the axis: the footprint is the sphere centred at v when it is
      // on the segment (and d_r^2 < 1), so the distance is -r(t) there.
      const double t = (v.x() - s.c[0].x()) / (s.c[1].x() - s.c[0].x());
      const double dr = (s.r[1] - s.r[0]) / (s.c[1] - s.c[0]).norm();
      if (t > 1e-9 && t < 1.0 - 1e-9 && dr * dr < 1.0 && !f.inner)
      {
        log.add("on-axis point inside the segment is not inner: " + describe(v, s));
      }
    }
    else
    {
      const Vec3 dc = (s.c[1] - s.c[0]).normalized();
      const Vec3 v = s.c[0] + uniform(rng, -0.5, 1.5) * (s.c[1] - s.c[0]) +
        logUniform(rng, -13.0, -2.0) * perpendicular(rng, dc);
      stats.add(s, checkAgainstBruteForce(v, s, log));
    }
  }
  stats.report("points near the axis");
  EXPECT_EQ(log.count, 0) << log.first;
}

TEST(ConeFootprint, NormalIsUnitAndSatisfiesEq3NearTheAxis)
{
  // Points 1e-10 .. 1e-5 off an oblique axis. Footprint.cpp's w = radial / h
  // keeps the rounding of radial = rel - s d_c along d_c (about eps |rel| / h),
  // so n = sqrt(1 - d_r^2) w - d_r d_c is neither unit nor satisfies
  // n.d_c = -d_r; re-orthogonalising w against d_c makes both exact.
  const Vec3 c0(0.1, 0.2, 0.3);
  const Vec3 c1(0.9, -0.4, 0.7);
  const double r0 = 0.3;
  const double r1 = 0.6;
  const double length = (c1 - c0).norm();
  const Vec3 dc = (c1 - c0) / length;
  const double dr = (r1 - r0) / length;
  const Vec3 p = dc.cross(Vec3::UnitZ()).normalized();
  double worstUnit = 0.0;
  double worstEq3 = 0.0;
  for (double h : {1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5})
  {
    for (int k = 1; k < 100; ++k)
    {
      const Vec3 v = c0 + (k / 100.0) * (c1 - c0) + h * p;
      const Footprint f = dmat::coneFootprint(v, c0, r0, c1, r1);
      ASSERT_TRUE(f.inner);
      worstUnit = std::max(worstUnit, std::abs(f.normal.norm() - 1.0));
      worstEq3 = std::max(worstEq3, std::abs(f.normal.dot(dc) + dr));
    }
  }
  EXPECT_LE(worstUnit, 1e-12) << "e.g. v = c0 + 0.5 (c1 - c0) + 1e-10 p, p = unit(d_c x z)";
  EXPECT_LE(worstEq3, 1e-12);
}

TEST(ConeFootprint, ContainmentIsTheLargerSphere)
{
  // r1 - r0 = 2 > |c1 - c0| = 1: the volume is sphere 1, whatever v is.
  const Vec3 c0(0.0, 0.0, 0.0);
  const Vec3 c1(1.0, 0.0, 0.0);
  for (const Vec3& v : {Vec3(-3.0, 0.0, 0.0), Vec3(0.0, 0.0, 0.0), Vec3(0.3, 2.0, -1.0), Vec3(1.0, 0.0, 0.0)})
  {
    const Footprint f = dmat::coneFootprint(v, c0, 0.5, c1, 2.5);
    EXPECT_NEAR(f.signedDistance, (v - c1).norm() - 2.5, 1e-15);
    EXPECT_EQ(f.barycentric, Vec3(0.0, 1.0, 0.0));
    EXPECT_FALSE(f.inner);
    EXPECT_TRUE(allFinite(f));
  }
  // Coincident centres: the larger sphere, finite normal even at the centre.
  const Footprint g = dmat::coneFootprint(c0, c0, 0.5, c0, 0.7);
  EXPECT_EQ(g.signedDistance, -0.7);
  EXPECT_TRUE(allFinite(g));
  EXPECT_NEAR(g.normal.norm(), 1.0, 1e-15);
}

TEST(ConeFootprint, CapsuleClosedForm)
{
  // Equal radii: the capsule distance is the distance to the segment minus r.
  const Vec3 c0(0.0, 0.0, 0.0);
  const Vec3 c1(2.0, 0.0, 0.0);
  const Footprint f = dmat::coneFootprint(Vec3(0.5, 3.0, 4.0), c0, 1.0, c1, 1.0);
  EXPECT_NEAR(f.signedDistance, 4.0, 1e-14);
  EXPECT_NEAR(f.barycentric[1], 0.25, 1e-14);
  EXPECT_TRUE(f.inner);
  EXPECT_TRUE(f.normal.isApprox(Vec3(0.0, 0.6, 0.8), 1e-14));
}

TEST(SlabFootprint, MatchesBruteForceOnRandomSlabs)
{
  Rng rng(99991);
  FailureLog log;
  FailureLog normalLog;
  DiscrepancyStats stats;
  int innerCount = 0;
  for (int i = 0; i < 2700; ++i)
  {
    const Spheres s = randomSlab(rng, i);
    for (int kind = 0; kind < 5; ++kind)
    {
      const Vec3 v = randomQuery(rng, s, kind + i);
      stats.add(s, checkAgainstBruteForce(v, s, log));
      const Footprint f = evaluate(v, s);
      if (!f.inner)
      {
        continue;
      }
      ++innerCount;
      // Inner slab footprint: n = -g +- sqrt(1 - |g|^2) N, the one on v's side.
      Vec3 planeNormal;
      const Vec3 g = radiusGradient(s, planeNormal);
      const double z = (v - s.c[0]).dot(planeNormal);
      const double root = std::sqrt(std::max(0.0, 1.0 - g.squaredNorm()));
      const Vec3 plus = -g + root * planeNormal;
      const Vec3 minus = -g - root * planeNormal;
      const double scale = caseScale(v, s);
      // Near |g| = 1 the root amplifies rounding in g by 1/sqrt(1 - |g|^2).
      const double tol = relaxed(s, 1e-9) / std::max(root, 1e-3);
      if (std::abs(z) > 1e-9 * scale)
      {
        const Vec3 expected = z > 0.0 ? plus : minus;
        if ((f.normal - expected).norm() > tol)
        {
          normalLog.add("normal is not -g + sign(z) sqrt(1-|g|^2) N: " + describe(v, s));
        }
        if ((f.normal.dot(planeNormal) > 0.0) != (z > 0.0))
        {
          normalLog.add("normal not on v's side of the plane: " + describe(v, s));
        }
      }
      else if (std::min((f.normal - plus).norm(), (f.normal - minus).norm()) > tol)
      {
        normalLog.add("in-plane v: normal is neither tangent-plane normal: " + describe(v, s));
      }
    }
  }
  stats.report("slabs");
  EXPECT_EQ(log.count, 0) << log.first;
  EXPECT_EQ(normalLog.count, 0) << normalLog.first;
  EXPECT_GT(innerCount, 1000);
}

TEST(SlabFootprint, BruteForceAgreesWithDenseGrid)
{
  // Guards the brute force itself: the nested golden search must never be
  // above the dense (step 1/400) barycentric grid, and the footprint must
  // not be above it either (it is the minimum).
  Rng rng(4242);
  FailureLog log;
  for (int i = 0; i < 24; ++i)
  {
    const Spheres s = randomSlab(rng, i);
    const Vec3 v = randomQuery(rng, s, i);
    const double grid = gridSlab(v, s, 400);
    const double brute = bruteForceSlab(v, s);
    const double sd = evaluate(v, s).signedDistance;
    const double tol = 1e-12 * caseScale(v, s);
    if (brute > grid + tol || sd > grid + 1e-9 * caseScale(v, s))
    {
      std::ostringstream out;
      out << std::setprecision(17) << "grid " << grid << ", golden " << brute << ", footprint " << sd
          << ": " << describe(v, s);
      log.add(out.str());
    }
  }
  EXPECT_EQ(log.count, 0) << log.first;
}

TEST(SlabFootprint, NearCollinearTriangles)
{
  // Thin triangles with heights from 1e-12 to 1e-3 of the edge: the Gram
  // determinant g11 g22 - g12^2 cancels badly there, so every closed-form
  // branch decision is exercised against the brute force.
  Rng rng(31337);
  FailureLog log;
  DiscrepancyStats stats;
  for (int i = 0; i < 1500; ++i)
  {
    const Spheres s = randomSlab(rng, i % 2 == 0 ? 3 : 8);
    for (int kind = 0; kind < 3; ++kind)
    {
      const Vec3 v = randomQuery(rng, s, kind == 2 ? 4 : kind);
      stats.add(s, checkAgainstBruteForce(v, s, log));
    }
  }
  stats.report("near-collinear slabs");
  EXPECT_EQ(log.count, 0) << log.first;
}

TEST(SlabFootprint, ThinTriangleInteriorPoint)
{
  // Height 1e-8 of the long edge: well above Footprint.cpp's collinearity
  // threshold (1e-12), so the closed form is used. v projects inside the
  // triangle and the radii are equal, so the answer is |z| - r with centre v's
  // projection. Footprint.cpp solves the Gram system, whose determinant
  // g11 g22 - g12^2 (~1e-16 here) cancels to rounding noise, and returns a
  // wrong interior point (sd -0.05 instead of -0.1 at z = 0). Barycentrics
  // from cross products ((x - c0) x e2).N / |e1 x e2| are exact here.
  const Vec3 c0(0.0, 0.0, 0.0);
  const Vec3 c1(1.0, 0.0, 0.0);
  const Vec3 c2(0.6, 1e-8, 0.0);
  const double r = 0.1;
  for (double z : {0.0, 1e-3, 0.01, 0.5})
  {
    const Vec3 v(0.5, 3e-9, z);
    const Footprint f = dmat::slabFootprint(v, c0, r, c1, r, c2, r);
    EXPECT_NEAR(f.signedDistance, z - r, 1e-9) << "z = " << z;
    EXPECT_NEAR(f.center.x(), 0.5, 1e-9) << "z = " << z;
    EXPECT_NEAR(f.radius, r, 1e-15);
    EXPECT_LE((v - (f.center + (f.radius + f.signedDistance) * f.normal)).norm(), 1e-9) << "z = " << z;
  }
}

TEST(SlabFootprint, SymmetricSlabNormalsPointToTheVertexSide)
{
  // Equal radii: g = 0, the two tangent planes are z = +-r and Eq. (7) read
  // with sphere centres cannot tell them apart (METHOD.md).
  const Vec3 c0(0.0, 0.0, 0.0);
  const Vec3 c1(2.0, 0.0, 0.0);
  const Vec3 c2(0.0, 2.0, 0.0);
  const double r = 0.3;
  for (double z : {2.0, 0.5, 0.1, 1e-6, -1e-6, -0.1, -0.5, -2.0})
  {
    const Vec3 v(0.4, 0.5, z);
    const Footprint f = dmat::slabFootprint(v, c0, r, c1, r, c2, r);
    EXPECT_TRUE(f.inner) << "z = " << z;
    EXPECT_NEAR(f.signedDistance, std::abs(z) - r, 1e-15) << "z = " << z;
    EXPECT_TRUE(f.normal.isApprox(Vec3(0.0, 0.0, z > 0.0 ? 1.0 : -1.0), 1e-14)) << "z = " << z;
    EXPECT_NEAR(f.center.x(), 0.4, 1e-15);
    EXPECT_NEAR(f.center.y(), 0.5, 1e-15);
    // Same with the triangle's orientation reversed (N flips, the answer must not).
    const Footprint g = dmat::slabFootprint(v, c0, r, c2, r, c1, r);
    EXPECT_TRUE(g.normal.isApprox(f.normal, 1e-14)) << "z = " << z;
  }
}

TEST(SlabFootprint, InPlanePointInsideTheTriangle)
{
  const double r = 0.3;
  const Vec3 c0(0.0, 0.0, 0.0);
  const Vec3 c1(2.0, 0.0, 0.0);
  const Vec3 c2(0.0, 2.0, 0.0);
  const Vec3 v(0.5, 0.25, 0.0);
  const Footprint f = dmat::slabFootprint(v, c0, r, c1, r, c2, r);
  EXPECT_EQ(f.signedDistance, -r);
  EXPECT_TRUE(f.inner);
  EXPECT_TRUE(allFinite(f));
  EXPECT_NEAR(f.normal.norm(), 1.0, 1e-15);
  EXPECT_NEAR(f.barycentric[0], 0.625, 1e-15);
  EXPECT_NEAR(f.barycentric[1], 0.25, 1e-15);
  EXPECT_NEAR(f.barycentric[2], 0.125, 1e-15);
  // Unequal radii (|g| < 1): still the interpolated sphere centred at v.
  const Footprint g = dmat::slabFootprint(v, c0, 0.2, c1, 0.6, c2, 0.4);
  EXPECT_NEAR(g.signedDistance, -(0.625 * 0.2 + 0.25 * 0.6 + 0.125 * 0.4), 1e-15);
  EXPECT_TRUE(allFinite(g));
  EXPECT_NEAR(g.normal.norm(), 1.0, 1e-15);
}

TEST(SlabFootprint, EndSphereBeatsAnInnerBoundaryConeFootprint)
{
  // A big sphere at c0 and two small far ones: the cone (c1, c2) has an inner
  // footprint, but v is much nearer sphere 0 (METHOD.md "Slab footprint off
  // the interior": the appendix's rule would return the cone's footprint).
  const Vec3 c0(0.0, 0.0, 0.0);
  const Vec3 c1(3.0, 0.0, 0.0);
  const Vec3 c2(0.0, 3.0, 0.0);
  const Vec3 v(0.2, 0.2, 1.5);
  const Footprint cone12 = dmat::coneFootprint(v, c1, 0.1, c2, 0.1);
  ASSERT_TRUE(cone12.inner);
  const Footprint f = dmat::slabFootprint(v, c0, 1.0, c1, 0.1, c2, 0.1);
  const double expected = v.norm() - 1.0;
  ASSERT_LT(expected, cone12.signedDistance - 1.0);
  EXPECT_NEAR(f.signedDistance, expected, 1e-15);
  EXPECT_EQ(f.barycentric, Vec3(1.0, 0.0, 0.0));
  EXPECT_FALSE(f.inner);
  EXPECT_NEAR(bruteForceSlab(v, makeSlab(c0, 1.0, c1, 0.1, c2, 0.1)), expected, 1e-12);

  // The same situation found by random search: every such case must still be
  // the brute-force minimum.
  Rng rng(5150);
  FailureLog log;
  int found = 0;
  for (int i = 0; i < 4000 && found < 200; ++i)
  {
    const Spheres s = randomSlab(rng, 0);
    const Vec3 q = randomQuery(rng, s, 0);
    const Footprint cones[3] = {dmat::coneFootprint(q, s.c[0], s.r[0], s.c[1], s.r[1]),
      dmat::coneFootprint(q, s.c[1], s.r[1], s.c[2], s.r[2]),
      dmat::coneFootprint(q, s.c[0], s.r[0], s.c[2], s.r[2])};
    double bestInner = std::numeric_limits<double>::infinity();
    for (const Footprint& c : cones)
    {
      if (c.inner)
      {
        bestInner = std::min(bestInner, c.signedDistance);
      }
    }
    double bestSphere = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k)
    {
      bestSphere = std::min(bestSphere, (q - s.c[k]).norm() - s.r[k]);
    }
    const Footprint f = evaluate(q, s);
    if (f.inner || !(bestSphere < bestInner - 1e-6))
    {
      continue;
    }
    ++found;
    const double brute = bruteForceSlab(q, s);
    if (std::abs(f.signedDistance - brute) > 1e-9 * caseScale(q, s) ||
      std::abs(f.signedDistance - bestSphere) > 1e-12 * caseScale(q, s))
    {
      log.add("end-sphere case not the minimum: " + describe(q, s));
    }
  }
  EXPECT_GT(found, 20);
  EXPECT_EQ(log.count, 0) << log.first;
}

TEST(PrimitiveFootprint, DispatchesBySize)
{
  Rng rng(8);
  std::vector<Vec3> centers;
  std::vector<double> radii;
  for (int k = 0; k < 6; ++k)
  {
    centers.push_back(randomVec(rng, 1.0));
    radii.push_back(randomRadius(rng));
  }
  const auto same = [](const Footprint& a, const Footprint& b) {
    return a.signedDistance == b.signedDistance && a.barycentric == b.barycentric &&
      a.center == b.center && a.radius == b.radius && a.normal == b.normal && a.inner == b.inner;
  };
  for (int i = 0; i < 200; ++i)
  {
    const Vec3 v = randomVec(rng, 2.0);
    // Indices out of order, so slot order = the primitive's sphere order is tested.
    dmat::Primitive slab;
    slab.size = 3;
    slab.spheres = {4, 1, 2};
    EXPECT_TRUE(same(dmat::primitiveFootprint(v, slab, centers, radii),
      dmat::slabFootprint(v, centers[4], radii[4], centers[1], radii[1], centers[2], radii[2])));
    dmat::Primitive cone;
    cone.size = 2;
    cone.spheres = {5, 0, -1};
    EXPECT_TRUE(same(dmat::primitiveFootprint(v, cone, centers, radii),
      dmat::coneFootprint(v, centers[5], radii[5], centers[0], radii[0])));
    dmat::Primitive sphere;
    sphere.size = 1;
    sphere.spheres = {3, -1, -1};
    EXPECT_TRUE(same(dmat::primitiveFootprint(v, sphere, centers, radii),
      dmat::sphereFootprint(v, centers[3], radii[3])));
  }
}

TEST(Footprint, ExtremeScalesStayFiniteAndMatchBruteForce)
{
  // Sizes from 1e-8 to 1e8, some translated by 100 sizes: nothing may become
  // NaN and the brute force (scale-free) must still agree.
  Rng rng(271828);
  FailureLog log;
  DiscrepancyStats stats;
  for (int i = 0; i < 1200; ++i)
  {
    const double scale = logUniform(rng, -8.0, 8.0);
    const bool slab = i % 2 == 0;
    const Spheres unit = slab ? randomSlab(rng, i / 2) : randomCone(rng, i / 2);
    Spheres scaled = unit;
    // A translation of up to 100 sizes as well (for half of the cases).
    const Vec3 offset = i % 4 < 2 ? Vec3::Zero() : Vec3(100.0 * randomVec(rng, 1.0));
    for (int k = 0; k < unit.count; ++k)
    {
      scaled.c[k] = scale * (unit.c[k] + offset);
      scaled.r[k] = scale * unit.r[k];
    }
    for (int kind = 0; kind < 5; ++kind)
    {
      const Vec3 vUnit = randomQuery(rng, unit, kind);
      const Vec3 v = kind == 3 ? scaled.c[i % unit.count] : Vec3(scale * (vUnit + offset));
      const Footprint f = evaluate(v, scaled);
      if (!allFinite(f))
      {
        log.add("non-finite field: " + describe(v, scaled));
        continue;
      }
      stats.add(scaled, checkAgainstBruteForce(v, scaled, log));
    }
  }
  stats.report("extreme scales");
  EXPECT_EQ(log.count, 0) << log.first;

  // Points exactly at centres of huge and tiny primitives.
  for (double scale : {1e-8, 1e-3, 1.0, 1e3, 1e8})
  {
    const Vec3 a = scale * Vec3(0.1, 0.2, 0.3);
    const Vec3 b = scale * Vec3(0.9, -0.2, 0.3);
    const Vec3 c = scale * Vec3(0.4, 0.7, -0.1);
    for (const Vec3& v : {a, b, c, Vec3(0.5 * (a + b))})
    {
      EXPECT_TRUE(allFinite(dmat::coneFootprint(v, a, 0.1 * scale, b, 0.2 * scale)));
      EXPECT_TRUE(allFinite(dmat::coneFootprint(v, a, 0.1 * scale, a, 0.2 * scale)));
      EXPECT_TRUE(allFinite(dmat::slabFootprint(v, a, 0.1 * scale, b, 0.2 * scale, c, 0.15 * scale)));
      EXPECT_TRUE(allFinite(dmat::slabFootprint(v, a, 0.1 * scale, a, 0.2 * scale, a, 0.15 * scale)));
      const Vec3 mid = 0.5 * (a + b); // collinear slab with equal radii
      EXPECT_TRUE(allFinite(dmat::slabFootprint(v, a, 0.1 * scale, b, 0.1 * scale, mid, 0.1 * scale)));
    }
  }
}

// The envelope queries compare primitiveSignedDistance on prepared shapes and
// build the footprint of the winner only; that is exact only if both are the
// footprint functions' values bit for bit, on every branch.
TEST(PrimitiveShape, SignedDistanceAndFootprintEqualTheFreeFunctionsBitForBit)
{
  Rng rng(77);
  int inner = 0, outer = 0;
  for (int i = 0; i < 4000; ++i)
  {
    const Spheres s = i % 2 == 0 ? randomCone(rng, i / 2) : randomSlab(rng, i / 2);
    std::vector<Vec3> centers(s.c.begin(), s.c.begin() + s.count);
    std::vector<double> radii(s.r.begin(), s.r.begin() + s.count);
    dmat::Primitive p{s.count, {0, 1, s.count == 3 ? 2 : -1}};
    const dmat::PrimitiveShape shape = dmat::primitiveShape(p, centers, radii);
    for (int kind = 0; kind < 5; ++kind)
    {
      const Vec3 v = kind == 3 ? s.c[i % s.count] : randomQuery(rng, s, kind);
      const Footprint expected = evaluate(v, s);
      const Footprint f = dmat::primitiveFootprint(v, shape);
      const double d = dmat::primitiveSignedDistance(v, shape);
      ASSERT_EQ(d, f.signedDistance) << describe(v, s);
      ASSERT_EQ(f.signedDistance, expected.signedDistance) << describe(v, s);
      ASSERT_EQ(f.barycentric, expected.barycentric) << describe(v, s);
      ASSERT_EQ(f.center, expected.center) << describe(v, s);
      ASSERT_EQ(f.radius, expected.radius) << describe(v, s);
      ASSERT_EQ(f.normal, expected.normal) << describe(v, s);
      ASSERT_EQ(f.inner, expected.inner) << describe(v, s);
      ++(f.inner ? inner : outer);
    }
  }
  // Both the closed forms and the clamped branches were exercised.
  EXPECT_GT(inner, 2000);
  EXPECT_GT(outer, 2000);
  // A single sphere.
  const std::vector<Vec3> c{Vec3(1.0, 2.0, 3.0)};
  const std::vector<double> r{0.5};
  const dmat::PrimitiveShape sphere = dmat::primitiveShape(dmat::Primitive{1, {0, -1, -1}}, c, r);
  for (const Vec3& v : {Vec3(1.0, 2.0, 3.0), Vec3(2.0, 2.0, 3.0), Vec3(-4.0, 0.5, 9.0)})
  {
    const Footprint expected = dmat::sphereFootprint(v, c[0], r[0]);
    EXPECT_EQ(dmat::primitiveSignedDistance(v, sphere), expected.signedDistance);
    EXPECT_EQ(dmat::primitiveFootprint(v, sphere).normal, expected.normal);
  }
}
} // namespace
