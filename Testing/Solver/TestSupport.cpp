#include "TestSupport.h"

#include <filesystem>
#include <random>

namespace dmat_test
{
std::string sharedDataDir()
{
  const std::filesystem::path dir(DMAT_SHARED_DATA_DIR);
  std::error_code ec;
  if (std::filesystem::is_directory(dir / "horse-gallop", ec))
  {
    return dir.string();
  }
  return {};
}

std::string sharedDataPath(const std::string& relative)
{
  return (std::filesystem::path(sharedDataDir()) / relative).string();
}

TempDir::TempDir(const std::string& name)
{
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() /
    ("dmat-test-" + name + "-" + std::to_string(rd()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  path_ = dir.string();
}

TempDir::~TempDir()
{
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}
} // namespace dmat_test

#include <Eigen/Geometry>
#include <cmath>

namespace dmat_test
{
using dmat::Mat3;
using dmat::Vec3;

dmat::TriangleSurface capsuleSurface(
  const Vec3& c0, double r0, const Vec3& c1, double r1, int rings, int segments)
{
  const double length = (c1 - c0).norm();
  const Vec3 z = (c1 - c0) / length;
  const Vec3 x = z.unitOrthogonal();
  const Vec3 y = z.cross(x);
  const double dr = (r1 - r0) / length;
  const double tangentPolar = std::acos(-dr); // n . z = -dr on the cone's side
  const double pi = std::acos(-1.0);
  // The profile runs from the pole of sphere 1 to the pole of sphere 0; the
  // cone's side is the straight segment between the two tangent circles.
  std::vector<Vec3> axial; // profile points at azimuth 0, in the (x, z) half-plane
  const auto onSphere = [&](const Vec3& c, double r, double polar) {
    return Vec3(c + r * (std::cos(polar) * z + std::sin(polar) * x));
  };
  for (int k = 0; k <= rings; ++k)
  {
    axial.push_back(onSphere(c1, r1, tangentPolar * k / rings));
  }
  const Vec3 top = onSphere(c1, r1, tangentPolar);
  const Vec3 bottom = onSphere(c0, r0, tangentPolar);
  for (int k = 1; k < rings; ++k)
  {
    axial.push_back(top + (bottom - top) * (static_cast<double>(k) / rings));
  }
  for (int k = 0; k <= rings; ++k)
  {
    axial.push_back(onSphere(c0, r0, tangentPolar + (pi - tangentPolar) * k / rings));
  }
  dmat::TriangleSurface s;
  // Poles are single vertices; every other profile point is a ring.
  s.vertices.push_back(axial.front());
  const int ringCount = static_cast<int>(axial.size()) - 2;
  for (int k = 1; k <= ringCount; ++k)
  {
    const Vec3 rel = axial[k] - c0;
    const double h = rel.dot(z);
    const double rho = (rel - h * z).norm();
    for (int m = 0; m < segments; ++m)
    {
      const double phi = 2.0 * pi * m / segments;
      s.vertices.push_back(c0 + h * z + rho * (std::cos(phi) * x + std::sin(phi) * y));
    }
  }
  s.vertices.push_back(axial.back());
  const int last = static_cast<int>(s.vertices.size()) - 1;
  const auto ring = [&](int k, int m) { return 1 + (k - 1) * segments + (m % segments); };
  // Counter-clockwise seen from outside: outward normals, winding number 1 inside.
  for (int m = 0; m < segments; ++m)
  {
    s.triangles.push_back({0, ring(1, m), ring(1, m + 1)});
    s.triangles.push_back({last, ring(ringCount, m + 1), ring(ringCount, m)});
  }
  for (int k = 1; k < ringCount; ++k)
  {
    for (int m = 0; m < segments; ++m)
    {
      s.triangles.push_back({ring(k, m), ring(k + 1, m + 1), ring(k, m + 1)});
      s.triangles.push_back({ring(k, m), ring(k + 1, m), ring(k + 1, m + 1)});
    }
  }
  return s;
}

Mat3 rotationAbout(const Vec3& axis, double angle)
{
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

dmat::TriangleSurface movedRigidly(
  const dmat::TriangleSurface& s, const Mat3& rotation, const Vec3& translation)
{
  dmat::TriangleSurface moved = s;
  for (Vec3& v : moved.vertices)
  {
    v = rotation * v + translation;
  }
  return moved;
}
} // namespace dmat_test

#include <algorithm>
#include <set>

namespace dmat_test
{
using dmat::MedialMesh;
/// A random medial mesh: spheres in a box, random slabs and cones.
MedialMesh randomMedialMesh(std::mt19937& rng, int spheres, int slabs, int cones)
{
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  std::uniform_real_distribution<double> radius(0.02, 0.3);
  std::uniform_int_distribution<int> pick(0, spheres - 1);
  MedialMesh m;
  for (int l = 0; l < spheres; ++l)
  {
    m.centers.emplace_back(coord(rng), coord(rng), coord(rng));
    m.radii.push_back(radius(rng));
  }
  std::set<std::array<int, 3>> triangles;
  while (static_cast<int>(triangles.size()) < slabs)
  {
    std::array<int, 3> t{pick(rng), pick(rng), pick(rng)};
    std::sort(t.begin(), t.end());
    if (t[0] != t[1] && t[1] != t[2])
    {
      triangles.insert(t);
    }
  }
  m.triangles.assign(triangles.begin(), triangles.end());
  std::set<std::array<int, 2>> edges;
  while (static_cast<int>(edges.size()) < cones)
  {
    std::array<int, 2> e{pick(rng), pick(rng)};
    std::sort(e.begin(), e.end());
    if (e[0] != e[1])
    {
      edges.insert(e);
    }
  }
  m.edges.assign(edges.begin(), edges.end());
  return m;
}

std::vector<Vec3> randomPoints(std::mt19937& rng, int n, double extent)
{
  std::uniform_real_distribution<double> coord(-extent, extent);
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i)
  {
    points.emplace_back(coord(rng), coord(rng), coord(rng));
  }
  return points;
}

} // namespace dmat_test
