#include "dmat/FitParameters.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dmat
{
FrameStart parseFrameStart(const std::string& name)
{
  if (name == "neighbour")
  {
    return FrameStart::Neighbour;
  }
  if (name == "transferred")
  {
    return FrameStart::Transferred;
  }
  if (name == "better")
  {
    return FrameStart::Better;
  }
  throw std::invalid_argument(
    "unknown frame start '" + name + "' (expected 'neighbour', 'transferred' or 'better')");
}

const char* frameStartName(FrameStart start)
{
  switch (start)
  {
    case FrameStart::Neighbour:
      return "neighbour";
    case FrameStart::Transferred:
      return "transferred";
    case FrameStart::Given:
      return "given";
    case FrameStart::Better:
      break;
  }
  return "better";
}

void FitParameters::validate() const
{
  if (!(arapWeight > 0.0) || !std::isfinite(arapWeight))
  {
    throw std::invalid_argument("ARAP weight must be positive and finite (got " +
      std::to_string(arapWeight) + ")");
  }
  if (!(updateArapWeight > 0.0) || !std::isfinite(updateArapWeight))
  {
    throw std::invalid_argument("ARAP weight after footprint updates must be positive and "
                                "finite (got " +
      std::to_string(updateArapWeight) + ")");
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
  if (footprintUpdates < 0 || footprintUpdates > 1000)
  {
    throw std::invalid_argument(
      "footprint updates must be in [0, 1000] (got " + std::to_string(footprintUpdates) + ")");
  }
  if (iterationsPerUpdate < 1 || iterationsPerUpdate > 100000)
  {
    throw std::invalid_argument("iterations per footprint update must be in [1, 100000] (got " +
      std::to_string(iterationsPerUpdate) + ")");
  }
  if (!(updateTolerance >= 0.0) || !std::isfinite(updateTolerance))
  {
    throw std::invalid_argument("footprint update tolerance must be finite and >= 0");
  }
  if (!(minRadiusRatio > 0.0) || !(minRadiusRatio < 1.0))
  {
    throw std::invalid_argument("minimum radius ratio must be in (0, 1)");
  }
}
} // namespace dmat
