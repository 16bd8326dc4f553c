#pragma once
// Nearest-primitive queries over all primitives of a medial mesh, accelerated
// by a bounding-volume hierarchy. Results equal brute force exactly (same
// footprint values, ties broken by the smaller primitive index).
#include "dmat/Footprint.h"
#include "dmat/MedialMesh.h"

#include <utility>
#include <vector>

namespace dmat
{
/// The primitive a query selected and v's footprint on it.
struct PrimitiveHit
{
  int primitive = -1;
  Footprint footprint;
};

class EnvelopeQuery
{
public:
  /// Prepares every primitive (`primitives` index into the spheres).
  EnvelopeQuery(const std::vector<Vec3>& centers, const std::vector<double>& radii,
    std::vector<Primitive> primitives);

  /// The primitive with the smallest signed distance from v: the one defining
  /// the envelope near v; its signed distance is v's signed distance to the
  /// envelope (METHOD.md "Reconstruction error"). `hint` (a primitive likely to
  /// be near, or -1) only speeds the search up.
  PrimitiveHit minSignedDistance(const Vec3& v, int hint = -1) const;

  /// The primitive with the smallest E_d = signedDistance^2 (the appendix's
  /// correspondence rule).
  PrimitiveHit minSquaredDistance(const Vec3& v, int hint = -1) const;

  const std::vector<Primitive>& primitives() const { return primitives_; }

private:
  struct Node
  {
    Vec3 lo, hi; ///< the box of the centres of the primitives below
    double maxRadius = 0.0;
    Vec3 envelopeLo, envelopeHi; ///< the box of their spheres (centre +- radius)
    Vec3 ballCentre;             ///< a ball containing their spheres
    double ballRadius = 0.0;
    int first = 0; ///< leaf: first index into order_; inner: left child
    int count = 0; ///< leaf: number of primitives; inner: 0
    int right = -1;
  };

  int build(int begin, int end, const std::vector<Vec3>& boxCentres,
    const std::vector<Vec3>& centers, const std::vector<double>& radii);
  template <class Value>
  PrimitiveHit search(const Vec3& v, int hint, Value value, bool signedBound) const;

  std::vector<Primitive> primitives_;
  std::vector<PrimitiveShape> shapes_; ///< per primitive
  std::vector<Vec3> primLo_, primHi_;
  std::vector<double> primMaxRadius_;
  /// A cone's two centres; a slab's first centre and unit normal (zero when
  /// its centres are collinear).
  std::vector<std::pair<Vec3, Vec3>> primAxis_;
  double boundSlack_ = 0.0;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

/// Brute force over every primitive (tests, and the definition).
PrimitiveHit bruteForceMinSignedDistance(const Vec3& v, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Primitive>& primitives);
PrimitiveHit bruteForceMinSquaredDistance(const Vec3& v, const std::vector<Vec3>& centers,
  const std::vector<double>& radii, const std::vector<Primitive>& primitives);
} // namespace dmat
