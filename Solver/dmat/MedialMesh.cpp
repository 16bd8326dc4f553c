#include "dmat/MedialMesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>
#include <sstream>
#include <stdexcept>

namespace dmat
{
namespace
{
[[noreturn]] void fail(const std::string& message)
{
  throw std::invalid_argument("invalid medial mesh: " + message);
}

template <std::size_t K>
void checkSimplices(const std::vector<std::array<int, K>>& simplices, int sphereCount,
  const char* kind)
{
  // Each simplex's sorted spheres with its index; sorted together, equal
  // neighbours are duplicates (reported at the first index that repeats).
  std::vector<std::pair<std::array<int, K>, std::size_t>> keys;
  keys.reserve(simplices.size());
  for (std::size_t s = 0; s < simplices.size(); ++s)
  {
    std::array<int, K> sorted = simplices[s];
    for (int index : sorted)
    {
      if (index < 0 || index >= sphereCount)
      {
        std::ostringstream msg;
        msg << kind << ' ' << s << " refers to sphere " << index << " (the mesh has "
            << sphereCount << " spheres)";
        fail(msg.str());
      }
    }
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    {
      std::ostringstream msg;
      msg << kind << ' ' << s << " repeats a sphere";
      fail(msg.str());
    }
    keys.emplace_back(sorted, s);
  }
  std::sort(keys.begin(), keys.end());
  std::size_t repeated = simplices.size();
  for (std::size_t k = 1; k < keys.size(); ++k)
  {
    if (keys[k].first == keys[k - 1].first)
    {
      repeated = std::min(repeated, keys[k].second); // keys[k - 1] is the earlier one
    }
  }
  if (repeated < simplices.size())
  {
    std::ostringstream msg;
    msg << kind << ' ' << repeated << " is listed twice";
    fail(msg.str());
  }
}

Edge sortedEdge(int a, int b) { return a < b ? Edge{a, b} : Edge{b, a}; }
} // namespace

std::uint64_t edgeKey(int a, int b)
{
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
    static_cast<std::uint32_t>(std::max(a, b));
}

void validateMedialMesh(const MedialMesh& mesh)
{
  const int n = mesh.sphereCount();
  if (n == 0)
  {
    fail("it has no spheres");
  }
  if (mesh.radii.size() != mesh.centers.size())
  {
    std::ostringstream msg;
    msg << mesh.centers.size() << " centres but " << mesh.radii.size() << " radii";
    fail(msg.str());
  }
  for (int l = 0; l < n; ++l)
  {
    if (!mesh.centers[l].allFinite() || !std::isfinite(mesh.radii[l]))
    {
      fail("sphere " + std::to_string(l) + " has a non-finite centre or radius");
    }
    if (!(mesh.radii[l] > 0.0))
    {
      std::ostringstream msg;
      msg << "sphere " << l << " has non-positive radius " << mesh.radii[l];
      fail(msg.str());
    }
  }
  checkSimplices(mesh.edges, n, "edge");
  checkSimplices(mesh.triangles, n, "triangle");
}

std::vector<Edge> allEdges(const MedialMesh& mesh)
{
  std::vector<Edge> edges;
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(mesh.edges.size() + 3 * mesh.triangles.size());
  auto add = [&](int a, int b) {
    if (seen.insert(edgeKey(a, b)).second)
    {
      edges.push_back(sortedEdge(a, b));
    }
  };
  for (const Edge& e : mesh.edges)
  {
    add(e[0], e[1]);
  }
  for (const Triangle& t : mesh.triangles)
  {
    add(t[0], t[1]);
    add(t[1], t[2]);
    add(t[0], t[2]);
  }
  return edges;
}

std::vector<Primitive> medialPrimitives(const MedialMesh& mesh)
{
  std::vector<Primitive> primitives;
  std::unordered_set<std::uint64_t> slabEdges;
  slabEdges.reserve(3 * mesh.triangles.size());
  std::vector<char> used(mesh.centers.size(), 0);
  for (const Triangle& t : mesh.triangles)
  {
    primitives.push_back(Primitive{3, {t[0], t[1], t[2]}});
    slabEdges.insert(edgeKey(t[0], t[1]));
    slabEdges.insert(edgeKey(t[1], t[2]));
    slabEdges.insert(edgeKey(t[0], t[2]));
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  for (const Edge& e : mesh.edges)
  {
    used[e[0]] = used[e[1]] = 1;
    if (slabEdges.count(edgeKey(e[0], e[1])) == 0)
    {
      primitives.push_back(Primitive{2, {e[0], e[1], -1}});
    }
  }
  for (int l = 0; l < mesh.sphereCount(); ++l)
  {
    if (!used[l])
    {
      primitives.push_back(Primitive{1, {l, -1, -1}});
    }
  }
  return primitives;
}
} // namespace dmat
