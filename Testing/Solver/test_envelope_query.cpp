// The accelerated nearest-primitive queries (correspondences and envelope
// distances) equal brute force exactly, and do not depend on the threads.
#include "TestSupport.h"
#include "dmat/Correspondence.h"
#include "dmat/EnvelopeQuery.h"
#include "dmat/MaFile.h"
#include "dmat/ObjFile.h"
#include "dmat/ReconstructionError.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace dmat;
using dmat_test::randomMedialMesh;
using dmat_test::randomPoints;

namespace
{
void expectSameCorrespondences(
  const std::vector<Correspondence>& a, const std::vector<Correspondence>& b)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_EQ(a[i].primitive, b[i].primitive) << "vertex " << i;
    ASSERT_EQ(a[i].signedDistance, b[i].signedDistance) << "vertex " << i;
    ASSERT_EQ(a[i].barycentric, b[i].barycentric) << "vertex " << i;
    ASSERT_EQ(a[i].normal, b[i].normal) << "vertex " << i;
  }
}
} // namespace

TEST(EnvelopeQuery, RandomMeshesEqualBruteForce)
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 6; ++trial)
  {
    const MedialMesh mesh = randomMedialMesh(rng, 40, 30, 25);
    const std::vector<Primitive> primitives = medialPrimitives(mesh);
    const EnvelopeQuery query(mesh.centers, mesh.radii, primitives);
    const std::vector<Vec3> points = randomPoints(rng, 1500, 1.6);
    std::uniform_int_distribution<int> hintPick(-1, static_cast<int>(primitives.size()) - 1);
    for (const Vec3& v : points)
    {
      const PrimitiveHit s = bruteForceMinSignedDistance(v, mesh.centers, mesh.radii, primitives);
      const PrimitiveHit q = bruteForceMinSquaredDistance(v, mesh.centers, mesh.radii, primitives);
      const int hint = hintPick(rng);
      const PrimitiveHit fs = query.minSignedDistance(v, hint);
      const PrimitiveHit fq = query.minSquaredDistance(v, hint);
      ASSERT_EQ(fs.primitive, s.primitive);
      ASSERT_EQ(fs.footprint.signedDistance, s.footprint.signedDistance);
      ASSERT_EQ(fq.primitive, q.primitive);
      ASSERT_EQ(fq.footprint.signedDistance, q.footprint.signedDistance);
      // The two rules really differ: sd <= the E_d pick's sd, |sd| the other way.
      ASSERT_LE(s.footprint.signedDistance, q.footprint.signedDistance);
      ASSERT_LE(std::abs(q.footprint.signedDistance), std::abs(s.footprint.signedDistance));
    }
  }
}

// The pruning bounds (a cone's segment, a slab's plane, the box of the
// spheres) must stay below the exact values on degenerate primitives too:
// collinear and coincident slab centres, a zero-length cone, a sphere inside
// its neighbour, tiny spheres beside a large one; and for points on and just
// off the envelope, where the best value is near 0 and every bound counts.
TEST(EnvelopeQuery, DegeneratePrimitivesAndPointsOnTheEnvelopeEqualBruteForce)
{
  MedialMesh mesh;
  const auto sphere = [&](const Vec3& c, double r) {
    mesh.centers.push_back(c);
    mesh.radii.push_back(r);
    return mesh.sphereCount() - 1;
  };
  const int big = sphere(Vec3(0, 0, 0), 1.0);
  const int tinyA = sphere(Vec3(1.2, 0, 0), 0.01);
  const int tinyB = sphere(Vec3(1.2, 0.3, 0), 0.02);
  const int line0 = sphere(Vec3(-2, -1, 0), 0.2); // three collinear centres
  const int line1 = sphere(Vec3(-1.5, -1, 0), 0.3);
  const int line2 = sphere(Vec3(-1, -1, 0), 0.25);
  const int same0 = sphere(Vec3(0, 2, 1), 0.3); // two coincident centres
  const int same1 = sphere(Vec3(0, 2, 1), 0.4);
  const int other = sphere(Vec3(0.5, 2.5, 1), 0.2);
  const int inner = sphere(Vec3(0.1, 0.1, 0.1), 0.3); // inside the big sphere
  const int flat0 = sphere(Vec3(2, 2, 0), 0.5); // a slab in the plane z = 0
  const int flat1 = sphere(Vec3(3, 2, 0), 0.5);
  const int flat2 = sphere(Vec3(2.5, 3, 0), 0.5);
  sphere(Vec3(-3, 3, 3), 0.1); // a lone sphere
  mesh.triangles = {{big, tinyA, tinyB}, {line0, line1, line2}, {same0, same1, other},
    {flat0, flat1, flat2}};
  mesh.edges = {{big, inner}, {tinyA, line2}, {same0, same1}, {flat0, big}};
  validateMedialMesh(mesh);
  const std::vector<Primitive> primitives = medialPrimitives(mesh);
  const EnvelopeQuery query(mesh.centers, mesh.radii, primitives);
  std::mt19937 rng(11);
  std::vector<Vec3> points = randomPoints(rng, 3000, 4.0);
  // Points on the envelope (each random point's nearest footprint) and a
  // hair inside and outside it, and points in the slab's plane.
  std::normal_distribution<double> hair(0.0, 1e-9);
  const std::size_t random = points.size();
  for (std::size_t i = 0; i < random; ++i)
  {
    const Footprint f =
      bruteForceMinSignedDistance(points[i], mesh.centers, mesh.radii, primitives).footprint;
    const Vec3 onEnvelope = f.center + f.radius * f.normal;
    points.push_back(onEnvelope);
    points.push_back(onEnvelope + hair(rng) * f.normal);
    points.push_back(Vec3(points[i].x(), points[i].y(), 0.0));
  }
  for (const Vec3& v : points)
  {
    for (const int hint : {-1, 0, static_cast<int>(primitives.size()) - 1})
    {
      const PrimitiveHit s = bruteForceMinSignedDistance(v, mesh.centers, mesh.radii, primitives);
      const PrimitiveHit q = bruteForceMinSquaredDistance(v, mesh.centers, mesh.radii, primitives);
      const PrimitiveHit fs = query.minSignedDistance(v, hint);
      const PrimitiveHit fq = query.minSquaredDistance(v, hint);
      ASSERT_EQ(fs.primitive, s.primitive) << v.transpose();
      ASSERT_EQ(fs.footprint.signedDistance, s.footprint.signedDistance) << v.transpose();
      ASSERT_EQ(fq.primitive, q.primitive) << v.transpose();
      ASSERT_EQ(fq.footprint.signedDistance, q.footprint.signedDistance) << v.transpose();
    }
  }
}

