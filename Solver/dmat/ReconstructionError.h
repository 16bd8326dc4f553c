#pragma once
// Reconstruction error (METHOD.md "Reconstruction error"): per vertex, the
// distance |min_j sd_j(v)| from the vertex to the envelope of all primitives;
// per frame, mean, RMS and max divided by the reference bounding-box diagonal.
#include "dmat/MedialMesh.h"

#include <vector>

namespace dmat
{
struct ErrorStats
{
  double mean = 0.0;
  double rms = 0.0;
  double max = 0.0; ///< the one-sided Hausdorff distance surface -> envelope
};

/// |min over all primitives of the signed distance| for every vertex
/// (accelerated, equal to brute force). `hints` (one primitive per vertex,
/// e.g. its correspondence, or empty) only speed the search up. Parallel over
/// vertices; independent of the thread count.
std::vector<double> envelopeDistances(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::vector<Primitive>& primitives, const std::vector<int>& hints = {});

/// The same by brute force (tests).
std::vector<double> envelopeDistancesBruteForce(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::vector<Primitive>& primitives);

/// Mean, RMS and max of `errors`, each divided by `diagonal` (> 0). Summed in
/// index order, so the result does not depend on threading.
ErrorStats relativeErrorStats(const std::vector<double>& errors, double diagonal);
} // namespace dmat
