#ifndef dmatFitSettings_h
#define dmatFitSettings_h
// The fit's settings as the filters' properties give them (Deformable Medial
// Mesh and Reference Frame Sweep share them): one conversion, so that the two
// filters fit the same way for the same property values.

#include "dmat/FitParameters.h"

namespace dmat_vtk
{
/// The properties that set a fit; CorrespondenceRule is 0 (squared
/// distance, the appendix's rule) or 1 (signed distance).
struct FitProperties
{
  double arapWeight;
  double updateArapWeight;
  int maxIterations;
  double convergenceTolerance;
  bool optimizeRadii;
  int correspondenceRule;
};

/// The solver's parameters for them. Throws std::invalid_argument for a
/// CorrespondenceRule other than 0 or 1; the others are checked by
/// FitParameters::validate where the fit starts.
dmat::FitParameters fitParameters(const FitProperties& properties);
} // namespace dmat_vtk

#endif
