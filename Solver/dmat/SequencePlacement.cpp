#include "dmat/SequencePlacement.h"

#include "dmat/Refinement.h"

namespace dmat
{
PlacementReference placementReference(const TriangleSurface& surface,
  const MedialAxisParameters& parameters, double fraction,
  const std::function<bool()>& cancelled)
{
  PlacementReference out;
  const int placed = sequencePlacedSpheres(parameters.targetSpheres, fraction);
  if (placed == 0)
  {
    out.mesh = medialAxisTransform(surface, parameters, cancelled).mesh;
    return out;
  }
  MedialAxisParameters reduced = parameters;
  reduced.targetSpheres = parameters.targetSpheres - placed;
  out.reducedSpheres = reduced.targetSpheres;
  MedialAxisResult fewer = medialAxisTransform(surface, reduced, cancelled);
  MedialAxisResult all = medialAxisTransform(surface, parameters, cancelled);
  out.reducedError = fewer.meanError;
  out.fullError = all.meanError;
  out.lostPart = fewer.meanError > kLostPartRatio * all.meanError;
  if (out.lostPart)
  {
    out.mesh = std::move(all.mesh);
  }
  else
  {
    out.mesh = std::move(fewer.mesh);
    out.placedSpheres = placed;
  }
  return out;
}
} // namespace dmat
