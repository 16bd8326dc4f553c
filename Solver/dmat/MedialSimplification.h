#pragma once
// Simplification of a medial mesh to a target sphere count by edge collapse,
// the Q-MAT kind (Li et al. 2015, METHOD.md "Reference medial mesh"): each
// sphere carries a spherical quadric (SQEM, Thiery et al. 2013) of the
// tangent planes it must keep touching; an edge (u, v) collapses to the sphere
// minimising the sum of its ends' quadrics, and edges are taken in the order
// of (quadric error + k) * stability^2, where the stability ratio
// (|c_u - c_v| - |r_u - r_v|) / |c_u - c_v| is near 0 for the unstable spikes
// (one sphere almost inside the other) that are removed first.
#include "dmat/MedialMesh.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace dmat
{
using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

/// E(s) = sum_k w_k (N_k . s - d_k)^2 over tangent planes, s = (c, r),
/// N = (n, 1), d = n . p for a plane through p with unit normal n pointing
/// away from the sphere: the sphere (c, r) touches the plane from inside
/// exactly when n . (p - c) = r.
struct SphereQuadric
{
  Mat4 A = Mat4::Zero(); ///< sum w N N^T
  Vec4 b = Vec4::Zero(); ///< sum w d N
  double c = 0.0;        ///< sum w d^2

  void addTangentPlane(const Vec3& point, const Vec3& normal, double weight = 1.0);
  double error(const Vec4& sphere) const { return sphere.dot(A * sphere) - 2.0 * b.dot(sphere) + c; }
  SphereQuadric& operator+=(const SphereQuadric& other);
};

struct SimplificationParameters
{
  int targetSpheres = 200;
  /// k of the collapse cost (quadric error + k) * stability^2, in squared
  /// model units: it lets the stability ratio order edges of equal error.
  double stabilityOffset = 1e-5;
  /// Check the whole complex after every collapse (tests; slow).
  bool validateEachStep = false;
};

struct SimplificationResult
{
  MedialMesh mesh;
  int collapses = 0;
  /// Collapses that had to break the link condition because no edge
  /// satisfying it was left (0 when the target was reached topologically).
  int forcedCollapses = 0;
};

/// Collapses edges of `initial` (valid, one quadric per sphere) until
/// `targetSpheres` spheres are left, or no edge is left. Spheres in no edge
/// are kept as they are. Deterministic. `cancelled` is polled every 1000
/// collapses. Throws std::invalid_argument for bad input (quadric count,
/// target < 1).
SimplificationResult simplifyMedialMesh(const MedialMesh& initial,
  std::vector<SphereQuadric> quadrics, const SimplificationParameters& parameters,
  const std::function<bool()>& cancelled = {});

/// The same for several targets at once (parameters.targetSpheres is not
/// used): one run of the collapses to the smallest, which passes through the
/// larger ones; result t is exactly what simplifyMedialMesh to targets[t]
/// gives.
std::vector<SimplificationResult> simplifyMedialMeshTo(const MedialMesh& initial,
  std::vector<SphereQuadric> quadrics, const SimplificationParameters& parameters,
  const std::vector<int>& targets, const std::function<bool()>& cancelled = {});
} // namespace dmat
