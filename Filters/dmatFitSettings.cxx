#include "dmatFitSettings.h"

#include <stdexcept>

namespace dmat_vtk
{
dmat::FitParameters fitParameters(const FitProperties& properties)
{
  if (properties.correspondenceRule != 0 && properties.correspondenceRule != 1)
  {
    throw std::invalid_argument(
      "CorrespondenceRule must be 0 (squared distance) or 1 (signed distance)");
  }
  dmat::FitParameters parameters;
  parameters.arapWeight = properties.arapWeight;
  parameters.updateArapWeight = properties.updateArapWeight;
  parameters.maxIterations = properties.maxIterations;
  parameters.tolerance = properties.convergenceTolerance;
  parameters.optimizeRadii = properties.optimizeRadii;
  parameters.correspondenceRule = properties.correspondenceRule == 0
    ? dmat::CorrespondenceRule::SquaredDistance
    : dmat::CorrespondenceRule::SignedDistance;
  return parameters;
}
} // namespace dmat_vtk
