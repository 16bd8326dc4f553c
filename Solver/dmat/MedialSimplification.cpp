#include "dmat/MedialSimplification.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <set>

namespace dmat
{
void SphereQuadric::addTangentPlane(const Vec3& point, const Vec3& normal, double weight)
{
  const Vec4 n(normal.x(), normal.y(), normal.z(), 1.0);
  const double d = normal.dot(point);
  A += weight * n * n.transpose();
  b += weight * d * n;
  c += weight * d * d;
}

SphereQuadric& SphereQuadric::operator+=(const SphereQuadric& other)
{
  A += other.A;
  b += other.b;
  c += other.c;
  return *this;
}

namespace
{
Triangle sortedTriangle(Triangle t)
{
  std::sort(t.begin(), t.end());
  return t;
}

Vec3 centerOf(const Vec4& s) { return s.head<3>(); }

/// The stability ratio of Q-MAT: (L - |r_u - r_v|) / L in [0, 1].
double stabilityRatio(const Vec4& u, const Vec4& v)
{
  const double length = (centerOf(u) - centerOf(v)).norm();
  if (!(length > 0.0))
  {
    return 0.0;
  }
  return std::max(0.0, length - std::abs(u[3] - v[3])) / length;
}

/// The simplicial complex being collapsed.
class Complex
{
public:
  Complex(const MedialMesh& mesh, std::vector<SphereQuadric> quadrics)
    : quadric(std::move(quadrics))
  {
    const int n = mesh.sphereCount();
    sphere.resize(n);
    for (int l = 0; l < n; ++l)
    {
      sphere[l] << mesh.centers[l], mesh.radii[l];
    }
    alive.assign(n, 1);
    version.assign(n, 0);
    neighbors.assign(n, {});
    trianglesOf.assign(n, {});
    // The edges and the triangles' sides (link keeps each list sorted and
    // free of repeats).
    for (const Edge& e : mesh.edges)
    {
      link(e[0], e[1]);
    }
    for (const Triangle& t : mesh.triangles)
    {
      const int id = static_cast<int>(triangles.size());
      triangles.push_back(t);
      triangleAlive.push_back(1);
      for (int k = 0; k < 3; ++k)
      {
        trianglesOf[t[k]].push_back(id);
        link(t[k], t[(k + 1) % 3]);
      }
    }
    aliveCount = n;
  }

  std::vector<Vec4> sphere;
  std::vector<SphereQuadric> quadric;
  std::vector<char> alive;
  std::vector<int> version;
  std::vector<std::vector<int>> neighbors; ///< sorted
  std::vector<std::vector<int>> trianglesOf;
  std::vector<Triangle> triangles;
  std::vector<char> triangleAlive;
  int aliveCount = 0;

  /// Third vertices of the live triangles on edge (u, v), sorted.
  std::vector<int> edgeApexes(int u, int v) const
  {
    std::vector<int> apexes;
    for (int id : trianglesOf[u])
    {
      const Triangle& t = triangles[id];
      if (triangleAlive[id] && std::find(t.begin(), t.end(), v) != t.end())
      {
        for (int x : t)
        {
          if (x != u && x != v)
          {
            apexes.push_back(x);
          }
        }
      }
    }
    std::sort(apexes.begin(), apexes.end());
    return apexes;
  }

  /// The link condition: the common neighbours of u and v are exactly the
  /// apexes of the triangles on (u, v), so the collapse changes no topology.
  bool satisfiesLink(int u, int v) const
  {
    std::vector<int> common;
    std::set_intersection(neighbors[u].begin(), neighbors[u].end(), neighbors[v].begin(),
      neighbors[v].end(), std::back_inserter(common));
    return common == edgeApexes(u, v);
  }

  /// No triangle around u or v (other than those on (u, v)) turns over when
  /// its corner moves to `target`.
  bool keepsOrientation(int u, int v, const Vec3& target) const
  {
    for (int end : {u, v})
    {
      const int other = end == u ? v : u;
      for (int id : trianglesOf[end])
      {
        const Triangle& t = triangles[id];
        if (!triangleAlive[id] || std::find(t.begin(), t.end(), other) != t.end())
        {
          continue;
        }
        Vec3 before[3], after[3];
        for (int k = 0; k < 3; ++k)
        {
          before[k] = centerOf(sphere[t[k]]);
          after[k] = t[k] == end ? target : before[k];
        }
        const Vec3 n0 = (before[1] - before[0]).cross(before[2] - before[0]);
        const Vec3 n1 = (after[1] - after[0]).cross(after[2] - after[0]);
        if (n0.dot(n1) < 0.0)
        {
          return false;
        }
      }
    }
    return true;
  }

