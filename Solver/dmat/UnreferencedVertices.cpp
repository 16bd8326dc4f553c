#include "dmat/UnreferencedVertices.h"

namespace dmat
{
std::vector<int> referencedVertices(const std::vector<Triangle>& triangles, std::size_t vertexCount)
{
  std::vector<char> used(vertexCount, 0);
  for (const Triangle& t : triangles)
  {
    for (int i : t)
    {
      used[static_cast<std::size_t>(i)] = 1;
    }
  }
  std::vector<int> indices;
  indices.reserve(vertexCount);
  for (std::size_t v = 0; v < vertexCount; ++v)
  {
    if (used[v])
    {
      indices.push_back(static_cast<int>(v));
    }
  }
  return indices;
}

std::vector<Vec3> selectedPoints(const std::vector<Vec3>& points, const std::vector<int>& indices)
{
  std::vector<Vec3> selected;
  selected.reserve(indices.size());
  for (int i : indices)
  {
    selected.push_back(points[static_cast<std::size_t>(i)]);
  }
  return selected;
}

TriangleSurface withoutUnreferencedVertices(const TriangleSurface& surface)
{
  const std::vector<int> kept = referencedVertices(surface.triangles, surface.vertices.size());
  if (kept.size() == surface.vertices.size())
  {
    return surface;
  }
  std::vector<int> renumbered(surface.vertices.size(), -1);
  for (std::size_t n = 0; n < kept.size(); ++n)
  {
    renumbered[static_cast<std::size_t>(kept[n])] = static_cast<int>(n);
  }
  TriangleSurface compact;
  compact.vertices = selectedPoints(surface.vertices, kept);
  compact.triangles.reserve(surface.triangles.size());
  for (const Triangle& t : surface.triangles)
  {
    compact.triangles.push_back({renumbered[t[0]], renumbered[t[1]], renumbered[t[2]]});
  }
  return compact;
}
} // namespace dmat
