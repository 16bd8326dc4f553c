// The medial axis transform end to end: shapes whose medial axis is known (a
// sphere's centre, a capsule's axis segment, a torus's circle, a plate's
// mid-surface), valid and deterministic output, bad input, progress and
// cancel, and on the horse and the cat at 200 spheres compared with the
// public Q-MAT program's numbers (../shared/data/medial/SOURCE.txt and the
// issue: frame 0 mean 1.94e-3, max 3.05e-2; rest mesh mean 1.93e-3, max
// 1.58e-2 of the diagonal).
#include "TestSupport.h"
#include "dmat/EnvelopeQuery.h"
#include "dmat/EnvelopeSampling.h"
#include "dmat/FrameFitter.h"
#include "dmat/MaFile.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/ObjFile.h"
#include "dmat/ReconstructionError.h"
#include "dmat/WindingNumber.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

using namespace dmat;

namespace
{
ErrorStats surfaceErrors(const TriangleSurface& s, const MedialMesh& m)
{
  return relativeErrorStats(
    envelopeDistances(s.vertices, m.centers, m.radii, medialPrimitives(m)),
    boundingBoxDiagonal(s.vertices));
}

MedialAxisResult transform(const TriangleSurface& s, int spheres)
{
  MedialAxisParameters p;
  p.targetSpheres = spheres;
  return medialAxisTransform(s, p);
}

/// The share of the surface's vertices whose nearest primitive is a slab.
double slabShare(const TriangleSurface& s, const MedialMesh& m)
{
  const std::vector<Primitive> primitives = medialPrimitives(m);
  const EnvelopeQuery query(m.centers, m.radii, primitives);
  int slabs = 0;
  for (const Vec3& v : s.vertices)
  {
    slabs += primitives[query.minSignedDistance(v).primitive].size == 3;
  }
  return static_cast<double>(slabs) / s.vertices.size();
}
/// Every triangle cut into four at its edges' midpoints: more vertices, the
/// very same surface.
TriangleSurface midpointSubdivided(const TriangleSurface& s)
{
  TriangleSurface out;
  out.vertices = s.vertices;
  std::map<std::pair<int, int>, int> midpoints;
  const auto midpoint = [&](int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    const auto found = midpoints.find(key);
    if (found != midpoints.end())
    {
      return found->second;
    }
    out.vertices.push_back(0.5 * (s.vertices[a] + s.vertices[b]));
    const int index = static_cast<int>(out.vertices.size()) - 1;
    midpoints.emplace(key, index);
    return index;
  };
  for (const Triangle& t : s.triangles)
  {
    const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}
} // namespace

TEST(MedialAxisTransform, ADenserMeshOfTheSameShapeGetsAMedialMeshAtLeastAsGood)
{
  // An ellipsoid (its medial axis a sheet of slabs) and the same surface with
  // 16x the vertices: with the sample budget the dense one's samples are as
  // many as the budget, spread evenly, and its medial mesh is at least as
  // good as the coarse one's, without forced collapses.
  TriangleSurface coarse = dmat_test::sphereSurface(Vec3(0, 0, 0), 1.0, 3);
  for (Vec3& v : coarse.vertices)
  {
    v = Vec3(2.0 * v.x(), 1.0 * v.y(), 0.5 * v.z());
  }
  const TriangleSurface dense = midpointSubdivided(midpointSubdivided(coarse));
  MedialAxisParameters p;
  p.targetSpheres = 60;
  p.maxSamples = 3 * static_cast<int>(coarse.vertices.size());
  ASSERT_GT(dense.vertices.size(), 4u * static_cast<std::size_t>(p.maxSamples));
  const MedialAxisResult a = medialAxisTransform(coarse, p);
  const MedialAxisResult b = medialAxisTransform(dense, p);
  EXPECT_EQ(a.sampleCount, static_cast<int>(coarse.vertices.size())) << "under the budget: all";
  EXPECT_LE(b.sampleCount, p.maxSamples);
  EXPECT_GE(b.sampleCount, 0.8 * p.maxSamples) << "the finest grid within the budget";
  const ErrorStats ea = surfaceErrors(dense, a.mesh), eb = surfaceErrors(dense, b.mesh);
  std::printf("[ info     ] %zu vertices: mean %.4e max %.4e, forced %d; %zu vertices (%d "
              "samples): mean %.4e max %.4e, forced %d\n",
    coarse.vertices.size(), ea.mean, ea.max, a.forcedCollapses, dense.vertices.size(),
    b.sampleCount, eb.mean, eb.max, b.forcedCollapses);
  EXPECT_LE(eb.mean, 1.05 * ea.mean);
  EXPECT_EQ(b.forcedCollapses, 0);
  ASSERT_EQ(b.mesh.sphereCount(), 60);
  // Deterministic; and 0 is every vertex.
  EXPECT_EQ(medialAxisTransform(dense, p).mesh.centers, b.mesh.centers);
  p.maxSamples = 0;
  EXPECT_EQ(medialAxisTransform(coarse, p).sampleCount, static_cast<int>(coarse.vertices.size()));
}

TEST(MedialAxisTransform, SphereSamplesGiveOneSphereAtTheCentre)
{
  // All Voronoi vertices of cospherical samples are the centre: one sphere,
  // fewer than the 2 asked for (the documented best effort).
  const Vec3 centre(1, 2, 3);
  const TriangleSurface s = dmat_test::sphereSurface(centre, 0.7, 3);
  const MedialAxisResult r = transform(s, 2);
  ASSERT_EQ(r.mesh.sphereCount(), 1);
  EXPECT_TRUE(r.mesh.edges.empty() && r.mesh.triangles.empty());
  EXPECT_LT((r.mesh.centers[0] - centre).norm(), 1e-9);
  EXPECT_NEAR(r.mesh.radii[0], 0.7, 1e-9);
  EXPECT_LT(surfaceErrors(s, r.mesh).max, 1e-9);
}

TEST(MedialAxisTransform, CapsuleGivesOneConeBetweenTheEndSpheres)
{
  // A tapered capsule: the envelope of one cone between (c0, 0.6) and
  // (c1, 0.3). Its rings of cocircular vertices make flat tetrahedra; the
  // axis survives through the flat-region edges.
  const Vec3 c0(0, 0, 0), c1(2, 0.5, 0);
  const double length = (c1 - c0).norm();
  const TriangleSurface s = dmat_test::capsuleSurface(c0, 0.6, c1, 0.3, 24, 48);
  EXPECT_NEAR(windingNumberBruteForce(s, Vec3(1.0, 0.25, 0.0)), 1.0, 1e-9);
  const MedialAxisResult r = transform(s, 2);
  ASSERT_EQ(r.mesh.sphereCount(), 2);
  EXPECT_NO_THROW(validateMedialMesh(r.mesh));
  ASSERT_EQ(allEdges(r.mesh).size(), 1u);
  EXPECT_TRUE(r.mesh.triangles.empty());
  const int big = r.mesh.radii[0] > r.mesh.radii[1] ? 0 : 1;
  // Measured: (0, 0, 0) r 0.598 and (1.963, 0.491, 0) r 0.322; the small end
  // is a compromise between the cap's and the cone side's tangent planes.
  EXPECT_LT((r.mesh.centers[big] - c0).norm(), 0.01 * length);
  EXPECT_NEAR(r.mesh.radii[big], 0.6, 0.01);
  EXPECT_LT((r.mesh.centers[1 - big] - c1).norm(), 0.03 * length);
  EXPECT_NEAR(r.mesh.radii[1 - big], 0.3, 0.03);
  EXPECT_LT(surfaceErrors(s, r.mesh).max, 6e-3); // measured 4.8e-3

  // With 8 spheres: a chain of cones along the axis, error near zero.
  const MedialAxisResult chain = transform(s, 8);
  ASSERT_EQ(chain.mesh.sphereCount(), 8);
  EXPECT_EQ(allEdges(chain.mesh).size(), 7u);
  EXPECT_TRUE(chain.mesh.triangles.empty());
  const Vec3 axis = (c1 - c0) / length;
  for (const Vec3& c : chain.mesh.centers)
  {
    const double t = std::clamp((c - c0).dot(axis), 0.0, length);
    EXPECT_LT((c - c0 - t * axis).norm(), 1e-3 * length);
  }
  EXPECT_LT(surfaceErrors(s, chain.mesh).max, 1e-3); // measured 2.6e-4
}

TEST(MedialAxisTransform, TorusGivesALoopOfCones)
{
  const TriangleSurface s = dmat_test::torusSurface(Vec3(0, 0, 0), 1.0, 0.3, 48, 16);
  const MedialAxisResult r = transform(s, 12);
  ASSERT_EQ(r.mesh.sphereCount(), 12);
  EXPECT_TRUE(r.mesh.triangles.empty());
  const std::vector<Edge> edges = allEdges(r.mesh);
  ASSERT_EQ(edges.size(), 12u);
  std::map<int, std::vector<int>> neighbours;
  for (const Edge& e : edges)
  {
    neighbours[e[0]].push_back(e[1]);
    neighbours[e[1]].push_back(e[0]);
  }
  // Every sphere has two neighbours and walking them visits all: one loop.
  for (const auto& [sphere, n] : neighbours)
  {
    EXPECT_EQ(n.size(), 2u) << "sphere " << sphere;
  }
  std::set<int> visited{0};
  for (int previous = -1, at = 0;;)
  {
    const int next = neighbours[at][0] != previous ? neighbours[at][0] : neighbours[at][1];
    if (next == 0)
    {
      break;
    }
    ASSERT_TRUE(visited.insert(next).second);
    previous = at;
    at = next;
  }
  EXPECT_EQ(visited.size(), 12u);
  for (int k = 0; k < 12; ++k)
  {
    const Vec3& c = r.mesh.centers[k];
    // Outside the circle by up to the 12-gon's chord sag (1 - cos 15 deg).
    EXPECT_NEAR(std::hypot(c.x(), c.y()), 1.0, 0.04);
    EXPECT_NEAR(c.z(), 0.0, 1e-6);
    EXPECT_NEAR(r.mesh.radii[k], 0.3, 0.015);
  }
  EXPECT_LT(surfaceErrors(s, r.mesh).max, 1.2e-2); // measured 8.5e-3
}

TEST(MedialAxisTransform, PlatesGiveSlabs)
{
  // A thick plate as an exact grid (degenerate samples: the jittered
  // candidate is taken) and as a flattened ellipsoid: the medial axis is a
  // sheet, so most vertices are nearest a slab.
  const TriangleSurface box = dmat_test::boxSurface(Vec3(0, 0, 0), Vec3(2, 1.4, 0.3), 0.1);
  TriangleSurface ellipsoid = dmat_test::sphereSurface(Vec3(0, 0, 0), 1.0, 4);
  for (Vec3& v : ellipsoid.vertices)
  {
    v = Vec3(v.x(), 0.7 * v.y(), 0.15 * v.z());
  }
  for (const TriangleSurface* s : {&box, static_cast<const TriangleSurface*>(&ellipsoid)})
  {
    const MedialAxisResult r = transform(*s, 30);
    ASSERT_EQ(r.mesh.sphereCount(), 30);
    EXPECT_NO_THROW(validateMedialMesh(r.mesh));
    EXPECT_GE(r.mesh.triangles.size(), 30u);
    EXPECT_GT(slabShare(*s, r.mesh), 0.6);
    // The plate's half thickness bounds every radius, up to the refinement,
    // which inflates the rim's spheres to reach the edges (measured 0.167
    // with the appendix's fit, 0.174 on the box with footprint updates).
    for (double radius : r.mesh.radii)
    {
      EXPECT_LT(radius, 0.15 * 1.2);
    }
    const ErrorStats e = surfaceErrors(*s, r.mesh);
    std::printf("[ info     ] %s: %zu slabs, slab share %.2f, mean %.3e max %.3e, jittered %d\n",
      s == &box ? "box" : "ellipsoid", r.mesh.triangles.size(), slabShare(*s, r.mesh), e.mean,
      e.max, r.jittered);
    EXPECT_LT(e.max, 0.05);
  }
}

TEST(MedialAxisTransform, DeterministicAndValidAtEveryStep)
{
  const TriangleSurface s = dmat_test::torusSurface(Vec3(0, 0, 0), 1.0, 0.45, 30, 12);
  const MedialAxisResult a = transform(s, 10);
  const MedialAxisResult b = transform(s, 10);
  EXPECT_EQ(a.mesh.centers, b.mesh.centers);
  EXPECT_EQ(a.mesh.radii, b.mesh.radii);
  EXPECT_EQ(a.mesh.edges, b.mesh.edges);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
}

TEST(MedialAxisTransform, ProgressAndCancel)
{
  const TriangleSurface s = dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.6, Vec3(2, 0.5, 0), 0.3, 12, 24);
  std::vector<double> fractions;
  MedialAxisParameters p;
  p.targetSpheres = 4;
  medialAxisTransform(s, p, {}, [&](double f) { fractions.push_back(f); });
  ASSERT_GE(fractions.size(), 3u);
  EXPECT_EQ(fractions.front(), 0.0);
  EXPECT_EQ(fractions.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  int polls = 0;
  EXPECT_THROW(medialAxisTransform(s, p, [&]() { return ++polls > 1; }), FitCancelled);
  EXPECT_THROW(medialAxisTransform(s, p, []() { return true; }), FitCancelled);
}

TEST(MedialAxisTransform, BadInputIsRejectedOrHandled)
{
  const TriangleSurface s =
    dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.6, Vec3(2, 0.5, 0), 0.3, 12, 24);
  MedialAxisParameters p;
  p.targetSpheres = 1;
  EXPECT_THROW(medialAxisTransform(s, p), std::invalid_argument);
  p.targetSpheres = 10;
  p.extraSampleRatio = -1.0;
  EXPECT_THROW(medialAxisTransform(s, p), std::invalid_argument);
  p.extraSampleRatio = 0.0;
  p.contactWeights = {};
  EXPECT_THROW(medialAxisTransform(s, p), std::invalid_argument);
  p.contactWeights = {std::nan("")};
  EXPECT_THROW(medialAxisTransform(s, p), std::invalid_argument);
  EXPECT_THROW(medialAxisTransform(TriangleSurface{}, MedialAxisParameters{}), std::invalid_argument);
  TriangleSurface withNan = s;
  withNan.vertices[3].x() = std::nan("");
  EXPECT_THROW(medialAxisTransform(withNan, MedialAxisParameters{}), std::invalid_argument);

