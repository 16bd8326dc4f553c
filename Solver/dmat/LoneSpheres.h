#pragma once
// Lone spheres of a medial mesh (in no edge and no triangle: a primitive of
// their own) and what each adds to the surface's fit. The greedy
// simplification turns every small component of the initial Voronoi medial
// mesh into one, and on a compact pose they take much of the budget: the
// cat's poses at 200 spheres keep 17 to 40, each lowering the mean error by
// at most 1 % (cat-04: 34 of 40 by less than 0.2 %).
#include "dmat/MedialMesh.h"

#include <vector>

namespace dmat
{
/// The spheres in no edge and no triangle, in index order.
std::vector<int> loneSpheres(const MedialMesh& mesh);

/// For each of `lone` (lone spheres of `mesh`), how much the sum over the
/// vertices of their distance to the envelope rises without it: over the
/// vertices whose nearest primitive (smallest signed distance) it is, their
/// distance to the envelope of the other primitives minus their distance
/// now. Every sphere of `lone` is left out of "the other primitives" at once
/// (lone spheres lie apart, so a vertex rarely has two near it).
std::vector<double> loneSphereGains(const std::vector<Vec3>& vertices, const MedialMesh& mesh,
  const std::vector<int>& lone);

/// The mesh without the spheres `drop` (lone spheres of it), the other
/// spheres renumbered in order. Throws std::invalid_argument when one of
/// them is not a lone sphere.
MedialMesh withoutLoneSpheres(const MedialMesh& mesh, const std::vector<int>& drop);
} // namespace dmat