  /// A live triangle of u's with the same spheres as t (which has u)?
  bool hasTriangle(int u, const Triangle& t) const
  {
    const Triangle key = sortedTriangle(t);
    for (int id : trianglesOf[u])
    {
      if (triangleAlive[id] && sortedTriangle(triangles[id]) == key)
      {
        return true;
      }
    }
    return false;
  }

  /// Merges v into u, which becomes `target`.
  void collapse(int u, int v, const Vec4& target)
  {
    for (int id : trianglesOf[v])
    {
      if (!triangleAlive[id])
      {
        continue;
      }
      Triangle& t = triangles[id];
      if (std::find(t.begin(), t.end(), u) != t.end())
      {
        triangleAlive[id] = 0; // degenerate: it was on the edge
        continue;
      }
      std::replace(t.begin(), t.end(), v, u);
      if (hasTriangle(u, t))
      {
        triangleAlive[id] = 0; // a duplicate of a triangle u already has
        continue;
      }
      trianglesOf[u].push_back(id);
    }
    trianglesOf[v].clear();
    auto& nu = trianglesOf[u];
    nu.erase(std::remove_if(nu.begin(), nu.end(), [&](int id) { return !triangleAlive[id]; }),
      nu.end());
    std::sort(nu.begin(), nu.end());
    nu.erase(std::unique(nu.begin(), nu.end()), nu.end());

    for (int x : neighbors[v])
    {
      unlinkOne(x, v);
      if (x != u)
      {
        link(u, x);
      }
    }
    neighbors[v].clear();
    sphere[u] = target;
    quadric[u] += quadric[v];
    alive[v] = 0;
    ++version[u];
    ++version[v];
    --aliveCount;
  }

  /// Throws std::logic_error if the complex is inconsistent.
  void validate() const
  {
    for (int l = 0; l < static_cast<int>(sphere.size()); ++l)
    {
      if (!alive[l])
      {
        if (!neighbors[l].empty())
        {
          throw std::logic_error("a dead sphere has neighbours");
        }
        continue;
      }
      if (!sphere[l].allFinite() || !(sphere[l][3] > 0.0))
      {
        throw std::logic_error("sphere " + std::to_string(l) + " is invalid");
      }
      for (int x : neighbors[l])
      {
        if (x == l || !alive[x] ||
          !std::binary_search(neighbors[x].begin(), neighbors[x].end(), l))
        {
          throw std::logic_error("edge lists are inconsistent at sphere " + std::to_string(l));
        }
      }
    }
    std::set<Triangle> seen;
    for (int id = 0; id < static_cast<int>(triangles.size()); ++id)
    {
      if (!triangleAlive[id])
      {
        continue;
      }
      const Triangle& t = triangles[id];
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      {
        throw std::logic_error("degenerate triangle");
      }
      if (!seen.insert(sortedTriangle(t)).second)
      {
        throw std::logic_error("duplicate triangle");
      }
      for (int k = 0; k < 3; ++k)
      {
        const int a = t[k], b = t[(k + 1) % 3];
        if (!alive[a] || !std::binary_search(neighbors[a].begin(), neighbors[a].end(), b))
        {
          throw std::logic_error("a triangle edge is missing from the edge lists");
        }
        if (std::find(trianglesOf[a].begin(), trianglesOf[a].end(), id) == trianglesOf[a].end())
        {
          throw std::logic_error("a triangle is missing from its sphere's list");
        }
      }
    }
  }

private:
  void link(int a, int b)
  {
    for (auto [x, y] : {std::pair<int, int>{a, b}, std::pair<int, int>{b, a}})
    {
      auto& n = neighbors[x];
      const auto it = std::lower_bound(n.begin(), n.end(), y);
      if (it == n.end() || *it != y)
      {
        n.insert(it, y);
      }
    }
  }