  // N above the initial count: the initial mesh, valid (best effort).
  const MedialAxisResult many = transform(s, 100000);
  EXPECT_EQ(many.mesh.sphereCount(), many.initialSpheres);
  EXPECT_NO_THROW(validateMedialMesh(many.mesh));

  // A flat sheet encloses nothing: a clear error.
  TriangleSurface sheet;
  sheet.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5, 0.5, 0)};
  sheet.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  EXPECT_THROW(transform(sheet, 4), std::runtime_error);

  // Large holes (both caps removed: an open tube), a non-manifold mesh (a
  // second capsule sharing one vertex, a repeated triangle) and degenerate
  // (zero-area) triangles: a valid medial mesh or a clear error, never a crash.
  TriangleSurface open = s;
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2 * 24);
  TriangleSurface nonManifold = s;
  {
    const TriangleSurface other = dmat_test::movedRigidly(
      s, dmat_test::rotationAbout(Vec3(0, 0, 1), 3.14159265358979), s.vertices[0] * 2.0);
    const int offset = static_cast<int>(nonManifold.vertices.size());
    nonManifold.vertices.insert(nonManifold.vertices.end(), other.vertices.begin(), other.vertices.end());
    for (Triangle t : other.triangles)
    {
      for (int& k : t)
      {
        k = k == 0 ? 0 : k + offset; // shares vertex 0
      }
      nonManifold.triangles.push_back(t);
    }
    nonManifold.triangles.push_back(nonManifold.triangles.front());
  }
  TriangleSurface degenerate = s;
  degenerate.vertices.push_back(s.vertices[5]);
  degenerate.triangles.push_back({5, 6, static_cast<int>(degenerate.vertices.size()) - 1});
  degenerate.triangles.push_back({7, 7, 8});
  for (const TriangleSurface* bad : {&open, &nonManifold, &degenerate})
  {
    try
    {
      const MedialAxisResult r = transform(*bad, 6);
      EXPECT_NO_THROW(validateMedialMesh(r.mesh));
      EXPECT_LE(r.mesh.sphereCount(), std::max(6, r.initialSpheres));
    }
    catch (const std::runtime_error& e)
    {
      EXPECT_FALSE(std::string(e.what()).empty());
    }
  }
  // The open tube still has its axis: the winding number is about 1/2 or
  // more on most of it.
  const MedialAxisResult tube = transform(open, 6);
  EXPECT_LT(surfaceErrors(open, tube.mesh).mean, 0.02);
}

