// Vertices that no triangle uses (issue 11: a stray `v 10 0 0` inflated the
// bounding-box diagonal 4x, so the errors looked better while the fit was
// worse; a stray vertex at 1e10 made the medial axis transform fail). They
// are left out of the fit and the transform, and results stay indexed by the
// input's own vertices.
#include "TestSupport.h"

#include "dmat/MedialAxisTransform.h"
#include "dmat/SequenceFitter.h"
#include "dmat/UnreferencedVertices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace dmat;

namespace
{
/// The surface with a vertex inserted before vertex `at` (the triangles
/// renumbered: the same surface) at `where`.
TriangleSurface withStrayVertex(const TriangleSurface& s, int at, const Vec3& where)
{
  TriangleSurface out;
  out.vertices = s.vertices;
  out.vertices.insert(out.vertices.begin() + at, where);
  for (Triangle t : s.triangles)
  {
    for (int& i : t)
    {
      i += i >= at ? 1 : 0;
    }
    out.triangles.push_back(t);
  }
  return out;
}

/// A box that stretches along x and turns about z over the frames: errors
/// that are not zero, so an inflated diagonal would show.
std::vector<TriangleSurface> stretchingBox(int frames)
{
  const TriangleSurface box = dmat_test::boxSurface(Vec3(0, 0, 0), Vec3(2, 1.4, 0.6), 0.2);
  std::vector<TriangleSurface> out;
  for (int k = 0; k < frames; ++k)
  {
    TriangleSurface f = box;
    for (Vec3& v : f.vertices)
    {
      v.x() *= 1.0 + 0.15 * k;
      v.y() += 0.1 * k * v.x() * v.x();
    }
    out.push_back(dmat_test::movedRigidly(
      f, dmat_test::rotationAbout(Vec3(0, 0, 1), 0.2 * k), Vec3(0.1 * k, 0, 0)));
  }
  return out;
}
} // namespace

TEST(UnreferencedVertices, CompactionKeepsEveryTriangleInSpace)
{
  const TriangleSurface clean = dmat_test::sphereSurface(Vec3(1, 2, 3), 0.5, 2);
  TriangleSurface dirty = withStrayVertex(clean, 0, Vec3(10, 0, 0));
  dirty = withStrayVertex(dirty, 17, Vec3(-1e10, 3, 0));
  dirty = withStrayVertex(dirty, static_cast<int>(dirty.vertices.size()), Vec3(0, 0, 1e300));
  ASSERT_EQ(referencedVertices(dirty.triangles, dirty.vertices.size()).size(),
    clean.vertices.size());
  const TriangleSurface compact = withoutUnreferencedVertices(dirty);
  // The clean surface back, vertex for vertex and triangle for triangle.
  ASSERT_EQ(compact.vertices.size(), clean.vertices.size());
  for (std::size_t i = 0; i < clean.vertices.size(); ++i)
  {
    EXPECT_EQ(compact.vertices[i], clean.vertices[i]) << i;
  }
  EXPECT_EQ(compact.triangles, clean.triangles);
  // With nothing to drop, the surface itself.
  const TriangleSurface same = withoutUnreferencedVertices(clean);
  EXPECT_EQ(same.triangles, clean.triangles);
  EXPECT_EQ(same.vertices.size(), clean.vertices.size());
}

