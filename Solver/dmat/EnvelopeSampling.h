#pragma once
// Points on the envelope of a medial mesh (the boundary of the union of its
// spheres, cones and slabs), and the envelope-to-surface error they measure:
// the direction of the reconstruction error that tells whether the envelope
// pokes out of the surface (METHOD.md "Reference medial mesh"; the issue's
// "report the envelope-to-surface distance too, from envelope samples").
#include "dmat/MedialMesh.h"

#include <vector>

namespace dmat
{
/// Samples about `spacing` apart on every sphere, on the side of every cone
/// (the surface tangent to its two spheres) and on both tangent triangles of
/// every slab, then only those not strictly inside another primitive (signed
/// distance to the envelope >= -1e-9 of the mesh's extent): points on the
/// envelope itself. At most `maxPerPrimitive` samples per sphere, cone or
/// slab side. Deterministic. Throws std::invalid_argument for an invalid
/// mesh or a spacing that is not positive and finite.
std::vector<Vec3> envelopeSamples(const MedialMesh& mesh, double spacing, int maxPerPrimitive = 4000);

struct EnvelopeToSurfaceErrors
{
  int samples = 0;
  double mean = 0.0; ///< of the distance from the envelope samples to the surface, / diagonal
  double rms = 0.0;
  double max = 0.0;  ///< the one-sided Hausdorff distance envelope -> surface
  /// The samples outside the surface (generalised winding number < 1/2): the
  /// envelope pokes out there. Their largest distance, / diagonal, and their
  /// share of the samples.
  double outsideMax = 0.0;
  double outsideFraction = 0.0;
};

/// The envelope-to-surface errors of `mesh` against `surface`, relative to
/// the surface's bounding-box diagonal, from envelopeSamples with spacing
/// diagonal / samplesPerDiagonal.
EnvelopeToSurfaceErrors envelopeToSurfaceErrors(
  const TriangleSurface& surface, const MedialMesh& mesh, double samplesPerDiagonal = 250.0);
} // namespace dmat