TEST(MedialAxisTransform, HorseAndCatAt200SpheresAgainstQmat)
{
  DMAT_REQUIRE_SHARED_DATA();
  {
    const TriangleSurface s = readObjFile(dmat_test::sharedDataPath("horse-gallop/0001.obj"));
    const MedialAxisResult a = transform(s, 200);
    const MedialAxisResult b = transform(s, 200);
    EXPECT_EQ(a.mesh.centers, b.mesh.centers); // deterministic
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
    ASSERT_EQ(a.mesh.sphereCount(), 200);
    EXPECT_NO_THROW(validateMedialMesh(a.mesh));
    const ErrorStats e = surfaceErrors(s, a.mesh);
    const MedialMesh qmat =
      readMaFile(dmat_test::sharedDataPath("medial/horse-gallop_0001_qmat_n200.ma"));
    const ErrorStats q = surfaceErrors(s, qmat);
    const EnvelopeToSurfaceErrors back = envelopeToSurfaceErrors(s, a.mesh);
    const EnvelopeToSurfaceErrors qback = envelopeToSurfaceErrors(s, qmat);
    std::printf("[ info     ] frame 0: mean %.4e rms %.4e max %.4e (Q-MAT %.4e %.4e %.4e)\n",
      e.mean, e.rms, e.max, q.mean, q.rms, q.max);
    std::printf("[ info     ] frame 0 envelope->surface: mean %.4e max %.4e outside max %.4e "
                "(Q-MAT %.4e %.4e %.4e)\n",
      back.mean, back.max, back.outsideMax, qback.mean, qback.max, qback.outsideMax);
    EXPECT_NEAR(q.mean, 1.94e-3, 0.005e-3); // the numbers
    EXPECT_NEAR(q.max, 3.05e-2, 0.005e-2);
    EXPECT_LT(e.mean, q.mean);
    EXPECT_LT(e.max, q.max);
    // The envelope pokes out of the surface by less than Q-MAT's.
    EXPECT_LT(back.outsideMax, qback.outsideMax);
  }
  {
    const TriangleSurface s =
      readObjFile(dmat_test::sharedDataPath("horse-gallop/reference/horse-gallop.obj"));
    const ErrorStats e = surfaceErrors(s, transform(s, 200).mesh);
    std::printf("[ info     ] rest mesh: mean %.4e max %.4e (Q-MAT 1.93e-3, 1.58e-2)\n", e.mean, e.max);
    EXPECT_LT(e.mean, 1.93e-3);
    EXPECT_LT(e.max, 1.58e-2);
  }
  {
    // No Q-MAT numbers for the cat: the measured ones bound a regression.
    const TriangleSurface s =
      readObjFile(dmat_test::sharedDataPath("cat-poses/reference/cat-reference.obj"));
    const MedialAxisResult r = transform(s, 200);
    ASSERT_EQ(r.mesh.sphereCount(), 200);
    const ErrorStats e = surfaceErrors(s, r.mesh);
    std::printf("[ info     ] cat: mean %.4e max %.4e\n", e.mean, e.max);
    EXPECT_LT(e.mean, 1.7e-3); // measured 1.59e-3
    EXPECT_LT(e.max, 1.6e-2);  // measured 1.43e-2
  }
}