TEST(UnreferencedVertices, TheFitIgnoresThemAndKeepsTheInputsIndices)
{
  const std::vector<TriangleSurface> clean = stretchingBox(4);
  MedialAxisParameters mat;
  mat.targetSpheres = 20;
  const MedialMesh medial = medialAxisTransform(clean[1], mat).mesh;
  // A stray vertex first (every index moves) and one far away at the end,
  // in every frame (the same vertices and triangles in each).
  std::vector<TriangleSurface> dirty;
  for (const TriangleSurface& f : clean)
  {
    TriangleSurface d = withStrayVertex(f, 0, Vec3(10, 0, 0));
    dirty.push_back(withStrayVertex(d, static_cast<int>(d.vertices.size()), Vec3(1e10, 0, 0)));
  }
  const SequenceResult a = fitSequence(framesInMemory(clean), medial, 1, FitParameters{});
  const SequenceResult b = fitSequence(framesInMemory(dirty), medial, 1, FitParameters{});
  EXPECT_EQ(a.unreferencedVertices, 0);
  EXPECT_EQ(b.unreferencedVertices, 2);
  // The diagonal is the surface's (a stray vertex once inflated it 4x).
  EXPECT_EQ(b.referenceDiagonal, a.referenceDiagonal);
  EXPECT_EQ(b.unfittedReferenceErrors.mean, a.unfittedReferenceErrors.mean);
  const std::size_t n = clean[0].vertices.size();
  ASSERT_EQ(b.correspondences.size(), n + 2);
  EXPECT_EQ(b.correspondences[0].primitive, -1);
  EXPECT_EQ(b.correspondences[n + 1].primitive, -1);
  for (int k = 0; k < 4; ++k)
  {
    const FrameResult& fa = a.frames[k];
    const FrameResult& fb = b.frames[k];
    ASSERT_GT(fa.errors.max, 1e-4) << "frame " << k << ": the errors must be measurable";
    // The same computation on the same vertices: the same numbers.
    EXPECT_EQ(fb.errors.mean, fa.errors.mean) << "frame " << k;
    EXPECT_EQ(fb.errors.max, fa.errors.max) << "frame " << k;
    ASSERT_EQ(fb.vertexErrors.size(), n + 2);
    ASSERT_EQ(fb.vertexPrimitives.size(), n + 2);
    EXPECT_TRUE(std::isnan(fb.vertexErrors[0]));
    EXPECT_TRUE(std::isnan(fb.vertexErrors[n + 1]));
    EXPECT_EQ(fb.vertexPrimitives[0], -1);
    EXPECT_EQ(fb.vertexPrimitives[n + 1], -1);
    for (std::size_t i = 0; i < n; ++i)
    {
      ASSERT_EQ(fb.vertexErrors[i + 1], fa.vertexErrors[i]) << "frame " << k << " vertex " << i;
      ASSERT_EQ(fb.vertexPrimitives[i + 1], fa.vertexPrimitives[i]) << i;
    }
    for (int l = 0; l < medial.sphereCount(); ++l)
    {
      EXPECT_EQ(fb.centers[l], fa.centers[l]);
      EXPECT_EQ(fb.radii[l], fa.radii[l]);
    }
  }
}

TEST(UnreferencedVertices, TheMedialAxisTransformIgnoresThem)
{
  // A stray vertex at 1e10 once gave "no Voronoi vertex ... is inside the
  // shape"; now the clean surface's medial mesh, reported.
  const TriangleSurface clean = stretchingBox(1)[0];
  const TriangleSurface dirty = withStrayVertex(clean, 5, Vec3(1e10, 0, 0));
  MedialAxisParameters p;
  p.targetSpheres = 20;
  const MedialAxisResult a = medialAxisTransform(clean, p);
  const MedialAxisResult b = medialAxisTransform(dirty, p);
  EXPECT_EQ(a.unreferencedVertices, 0);
  EXPECT_EQ(b.unreferencedVertices, 1);
  EXPECT_EQ(b.sampleCount, a.sampleCount);
  ASSERT_EQ(b.mesh.sphereCount(), a.mesh.sphereCount());
  EXPECT_EQ(b.meanError, a.meanError);
  for (int l = 0; l < a.mesh.sphereCount(); ++l)
  {
    EXPECT_EQ(b.mesh.centers[l], a.mesh.centers[l]) << l;
    EXPECT_EQ(b.mesh.radii[l], a.mesh.radii[l]) << l;
  }
}
