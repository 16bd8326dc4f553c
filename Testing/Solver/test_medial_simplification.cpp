// Edge-collapse simplification of medial meshes (Q-MAT kind): the complex
// stays valid after every collapse, the result is deterministic, quadric
// minimisers are exact, unstable spikes go first, and simplifying a real
// medial mesh keeps it close to the surface.
#include "TestSupport.h"
#include "dmat/EnvelopeQuery.h"
#include "dmat/MaFile.h"
#include "dmat/MedialSimplification.h"
#include "dmat/ObjFile.h"
#include "dmat/ReconstructionError.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

using namespace dmat;

namespace
{
/// Quadrics from a surface: each vertex adds the tangent plane at itself to
/// the sphere nearest to it (the contact the sphere should keep).
std::vector<SphereQuadric> surfaceQuadrics(const MedialMesh& mesh, const std::vector<Vec3>& surface)
{
  std::vector<SphereQuadric> q(mesh.centers.size());
  for (const Vec3& v : surface)
  {
    int best = 0;
    double bestDistance = 1e300;
    for (int l = 0; l < mesh.sphereCount(); ++l)
    {
      const double d = std::abs((v - mesh.centers[l]).norm() - mesh.radii[l]);
      if (d < bestDistance)
      {
        bestDistance = d;
        best = l;
      }
    }
    const Vec3 n = (v - mesh.centers[best]).normalized();
    q[best].addTangentPlane(v, n);
  }
  return q;
}
} // namespace

namespace
{
/// Horse-gallop frame 0001 and Q-MAT's 200-sphere mesh of it, with the
/// quadrics of its vertices (../shared/data).
struct HorseCase
{
  TriangleSurface surface;
  MedialMesh mesh;
  std::vector<SphereQuadric> quadrics;
};
HorseCase horseCase()
{
  HorseCase c;
  c.surface = readObjFile(dmat_test::sharedDataPath("horse-gallop/0001.obj"));
  c.mesh = readMaFile(dmat_test::sharedDataPath("medial/horse-gallop_0001_qmat_n200.ma"));
  c.quadrics = surfaceQuadrics(c.mesh, c.surface.vertices);
  return c;
}
} // namespace

TEST(SphereQuadric, ErrorIsTheSumOfSquaredTangentPlaneResiduals)
{
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  SphereQuadric q;
  std::vector<std::pair<Vec3, Vec3>> planes;
  for (int k = 0; k < 7; ++k)
  {
    const Vec3 p(g(rng), g(rng), g(rng));
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    q.addTangentPlane(p, n, 0.5 + k);
    planes.emplace_back(p, n);
  }
  for (int trial = 0; trial < 20; ++trial)
  {
    const Vec4 s(g(rng), g(rng), g(rng), std::abs(g(rng)));
    double expected = 0.0;
    for (int k = 0; k < 7; ++k)
    {
      const auto& [p, n] = planes[k];
      const double residual = n.dot(p - s.head<3>()) - s[3];
      expected += (0.5 + k) * residual * residual;
    }
    EXPECT_NEAR(q.error(s), expected, 1e-9 * (1.0 + expected));
  }
}

TEST(MedialSimplification, ASphereSampledOnItsBoundaryCollapsesToThatSphere)
{
  // A chain of spheres inside the unit sphere whose quadrics are the unit
  // sphere's tangent planes: the minimiser of their sum is the unit sphere.
  MedialMesh chain;
  for (int k = 0; k < 5; ++k)
  {
    chain.centers.push_back(Vec3(0.05 * k, 0.0, 0.0));
    chain.radii.push_back(0.9);
    if (k > 0)
    {
      chain.edges.push_back({k - 1, k});
    }
  }
  std::vector<SphereQuadric> q(5);
  std::mt19937 rng(2);
  std::normal_distribution<double> g;
  for (int s = 0; s < 200; ++s)
  {
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    q[s % 5].addTangentPlane(Vec3(1.0, 2.0, 3.0) + n, n);
  }
  SimplificationParameters p;
  p.targetSpheres = 1;
  p.validateEachStep = true;
  const SimplificationResult r = simplifyMedialMesh(chain, q, p);
  ASSERT_EQ(r.mesh.sphereCount(), 1);
  EXPECT_EQ(r.collapses, 4);
  EXPECT_LT((r.mesh.centers[0] - Vec3(1.0, 2.0, 3.0)).norm(), 1e-6);
  EXPECT_NEAR(r.mesh.radii[0], 1.0, 1e-6);
}

