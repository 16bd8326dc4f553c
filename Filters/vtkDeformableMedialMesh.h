#ifndef vtkDeformableMedialMesh_h
#define vtkDeformableMedialMesh_h
// Fits one consistent medial mesh to every time step of a temporal triangle
// surface (the deformable medial axis of ../shared/METHOD.md), and reports how
// well it fits.
//
// Inputs: port 0, the temporal surface (the same points count and faces in
// every time step): a vtkPolyData, or a vtkUnstructuredGrid or composite
// dataset (multiblock, Exodus, .pvd of .vtu) whose outer surface, blocks
// merged, is taken (dmatSurfaceExtraction.h); port 1 (optional), the
// reference medial mesh, made on the reference frame (points = sphere
// centres, point array "Radius", polys = slabs, lines = cones). Without port
// 1 the reference is the .ma file ReferenceMedialMeshFileName, and without
// that the medial axis transform of the reference frame with NumberOfSpheres
// spheres, SequencePlacedSpheres of them placed by the whole sequence after
// the fit; GetReferenceInUse says which.
// Outputs: port 0, the fitted medial mesh at the requested time; port 1, the
// surface at that time with point arrays ReconstructionError,
// RelativeReconstructionError (a fraction of the reference frame's
// bounding-box diagonal, the active scalars), ReconstructionErrorPercent (the
// same in %: the GUI colours by it) and PrimitiveId, and field data SequenceErrorPercentile99
// (the 99th percentile of the vertex errors over all frames, in %: one colour
// range for the whole sequence); port 2, a vtkTable with one row per time
// step (Frame, Time, MeanError, RMSError, MaxError, Iterations, Energy,
// Stage2Dropped, MeanErrorPercent, RMSErrorPercent, MaxErrorPercent; with a
// refinement target, field data with its spheres against error per round,
// AddRefinementSteps). All three carry field data "FitCount". After an error the outputs are empty
// (and the request succeeds, so that views show nothing rather than the
// last picture); the error is reported through VTK's error mechanism.
//
// The first update fits the whole sequence once, one time step per pipeline
// pass (CONTINUE_EXECUTING), reference frame first, then forwards, then
// backwards, with progress and Abort. Later updates at other times serve the
// cached fit, with each time step's surface as the fit saw it
// (dmatFrameSurfaces.h): the input is asked for the time it already holds and
// does not execute again; a change of a property or of anything upstream
// refits. After
// an abort the outputs stay empty for the rest of that update; the next
// update (at any time) fits again (vtkMultiPassExecutive). ParaView 5.11's
// GUI cannot abort a filter (its stop button is never enabled), so
// FitTimeLimit bounds a fit instead; built against VTK >= 9.3 (ParaView >=
// 5.12) the fit also polls CheckAbort(), which that GUI's stop button sets.

#include "dmatFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <cstddef>
#include <memory>
#include <string>

class vtkFieldData;
class vtkTable;
namespace dmat
{
struct FitParameters;
struct TriangleSurface;
}

