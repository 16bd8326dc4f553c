// Validation of medial meshes and the derived primitive list.
#include "dmat/MedialMesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace dmat;

namespace
{
MedialMesh fourSpheres()
{
  MedialMesh m;
  m.centers = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(3, 0, 0), Vec3(9, 9, 9)};
  m.radii = {0.5, 0.4, 0.3, 0.2, 0.1};
  m.triangles = {{0, 1, 2}};
  // (0,1) is a slab edge and so no cone; (1,3) is a cone; sphere 4 is alone.
  m.edges = {{0, 1}, {1, 3}};
  return m;
}

void expectInvalid(const MedialMesh& m, const std::string& phrase)
{
  try
  {
    validateMedialMesh(m);
    FAIL() << "expected an invalid_argument mentioning '" << phrase << "'";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
  }
}
} // namespace

TEST(MedialMesh, PrimitivesAreSlabsThenConesThenLoneSpheres)
{
  const MedialMesh m = fourSpheres();
  EXPECT_NO_THROW(validateMedialMesh(m));
  const std::vector<Primitive> p = medialPrimitives(m);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].size, 3);
  EXPECT_EQ(p[0].spheres, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(p[1].size, 2);
  EXPECT_EQ(p[1].spheres[0], 1);
  EXPECT_EQ(p[1].spheres[1], 3);
  EXPECT_EQ(p[2].size, 1);
  EXPECT_EQ(p[2].spheres[0], 4);
}

TEST(MedialMesh, SlabEdgeListedReversedIsStillNoCone)
{
  MedialMesh m = fourSpheres();
  m.edges = {{2, 0}, {1, 3}};
  const std::vector<Primitive> p = medialPrimitives(m);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1].size, 2);
  EXPECT_EQ(p[1].spheres[0], 1);
}

TEST(MedialMesh, AllEdgesAddsMissingTriangleEdgesOnce)
{
  const std::vector<Edge> e = allEdges(fourSpheres());
  // (0,1), (1,3) given; (1,2), (0,2) from the triangle.
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0], (Edge{0, 1}));
  EXPECT_EQ(e[1], (Edge{1, 3}));
  EXPECT_EQ(e[2], (Edge{1, 2}));
  EXPECT_EQ(e[3], (Edge{0, 2}));
}

TEST(MedialMesh, InvalidMeshesAreRejectedWithTheReason)
{
  expectInvalid(MedialMesh{}, "no spheres");
  {
    MedialMesh m = fourSpheres();
    m.radii.pop_back();
    expectInvalid(m, "5 centres but 4 radii");
  }
  {
    MedialMesh m = fourSpheres();
    m.radii[2] = 0.0;
    expectInvalid(m, "sphere 2 has non-positive radius");
  }
  {
    MedialMesh m = fourSpheres();
    m.radii[1] = -1.0;
    expectInvalid(m, "sphere 1 has non-positive radius");
  }
  {
    MedialMesh m = fourSpheres();
    m.centers[3].y() = std::numeric_limits<double>::quiet_NaN();
    expectInvalid(m, "sphere 3 has a non-finite");
  }
  {
    MedialMesh m = fourSpheres();
    m.radii[0] = std::numeric_limits<double>::infinity();
    expectInvalid(m, "sphere 0 has a non-finite");
  }
  {
    MedialMesh m = fourSpheres();
    m.edges.push_back({2, 7});
    expectInvalid(m, "edge 2 refers to sphere 7");
  }
  {
    MedialMesh m = fourSpheres();
    m.triangles.push_back({-1, 1, 2});
    expectInvalid(m, "triangle 1 refers to sphere -1");
  }
  {
    MedialMesh m = fourSpheres();
    m.edges.push_back({3, 3});
    expectInvalid(m, "edge 2 repeats a sphere");
  }
  {
    MedialMesh m = fourSpheres();
    m.triangles.push_back({1, 2, 1});
    expectInvalid(m, "triangle 1 repeats a sphere");
  }
  {
    MedialMesh m = fourSpheres();
    m.edges.push_back({3, 1});
    expectInvalid(m, "edge 2 is listed twice");
  }
  {
    MedialMesh m = fourSpheres();
    m.triangles.push_back({2, 0, 1});
    expectInvalid(m, "triangle 1 is listed twice");
  }
}

TEST(MedialMesh, GeometricallyDegeneratePrimitivesAreValid)
{
  MedialMesh m;
  m.centers = {Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0)};
  m.radii = {1.0, 0.1, 0.2};
  m.triangles = {{0, 1, 2}};
  EXPECT_NO_THROW(validateMedialMesh(m));
}