  void unlinkOne(int x, int y)
  {
    auto& n = neighbors[x];
    const auto it = std::lower_bound(n.begin(), n.end(), y);
    if (it != n.end() && *it == y)
    {
      n.erase(it);
    }
  }
};

/// The sphere an edge collapses to: the quadric's minimiser (regularised
/// towards the midpoint along directions the quadric does not constrain), or
/// the best of the two ends and the midpoint when that is not a valid sphere.
Vec4 collapseTarget(const SphereQuadric& q, const Vec4& u, const Vec4& v)
{
  const Vec4 mid = 0.5 * (u + v);
  const double scale = std::max(q.A.trace() / 4.0, 1e-300);
  const double epsilon = 1e-9 * scale;
  const Vec4 solution = (q.A + epsilon * Mat4::Identity()).ldlt().solve(q.b + epsilon * mid);
  const double reach = (centerOf(u) - centerOf(v)).norm() + u[3] + v[3];
  if (solution.allFinite() && solution[3] > 0.0 &&
    (centerOf(solution) - centerOf(mid)).norm() <= 2.0 * reach)
  {
    return solution;
  }
  Vec4 best = u;
  for (const Vec4& candidate : {v, mid})
  {
    if (q.error(candidate) < q.error(best))
    {
      best = candidate;
    }
  }
  return best;
}

struct Candidate
{
  double cost;
  int u, v;
  int versionU, versionV;
  bool operator<(const Candidate& o) const
  {
    return std::tie(cost, u, v) < std::tie(o.cost, o.u, o.v);
  }
};

/// Min-heap of candidates, 4-ary: half the depth of a binary heap, and a
/// node's children share cache lines. Most entries go stale before they
/// reach the top, so pops dominate. The order is that of (cost, u, v), which
/// no two live entries share, so the collapse sequence does not depend on
/// the heap's layout.
class CandidateHeap
{
public:
  bool empty() const { return items_.empty(); }
  const Candidate& top() const { return items_.front(); }
  void clear() { items_.clear(); }

  void push(const Candidate& c)
  {
    std::size_t i = items_.size();
    items_.push_back(c);
    while (i > 0)
    {
      const std::size_t parent = (i - 1) / 4;
      if (!(c < items_[parent]))
      {
        break;
      }
      items_[i] = items_[parent];
      i = parent;
    }
    items_[i] = c;
  }