class DMATFILTERS_EXPORT vtkDeformableMedialMesh : public vtkPolyDataAlgorithm
{
public:
  static vtkDeformableMedialMesh* New();
  vtkTypeMacro(vtkDeformableMedialMesh, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The reference medial mesh (input port 1).
  void SetReferenceMedialMeshConnection(vtkAlgorithmOutput* output);

  /// 0-based index of the reference time step (default 0). A value outside
  /// the input's time steps is an error when the fit begins (never clamped).
  vtkSetMacro(ReferenceFrame, int);
  vtkGetMacro(ReferenceFrame, int);
  /// On: the fit chooses the reference frame itself, the most extended pose
  /// (dmat/ReferenceFrameChoice.h: the largest principal-axes box diagonal),
  /// from one pass over every time step before the fit; ReferenceFrame is
  /// not used and ReferenceInUse names the frame chosen. Only for a reference
  /// medial mesh computed by the filter (a given one is tied to its frame:
  /// an error). Off by default.
  vtkSetMacro(AutomaticReferenceFrame, bool);
  vtkGetMacro(AutomaticReferenceFrame, bool);
  vtkBooleanMacro(AutomaticReferenceFrame, bool);
  /// A Q-MAT .ma file read as the reference medial mesh when input port 1
  /// is not connected (empty: none, the default).
  vtkSetStdStringFromCharMacro(ReferenceMedialMeshFileName);
  vtkGetCharFromStdStringMacro(ReferenceMedialMeshFileName);
  /// Which reference medial mesh the last fit used, in words (for the
  /// panel): the connected input, the file, or the medial axis transform.
  const char* GetReferenceInUse() const { return this->ReferenceInUse.c_str(); }
  /// Seconds a fit may take, medial axis transform included; 0 (the
  /// default): no limit. A fit over its limit stops with an error.
  vtkSetMacro(FitTimeLimit, double);
  vtkGetMacro(FitTimeLimit, double);
  /// Spheres of the reference medial mesh computed on the reference frame by
  /// the medial axis transform when no ReferenceMedialMesh is given (200).
  vtkSetMacro(NumberOfSpheres, int);
  vtkGetMacro(NumberOfSpheres, int);
  /// The fraction of those NumberOfSpheres placed by the sequence, in [0,
  /// 0.5] (default 0.1; dmat-fit --sequence-spheres): the medial axis
  /// transform of the reference frame gets the others, and these are split
  /// in where the fit's error over all time steps is, in two rounds, each a
  /// refit (dmat::RefinementTarget::sequencePlacedSpheres). 0: every sphere
  /// from the reference frame. Not used with a given reference medial mesh;
  /// none below 20 spheres.
  vtkSetMacro(SequencePlacedSpheres, double);
  vtkGetMacro(SequencePlacedSpheres, double);
  /// w of Eq. (8), > 0, while a frame is fitted to the reference frame's
  /// correspondences (default 0.1).
  vtkSetMacro(ARAPWeight, double);
  vtkGetMacro(ARAPWeight, double);
  /// w once a frame's footprints are its own (after a footprint update, or
  /// from its neighbour's fit), > 0 (default 0.01).
  vtkSetMacro(ARAPWeightAfterUpdates, double);
  vtkGetMacro(ARAPWeightAfterUpdates, double);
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
  /// Error-targeted refinement with one connectivity (dmat/Refinement.h,
  /// dmat-fit --target-error): after the fit, spheres are added to the one
  /// medial mesh where a frame's max error is above TargetError (a fraction
  /// of the reference frame's bounding-box diagonal) or its mean above
  /// TargetMeanError, and the sequence is refitted, until every frame meets
  /// them or the mesh has MaximumNumberOfSpheres (0: twice the reference's).
  /// 0, the default of both targets: no refinement. Negative or non-finite
  /// values are an error when the fit begins.
  vtkSetMacro(TargetError, double);
  vtkGetMacro(TargetError, double);
  vtkSetMacro(TargetMeanError, double);
  vtkGetMacro(TargetMeanError, double);
  vtkSetMacro(MaximumNumberOfSpheres, int);
  vtkGetMacro(MaximumNumberOfSpheres, int);
  /// Threads of the fit's parallel loops: -1 (the default) OMP_NUM_THREADS,
  /// or all cores where it is unset; 0 all cores; N at most N (never more
  /// than the cores: a larger count is used as the cores, with a warning).
  /// Set for the fit only (dmat::ScopedThreadCount); the results are the
  /// same, bit for bit, for any count. Below -1: an error when the fit begins.
  vtkSetMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);

  /// How many times the whole sequence has been fitted (scrubbing the time
  /// does not refit).
  int GetFitCount() const { return this->FitCount; }

  /// Hands the input-failure callback to a vtkMultiPassExecutive (ParaView
  /// sets the executive named in the proxy's XML through this).
  void SetExecutive(vtkExecutive* executive) override;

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

