#include "dmat/VoronoiMedialMesh.h"

#include "dmat/Delaunay.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace dmat
{
namespace
{
/// Why a tetrahedron has no circumsphere in the mesh.
enum class Skip : char
{
  None,
  Flat,  ///< minShape: circumcentre undefined or round-off
  Large, ///< maxRadiusFactor, or a far point's: no medial ball
};

class UnionFind
{
public:
  explicit UnionFind(int n)
    : parent_(n)
  {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int find(int x)
  {
    while (parent_[x] != x)
    {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  /// The smaller root survives, so a cluster's root is its lowest member.
  void unite(int a, int b)
  {
    a = find(a);
    b = find(b);
    if (a != b)
    {
      parent_[std::max(a, b)] = std::min(a, b);
    }
  }

private:
  std::vector<int> parent_;
};

/// Unites the tetrahedra of `members` whose centres lie within `tolerance`:
/// sorted by x, only those within tolerance in x are compared.
void uniteCoincident(std::vector<int>& members, const std::vector<Circumsphere>& spheres,
  double tolerance, UnionFind& clusters)
{
  std::sort(members.begin(), members.end(), [&](int a, int b) {
    const double xa = spheres[a].center.x();
    const double xb = spheres[b].center.x();
    return xa < xb || (xa == xb && a < b);
  });
  for (std::size_t i = 0; i < members.size(); ++i)
  {
    const Vec3& ci = spheres[members[i]].center;
    for (std::size_t j = i + 1;
         j < members.size() && spheres[members[j]].center.x() - ci.x() <= tolerance; ++j)
    {
      if ((spheres[members[j]].center - ci).norm() <= tolerance)
      {
        clusters.unite(members[i], members[j]);
      }
    }
  }
}

/// A connected region of flat tetrahedra (sharing faces).
struct FlatRegion
{
  std::vector<int> neighbours; ///< the valid (Skip::None) tetrahedra next to it, sorted
  std::vector<int> samples;    ///< the samples of its tetrahedra, with repeats
};

/// Every connected region of flat tetrahedra, in the order of their lowest
/// tetrahedron.
std::vector<FlatRegion> flatRegions(const Tetrahedralization& dt, const std::vector<Skip>& skip)
{
  const int count = static_cast<int>(dt.tetrahedra.size());
  UnionFind regions(count);
  bool anyFlat = false;
  for (int t = 0; t < count; ++t)
  {
    if (skip[t] != Skip::Flat)
    {
      continue;
    }
    anyFlat = true;
    for (int u : dt.neighbors[t])
    {
      if (u >= 0 && skip[u] == Skip::Flat)
      {
        regions.unite(t, u);
      }
    }
  }
  std::vector<FlatRegion> flat;
  if (!anyFlat)
  {
    return flat;
  }
  std::vector<int> index(count, -1); // region root -> position in flat
  for (int t = 0; t < count; ++t)
  {
    if (skip[t] != Skip::Flat)
    {
      continue;
    }
    const int root = regions.find(t);
    if (index[root] < 0)
    {
      index[root] = static_cast<int>(flat.size());
      flat.emplace_back();
    }
    FlatRegion& region = flat[index[root]];
    region.samples.insert(region.samples.end(), dt.tetrahedra[t].begin(), dt.tetrahedra[t].end());
    for (int u : dt.neighbors[t])
    {
      if (u >= 0 && skip[u] == Skip::None)
      {
        region.neighbours.push_back(u);
      }
    }
  }
  for (FlatRegion& region : flat)
  {
    std::sort(region.neighbours.begin(), region.neighbours.end());
    region.neighbours.erase(
      std::unique(region.neighbours.begin(), region.neighbours.end()), region.neighbours.end());
  }
  return flat;
}

/// Clusters of tetrahedra with coinciding circumcentres. Coinciding Voronoi
/// vertices come from cospherical samples, whose tetrahedra triangulate one
/// Delaunay cell and so are connected across faces, possibly through flat
/// tetrahedra of the same cell: only those pairs are compared (linear time,
/// unlike a global proximity search).
UnionFind coincidentClusters(const Tetrahedralization& dt,
  const std::vector<Circumsphere>& spheres, const std::vector<Skip>& skip,
  const std::vector<FlatRegion>& flat, double tolerance)
{
  const int count = static_cast<int>(dt.tetrahedra.size());
  UnionFind clusters(count);
  for (int t = 0; t < count; ++t)
  {
    for (int u : dt.neighbors[t])
    {
      if (u > t && skip[t] == Skip::None && skip[u] == Skip::None &&
        (spheres[t].center - spheres[u].center).norm() <= tolerance)
      {
        clusters.unite(t, u);
      }
    }
  }
  for (const FlatRegion& region : flat)
  {
    if (region.neighbours.size() > 1)
    {
      std::vector<int> members = region.neighbours; // reordered by uniteCoincident
      uniteCoincident(members, spheres, tolerance, clusters);
    }
  }
  return clusters;
}

struct TriangleHash
{
  std::size_t operator()(const Triangle& t) const
  {
    std::uint64_t h = static_cast<std::uint32_t>(t[0]);
    h = h * 0x9E3779B97F4A7C15ULL + static_cast<std::uint32_t>(t[1]);
    h = h * 0x9E3779B97F4A7C15ULL + static_cast<std::uint32_t>(t[2]);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

/// Voronoi edges: the dual of each interior Delaunay triangle, between the
/// spheres of its two tetrahedra. Two tetrahedra share at most one face, so
/// only an edge at a merged sphere (`merged`: more than one tetrahedron) can
/// come up twice; only those are looked up.
std::vector<Edge> voronoiEdges(const Tetrahedralization& dt, const std::vector<int>& tetSphere,
  const std::vector<char>& merged)
{
  std::vector<Edge> edges;
  std::unordered_set<std::uint64_t> seen;
  for (int t = 0; t < static_cast<int>(dt.tetrahedra.size()); ++t)
  {
    for (int u : dt.neighbors[t])
    {
      if (u <= t || tetSphere[t] < 0 || tetSphere[u] < 0 || tetSphere[t] == tetSphere[u])
      {
        continue;
      }
      const int a = tetSphere[t];
      const int b = tetSphere[u];
      if ((!merged[a] && !merged[b]) || seen.insert(edgeKey(a, b)).second)
      {
        edges.push_back(Edge{std::min(a, b), std::max(a, b)});
      }
    }
  }
  return edges;
}

/// Voronoi edges through regions of flat tetrahedra. Four cocircular samples
/// (the rings of a surface of revolution, the grid of a box's face) make flat
/// tetrahedra whose dual is a segment of the circle's axis, joining the
/// Voronoi vertices on either side: spheres through every sample of the
/// region (within `tolerance`). So the distinct inner spheres around one
/// connected flat region that pass through all its samples are joined
/// pairwise (up to `maxSpheres` of them; a region touching more is left open
/// rather than turned into a clique), but only where an edge is missing: when
/// it joins two otherwise unconnected parts of the complex, or continues a
/// curve (an end has fewer than 2 edges: a tube's axis, a torus's loop).
/// Where the complex is already connected such edges only add redundant
/// cycles, which made the simplified horse worse (mean 2.17e-3 instead of
/// 2.00e-3 of the diagonal at 200 spheres). A nearly flat sliver of samples
/// in general position passes no such test and adds nothing. Appended to
/// `edges`.
void addFlatRegionEdges(const std::vector<FlatRegion>& flat, const std::vector<Vec3>& samples,
  const std::vector<int>& tetSphere, const MedialMesh& mesh, double tolerance,
  std::vector<Edge>& edges, std::size_t maxSpheres = 4)
{
  const auto throughAll = [&](int sphere, const std::vector<int>& region) {
    for (int i : region)
    {
      if (std::abs((samples[i] - mesh.centers[sphere]).norm() - mesh.radii[sphere]) > tolerance)
      {
        return false;
      }
    }
    return true;
  };
  std::vector<std::vector<int>> around(flat.size());
  for (std::size_t r = 0; r < flat.size(); ++r)
  {
    std::vector<int>& spheres = around[r];
    for (int u : flat[r].neighbours)
    {
      if (tetSphere[u] >= 0)
      {
        spheres.push_back(tetSphere[u]);
      }
    }
    std::sort(spheres.begin(), spheres.end());
    spheres.erase(std::unique(spheres.begin(), spheres.end()), spheres.end());
    spheres.erase(std::remove_if(spheres.begin(), spheres.end(),
                    [&](int k) { return !throughAll(k, flat[r].samples); }),
      spheres.end());
  }
  UnionFind components(static_cast<int>(mesh.centers.size()));
  std::vector<int> degree(mesh.centers.size(), 0);
  std::unordered_set<std::uint64_t> seen;
  for (const Edge& e : edges)
  {
    components.unite(e[0], e[1]);
    ++degree[e[0]];
    ++degree[e[1]];
    seen.insert(edgeKey(e[0], e[1]));
  }
  for (std::vector<int>& spheres : around)
  {
    std::sort(spheres.begin(), spheres.end());
    spheres.erase(std::unique(spheres.begin(), spheres.end()), spheres.end());
    if (spheres.size() < 2 || spheres.size() > maxSpheres)
    {
      continue;
    }
    for (std::size_t i = 0; i < spheres.size(); ++i)
    {
      for (std::size_t j = i + 1; j < spheres.size(); ++j)
      {
        const int a = spheres[i];
        const int b = spheres[j];
        const bool joins = components.find(a) != components.find(b);
        const bool extendsCurve = degree[a] < 2 || degree[b] < 2;
        if ((joins || extendsCurve) && seen.insert(edgeKey(a, b)).second)
        {
          components.unite(a, b);
          ++degree[a];
          ++degree[b];
          edges.push_back(Edge{a, b});
        }
      }
    }
  }
}

/// The spheres around Delaunay edge (a, b) of tetrahedron t, in cyclic order,
/// into `cycle`; false unless t is the cycle's lowest tetrahedron and every
/// tetrahedron of a closed cycle has a sphere (so each bounded all-inner
/// Voronoi face is found once).
bool voronoiFaceCycle(const Tetrahedralization& dt, const std::vector<int>& tetSphere, int t,
  int i, int j, std::vector<int>& cycle)
{
  const std::array<int, 4>& tet = dt.tetrahedra[t];
  int others[2];
  int n = 0;
  for (int m = 0; m < 4; ++m)
  {
    if (m != i && m != j)
    {
      others[n++] = m;
    }
  }
  const int a = tet[i];
  const int b = tet[j];
  int c = tet[others[0]];
  int next = dt.neighbors[t][others[1]]; // across the face (a, b, c)
  cycle.clear();
  cycle.push_back(tetSphere[t]);
  const int maxSteps = static_cast<int>(dt.tetrahedra.size());
  for (int step = 0; next != t; ++step)
  {
    if (next < t || tetSphere[next] < 0)
    {
      return false; // not the owner, an open (hull) face, or an outer vertex
    }
    if (step > maxSteps)
    {
      throw std::logic_error("innerVoronoiMedialMesh: inconsistent tetrahedron adjacency");
    }
    cycle.push_back(tetSphere[next]);
    // Entered through (a, b, c); leave through (a, b, e), opposite c.
    const std::array<int, 4>& nt = dt.tetrahedra[next];
    int cLocal = -1;
    int e = -1;
    for (int m = 0; m < 4; ++m)
    {
      if (nt[m] == c)
      {
        cLocal = m;
      }
      else if (nt[m] != a && nt[m] != b)
      {
        e = nt[m];
      }
    }
    if (cLocal < 0 || e < 0)
    {
      throw std::logic_error("innerVoronoiMedialMesh: inconsistent tetrahedron adjacency");
    }
    next = dt.neighbors[next][cLocal];
    c = e;
  }
  return true;
}

/// Voronoi faces whose vertices are all inner spheres, fan-triangulated.
/// Without merged spheres a triangle's three tetrahedra determine the
/// Delaunay edge (three tetrahedra share at most one edge), so again only
/// triangles at a merged sphere are looked up for repeats.
std::vector<Triangle> voronoiTriangles(const Tetrahedralization& dt,
  const std::vector<int>& tetSphere, const std::vector<char>& merged)
{
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::vector<Triangle> triangles;
  std::unordered_set<Triangle, TriangleHash> seen;
  std::vector<int> cycle;
  std::vector<int> polygon;
  for (int t = 0; t < static_cast<int>(dt.tetrahedra.size()); ++t)
  {
    if (tetSphere[t] < 0)
    {
      continue;
    }
    for (const auto& edge : kEdges)
    {
      if (!voronoiFaceCycle(dt, tetSphere, t, edge[0], edge[1], cycle))
      {
        continue;
      }
      // Merged spheres repeat along the cycle: drop consecutive repeats.
      polygon.clear();
      for (int s : cycle)
      {
        if (polygon.empty() || polygon.back() != s)
        {
          polygon.push_back(s);
        }
      }
      while (polygon.size() > 1 && polygon.front() == polygon.back())
      {
        polygon.pop_back();
      }
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      {
        const Triangle tri{polygon[0], polygon[k], polygon[k + 1]};
        if (tri[1] == tri[0] || tri[2] == tri[0])
        {
          continue;
        }
        if (!merged[tri[0]] && !merged[tri[1]] && !merged[tri[2]])
        {
          triangles.push_back(tri);
          continue;
        }
        Triangle key = tri;
        std::sort(key.begin(), key.end());
        if (seen.insert(key).second)
        {
          triangles.push_back(tri);
        }
      }
    }
  }
  return triangles;
}
/// The samples followed by the 8 corners of their bounding box grown by
/// (2 f + 1) diagonals on every side (f = maxRadiusFactor, at least 1, at most
/// 10). The corners keep the samples off the convex hull, where Qhull merges
/// coplanar samples (a box's faces) in quadratic time, and they change no
/// tetrahedron whose circumradius is at most f diagonals: such a circumsphere
/// passes through samples, so it lies within 2 f diagonals of their box and
/// contains no corner.
std::vector<Vec3> withFarPoints(const std::vector<Vec3>& samples,
  const VoronoiMedialMeshOptions& options)
{
  Vec3 lo = samples.front();
  Vec3 hi = samples.front();
  for (const Vec3& p : samples)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double factor = std::clamp(options.maxRadiusFactor, 1.0, 10.0);
  const Vec3 margin = Vec3::Constant((2.0 * factor + 1.0) * (hi - lo).norm());
  const Vec3 farLo = lo - margin;
  const Vec3 farHi = hi + margin;
  std::vector<Vec3> points = samples;
  for (int corner = 0; corner < 8; ++corner)
  {
    points.emplace_back(corner & 1 ? farHi.x() : farLo.x(), corner & 2 ? farHi.y() : farLo.y(),
      corner & 4 ? farHi.z() : farLo.z());
  }
  return points;
}
} // namespace

std::optional<Circumsphere> tetrahedronCircumsphere(
  const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double minShape)
{
  // Relative to a: the centre x solves 2 [u v w]^T x = (|u|^2, |v|^2, |w|^2).
  const Vec3 u = b - a;
  const Vec3 v = c - a;
  const Vec3 w = d - a;
  const double det = u.dot(v.cross(w));
  const double longest = std::sqrt(std::max({u.squaredNorm(), v.squaredNorm(), w.squaredNorm(),
    (v - u).squaredNorm(), (w - u).squaredNorm(), (w - v).squaredNorm()}));
  if (!(std::abs(det) > minShape * longest * longest * longest))
  {
    return std::nullopt;
  }
  const Vec3 x = (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) +
                   w.squaredNorm() * u.cross(v)) /
    (2.0 * det);
  Circumsphere s;
  s.center = a + x;
  s.radius = std::min({x.norm(), (x - u).norm(), (x - v).norm(), (x - w).norm()});
  return s;
}

MedialMesh innerVoronoiMedialMesh(const std::vector<Vec3>& samples, const InsideTest& inside,
  const VoronoiMedialMeshOptions& options, VoronoiMedialMeshInfo* info)
{
  if (samples.size() < 4)
  {
    throw std::invalid_argument("the medial axis needs at least 4 surface points, got " +
      std::to_string(samples.size()));
  }
  const double diagonal = boundingBoxDiagonal(samples);
  const double maxRadius = options.maxRadiusFactor * diagonal;
  const int sampleCount = static_cast<int>(samples.size());
  const Tetrahedralization dt = delaunayTetrahedralization(withFarPoints(samples, options));
  const int tetCount = static_cast<int>(dt.tetrahedra.size());

  std::vector<Circumsphere> spheres(tetCount);
  std::vector<Skip> skip(tetCount, Skip::None);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < tetCount; ++t)
  {
    const std::array<int, 4>& tet = dt.tetrahedra[t];
    if (*std::max_element(tet.begin(), tet.end()) >= sampleCount)
    {
      skip[t] = Skip::Large;
      continue;
    }
    const std::optional<Circumsphere> s = tetrahedronCircumsphere(
      samples[tet[0]], samples[tet[1]], samples[tet[2]], samples[tet[3]], options.minShape);
    if (!s)
    {
      skip[t] = Skip::Flat;
    }
    else if (!(s->radius <= maxRadius) || !s->center.allFinite())
    {
      skip[t] = Skip::Large;
    }
    else
    {
      spheres[t] = *s;
    }
  }

  if (std::count(skip.begin(), skip.end(), Skip::None) == 0)
  {
    throw std::runtime_error("the surface encloses no volume: no tetrahedron of its " +
      std::to_string(samples.size()) + " points has a usable circumsphere (are they coplanar?)");
  }
  const std::vector<FlatRegion> flat = flatRegions(dt, skip);
  UnionFind clusters =
    coincidentClusters(dt, spheres, skip, flat, options.mergeTolerance * diagonal);
  // One inside query per cluster, at its root's (lowest tetrahedron's) centre.
  std::vector<int> roots;
  std::vector<Vec3> candidates;
  for (int t = 0; t < tetCount; ++t)
  {
    if (skip[t] == Skip::None && clusters.find(t) == t)
    {
      roots.push_back(t);
      candidates.push_back(spheres[t].center);
    }
  }
  const std::vector<char> isInside = inside(candidates);
  if (isInside.size() != candidates.size())
  {
    throw std::invalid_argument("innerVoronoiMedialMesh: the inside test returned " +
      std::to_string(isInside.size()) + " answers for " + std::to_string(candidates.size()) +
      " points");
  }

  MedialMesh mesh;
  std::vector<int> rootSphere(tetCount, -1);
  for (std::size_t k = 0; k < roots.size(); ++k)
  {
    if (isInside[k])
    {
      rootSphere[roots[k]] = mesh.sphereCount();
      mesh.centers.push_back(spheres[roots[k]].center);
      mesh.radii.push_back(spheres[roots[k]].radius);
    }
  }
  if (mesh.centers.empty())
  {
    throw std::runtime_error("the surface encloses no volume: no centre of the medial axis of its " +
      std::to_string(samples.size()) + " points is inside it (is it an open sheet?)");
  }
  std::vector<int> tetSphere(tetCount, -1);
  std::vector<char> merged(mesh.centers.size(), 0);
  for (int t = 0; t < tetCount; ++t)
  {
    if (skip[t] == Skip::None)
    {
      const int root = clusters.find(t);
      tetSphere[t] = rootSphere[root];
      if (root != t && tetSphere[t] >= 0)
      {
        merged[tetSphere[t]] = 1;
      }
    }
  }
  if (info)
  {
    info->tetrahedra = tetCount;
    info->flatTetrahedra = static_cast<int>(std::count(skip.begin(), skip.end(), Skip::Flat));
    std::vector<std::vector<int>>* contactSamples = &info->contactSamples;
    contactSamples->assign(mesh.centers.size(), {});
    for (int t = 0; t < tetCount; ++t)
    {
      if (tetSphere[t] >= 0)
      {
        std::vector<int>& contacts = (*contactSamples)[tetSphere[t]];
        contacts.insert(contacts.end(), dt.tetrahedra[t].begin(), dt.tetrahedra[t].end());
      }
    }
    for (std::vector<int>& contacts : *contactSamples)
    {
      std::sort(contacts.begin(), contacts.end());
      contacts.erase(std::unique(contacts.begin(), contacts.end()), contacts.end());
    }
  }
  mesh.edges = voronoiEdges(dt, tetSphere, merged);
  addFlatRegionEdges(flat, samples, tetSphere, mesh, 1e-9 * diagonal, mesh.edges);
  mesh.triangles = voronoiTriangles(dt, tetSphere, merged);
  return mesh;
}
} // namespace dmat