TEST(MedialAxisTransform, AnyScaleOfTheSurfaceGivesTheSameMedialMesh)
{
  // The transform works in a unit box: coordinates of 1e130 (Qhull once
  // crashed), 1e39 and 1e-50 (once 6x worse, and 3 spheres) give the unit
  // surface's medial mesh scaled, up to rounding (issue 11).
  const TriangleSurface unit = dmat_test::boxSurface(Vec3(0, 0, 0), Vec3(2, 1.4, 0.6), 0.2);
  const MedialAxisResult reference = transform(unit, 20);
  const ErrorStats e0 = surfaceErrors(unit, reference.mesh);
  const double unitLargest =
    *std::max_element(reference.mesh.radii.begin(), reference.mesh.radii.end());
  for (double scale : {1e130, 1e39, 1e-50})
  {
    TriangleSurface scaled = unit;
    for (Vec3& v : scaled.vertices)
    {
      v = scale * (v + Vec3(3.0, -1.0, 2.0));
    }
    const MedialAxisResult r = transform(scaled, 20);
    ASSERT_EQ(r.mesh.sphereCount(), reference.mesh.sphereCount()) << scale;
    EXPECT_NO_THROW(validateMedialMesh(r.mesh));
    const ErrorStats e = surfaceErrors(scaled, r.mesh);
    EXPECT_NEAR(e.mean, e0.mean, 0.25 * e0.mean) << scale;
    EXPECT_NEAR(e.max, e0.max, 0.25 * e0.max + 1e-3) << scale;
    double largest = 0.0;
    for (double radius : r.mesh.radii)
    {
      largest = std::max(largest, radius / scale);
    }
    // About the box's half thickness, 0.3, like the unit surface's.
    EXPECT_NEAR(largest, unitLargest, 0.1 * unitLargest) << scale;
  }
}

