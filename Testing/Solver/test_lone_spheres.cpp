// Lone spheres of a medial mesh (LoneSpheres.h) and the medial axis
// transform's reuse of their budget (MedialAxisParameters::reuseLoneSphereBudget):
// known answers, brute force, and the cat's poses.
#include "TestSupport.h"
#include "dmat/LoneSpheres.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/ObjFile.h"
#include "dmat/ReconstructionError.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

using namespace dmat;

namespace
{
/// A cone from (0,0,0) to (1,0,0), a slab beside it and three lone spheres
/// apart from it and from each other (spheres 2, 6 and 7).
MedialMesh coneSlabAndLoneSpheres()
{
  MedialMesh m;
  m.centers = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(3, 3, 0), Vec3(0, 3, 0), Vec3(1, 3, 0),
    Vec3(0.5, 4, 0), Vec3(-3, 0, 0), Vec3(5, -2, 1)};
  m.radii = {0.3, 0.2, 0.25, 0.3, 0.3, 0.3, 0.4, 0.1};
  m.edges = {Edge{0, 1}};
  m.triangles = {Triangle{3, 4, 5}};
  return m;
}

/// Points around every sphere of the mesh, a few inside and most near its
/// surface.
std::vector<Vec3> pointsAround(const MedialMesh& m)
{
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> shell(0.6, 1.4);
  std::vector<Vec3> points;
  for (int l = 0; l < m.sphereCount(); ++l)
  {
    for (int k = 0; k < 200; ++k)
    {
      Vec3 d(gauss(rng), gauss(rng), gauss(rng));
      points.push_back(m.centers[l] + shell(rng) * m.radii[l] * d.normalized());
    }
  }
  return points;
}
} // namespace

TEST(LoneSpheres, AreTheSpheresInNoEdgeAndNoTriangleAndDropRenumbersTheRest)
{
  const MedialMesh m = coneSlabAndLoneSpheres();
  EXPECT_EQ(loneSpheres(m), (std::vector<int>{2, 6, 7}));
  const MedialMesh out = withoutLoneSpheres(m, {2, 7});
  ASSERT_EQ(out.sphereCount(), 6);
  EXPECT_EQ(out.centers[2], m.centers[3]); // sphere 3 is now 2
  EXPECT_EQ(out.radii[5], m.radii[6]);     // sphere 6 is now 5
  EXPECT_EQ(out.edges, (std::vector<Edge>{Edge{0, 1}}));
  EXPECT_EQ(out.triangles, (std::vector<Triangle>{Triangle{2, 3, 4}}));
  EXPECT_EQ(loneSpheres(out), (std::vector<int>{5}));
  EXPECT_THROW(withoutLoneSpheres(m, {1}), std::invalid_argument); // in the cone
  EXPECT_THROW(withoutLoneSpheres(m, {4}), std::invalid_argument); // in the slab
  EXPECT_THROW(withoutLoneSpheres(m, {8}), std::invalid_argument);
  EXPECT_THROW(withoutLoneSpheres(m, {-1}), std::invalid_argument);
}

TEST(LoneSpheres, GainsAreTheErrorsRiseWithoutEachSphereByBruteForce)
{
  // The lone spheres lie apart, so leaving all out at once (the definition's
  // shortcut) equals leaving each out alone.
  const MedialMesh m = coneSlabAndLoneSpheres();
  const std::vector<Vec3> points = pointsAround(m);
  const std::vector<int> lone = loneSpheres(m);
  const std::vector<double> gains = loneSphereGains(points, m, lone);
  ASSERT_EQ(gains.size(), lone.size());
  const auto total = [&](const MedialMesh& mesh) {
    double sum = 0.0;
    for (double e : envelopeDistancesBruteForce(points, mesh.centers, mesh.radii, medialPrimitives(mesh)))
    {
      sum += e;
    }
    return sum;
  };
  const double all = total(m);
  for (std::size_t k = 0; k < lone.size(); ++k)
  {
    const double without = total(withoutLoneSpheres(m, {lone[k]}));
    EXPECT_NEAR(gains[k], without - all, 1e-9 * without) << "sphere " << lone[k];
    EXPECT_GT(gains[k], 0.0);
  }
  // A sphere inside another primitive adds nothing.
  MedialMesh covered = m;
  covered.centers.push_back(Vec3(0.5, 0, 0));
  covered.radii.push_back(0.1);
  const std::vector<double> none = loneSphereGains(points, covered, {8});
  EXPECT_EQ(none, std::vector<double>{0.0});
  // Without any other primitive there is nothing to fall back on.
  MedialMesh single;
  single.centers = {Vec3(0, 0, 0)};
  single.radii = {1.0};
  const std::vector<double> only = loneSphereGains(points, single, {0});
  EXPECT_TRUE(std::isinf(only[0]));
  EXPECT_TRUE(loneSphereGains(points, m, {}).empty());
}

// Measured at 200 spheres: the open cat poses keep 17 to 31 lone spheres
// without the reuse; with it cat-05 gets 0 and a mean error of 9.91e-4
// instead of 1.039e-3 of its diagonal (cat-02 1.339e-3 against 1.420e-3).
// The compact poses (cat-01, -04, -07) keep theirs: there the wider
// simplification's mesh was worse.
TEST(LoneSpheres, TheTransformSpendsTheirBudgetOnTheConnectedMeshWhereThatIsBetter)
{
  DMAT_REQUIRE_SHARED_DATA();
  const TriangleSurface cat = readObjFile(dmat_test::sharedDataPath("cat-poses/cat-05.obj"));
  MedialAxisParameters reuse;
  reuse.targetSpheres = 200;
  MedialAxisParameters keep = reuse;
  keep.reuseLoneSphereBudget = false;
  const MedialAxisResult with = medialAxisTransform(cat, reuse);
  const MedialAxisResult without = medialAxisTransform(cat, keep);
  const double diagonal = boundingBoxDiagonal(cat.vertices);
  const auto mean = [&](const MedialMesh& mesh) {
    return relativeErrorStats(
      envelopeDistances(cat.vertices, mesh.centers, mesh.radii, medialPrimitives(mesh)), diagonal)
      .mean;
  };
  EXPECT_GT(loneSpheres(without.mesh).size(), 10u);
  EXPECT_EQ(without.loneSpheresReplaced, 0);
  ASSERT_GT(with.loneSpheresReplaced, 0);
  EXPECT_EQ(with.mesh.sphereCount(), 200);
  EXPECT_LT(loneSpheres(with.mesh).size(), loneSpheres(without.mesh).size());
  EXPECT_NEAR(with.meanError, mean(with.mesh), 1e-12);
  EXPECT_LT(mean(with.mesh), 0.98 * mean(without.mesh));
}
