// Point-to-surface distance against brute force, and envelope samples that
// lie on the envelope: the two halves of the envelope-to-surface error.
#include "TestSupport.h"
#include "dmat/EnvelopeQuery.h"
#include "dmat/EnvelopeSampling.h"
#include "dmat/SurfaceDistance.h"

#include <gtest/gtest.h>

#include <random>

using namespace dmat;

TEST(SurfaceDistance, ClosestPointOnTriangleKnownAnswers)
{
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closestPointOnTriangle(Vec3(0.2, 0.3, 5), a, b, c).isApprox(Vec3(0.2, 0.3, 0)));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(-1, -1, 1), a, b, c).isApprox(a));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(2, -1, 0), a, b, c).isApprox(b));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(0.5, -2, 0), a, b, c).isApprox(Vec3(0.5, 0, 0)));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(1, 1, 0), a, b, c).isApprox(Vec3(0.5, 0.5, 0)));
  // A degenerate (collinear) triangle: the nearest point of its segments.
  EXPECT_TRUE(closestPointOnTriangle(Vec3(0.5, 1, 0), a, b, Vec3(2, 0, 0)).isApprox(Vec3(0.5, 0, 0)));
}

TEST(SurfaceDistance, EqualsBruteForce)
{
  const TriangleSurface s = dmat_test::torusSurface(Vec3(0.1, 0.2, 0.3), 1.0, 0.35, 40, 14);
  const SurfaceDistance distance(s);
  std::mt19937 rng(5);
  for (const Vec3& p : dmat_test::randomPoints(rng, 3000, 2.0))
  {
    EXPECT_NEAR(distance.distance(p), surfaceDistanceBruteForce(p, s), 1e-12);
  }
  // Points on the surface are at distance 0.
  for (std::size_t k = 0; k < s.vertices.size(); k += 17)
  {
    EXPECT_NEAR(distance.distance(s.vertices[k]), 0.0, 1e-15);
  }
  EXPECT_THROW(SurfaceDistance(TriangleSurface{}), std::invalid_argument);
}

TEST(EnvelopeSampling, SamplesLieOnTheEnvelope)
{
  std::mt19937 rng(9);
  const MedialMesh mesh = dmat_test::randomMedialMesh(rng, 12, 5, 6);
  const std::vector<Vec3> samples = envelopeSamples(mesh, 0.02);
  ASSERT_GT(samples.size(), 1000u);
  const EnvelopeQuery query(mesh.centers, mesh.radii, medialPrimitives(mesh));
  for (const Vec3& p : samples)
  {
    // On the boundary of the union: no primitive contains it.
    EXPECT_NEAR(query.minSignedDistance(p).footprint.signedDistance, 0.0, 1e-9);
  }
}

TEST(EnvelopeSampling, CapsuleEnvelopeMatchesItsSurface)
{
  // capsuleSurface lies on the envelope of one cone: envelope-to-surface
  // distances are only the tessellation's chord error, and nothing of the
  // envelope lies far outside.
  const Vec3 c0(0, 0, 0), c1(2, 0.5, 0);
  const TriangleSurface s = dmat_test::capsuleSurface(c0, 0.6, c1, 0.3, 24, 48);
  MedialMesh mesh;
  mesh.centers = {c0, c1};
  mesh.radii = {0.6, 0.3};
  mesh.edges = {{0, 1}};
  const EnvelopeToSurfaceErrors e = envelopeToSurfaceErrors(s, mesh);
  const double diagonal = boundingBoxDiagonal(s.vertices);
  const double chord = 0.6 * (1.0 - std::cos(3.14159265358979 / 48)) / diagonal; // sagitta
  EXPECT_GT(e.samples, 1000);
  EXPECT_LT(e.max, 2.0 * chord);
  EXPECT_LT(e.mean, chord);
  // The envelope bulges over the flat triangles: pokes out by the chord error.
  EXPECT_GT(e.outsideFraction, 0.5);
  EXPECT_LT(e.outsideMax, 2.0 * chord);

  // A sphere that is too small: the envelope lies inside, every distance at
  // least the shortfall.
  MedialMesh small = mesh;
  small.radii = {0.5, 0.2};
  const EnvelopeToSurfaceErrors inside = envelopeToSurfaceErrors(s, small);
  EXPECT_EQ(inside.outsideFraction, 0.0);
  EXPECT_GT(inside.mean * diagonal, 0.09);
  EXPECT_LT(inside.max * diagonal, 0.1 + 1e-9);
}

TEST(EnvelopeSampling, BadInput)
{
  MedialMesh mesh;
  mesh.centers = {Vec3(0, 0, 0)};
  mesh.radii = {1.0};
  EXPECT_THROW(envelopeSamples(mesh, 0.0), std::invalid_argument);
  EXPECT_THROW(envelopeSamples(mesh, std::nan("")), std::invalid_argument);
  EXPECT_THROW(envelopeSamples(MedialMesh{}, 0.1), std::invalid_argument);
  EXPECT_EQ(envelopeSamples(mesh, 10.0).size(), 12u); // at least 12 on a sphere
}
