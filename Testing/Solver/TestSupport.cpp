#include "TestSupport.h"

#include <array>
#include <map>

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

namespace dmat_test
{
dmat::TriangleSurface sphereSurface(const Vec3& center, double radius, int subdivisions)
{
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
    {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  std::vector<dmat::Triangle> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
    {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6},
    {3, 6, 8}, {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (Vec3& p : v)
  {
    p.normalize();
  }
  for (int level = 0; level < subdivisions; ++level)
  {
    std::map<std::pair<int, int>, int> midpoints;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto found = midpoints.find(key);
      if (found != midpoints.end())
      {
        return found->second;
      }
      v.push_back((v[a] + v[b]).normalized());
      midpoints.emplace(key, static_cast<int>(v.size()) - 1);
      return static_cast<int>(v.size()) - 1;
    };
    std::vector<dmat::Triangle> finer;
    for (const dmat::Triangle& t : f)
    {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    f = std::move(finer);
  }
  dmat::TriangleSurface s;
  for (const Vec3& p : v)
  {
    s.vertices.push_back(center + radius * p);
  }
  s.triangles = std::move(f);
  return s;
}

dmat::TriangleSurface boxSurface(const Vec3& lo, const Vec3& hi, double cell)
{
  dmat::TriangleSurface s;
  std::map<std::array<long, 3>, int> index; // grid point -> vertex, shared along edges
  std::array<int, 3> cells;
  for (int a = 0; a < 3; ++a)
  {
    cells[a] = std::max(1, static_cast<int>(std::lround((hi[a] - lo[a]) / cell)));
  }
  const auto vertex = [&](std::array<long, 3> g) {
    const auto found = index.find(g);
    if (found != index.end())
    {
      return found->second;
    }
    Vec3 p;
    for (int a = 0; a < 3; ++a)
    {
      p[a] = lo[a] + (hi[a] - lo[a]) * static_cast<double>(g[a]) / cells[a];
    }
    s.vertices.push_back(p);
    index.emplace(g, static_cast<int>(s.vertices.size()) - 1);
    return static_cast<int>(s.vertices.size()) - 1;
  };
  for (int normal = 0; normal < 3; ++normal)
  {
    const int u = (normal + 1) % 3, w = (normal + 2) % 3; // (u, w, normal) right-handed
    for (int side = 0; side < 2; ++side)
    {
      for (long i = 0; i < cells[u]; ++i)
      {
        for (long j = 0; j < cells[w]; ++j)
        {
          const auto at = [&](long di, long dj) {
            std::array<long, 3> g;
            g[normal] = side ? cells[normal] : 0;
            g[u] = i + di;
            g[w] = j + dj;
            return vertex(g);
          };
          const int a = at(0, 0), b = at(1, 0), c = at(1, 1), d = at(0, 1);
          if (side) // outward +normal: counter-clockwise in (u, w)
          {
            s.triangles.push_back({a, b, c});
            s.triangles.push_back({a, c, d});
          }
          else
          {
            s.triangles.push_back({a, c, b});
            s.triangles.push_back({a, d, c});
          }
        }
      }
    }
  }
  return s;
}

dmat::TriangleSurface torusSurface(const Vec3& center, double major, double minor, int around, int tube)
{
  const double pi = std::acos(-1.0);
  dmat::TriangleSurface s;
  for (int i = 0; i < around; ++i)
  {
    const double theta = 2.0 * pi * i / around;
    const Vec3 radial(std::cos(theta), std::sin(theta), 0.0);
    for (int j = 0; j < tube; ++j)
    {
      const double phi = 2.0 * pi * j / tube;
      s.vertices.push_back(center + (major + minor * std::cos(phi)) * radial +
        minor * std::sin(phi) * Vec3::UnitZ());
    }
  }
  const auto at = [&](int i, int j) { return (i % around) * tube + (j % tube); };
  for (int i = 0; i < around; ++i)
  {
    for (int j = 0; j < tube; ++j)
    {
      // d/dtheta x d/dphi points outward.
      s.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return s;
}
} // namespace dmat_test
