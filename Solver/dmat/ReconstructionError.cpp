#include "dmat/ReconstructionError.h"

#include "dmat/EnvelopeQuery.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dmat
{
std::vector<double> envelopeDistances(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::vector<Primitive>& primitives, const std::vector<int>& hints)
{
  if (!hints.empty() && hints.size() != vertices.size())
  {
    throw std::invalid_argument("envelopeDistances: one hint per vertex expected");
  }
  const EnvelopeQuery query(centers, radii, primitives);
  const int n = static_cast<int>(vertices.size());
  std::vector<double> errors(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (int i = 0; i < n; ++i)
  {
    const int hint = hints.empty() ? -1 : hints[i];
    errors[i] = std::abs(query.minSignedDistance(vertices[i], hint).footprint.signedDistance);
  }
  return errors;
}

std::vector<double> envelopeDistancesBruteForce(const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const std::vector<Primitive>& primitives)
{
  std::vector<double> errors;
  errors.reserve(vertices.size());
  for (const Vec3& v : vertices)
  {
    errors.push_back(
      std::abs(bruteForceMinSignedDistance(v, centers, radii, primitives).footprint.signedDistance));
  }
  return errors;
}

ErrorStats relativeErrorStats(const std::vector<double>& errors, double diagonal)
{
  if (!(diagonal > 0.0) || !std::isfinite(diagonal))
  {
    throw std::invalid_argument("relativeErrorStats: the diagonal must be positive and finite");
  }
  ErrorStats stats;
  if (errors.empty())
  {
    return stats;
  }
  double sum = 0.0;
  double sumSquares = 0.0;
  double max = 0.0;
  for (double e : errors)
  {
    sum += e;
    sumSquares += e * e;
    max = std::max(max, e);
  }
  const double n = static_cast<double>(errors.size());
  stats.mean = sum / n / diagonal;
  stats.rms = std::sqrt(sumSquares / n) / diagonal;
  stats.max = max / diagonal;
  return stats;
}
} // namespace dmat
