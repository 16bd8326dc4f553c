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
  out.reducedSpheres = parameters.targetSpheres - placed;
  // One Voronoi step for both transforms.
  std::vector<MedialAxisResult> both = medialAxisTransforms(
    surface, parameters, {out.reducedSpheres, parameters.targetSpheres}, cancelled);
  MedialAxisResult& fewer = both[0];
  MedialAxisResult& all = both[1];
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