TEST(MedialSimplification, UnstableSpikesCollapseBeforeStableEdges)
{
  // Sphere 2 hangs off sphere 1 almost inside it (stability ratio ~0); the
  // edge 0-1 is long and stable. With equal quadric errors the spike goes.
  MedialMesh m;
  m.centers = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2.5, 0, 0)};
  m.radii = {0.5, 1.0, 0.5001};
  m.edges = {{0, 1}, {1, 2}};
  SimplificationParameters p;
  p.targetSpheres = 2;
  const SimplificationResult r = simplifyMedialMesh(m, std::vector<SphereQuadric>(3), p);
  ASSERT_EQ(r.mesh.sphereCount(), 2);
  EXPECT_EQ(r.mesh.centers[0], Vec3(0, 0, 0)); // sphere 0 untouched
}

TEST(MedialSimplification, HorseMedialMeshStaysValidDeterministicAndClose)
{
  DMAT_REQUIRE_SHARED_DATA();
  const HorseCase horse = horseCase();
  const TriangleSurface& surface = horse.surface;
  const MedialMesh& mesh = horse.mesh;
  const std::vector<SphereQuadric>& quadrics = horse.quadrics;
  SimplificationParameters p;
  p.targetSpheres = 120;
  p.validateEachStep = true;
  const SimplificationResult a = simplifyMedialMesh(mesh, quadrics, p);
  const SimplificationResult b = simplifyMedialMesh(mesh, quadrics, p);
  EXPECT_EQ(a.mesh.sphereCount(), 120);
  EXPECT_EQ(a.collapses, 80);
  EXPECT_EQ(a.mesh.centers, b.mesh.centers);
  EXPECT_EQ(a.mesh.radii, b.mesh.radii);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.edges, b.mesh.edges);
  const double diagonal = boundingBoxDiagonal(surface.vertices);
  const ErrorStats before = relativeErrorStats(
    envelopeDistances(surface.vertices, mesh.centers, mesh.radii, medialPrimitives(mesh)), diagonal);
  const ErrorStats after = relativeErrorStats(envelopeDistances(surface.vertices, a.mesh.centers,
                                                a.mesh.radii, medialPrimitives(a.mesh)),
    diagonal);
  // Fewer spheres fit less well, but not much worse: a wrong target sphere
  // or cost would make it fall apart.
  std::printf("[ info     ] 200 -> 120 spheres: mean %.3e -> %.3e, max %.3e -> %.3e, forced %d\n", before.mean, after.mean, before.max, after.max, a.forcedCollapses);
  EXPECT_LT(after.mean, 3.0 * before.mean) << before.mean << " -> " << after.mean;
  EXPECT_LT(after.max, 3.0 * before.max) << before.max << " -> " << after.max;
}

TEST(MedialSimplification, BadInputIsRejected)
{
  MedialMesh m;
  m.centers = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  m.radii = {0.5, 0.5};
  m.edges = {{0, 1}};
  SimplificationParameters p;
  EXPECT_THROW(simplifyMedialMesh(m, std::vector<SphereQuadric>(1), p), std::invalid_argument);
  p.targetSpheres = 0;
  EXPECT_THROW(simplifyMedialMesh(m, std::vector<SphereQuadric>(2), p), std::invalid_argument);
}

namespace
{
void expectSameResult(const SimplificationResult& a, const SimplificationResult& b, int target)
{
  EXPECT_EQ(a.mesh.centers, b.mesh.centers) << "target " << target;
  EXPECT_EQ(a.mesh.radii, b.mesh.radii) << "target " << target;
  EXPECT_EQ(a.mesh.edges, b.mesh.edges) << "target " << target;
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles) << "target " << target;
  EXPECT_EQ(a.collapses, b.collapses) << "target " << target;
  EXPECT_EQ(a.forcedCollapses, b.forcedCollapses) << "target " << target;
}

