#include "dmat/SurfaceDistance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dmat
{
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  // Voronoi regions of the vertices, then the edges, then the face.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && d1 - d3 > 0.0)
  {
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && d2 - d6 > 0.0)
  {
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 && (d4 - d3) + (d5 - d6) > 0.0)
  {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0))
  {
    // Degenerate (zero-area) triangle: the nearest of its edges.
    const auto onSegment = [&](const Vec3& s, const Vec3& e) {
      const Vec3 d = e - s;
      const double len2 = d.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((p - s).dot(d) / len2, 0.0, 1.0) : 0.0;
      return Vec3(s + t * d);
    };
    Vec3 best = onSegment(a, b);
    for (const Vec3& q : {onSegment(b, c), onSegment(c, a)})
    {
      if ((q - p).squaredNorm() < (best - p).squaredNorm())
      {
        best = q;
      }
    }
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + v * ab + w * ac;
}

SurfaceDistance::SurfaceDistance(const TriangleSurface& surface)
  : vertices_(surface.vertices)
  , triangles_(surface.triangles)
{
  if (triangles_.empty())
  {
    throw std::invalid_argument("SurfaceDistance: the surface has no triangles");
  }
  const int n = static_cast<int>(vertices_.size());
  std::vector<Vec3> centroids(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t)
  {
    for (int k : triangles_[t])
    {
      if (k < 0 || k >= n)
      {
        throw std::invalid_argument("SurfaceDistance: triangle " + std::to_string(t) +
          " has vertex index " + std::to_string(k) + " out of range");
      }
    }
    centroids[t] = (vertices_[triangles_[t][0]] + vertices_[triangles_[t][1]] +
                     vertices_[triangles_[t][2]]) / 3.0;
  }
  order_.resize(triangles_.size());
  for (std::size_t t = 0; t < order_.size(); ++t)
  {
    order_[t] = static_cast<int>(t);
  }
  nodes_.reserve(2 * triangles_.size());
  build(0, static_cast<int>(order_.size()), centroids);
}

int SurfaceDistance::build(int begin, int end, const std::vector<Vec3>& centroids)
{
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  Vec3 clo = lo, chi = hi;
  for (int k = begin; k < end; ++k)
  {
    for (int v : triangles_[order_[k]])
    {
      lo = lo.cwiseMin(vertices_[v]);
      hi = hi.cwiseMax(vertices_[v]);
    }
    clo = clo.cwiseMin(centroids[order_[k]]);
    chi = chi.cwiseMax(centroids[order_[k]]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (end - begin <= 8)
  {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
    [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  const int left = build(begin, mid, centroids);
  const int right = build(mid, end, centroids);
  nodes_[index].first = left;
  nodes_[index].right = right;
  return index;
}

double SurfaceDistance::distance(const Vec3& p) const
{
  const auto boxDistance2 = [&](const Node& node) {
    return (p - p.cwiseMax(node.lo).cwiseMin(node.hi)).squaredNorm();
  };
  double best = std::numeric_limits<double>::infinity();
  // Depth-first, nearer child first, pruned by the boxes.
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0)
  {
    const Node& node = nodes_[stack[--top]];
    if (boxDistance2(node) >= best)
    {
      continue;
    }
    if (node.count > 0)
    {
      for (int k = node.first; k < node.first + node.count; ++k)
      {
        const Triangle& t = triangles_[order_[k]];
        const Vec3 q = closestPointOnTriangle(p, vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]);
        best = std::min(best, (q - p).squaredNorm());
      }
      continue;
    }
    int near = node.first, far = node.right;
    if (boxDistance2(nodes_[far]) < boxDistance2(nodes_[near]))
    {
      std::swap(near, far);
    }
    stack[top++] = far;
    stack[top++] = near;
  }
  return std::sqrt(best);
}

std::vector<double> SurfaceDistance::distances(const std::vector<Vec3>& points) const
{
  std::vector<double> out(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i)
  {
    out[i] = distance(points[i]);
  }
  return out;
}

double surfaceDistanceBruteForce(const Vec3& p, const TriangleSurface& surface)
{
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : surface.triangles)
  {
    const Vec3 q = closestPointOnTriangle(
      p, surface.vertices[t[0]], surface.vertices[t[1]], surface.vertices[t[2]]);
    best = std::min(best, (q - p).squaredNorm());
  }
  return std::sqrt(best);
}
} // namespace dmat