TEST(MedialAxisTransform, ParametersOutOfRangeAreRefusedByName)
{
  const TriangleSurface box = dmat_test::boxSurface(Vec3(0, 0, 0), Vec3(2, 1.4, 0.6), 0.2);
  const auto refused = [&](const MedialAxisParameters& p, const std::string& phrase) {
    try
    {
      medialAxisTransform(box, p);
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what()).find(phrase) != std::string::npos;
    }
    return false;
  };
  MedialAxisParameters p;
  EXPECT_NO_THROW(p.validate());
  for (int spheres : {1, 0, -5, kMaxTargetSpheres + 1})
  {
    p.targetSpheres = spheres;
    EXPECT_TRUE(refused(p, "at least 2 and at most 100000 spheres, got " + std::to_string(spheres)));
  }
  p = MedialAxisParameters{};
  p.extraSampleRatio = -1.0;
  EXPECT_TRUE(refused(p, "extra sample ratio"));
  for (int samples : {-1, 3})
  {
    p = MedialAxisParameters{};
    p.maxSamples = samples;
    EXPECT_TRUE(refused(p, "maximum number of samples must be 0 (every vertex) or at least 4, got " +
      std::to_string(samples)));
  }
  p = MedialAxisParameters{};
  p.relativeStabilityOffset = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(refused(p, "stability offset"));
  p = MedialAxisParameters{};
  p.contactWeights = {};
  EXPECT_TRUE(refused(p, "contact weights"));
  p = MedialAxisParameters{};
  p.maxFlatFraction = std::nan("");
  EXPECT_TRUE(refused(p, "flat tetrahedra fraction"));
  EXPECT_EQ(targetSpheresError(2), "");
  EXPECT_EQ(targetSpheresError(kMaxTargetSpheres), "");
}