/// A strip of slabs (two rows of spheres, triangles between them) and one
/// sphere in no edge, which no collapse can reach: the collapses get stuck
/// at 2 spheres.
MedialMesh stripAndLoneSphere(int columns)
{
  MedialMesh m;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  for (int c = 0; c < columns; ++c)
  {
    for (int r = 0; r < 2; ++r)
    {
      m.centers.push_back(Vec3(c + jitter(rng), r + jitter(rng), jitter(rng)));
      m.radii.push_back(0.4 + jitter(rng));
    }
  }
  for (int c = 0; c + 1 < columns; ++c)
  {
    const int a = 2 * c, b = 2 * c + 1, d = 2 * c + 2, e = 2 * c + 3;
    m.triangles.push_back({a, b, d});
    m.triangles.push_back({b, e, d});
  }
  m.edges = {};
  for (const Triangle& t : m.triangles)
  {
    for (int i = 0; i < 3; ++i)
    {
      const int u = std::min(t[i], t[(i + 1) % 3]), v = std::max(t[i], t[(i + 1) % 3]);
      if (std::find(m.edges.begin(), m.edges.end(), std::array<int, 2>{u, v}) == m.edges.end())
      {
        m.edges.push_back({u, v});
      }
    }
  }
  m.centers.push_back(Vec3(0, 5, 0));
  m.radii.push_back(0.3);
  return m;
}
} // namespace

TEST(MedialSimplification, OneRunToSeveralTargetsGivesEachTargetsOwnResult)
{
  // simplifyMedialMeshTo is what simplifyMedialMesh gives at each target:
  // targets above the sphere count (nothing to do), on the way, and below
  // where the collapses get stuck (the lone sphere and one more).
  const MedialMesh m = stripAndLoneSphere(8);
  std::vector<Vec3> surface;
  for (int l = 0; l < m.sphereCount(); ++l)
  {
    for (const Vec3& d : std::vector<Vec3>{Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0),
           Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)})
    {
      surface.push_back(m.centers[l] + m.radii[l] * d);
    }
  }
  const std::vector<SphereQuadric> quadrics = surfaceQuadrics(m, surface);
  SimplificationParameters p;
  const std::vector<int> targets = {12, 40, 1, 5, 17, 2, 16};
  const std::vector<SimplificationResult> all = simplifyMedialMeshTo(m, quadrics, p, targets);
  ASSERT_EQ(all.size(), targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t)
  {
    p.targetSpheres = targets[t];
    expectSameResult(all[t], simplifyMedialMesh(m, quadrics, p), targets[t]);
  }
  EXPECT_EQ(all[1].mesh.sphereCount(), 17); // 40: the 17 spheres as they are
  EXPECT_EQ(all[1].collapses, 0);
  EXPECT_EQ(all[0].mesh.sphereCount(), 12);
  EXPECT_EQ(all[2].mesh.sphereCount(), 2); // 1: stuck at the lone sphere and one more
  EXPECT_EQ(all[5].mesh.sphereCount(), 2);
  EXPECT_THROW(simplifyMedialMeshTo(m, quadrics, p, {}), std::invalid_argument);
  EXPECT_THROW(simplifyMedialMeshTo(m, quadrics, p, {5, 0}), std::invalid_argument);
}

TEST(MedialSimplification, OneRunToSeveralTargetsOnTheHorse)
{
  DMAT_REQUIRE_SHARED_DATA();
  const HorseCase horse = horseCase();
  const MedialMesh& mesh = horse.mesh;
  const std::vector<SphereQuadric>& quadrics = horse.quadrics;
  SimplificationParameters p;
  const std::vector<int> targets = {150, 120, 199, 60};
  const std::vector<SimplificationResult> all = simplifyMedialMeshTo(mesh, quadrics, p, targets);
  for (std::size_t t = 0; t < targets.size(); ++t)
  {
    p.targetSpheres = targets[t];
    const SimplificationResult one = simplifyMedialMesh(mesh, quadrics, p);
    EXPECT_EQ(one.mesh.sphereCount(), targets[t]);
    expectSameResult(all[t], one, targets[t]);
  }
}
