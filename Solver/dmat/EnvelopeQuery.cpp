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
inline double boxDistance(const Vec3& v, const Vec3& lo, const Vec3& hi)
{
  const Vec3 below = (lo - v).cwiseMax(0.0);
  const Vec3 above = (v - hi).cwiseMax(0.0);
  return (below + above).norm();
}

/// Euclidean distance from v to the segment [a, b].
double segmentDistance(const Vec3& v, const Vec3& a, const Vec3& b)
{
  const Vec3 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((v - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (v - (a + t * ab)).norm();
}

/// Does (value, index) beat the current best? Smaller value, then smaller index.
bool improves(double value, int index, double bestValue, int bestIndex)
{
  return value < bestValue || (value == bestValue && index < bestIndex);
}

// Function objects (not pointers), so that the search inlines them.
struct SignedValue
{
  double operator()(double signedDistance) const { return signedDistance; }
};
struct AbsoluteValue
{
  double operator()(double signedDistance) const { return std::abs(signedDistance); }
};
constexpr SignedValue signedValue;
constexpr AbsoluteValue absoluteValue;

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
  primAxis_.resize(count);
  shapes_.reserve(count);
  std::vector<Vec3> boxCentres(count);
  double extent = 0.0;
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
      const double r = radii.at(p.spheres[k]);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
      maxRadius = std::max(maxRadius, r);
      extent = std::max(extent, c.cwiseAbs().maxCoeff() + r);
    }
    primLo_[j] = lo;
    primHi_[j] = hi;
    // A cone's centres lie on a segment, a slab's in a plane: the distance
    // to it bounds the distance to the centres' hull from below more
    // tightly than their box does.
    if (p.size == 2)
    {
      primAxis_[j] = {centers[p.spheres[0]], centers[p.spheres[1]]};
    }
    else if (p.size == 3)
    {
      const Vec3& c0 = centers[p.spheres[0]];
      const Vec3 normal = (centers[p.spheres[1]] - c0).cross(centers[p.spheres[2]] - c0);
      const double length = normal.norm();
      if (length > 0.0 && std::isfinite(length))
      {
        primAxis_[j] = {c0, normal / length};
      }
    }
    shapes_.push_back(primitiveShape(p, centers, radii)); // indices checked just above
    primMaxRadius_[j] = maxRadius;
    boxCentres[j] = 0.5 * (lo + hi);
  }
  // Rounding of the bounds' own arithmetic (far below any distance that
  // matters) is taken off them, so that they stay below the exact values.
  boundSlack_ = 1e-12 * std::max(extent, std::numeric_limits<double>::min());
  order_.resize(count);
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * count / kLeafSize + 2);
  if (count > 0)
  {
    build(0, count, boxCentres, centers, radii);
  }
}

int EnvelopeQuery::build(int begin, int end, const std::vector<Vec3>& boxCentres,
  const std::vector<Vec3>& centers, const std::vector<double>& radii)
{
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  node.envelopeLo = node.lo;
  node.envelopeHi = node.hi;
  Vec3 centreLo = node.lo;
  Vec3 centreHi = node.hi;
  for (int i = begin; i < end; ++i)
  {
    const int j = order_[i];
    node.lo = node.lo.cwiseMin(primLo_[j]);
    node.hi = node.hi.cwiseMax(primHi_[j]);
    node.maxRadius = std::max(node.maxRadius, primMaxRadius_[j]);
    const Primitive& p = primitives_[j];
    for (int k = 0; k < p.size; ++k)
    {
      const Vec3& c = centers[p.spheres[k]];
      const double r = radii[p.spheres[k]];
      node.envelopeLo = node.envelopeLo.cwiseMin(c - Vec3::Constant(r));
      node.envelopeHi = node.envelopeHi.cwiseMax(c + Vec3::Constant(r));
    }
    centreLo = centreLo.cwiseMin(boxCentres[j]);
    centreHi = centreHi.cwiseMax(boxCentres[j]);
  }
  // A ball around every sphere below: tighter than the box for a compact
  // cluster, where v can be inside the box and far from every sphere.
  node.ballCentre = 0.5 * node.envelopeLo + 0.5 * node.envelopeHi;
  node.ballRadius = 0.0;
  for (int i = begin; i < end; ++i)
  {
    const Primitive& p = primitives_[order_[i]];
    for (int k = 0; k < p.size; ++k)
    {
      node.ballRadius = std::max(node.ballRadius,
        (centers[p.spheres[k]] - node.ballCentre).norm() + radii[p.spheres[k]]);
    }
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
  node.first = build(begin, middle, boxCentres, centers, radii);
  node.right = build(middle, end, boxCentres, centers, radii);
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
  // Lower bounds of the value over primitives whose centres lie in a box
  // and whose radii are at most maxRadius: sd = min_t |v - c(t)| - r(t) >=
  // (distance to the box) - maxRadius, and |sd| >= max(0, that). When v is
  // outside the box of the primitives' spheres (centre +- radius) or the
  // node's ball around them, it is outside every primitive, and sd >= its
  // distance to them, which is tighter for small spheres next to a large one.
  const auto nodeBound = [&](const Node& node) {
    const double outside = std::max(boxDistance(v, node.envelopeLo, node.envelopeHi),
                             (v - node.ballCentre).norm() - node.ballRadius) - boundSlack_;
    if (outside > 0.0)
    {
      return outside;
    }
    const double d = boxDistance(v, node.lo, node.hi) - node.maxRadius;
    return signedBound ? d : std::max(d, 0.0);
  };
  // A primitive's centres are on its segment (cone) or in its plane (slab).
  const auto primitiveBound = [&](int j) {
    const int size = primitives_[j].size;
    double d;
    if (size == 2)
    {
      d = segmentDistance(v, primAxis_[j].first, primAxis_[j].second) - boundSlack_;
    }
    else
    {
      d = boxDistance(v, primLo_[j], primHi_[j]);
      if (size == 3 && primAxis_[j].second != Vec3::Zero())
      {
        d = std::max(d, std::abs((v - primAxis_[j].first).dot(primAxis_[j].second)) - boundSlack_);
      }
    }
    d -= primMaxRadius_[j];
    return signedBound ? d : std::max(d, 0.0);
  };
  struct Entry
  {
    int node;
    double bound;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = Entry{0, nodeBound(nodes_[0])};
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
        if (j == best.primitive || primitiveBound(j) > bestValue)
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
    Entry a{node.first, nodeBound(left)};
    Entry b{node.right, nodeBound(right)};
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
