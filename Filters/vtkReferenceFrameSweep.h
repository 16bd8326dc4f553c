#ifndef vtkReferenceFrameSweep_h
#define vtkReferenceFrameSweep_h
// The study's independent work spread over ParaView's MPI ranks: the fit of
// an animated surface from each of several reference frames (each with its
// own medial axis transform of that frame, as Deformable Medial Mesh makes
// it), and the per-frame baseline (an independent medial axis transform of
// every BaselineStride-th frame). The time steps are read in one pass each
// (the surface on the first rank, or split over the ranks and gathered
// whole), sent to every rank, and each rank does every K-th job of the list
// (K ranks); the first rank gathers the results. With one process it does
// them all. The numbers are Deformable Medial Mesh's to the last digit: the
// same solver calls in the same order.
//
// Output 0, Fits: one row per (reference frame, frame): ReferenceFrame,
// Frame, Time, MeanError, RMSError, MaxError (fractions of the reference
// frame's diagonal), Iterations, Energy, Stage2Dropped, Spheres, Seconds (of
// that reference frame's whole fit) and Rank (which rank fitted it). A
// reference frame whose fit failed has no rows; its number and message are
// in the field data (FailedReferenceFrames, FailureMessages).
// Output 1, Baseline: one row per baseline frame: Frame, MeanError, MaxError
// (fractions of that frame's own diagonal), SurfaceDiagonal, Spheres,
// Seconds, Rank. Both outputs are on the first rank; the others' are empty.

#include "dmatFiltersModule.h"

#include <vtkTableAlgorithm.h>

#include <memory>
#include <vector>

class DMATFILTERS_EXPORT vtkReferenceFrameSweep : public vtkTableAlgorithm
{
public:
  static vtkReferenceFrameSweep* New();
  vtkTypeMacro(vtkReferenceFrameSweep, vtkTableAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The reference frames (time step indices) to fit from; none: every frame.
  void SetReferenceFrames(int count, const int* frames);
  void SetNumberOfReferenceFrames(int count);
  void SetReferenceFrame(int index, int frame);
  const std::vector<int>& GetReferenceFrames() const { return this->ReferenceFrames; }

  /// Every BaselineStride-th frame (from 0) gets its own medial axis
  /// transform at NumberOfSpheres; 0: no baseline.
  vtkSetMacro(BaselineStride, int);
  vtkGetMacro(BaselineStride, int);

  /// As Deformable Medial Mesh's.
  vtkSetMacro(NumberOfSpheres, int);
  vtkGetMacro(NumberOfSpheres, int);
  /// As Deformable Medial Mesh's (default 0.1): each reference frame's fit
  /// places that fraction of its spheres by the sequence; not the baseline's.
  vtkSetMacro(SequencePlacedSpheres, double);
  vtkGetMacro(SequencePlacedSpheres, double);
  vtkSetMacro(ARAPWeight, double);
  vtkGetMacro(ARAPWeight, double);
  vtkSetMacro(ARAPWeightAfterUpdates, double);
  vtkGetMacro(ARAPWeightAfterUpdates, double);
  vtkSetMacro(MaxIterations, int);
  vtkGetMacro(MaxIterations, int);
  vtkSetMacro(ConvergenceTolerance, double);
  vtkGetMacro(ConvergenceTolerance, double);
  vtkSetMacro(OptimizeRadii, bool);
  vtkGetMacro(OptimizeRadii, bool);
  vtkSetMacro(CorrespondenceRule, int);
  vtkGetMacro(CorrespondenceRule, int);
  /// OpenMP threads of each rank's jobs: -1 the environment's, 0 all cores.
  vtkSetMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);

protected:
  vtkReferenceFrameSweep();
  ~vtkReferenceFrameSweep() override;

  vtkExecutive* CreateDefaultExecutive() override;
  /// Also ParaView's executive: an input that fails on a pass ends them.
  void SetExecutive(vtkExecutive* executive) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkReferenceFrameSweep(const vtkReferenceFrameSweep&) = delete;
  void operator=(const vtkReferenceFrameSweep&) = delete;

  /// One time step's pass: its surface kept (on the first rank). True when
  /// every time step is in.
  bool CollectFrame(vtkInformationVector** inputVector);
  /// After the last pass (collective): the jobs done, the outputs filled.
  void Sweep(vtkInformationVector* outputVector);

  struct Internals;
  std::unique_ptr<Internals> Internal;

  std::vector<int> ReferenceFrames;
  int BaselineStride = 0;
  int NumberOfSpheres = 200;
  double SequencePlacedSpheres = 0.1;
  double ARAPWeight = 0.1;
  double ARAPWeightAfterUpdates = 0.01;
  int MaxIterations = 50;
  double ConvergenceTolerance = 1e-6;
  bool OptimizeRadii = true;
  int CorrespondenceRule = 0;
  int NumberOfThreads = -1;
};

#endif
