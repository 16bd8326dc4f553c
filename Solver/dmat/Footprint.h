#pragma once
// Footprints of a point on medial primitives (appendix Sec. 1, METHOD.md
// "Footprints"): the interpolated sphere of the primitive minimising
// ||v - c(a)|| - r(a), which is the signed distance from v to the primitive's
// volume, together with the outward normal n at v.
#include "dmat/MedialMesh.h"
#include "dmat/Types.h"

namespace dmat
{
struct Footprint
{
  /// ||v - center|| - radius: signed distance from v to the primitive's volume.
  double signedDistance = 0.0;
  /// Barycentric coordinates over the primitive's spheres (unused slots 0).
  Vec3 barycentric = Vec3::Zero();
  Vec3 center = Vec3::Zero(); ///< c_ij = sum_k a_k c_k
  double radius = 0.0;        ///< r_ij = sum_k a_k r_k
  /// Unit outward normal: v = center + (radius + signedDistance) * normal.
  Vec3 normal = Vec3::UnitZ();
  /// Inner footprint: the minimiser is interior to the primitive (all a_k > 0
  /// over its spheres). Outer: clamped to a boundary cone or an end sphere.
  bool inner = false;

  double squaredDistance() const { return signedDistance * signedDistance; } ///< E_d
};

/// Footprint on a single sphere; the normal is (v - c)/||v - c|| (Eq. 6), or
/// +z when v is the centre. `inner` is false.
Footprint sphereFootprint(const Vec3& v, const Vec3& c, double r);

/// Footprint on the cone e_kl between spheres (c0, r0) and (c1, r1), Eq. (1)-(6).
/// Barycentric (1 - t, t, 0). Coincident centres or one sphere containing the
/// other (d_r^2 >= 1): the footprint on the larger sphere.
Footprint coneFootprint(const Vec3& v, const Vec3& c0, double r0, const Vec3& c1, double r1);

/// Footprint on the slab f_klt, Eq. (7) and METHOD.md: the interior stationary
/// point on the tangent plane of v's side when it lies inside the triangle,
/// else the best (smallest signed distance) of the three boundary cones'
/// footprints (the true minimiser: the distance is convex). Collinear or
/// coincident centres, and slabs without tangent planes (||grad r|| >= 1),
/// reduce to their boundary cones.
Footprint slabFootprint(const Vec3& v, const Vec3& c0, double r0, const Vec3& c1, double r1,
  const Vec3& c2, double r2);

/// The two tangent planes of a slab (METHOD.md "Footprints"): with N the unit
/// normal of the centres' plane ((c1 - c0) x (c2 - c0) normalised) and g the
/// in-plane gradient of the affine radius, n = -g +- sqrt(1 - |g|^2) N
/// (`plus` takes +). False, leaving them untouched, when the centres are
/// collinear or coincident or |g| >= 1 (no tangent planes).
bool slabTangentNormals(const Vec3& c0, double r0, const Vec3& c1, double r1, const Vec3& c2,
  double r2, Vec3& plus, Vec3& minus);

/// Footprint of v on primitive `p` of a mesh given by centres and radii.
Footprint primitiveFootprint(const Vec3& v, const Primitive& p, const std::vector<Vec3>& centers,
  const std::vector<double>& radii);
} // namespace dmat
