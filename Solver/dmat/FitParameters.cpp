#include "dmat/FitParameters.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dmat
{
void FitParameters::validate() const
{
  if (!(arapWeight > 0.0) || !std::isfinite(arapWeight))
  {
    throw std::invalid_argument("ARAP weight must be positive and finite (got " +
      std::to_string(arapWeight) + ")");
  }
  if (maxIterations < 1 || maxIterations > 100000)
  {
    throw std::invalid_argument(
      "max iterations must be in [1, 100000] (got " + std::to_string(maxIterations) + ")");
  }
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
  {
    throw std::invalid_argument("tolerance must be finite and >= 0");
  }
  if (!(minRadiusRatio > 0.0) || !(minRadiusRatio < 1.0))
  {
    throw std::invalid_argument("minimum radius ratio must be in (0, 1)");
  }
}
} // namespace dmat
