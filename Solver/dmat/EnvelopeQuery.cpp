#include "dmat/EnvelopeQuery.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dmat
{
namespace
{
constexpr int kLeafSize = 4;

/// Euclidean distance from v to the box [lo, hi] (0 inside).
double boxDistance(const Vec3& v, const Vec3& lo, const Vec3& hi)
{
  const Vec3 below = (lo - v).cwiseMax(0.0);
  const Vec3 above = (v - hi).cwiseMax(0.0);
  return (below + above).norm();
}

/// Does (value, index) beat the current best? Smaller value, then smaller index.
bool improves(double value, int index, double bestValue, int bestIndex)
{
  return value < bestValue || (value == bestValue && index < bestIndex);
}

double signedValue(double signedDistance) { return signedDistance; }
double absoluteValue(double signedDistance) { return std::abs(signedDistance); }

template <class Value>
PrimitiveHit bruteForce(const Vec3& v, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Primitive>& primitives, Value value)
{
  PrimitiveHit best;
  double bestValue = std::numeric_limits<double>::infinity();
  for (int j = 0; j < static_cast<int>(primitives.size()); ++j)
  {
    const double x = value(primitiveFootprint(v, primitives[j], centers, radii).signedDistance);
    if (improves(x, j, bestValue, best.primitive))
    {
      bestValue = x;
      best.primitive = j;
    }
  }
  if (best.primitive >= 0)
  {
    best.footprint = primitiveFootprint(v, primitives[best.primitive], centers, radii);
  }
  return best;
}
} // namespace

EnvelopeQuery::EnvelopeQuery(const std::vector<Vec3>& centers, const std::vector<double>& radii,
  std::vector<Primitive> primitives)
  : primitives_(std::move(primitives))
{
  const int count = static_cast<int>(primitives_.size());
  primLo_.resize(count);
  primHi_.resize(count);
  primMaxRadius_.resize(count);
  std::vector<Vec3> boxCentres(count);
  for (int j = 0; j < count; ++j)
  {
    // Every interpolated sphere (c(t), r(t)) of the primitive has its centre
    // in the box of the primitive's centres and r(t) <= the largest radius.
    const Primitive& p = primitives_[j];
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    double maxRadius = 0.0;
    for (int k = 0; k < p.size; ++k)
    {
      const Vec3& c = centers.at(p.spheres[k]);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
      maxRadius = std::max(maxRadius, radii.at(p.spheres[k]));
    }
    primLo_[j] = lo;
    primHi_[j] = hi;
    shapes_.push_back(primitiveShape(p, centers, radii)); // indices checked just above
    primMaxRadius_[j] = maxRadius;
    boxCentres[j] = 0.5 * (lo + hi);
  }
  order_.resize(count);
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * count / kLeafSize + 2);
  if (count > 0)
  {
    build(0, count, boxCentres);
  }
}

int EnvelopeQuery::build(int begin, int end, const std::vector<Vec3>& boxCentres)
{
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  Vec3 centreLo = node.lo;
  Vec3 centreHi = node.hi;
  for (int i = begin; i < end; ++i)
  {
    const int j = order_[i];
    node.lo = node.lo.cwiseMin(primLo_[j]);
    node.hi = node.hi.cwiseMax(primHi_[j]);
    node.maxRadius = std::max(node.maxRadius, primMaxRadius_[j]);
    centreLo = centreLo.cwiseMin(boxCentres[j]);
    centreHi = centreHi.cwiseMax(boxCentres[j]);
  }
  if (end - begin <= kLeafSize)
  {
    node.first = begin;
    node.count = end - begin;
    nodes_[index] = node;
    return index;
  }
  // Median split along the longest axis of the box centres; ties by index
  // keep the tree (and so the search order) deterministic.
  int axis = 0;
  (centreHi - centreLo).maxCoeff(&axis);
  const int middle = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
    [&](int a, int b) {
      return boxCentres[a][axis] < boxCentres[b][axis] ||
        (boxCentres[a][axis] == boxCentres[b][axis] && a < b);
    });
  node.first = build(begin, middle, boxCentres);
  node.right = build(middle, end, boxCentres);
  node.count = 0;
  nodes_[index] = node;
  return index;
}

template <class Value>
PrimitiveHit EnvelopeQuery::search(const Vec3& v, int hint, Value value, bool signedBound) const
{
  PrimitiveHit best;
  double bestValue = std::numeric_limits<double>::infinity();
  if (nodes_.empty())
  {
    return best;
  }
  // Only signed distances are compared; the winner's footprint is made at
  // the end (primitiveSignedDistance is its signedDistance, bit for bit).
  if (hint >= 0 && hint < static_cast<int>(primitives_.size()))
  {
    best.primitive = hint;
    bestValue = value(primitiveSignedDistance(v, shapes_[hint]));
  }
  // Lower bound of the value over the primitives of a box of centres whose
  // radii are at most maxRadius: sd = min_t |v - c(t)| - r(t) >= (distance
  // to the box) - maxRadius, and |sd| >= max(0, that). (It is tighter than
  // the distance to the box grown by the radii, whose corners reach beyond
  // every sphere.)
  const auto lowerBound = [&](const Vec3& lo, const Vec3& hi, double maxRadius) {
    const double d = boxDistance(v, lo, hi) - maxRadius;
    return signedBound ? d : std::max(d, 0.0);
  };
  struct Entry
  {
    int node;
    double bound;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = Entry{0, lowerBound(nodes_[0].lo, nodes_[0].hi, nodes_[0].maxRadius)};
  while (top > 0)
  {
    const Entry entry = stack[--top];
    // Equal bounds are not pruned: an equal value with a smaller index wins.
    if (entry.bound > bestValue)
    {
      continue;
    }
    const Node& node = nodes_[entry.node];
    if (node.count > 0)
    {
      for (int i = node.first; i < node.first + node.count; ++i)
      {
        const int j = order_[i];
        if (j == best.primitive ||
          lowerBound(primLo_[j], primHi_[j], primMaxRadius_[j]) > bestValue)
        {
          continue;
        }
        const double x = value(primitiveSignedDistance(v, shapes_[j]));
        if (improves(x, j, bestValue, best.primitive))
        {
          bestValue = x;
          best.primitive = j;
        }
      }
      continue;
    }
    const Node& left = nodes_[node.first];
    const Node& right = nodes_[node.right];
    Entry a{node.first, lowerBound(left.lo, left.hi, left.maxRadius)};
    Entry b{node.right, lowerBound(right.lo, right.hi, right.maxRadius)};
    if (a.bound < b.bound)
    {
      std::swap(a, b);
    }
    // Push the farther child first so the nearer one is searched first.
    stack[top++] = a;
    stack[top++] = b;
  }
  if (best.primitive >= 0)
  {
    best.footprint = primitiveFootprint(v, shapes_[best.primitive]);
  }
  return best;
}

PrimitiveHit EnvelopeQuery::minSignedDistance(const Vec3& v, int hint) const
{
  return search(v, hint, signedValue, true);
}

PrimitiveHit EnvelopeQuery::minSquaredDistance(const Vec3& v, int hint) const
{
  return search(v, hint, absoluteValue, false);
}

PrimitiveHit bruteForceMinSignedDistance(const Vec3& v, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Primitive>& primitives)
{
  return bruteForce(v, centers, radii, primitives, signedValue);
}

PrimitiveHit bruteForceMinSquaredDistance(const Vec3& v, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Primitive>& primitives)
{
  return bruteForce(v, centers, radii, primitives, absoluteValue);
}
} // namespace dmat
