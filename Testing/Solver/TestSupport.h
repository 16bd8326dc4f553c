#pragma once
// Helpers shared by the Solver tests.
#include "dmat/MedialMesh.h"
#include "dmat/Types.h"

#include <random>
#include <string>

namespace dmat_test
{
/// The shared third-party data folder (../shared/data beside the repo), or ""
/// when it is absent. Tests that need it call GTEST_SKIP() with a message.
std::string sharedDataDir();

/// Path under sharedDataDir(), e.g. sharedDataPath("horse-gallop/0001.obj").
std::string sharedDataPath(const std::string& relative);

/// A fresh empty temporary directory, removed with everything in it when the
/// object goes out of scope.
class TempDir
{
public:
  explicit TempDir(const std::string& name);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

private:
  std::string path_;
};
} // namespace dmat_test

#define DMAT_REQUIRE_SHARED_DATA()                                                         \
  do                                                                                       \
  {                                                                                        \
    if (dmat_test::sharedDataDir().empty())                                                \
    {                                                                                      \
      GTEST_SKIP() << "../shared/data is absent: skipping the test on third-party meshes"; \
    }                                                                                      \
  } while (0)

namespace dmat_test
{
/// A closed triangulated surface of revolution lying exactly on the envelope
/// of the cone between spheres (c0, r0) and (c1, r1) (|r1 - r0| < |c1 - c0|):
/// the cap of sphere 1, the cone's side, the cap of sphere 0.
dmat::TriangleSurface capsuleSurface(const dmat::Vec3& c0, double r0, const dmat::Vec3& c1,
  double r1, int rings, int segments);

/// A closed outward-oriented icosphere: the icosahedron subdivided
/// `subdivisions` times, its vertices projected onto the sphere.
dmat::TriangleSurface sphereSurface(const dmat::Vec3& center, double radius, int subdivisions);

/// A closed outward-oriented box [lo, hi], each face a grid of cells of about
/// `cell` side (at least one cell per side).
dmat::TriangleSurface boxSurface(const dmat::Vec3& lo, const dmat::Vec3& hi, double cell);

/// A closed outward-oriented torus about the z axis through `center`: tube
/// radius `minor` around the circle of radius `major`, `around` segments
/// along that circle and `tube` around the tube.
dmat::TriangleSurface torusSurface(
  const dmat::Vec3& center, double major, double minor, int around, int tube);

/// The rotation by `angle` radians about unit `axis`.
dmat::Mat3 rotationAbout(const dmat::Vec3& axis, double angle);

/// The surface moved rigidly: x -> rotation x + translation.
dmat::TriangleSurface movedRigidly(
  const dmat::TriangleSurface& s, const dmat::Mat3& rotation, const dmat::Vec3& translation);
} // namespace dmat_test

namespace dmat_test
{
/// A random valid medial mesh: `spheres` spheres in [-1, 1]^3 with radii in
/// [0.02, 0.3], `slabs` random triangles and `cones` random edges.
dmat::MedialMesh randomMedialMesh(std::mt19937& rng, int spheres, int slabs, int cones);
/// `n` points uniform in [-extent, extent]^3.
std::vector<dmat::Vec3> randomPoints(std::mt19937& rng, int n, double extent);
} // namespace dmat_test