TEST(EnvelopeQuery, TiesGoToTheSmallerPrimitiveIndex)
{
  // Two identical cones: every point ties; both searches must pick primitive 0.
  MedialMesh mesh;
  mesh.centers = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0)};
  mesh.radii = {0.2, 0.1, 0.2, 0.1};
  mesh.edges = {{2, 3}, {0, 1}};
  const std::vector<Primitive> primitives = medialPrimitives(mesh);
  const EnvelopeQuery query(mesh.centers, mesh.radii, primitives);
  std::mt19937 rng(3);
  for (const Vec3& v : randomPoints(rng, 200, 1.0))
  {
    EXPECT_EQ(query.minSignedDistance(v, 1).primitive, 0);
    EXPECT_EQ(query.minSquaredDistance(v, 1).primitive, 0);
  }
}

TEST(EnvelopeQuery, HorseCorrespondencesAndErrorsEqualBruteForce)
{
  DMAT_REQUIRE_SHARED_DATA();
  const TriangleSurface surface = readObjFile(dmat_test::sharedDataPath("horse-gallop/0001.obj"));
  const MedialMesh mesh =
    readMaFile(dmat_test::sharedDataPath("medial/horse-gallop_0001_qmat_n200.ma"));
  const std::vector<Primitive> primitives = medialPrimitives(mesh);
  for (CorrespondenceRule rule : {CorrespondenceRule::SquaredDistance, CorrespondenceRule::SignedDistance})
  {
    expectSameCorrespondences(computeCorrespondences(surface.vertices, mesh, primitives, rule),
      computeCorrespondencesBruteForce(surface.vertices, mesh, primitives, rule));
  }
  const std::vector<double> fast =
    envelopeDistances(surface.vertices, mesh.centers, mesh.radii, primitives);
  const std::vector<double> slow =
    envelopeDistancesBruteForce(surface.vertices, mesh.centers, mesh.radii, primitives);
  ASSERT_EQ(fast, slow);
  // The unfitted Q-MAT mesh's errors as SOURCE.txt states them (mean 1.94e-3,
  // RMS 3.11e-3, max 3.05e-2 of the diagonal 2.5434).
  const double diagonal = boundingBoxDiagonal(surface.vertices);
  EXPECT_NEAR(diagonal, 2.5434, 1e-4);
  const ErrorStats stats = relativeErrorStats(fast, diagonal);
  EXPECT_NEAR(stats.mean, 1.94e-3, 0.005e-3);
  EXPECT_NEAR(stats.rms, 3.11e-3, 0.005e-3);
  EXPECT_NEAR(stats.max, 3.05e-2, 0.005e-2);
}

TEST(EnvelopeQuery, ResultsDoNotDependOnTheThreadCount)
{
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  std::mt19937 rng(11);
  const MedialMesh mesh = randomMedialMesh(rng, 60, 40, 30);
  const std::vector<Primitive> primitives = medialPrimitives(mesh);
  const std::vector<Vec3> points = randomPoints(rng, 5000, 1.5);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto c1 = computeCorrespondences(points, mesh, primitives, CorrespondenceRule::SquaredDistance);
  const auto e1 = envelopeDistances(points, mesh.centers, mesh.radii, primitives);
  omp_set_num_threads(2);
  const auto c2 = computeCorrespondences(points, mesh, primitives, CorrespondenceRule::SquaredDistance);
  const auto e2 = envelopeDistances(points, mesh.centers, mesh.radii, primitives);
  omp_set_num_threads(threads);
  expectSameCorrespondences(c1, c2);
  EXPECT_EQ(e1, e2);
#endif
}

TEST(ReconstructionError, StatsAreMeanRmsMaxOverTheDiagonal)
{
  const ErrorStats s = relativeErrorStats({1.0, 2.0, 2.0, 4.0}, 2.0);
  EXPECT_DOUBLE_EQ(s.mean, 9.0 / 4.0 / 2.0);
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(25.0 / 4.0) / 2.0);
  EXPECT_DOUBLE_EQ(s.max, 2.0);
  EXPECT_THROW(relativeErrorStats({1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(relativeErrorStats({1.0}, std::nan("")), std::invalid_argument);
}
