#ifndef vtkMedialAxisTransform_h
#define vtkMedialAxisTransform_h
// Surface -> medial mesh with NumberOfSpheres spheres, at the current time,
// by the solver's medial axis transform (dmat::medialAxisTransform: inner
// Voronoi medial mesh of the vertices, winding-number inside test, Q-MAT
// style simplification, refinement by the deformable fit). An abort leaves
// the output empty for the rest of that update; the next update computes it
// again (vtkMultiPassExecutive).

#include "dmatFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

class DMATFILTERS_EXPORT vtkMedialAxisTransform : public vtkPolyDataAlgorithm
{
public:
  static vtkMedialAxisTransform* New();
  vtkTypeMacro(vtkMedialAxisTransform, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Target number of medial spheres, >= 2 (default 200).
  /// 2 to 100000 (dmat::kMinTargetSpheres..kMaxTargetSpheres); other values
  /// are reported by RequestData, as Deformable Medial Mesh does.
  vtkSetMacro(NumberOfSpheres, int);
  vtkGetMacro(NumberOfSpheres, int);
  /// Threads of the transform's parallel loops: -1 (the default)
  /// OMP_NUM_THREADS, or all cores where it is unset; 0 all cores; N at most
  /// N (a count above the cores is used as the cores, with a warning). The
  /// output is the same, bit for bit, for any count; below -1 is an error.
  vtkSetMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);

protected:
  vtkMedialAxisTransform() = default;
  ~vtkMedialAxisTransform() override = default;

  vtkExecutive* CreateDefaultExecutive() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMedialAxisTransform(const vtkMedialAxisTransform&) = delete;
  void operator=(const vtkMedialAxisTransform&) = delete;

  int NumberOfSpheres = 200;
  int NumberOfThreads = -1; // dmat::kThreadsFromEnvironment
};

#endif
