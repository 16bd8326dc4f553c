#pragma once
// Distance from points to a triangle surface, through a bounding-box
// hierarchy over the triangles: what measures how far the envelope of a
// medial mesh lies from the surface (the envelope-to-surface direction of the
// reconstruction error; METHOD.md "Reference medial mesh").
#include "dmat/Types.h"

#include <vector>

namespace dmat
{
/// The closest point of triangle abc to p (Ericson, Real-Time Collision
/// Detection, 5.1.5; degenerate triangles give a point on their edges).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class SurfaceDistance
{
public:
  /// Copies the surface. Throws std::invalid_argument for a surface without
  /// triangles or with an index out of range.
  explicit SurfaceDistance(const TriangleSurface& surface);

  /// The unsigned distance from p to the nearest triangle (equal to brute
  /// force up to rounding).
  double distance(const Vec3& p) const;

  /// All points, in parallel; independent of the thread count.
  std::vector<double> distances(const std::vector<Vec3>& points) const;

private:
  struct Node
  {
    Vec3 lo, hi;
    int first = 0; ///< leaf: first index into order_; inner: left child
    int count = 0; ///< leaf: number of triangles; inner: 0
    int right = -1;
  };
  int build(int begin, int end, const std::vector<Vec3>& centroids);

  std::vector<Vec3> vertices_;
  std::vector<Triangle> triangles_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

/// Brute force over every triangle (tests, and the definition).
double surfaceDistanceBruteForce(const Vec3& p, const TriangleSurface& surface);
} // namespace dmat