  void pop()
  {
    const Candidate last = items_.back();
    items_.pop_back();
    const std::size_t n = items_.size();
    if (n == 0)
    {
      return;
    }
    std::size_t i = 0;
    for (;;)
    {
      const std::size_t first = 4 * i + 1;
      if (first >= n)
      {
        break;
      }
      std::size_t best = first;
      const std::size_t end = std::min(first + 4, n);
      for (std::size_t k = first + 1; k < end; ++k)
      {
        if (items_[k] < items_[best])
        {
          best = k;
        }
      }
      if (!(items_[best] < last))
      {
        break;
      }
      items_[i] = items_[best];
      i = best;
    }
    items_[i] = last;
  }

private:
  std::vector<Candidate> items_;
};
/// The live spheres of `complex` as a medial mesh (in index order).
MedialMesh compactedMesh(const Complex& complex)
{
  std::vector<int> index(complex.sphere.size(), -1);
  MedialMesh mesh;
  for (int l = 0; l < static_cast<int>(complex.sphere.size()); ++l)
  {
    if (complex.alive[l])
    {
      index[l] = mesh.sphereCount();
      mesh.centers.push_back(centerOf(complex.sphere[l]));
      mesh.radii.push_back(complex.sphere[l][3]);
    }
  }
  for (int u = 0; u < static_cast<int>(complex.sphere.size()); ++u)
  {
    for (int v : complex.neighbors[u])
    {
      if (u < v)
      {
        mesh.edges.push_back({index[u], index[v]});
      }
    }
  }
  for (int id = 0; id < static_cast<int>(complex.triangles.size()); ++id)
  {
    if (complex.triangleAlive[id])
    {
      const Triangle& t = complex.triangles[id];
      mesh.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
    }
  }
  validateMedialMesh(mesh);
  return mesh;
}
} // namespace

SimplificationResult simplifyMedialMesh(const MedialMesh& initial,
  std::vector<SphereQuadric> quadrics, const SimplificationParameters& parameters,
  const std::function<bool()>& cancelled)
{
  return std::move(simplifyMedialMeshTo(
    initial, std::move(quadrics), parameters, {parameters.targetSpheres}, cancelled)[0]);
}

std::vector<SimplificationResult> simplifyMedialMeshTo(const MedialMesh& initial,
  std::vector<SphereQuadric> quadrics, const SimplificationParameters& parameters,
  const std::vector<int>& targets, const std::function<bool()>& cancelled)
{
  validateMedialMesh(initial);
  if (quadrics.size() != initial.centers.size())
  {
    throw std::invalid_argument("simplifyMedialMesh: one quadric per sphere expected");
  }
  if (targets.empty())
  {
    throw std::invalid_argument("simplifyMedialMesh: at least one target sphere count expected");
  }
  for (int target : targets)
  {
    if (target < 1)
    {
      throw std::invalid_argument("simplifyMedialMesh: the target sphere count must be >= 1");
    }
  }
  Complex complex(initial, std::move(quadrics));
  // The collapses do not depend on the target, which only stops them: the
  // run to the smallest target passes through every larger one, and its
  // state there is what a run to that target ends with.
  const int smallest = *std::min_element(targets.begin(), targets.end());
  std::vector<SimplificationResult> results(targets.size());
  std::vector<char> taken(targets.size(), 0);
  SimplificationResult result;
  // The state is taken for every target it has reached (or, `stuck`, for
  // every target left: no edge is left to collapse).
  const auto takeReached = [&](bool stuck) {
    for (std::size_t t = 0; t < targets.size(); ++t)
    {
      if (!taken[t] && (stuck || complex.aliveCount <= targets[t]))
      {
        results[t].collapses = result.collapses;
        results[t].forcedCollapses = result.forcedCollapses;
        results[t].mesh = compactedMesh(complex);
        taken[t] = 1;
      }
    }
  };
  takeReached(false);

  CandidateHeap queue;
  const auto push = [&](int a, int b) {
    const int u = std::min(a, b), v = std::max(a, b);
    SphereQuadric q = complex.quadric[u];
    q += complex.quadric[v];
    const Vec4 target = collapseTarget(q, complex.sphere[u], complex.sphere[v]);
    const double ratio = stabilityRatio(complex.sphere[u], complex.sphere[v]);
    const double cost = (std::max(0.0, q.error(target)) + parameters.stabilityOffset) * ratio * ratio;
    queue.push(Candidate{cost, u, v, complex.version[u], complex.version[v]});
  };
  const auto fill = [&]() {
    queue.clear();
    for (int u = 0; u < static_cast<int>(complex.sphere.size()); ++u)
    {
      for (int v : complex.neighbors[u])
      {
        if (u < v)
        {
          push(u, v);
        }
      }
    }
  };

  fill();
  bool forced = false;
  while (complex.aliveCount > smallest)
  {
    if (queue.empty())
    {
      if (forced)
      {
        break; // no edge left at all
      }
      // Every remaining edge breaks the link condition: allow those now
      // (the complex stays valid; only its topology may change).
      forced = true;
      fill();
      if (queue.empty())
      {
        break;
      }
      continue;
    }
    const Candidate c = queue.top();
    queue.pop();
    if (!complex.alive[c.u] || !complex.alive[c.v] || complex.version[c.u] != c.versionU ||
      complex.version[c.v] != c.versionV)
    {
      continue; // stale
    }
    SphereQuadric q = complex.quadric[c.u];
    q += complex.quadric[c.v];
    const Vec4 target = collapseTarget(q, complex.sphere[c.u], complex.sphere[c.v]);
    const bool link = complex.satisfiesLink(c.u, c.v);
    if ((!link && !forced) || !complex.keepsOrientation(c.u, c.v, centerOf(target)))
    {
      continue; // re-queued when a neighbourhood changes
    }
    complex.collapse(c.u, c.v, target);
    ++result.collapses;
    result.forcedCollapses += link ? 0 : 1;
    if (parameters.validateEachStep)
    {
      complex.validate();
    }
    for (int x : complex.neighbors[c.u])
    {
      push(c.u, x);
    }
    takeReached(false);
    if (cancelled && result.collapses % 1000 == 0 && cancelled())
    {
      throw std::runtime_error("the simplification was cancelled");
    }
  }

  // Stuck above a target: the run to it would end here too.
  takeReached(true);
  return results;
}
} // namespace dmat
