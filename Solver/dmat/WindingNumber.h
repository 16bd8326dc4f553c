#pragma once
// Generalized winding numbers of triangle surfaces (Jacobson et al. 2013): the
// signed solid angle the surface subtends at p, over 4 pi. It is 1 inside and 0
// outside a closed outward-oriented surface, counts overlapping pieces of a
// self-intersecting one (2 where two closed parts overlap), and varies smoothly
// across holes, so "winding >= 0.5" is an inside test for real meshes that are
// neither watertight nor free of self-intersections.
//
// WindingNumber evaluates it fast with the hierarchy of Barill et al. 2018
// ("Fast Winding Numbers for Soups and Clouds"): a BVH over the triangles whose
// nodes carry the multipole (Taylor) expansion of their triangles' far field
// about the area-weighted centroid; exact solid angles near the query. The
// paper's 2nd order leaves errors up to ~1e-2 at beta = 2 on the horse-gallop
// frames, so the expansion here goes to degree 6 (5th order): worst error
// ~3e-4 there against brute force, near the surface included.
#include "dmat/Types.h"

#include <vector>

namespace dmat
{
/// Signed solid angle of triangle (a, b, c) seen from p (Van Oosterom &
/// Strackee 1983), in (-2 pi, 2 pi]: positive when p is on the side opposite to
/// the normal (b - a) x (c - a), i.e. behind the triangle. 0 for degenerate
/// (zero-area) triangles and when p is a vertex; never NaN for finite input.
double triangleSolidAngle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// The definition: sum of the triangles' solid angles at p over 4 pi. Throws
/// std::invalid_argument for an empty surface or an index out of range.
double windingNumberBruteForce(const TriangleSurface& s, const Vec3& p);

class WindingNumber
{
public:
  /// Copies what it needs of the surface. A node's expansion replaces its
  /// triangles when the query is farther than beta * (node radius) from the
  /// node's centre (the radius: its farthest vertex); beta >= 1 (the
  /// expansion diverges inside the node's ball), larger is more accurate and
  /// slower, infinity is brute force (to rounding).
  /// Throws std::invalid_argument for an empty surface, an index out of
  /// range, a non-finite vertex or beta < 1.
  explicit WindingNumber(const TriangleSurface& s, double beta = 2.0);

  double operator()(const Vec3& p) const;

  /// All points, in parallel (OpenMP); every value is computed the same way as
  /// operator(), so results do not depend on the number of threads.
  std::vector<double> evaluate(const std::vector<Vec3>& points) const;

private:
  struct Node
  {
    Vec3 centre = Vec3::Zero(); ///< area-weighted centroid of the triangles
    double radius = 0.0;        ///< farthest vertex from the centre
    int first = 0; ///< leaf: first index into the reordered triangles; inner: left child
    int count = 0; ///< leaf: number of triangles; inner: 0
    int right = -1;
  };
  struct Corners
  {
    Vec3 a, b, c;
    Vec3 n; ///< (b - a) x (c - a)
  };
  struct Moments;

  int build(int begin, int end, int depth, std::vector<int>& order,
    const std::vector<Vec3>& centroids, const TriangleSurface& s, Moments& moments);
  /// The node's expansion at p, given r = centre - p and |r|^2.
  double farField(int node, const Vec3& r, double squaredDistance) const;

  double beta_;
  /// [m - 1]: (distance / radius)^2 from which degree m is accurate enough.
  std::vector<double> degreeThresholds_;
  /// The non-degenerate triangles in tree order: each leaf's are contiguous.
  std::vector<Corners> triangles_;
  std::vector<Node> nodes_;
  /// Per node, the far-field expansion as harmonic polynomials (see the .cpp).
  using Coefficient = float;
  std::vector<Coefficient> coefficients_;
};

/// winding >= 0.5, per point (1 = inside).
std::vector<char> insideMask(const WindingNumber& winding, const std::vector<Vec3>& points);
std::vector<char> insideMask(const TriangleSurface& s, const std::vector<Vec3>& points);
} // namespace dmat