  // The pass steps of a fit: BeginFit (in RequestUpdateExtent), one FitPass
  // per time step (RequestData), CompleteFit after the last one; then the
  // outputs are filled from the cache.
  enum class PassOutcome
  {
    NextPass,  ///< more time steps to fit: CONTINUE_EXECUTING
    Completed, ///< the last time step was fitted
    Aborted,   ///< AbortExecute was set during the pass
    Failed     ///< the fit ended with an error (cached)
  };
  void BeginFit();
  PassOutcome FitPass(vtkInformationVector** inputVector);
  /// The pass's fit of the whole surface `input` (nullptr: `inputError`);
  /// `referenceInput` is the ReferenceMedialMesh input's data, if any.
  PassOutcome FitSurface(
    vtkPolyData* input, const std::string& inputError, vtkPolyData* referenceInput);
  /// A pass over a surface split over the MPI ranks (collective): the pieces
  /// are gathered whole onto the first rank, which fits them (FitSurface);
  /// every rank keeps its own piece and follows the first rank's outcome.
  PassOutcome SplitPass(vtkPolyData* piece, vtkPolyData* referenceInput);
  /// After a split fit (collective): the first rank's vertex errors and
  /// primitives to every rank, which serves its own pieces with them.
  void ShareSplitResult();
  /// AutomaticReferenceFrame's pass over one time step (before the fit's).
  PassOutcome SurveyPass(const dmat::TriangleSurface& surface);
  /// With a target (TargetError, TargetMeanError) the passes only keep the
  /// time steps; after the last one this fits them all and refines.
  PassOutcome FitToTarget();
  bool Refines()
  {
    return this->TargetError > 0.0 || this->TargetMeanError > 0.0 || this->PlacedSpheres() > 0;
  }
  /// The spheres placed by the sequence in this fit: those of
  /// SequencePlacedSpheres when the reference medial mesh is computed, else 0.
  int PlacedSpheres();
  /// A fit the cancel poll stopped: Aborted, or at FitTimeLimit an error
  /// "The fit stopped at its Fit Time Limit of T s<where>" and Failed.
  PassOutcome StoppedPass(const std::string& where);
  /// The solver's parameters from the properties; throws
  /// std::invalid_argument for a CorrespondenceRule that is neither 0 nor 1.
  dmat::FitParameters SolverParameters() const;
  /// Warns of the input's points in no triangle, which the fit leaves out.
  void WarnOfUnreferencedPoints(int unreferenced, std::size_t points);
  void CompleteFit();
  int AbortFit(vtkInformation* request);
  /// Ends the fit in progress with `message` as its error; RequestData
  /// reports it now and at every later update until a refit.
  void EndFitWithError(const std::string& message);
  /// The input-failure callback of vtkMultiPassExecutive: no RequestData
  /// follows, so the error is reported here.
  void InputFailedDuringFit();
  /// The cancel poll of the solver: AbortExecute (and CheckAbort where VTK
  /// has it), or the fit's time limit passed (then `timedOut` is set).
  bool FitCancelled();
  void FillMedialMeshOutput(vtkPolyData* output) const;
  void FillSurfaceOutput(vtkPolyData* output, vtkPolyData* surface) const;
  void FillFrameErrorsOutput(vtkTable* output) const;
  /// With a target, the spheres-against-error table of the refinement as
  /// field data of Frame Errors (one value per round, the first the
  /// unrefined fit): RefinementSpheres, RefinementMeanAverage,
  /// RefinementMeanWorst, RefinementMaxAverage, RefinementMaxWorst.
  void AddRefinementSteps(vtkFieldData* fieldData) const;

  struct Internals;
  std::unique_ptr<Internals> Internal;

  int ReferenceFrame = 0;
  bool AutomaticReferenceFrame = false;
  int NumberOfSpheres = 200;
  double SequencePlacedSpheres = 0.1;
  double ARAPWeight = 0.1;
  double ARAPWeightAfterUpdates = 0.01;
  int MaxIterations = 50;
  double ConvergenceTolerance = 1e-6;
  bool OptimizeRadii = true;
  int CorrespondenceRule = 0;
  int NumberOfThreads = -1; // dmat::kThreadsFromEnvironment
  double TargetError = 0.0;
  double TargetMeanError = 0.0;
  int MaximumNumberOfSpheres = 0;
  std::string ReferenceMedialMeshFileName;
  std::string ReferenceInUse = "none yet (Apply fits)";
  double FitTimeLimit = 0.0;
  int FitCount = 0;
};

#endif
