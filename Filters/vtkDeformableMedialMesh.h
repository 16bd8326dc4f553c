#ifndef vtkDeformableMedialMesh_h
#define vtkDeformableMedialMesh_h
// Fits one consistent medial mesh to every time step of a temporal triangle
// surface (the deformable medial axis of ../shared/METHOD.md), and reports how
// well it fits.
//
// Inputs: port 0, the temporal surface (the same points count and faces in
// every time step); port 1 (optional: otherwise the medial axis transform of
// the reference frame with NumberOfSpheres spheres), the reference medial
// mesh, made on the reference frame (points = sphere centres, point array "Radius", polys =
// slabs, lines = cones).
// Outputs: port 0, the fitted medial mesh at the requested time; port 1, the
// input surface at that time with point arrays ReconstructionError,
// RelativeReconstructionError and PrimitiveId; port 2, a vtkTable with one row
// per time step (Frame, Time, MeanError, RMSError, MaxError, Iterations,
// Energy). Outputs 0 and 1 carry field data "FitCount".
//
// The first update fits the whole sequence once, one time step per pipeline
// pass (CONTINUE_EXECUTING), reference frame first, then forwards, then
// backwards, with progress and Abort. Later updates at other times serve the
// cached fit; a change of a property or of anything upstream refits.

#include "dmatFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <memory>

class DMATFILTERS_EXPORT vtkDeformableMedialMesh : public vtkPolyDataAlgorithm
{
public:
  static vtkDeformableMedialMesh* New();
  vtkTypeMacro(vtkDeformableMedialMesh, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The reference medial mesh (input port 1).
  void SetReferenceMedialMeshConnection(vtkAlgorithmOutput* output);

  /// 0-based index of the reference time step (default 0).
  vtkSetMacro(ReferenceFrame, int);
  vtkGetMacro(ReferenceFrame, int);
  /// Spheres of the reference medial mesh computed on the reference frame by
  /// the medial axis transform when no ReferenceMedialMesh is given (200).
  vtkSetMacro(NumberOfSpheres, int);
  vtkGetMacro(NumberOfSpheres, int);
  /// w of Eq. (8), > 0 (default 1).
  vtkSetMacro(ARAPWeight, double);
  vtkGetMacro(ARAPWeight, double);
  /// Iteration cap of each stage (default 50).
  vtkSetMacro(MaxIterations, int);
  vtkGetMacro(MaxIterations, int);
  /// Relative energy decrease that ends a stage (default 1e-6).
  vtkSetMacro(ConvergenceTolerance, double);
  vtkGetMacro(ConvergenceTolerance, double);
  /// Stage 2 (centres and radii) after stage 1 (default on).
  vtkSetMacro(OptimizeRadii, bool);
  vtkGetMacro(OptimizeRadii, bool);
  vtkBooleanMacro(OptimizeRadii, bool);
  /// 0: smallest E_d (the appendix, default); 1: smallest signed distance.
  vtkSetMacro(CorrespondenceRule, int);
  vtkGetMacro(CorrespondenceRule, int);

  /// How many times the whole sequence has been fitted (scrubbing the time
  /// does not refit).
  int GetFitCount() const { return this->FitCount; }

  /// Called by vtkDeformableMedialMeshExecutive when the input failed on a
  /// pass of the fit: ends the fit with an error naming the time step.
  void InputFailedDuringFit();


protected:
  vtkDeformableMedialMesh();
  ~vtkDeformableMedialMesh() override;

  vtkExecutive* CreateDefaultExecutive() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkDeformableMedialMesh(const vtkDeformableMedialMesh&) = delete;
  void operator=(const vtkDeformableMedialMesh&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;

  int ReferenceFrame = 0;
  int NumberOfSpheres = 200;
  double ARAPWeight = 1.0;
  int MaxIterations = 50;
  double ConvergenceTolerance = 1e-6;
  bool OptimizeRadii = true;
  int CorrespondenceRule = 0;
  int FitCount = 0;
};

#endif
