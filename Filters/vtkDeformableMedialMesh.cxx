#include "vtkDeformableMedialMesh.h"

#include "dmatFitSettings.h"
#include "dmatFrameSurfaces.h"
#include "dmatPieceGathering.h"
#include "dmatSurfaceExtraction.h"
#include "dmatVTKConversion.h"
#include "vtkMultiPassExecutive.h"

#include "dmat/MaFile.h"
#include "dmat/ReferenceFrameChoice.h"
#include "dmat/Cancellation.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/Refinement.h"
#include "dmat/SequencePlacement.h"
#include "dmat/SequenceFitter.h"
#include "dmat/Threads.h"

#include <vtkAlgorithmOutput.h>
#include <vtkCommunicator.h>
#include <vtkMultiProcessController.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkStringArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTable.h>
#include <vtkVersionMacros.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDeformableMedialMesh);

namespace
{
/// The modified time of everything the fit depends on: this filter and all
/// upstream; unchanged by a new time request.
vtkMTimeType pipelineKey(vtkAlgorithm* algorithm)
{
  vtkDemandDrivenPipeline* executive =
    vtkDemandDrivenPipeline::SafeDownCast(algorithm->GetExecutive());
  return executive ? executive->GetPipelineMTime() : algorithm->GetMTime();
}

/// The time the request asks for: that of the output port it came from
/// (FROM_OUTPUT_PORT), else the first of ports 0 and 1 that has one. The
/// requesting port comes first because the other port keeps the time of its
/// own last request, which may be another frame's.
bool requestedTime(vtkInformation* request, vtkInformationVector* outputVector, double& t)
{
  if (request && request->Has(vtkExecutive::FROM_OUTPUT_PORT()))
  {
    const int from = request->Get(vtkExecutive::FROM_OUTPUT_PORT());
    if (from >= 0 && from < outputVector->GetNumberOfInformationObjects())
    {
      vtkInformation* outInfo = outputVector->GetInformationObject(from);
      if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
      {
        t = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
        return true;
      }
    }
  }
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(port);
    if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
    {
      t = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
      return true;
    }
  }
  return false;
}

/// The time of the data the input port holds now, if it has any.
bool heldTime(vtkInformation* inInfo, double& t)
{
  vtkDataObject* data = inInfo ? inInfo->Get(vtkDataObject::DATA_OBJECT()) : nullptr;
  if (!data || !data->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()))
  {
    return false;
  }
  t = data->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP());
  return true;
}

/// A fit in progress: one time step per pipeline pass, in `order` (the
/// reference frame first). Empty `order`: no fit in progress.
struct FitPasses
{
  std::vector<int> order;
  std::size_t next = 0; ///< index into order of the pass to run
  /// The fit's reference frame; with AutomaticReferenceFrame, -1 while the
  /// survey passes (one over every time step, in `order`) measure each
  /// frame's extent, then the frame chosen.
  int referenceFrame = 0;
  /// The spheres the sequence places (SequencePlacedSpheres), as the
  /// reference frame's pass decided (0 where the smaller transform lost a
  /// part of the shape).
  int placedSpheres = 0;
  std::vector<double> extents; ///< of the frames surveyed so far
  bool distributionChecked = false; ///< the one MPI reduction of a fit is done
  /// The surface is split over the MPI ranks: every pass gathers it whole on
  /// the first rank (SplitPass), and each rank keeps its own piece here.
  bool split = false;
  std::vector<vtkSmartPointer<vtkPolyData>> pieces;
  dmat::MedialMesh reference;
  std::unique_ptr<dmat::SequenceFit> sequence; ///< without a target
  std::unique_ptr<dmat::RefinedSequence> refined; ///< with one, after the last pass
  /// Each time step's surface, kept on its pass: output 1 of every time step
  /// once the fit is complete.
  dmat_vtk::FrameSurfaces surfaces;
  std::chrono::steady_clock::time_point start; ///< when the fit began
  bool timedOut = false;                       ///< FitTimeLimit passed
  bool threadsNoted = false; ///< a clamped NumberOfThreads is warned of once a fit

  bool active() const { return !order.empty(); }
  bool surveying() const { return referenceFrame < 0; }
  int frame() const { return order[next]; }
};

/// The last fit's outcome, valid while the pipeline's modified time is `key`:
/// its result, or the error it ended with.
struct FitCache
{
  bool valid = false;
  vtkMTimeType key = 0;
  std::string error; ///< non-empty: the fit failed with this message
  /// An MPI rank after the first with an empty piece (or whose split fit
  /// failed on the first rank, which reports it): empty outputs, no error.
  bool emptyPiece = false;
  /// A split fit (FitPasses::split): each rank serves its own piece of every
  /// time step, its vertex errors looked up by global point id; the medial
  /// mesh and the table are on the first rank only (`follower` elsewhere).
  bool split = false;
  bool follower = false;
  std::vector<vtkSmartPointer<vtkPolyData>> pieces;
  dmat::MedialMesh reference;
  dmat::SequenceResult result;
  /// Every time step's surface: scrubbing serves them without asking
  /// upstream for the frame again.
  dmat_vtk::FrameSurfaces surfaces;
  /// With a target: spheres against error, one step per refinement round
  /// (the first the unrefined fit); empty without one.
  std::vector<dmat::RefinementStep> refinementSteps;
  /// The 99th percentile of all frames' vertex errors, in % of the diagonal.
  double percentile99 = 0.0;
};

/// The 99th percentile (nearest rank) of every frame's vertex errors, as a
/// fraction of the reference frame's diagonal: a colour range that a few
/// outlying vertices do not stretch and that holds for every frame.
double sequencePercentile99(const dmat::SequenceResult& result)
{
  std::vector<double> errors;
  for (const dmat::FrameResult& frame : result.frames)
  {
    // Unreferenced vertices have NaN errors (not surface, not fitted).
    std::copy_if(frame.vertexErrors.begin(), frame.vertexErrors.end(), std::back_inserter(errors),
      [](double e) { return std::isfinite(e); });
  }
  if (errors.empty() || !(result.referenceDiagonal > 0.0))
  {
    return 0.0;
  }
  const std::size_t rank = static_cast<std::size_t>(0.99 * static_cast<double>(errors.size() - 1));
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(rank), errors.end());
  return errors[rank] / result.referenceDiagonal;
}

/// The FitCount field array, shared by the three outputs.
vtkSmartPointer<vtkIntArray> fitCountArray(int fitCount)
{
  auto array = vtkSmartPointer<vtkIntArray>::New();
  array->SetName("FitCount");
  array->InsertNextValue(fitCount);
  return array;
}
} // namespace

struct vtkDeformableMedialMesh::Internals
{
  std::vector<double> times; ///< input time steps; empty: one static frame
  int requestedIndex = 0;    ///< the time step downstream asked for
  FitPasses passes;
  FitCache cache;

  int frameCount() const { return std::max<int>(1, static_cast<int>(times.size())); }

  /// The time step nearest to t (0 for a static input).
  int indexOf(double t) const
  {
    if (times.empty())
    {
      return 0;
    }
    const auto it = std::lower_bound(times.begin(), times.end(), t);
    if (it == times.end())
    {
      return static_cast<int>(times.size()) - 1;
    }
    if (it != times.begin() && (t - *(it - 1)) <= (*it - t))
    {
      return static_cast<int>(it - times.begin()) - 1;
    }
    return static_cast<int>(it - times.begin());
  }
};

namespace
{
/// With a target, the share of the progress bar of the passes that only
/// keep the time steps (the fit and refinement after them take the rest).
constexpr double kKeepingShare = 0.1;

/// The refinement properties' rule: targets finite and >= 0, the budget 0
/// or a sphere count. Empty when valid, else the error.
std::string refinementError(double targetError, double targetMeanError, int maximumSpheres)
{
  for (const auto& [name, value] : {std::pair<const char*, double>{"TargetError", targetError},
         std::pair<const char*, double>{"TargetMeanError", targetMeanError}})
  {
    if (!std::isfinite(value) || value < 0.0)
    {
      char got[32];
      std::snprintf(got, sizeof got, "%g", value);
      return std::string(name) + " must be 0 (no refinement) or a positive fraction of the " +
        "reference frame's bounding-box diagonal, got " + got;
    }
  }
  if (maximumSpheres != 0 && !dmat::targetSpheresError(maximumSpheres).empty())
  {
    return "MaximumNumberOfSpheres must be 0 (twice the reference's spheres) or " +
      dmat::targetSpheresError(maximumSpheres);
  }
  return {};
}

/// The ReferenceFrame policy, in one place: a 0-based time step of the
/// input, never clamped. Empty when valid, else the error.
std::string referenceFrameError(int referenceFrame, int frameCount)
{
  if (referenceFrame >= 0 && referenceFrame < frameCount)
  {
    return {};
  }
  return "ReferenceFrame " + std::to_string(referenceFrame) +
    " is out of range: the input has " + std::to_string(frameCount) + " time steps";
}
} // namespace

vtkDeformableMedialMesh::vtkDeformableMedialMesh()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
}

vtkDeformableMedialMesh::~vtkDeformableMedialMesh() = default;

vtkExecutive* vtkDeformableMedialMesh::CreateDefaultExecutive()
{
  return vtkMultiPassExecutive::New();
}

void vtkDeformableMedialMesh::SetExecutive(vtkExecutive* executive)
{
  this->Superclass::SetExecutive(executive);
  if (auto* multiPass = vtkMultiPassExecutive::SafeDownCast(executive))
  {
    multiPass->SetInputFailedCallback([this]() { this->InputFailedDuringFit(); });
  }
}

void vtkDeformableMedialMesh::SetReferenceMedialMeshConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

int vtkDeformableMedialMesh::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  if (port == 0)
  {
    // A volume mesh or a multiblock gives its outer surface: the whole
    // composite dataset comes in (no iteration over its blocks).
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  }
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkDeformableMedialMesh::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 2 ? "vtkTable" : "vtkPolyData");
  return 1;
}

int vtkDeformableMedialMesh::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  Internals& in = *this->Internal;
  in.times.clear();
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const double* steps = inInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    in.times.assign(
      steps, steps + inInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  }
  for (int port = 0; port < 3; ++port)
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(port);
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    // The medial mesh and the surface follow time; the per-frame table does not.
    if (port < 2 && !in.times.empty())
    {
      outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), in.times.data(),
        static_cast<int>(in.times.size()));
      const double range[2] = {in.times.front(), in.times.back()};
      outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    }
  }
  return 1;
}

int vtkDeformableMedialMesh::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  double t = 0.0;
  in.requestedIndex = requestedTime(request, outputVector, t) ? in.indexOf(t) : 0;
  if (!in.passes.active() && !(in.cache.valid && in.cache.key == pipelineKey(this)))
  {
    this->BeginFit();
  }
  // During a fit the input is the pass's time step. After it every time step
  // is served from the cache: the input is asked for the time it already
  // holds (whichever that is: another consumer may have moved it), so that it
  // does not execute again.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (!in.times.empty())
  {
    double held = 0.0;
    if (in.passes.active() || !heldTime(inInfo, held))
    {
      held = in.times[in.passes.active() ? in.passes.frame() : in.requestedIndex];
    }
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), held);
  }
  // A temporal reference medial mesh is taken at the reference frame's time.
  vtkInformation* refInfo = inputVector[1]->GetInformationObject(0);
  const int referenceFrame = in.passes.active() ? in.passes.referenceFrame : this->ReferenceFrame;
  if (refInfo && refInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()) &&
    !in.times.empty() && referenceFrameError(referenceFrame, in.frameCount()).empty())
  {
    refInfo->Set(
      vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), in.times[referenceFrame]);
  }
  return 1;
}

void vtkDeformableMedialMesh::BeginFit()
{
  Internals& in = *this->Internal;
  // An abort ended an earlier fit; VTK leaves the flag set, so clear it for
  // this one.
  this->SetAbortExecute(0);
  in.passes = FitPasses{};
  in.passes.start = std::chrono::steady_clock::now();
  in.passes.surfaces.reset(in.frameCount());
  in.cache = FitCache{};
  std::string error = dmat::threadCountError("NumberOfThreads", this->NumberOfThreads);
  if (error.empty())
  {
    error = refinementError(this->TargetError, this->TargetMeanError, this->MaximumNumberOfSpheres);
  }
  if (error.empty() && !(this->SequencePlacedSpheres >= 0.0 && this->SequencePlacedSpheres <= 0.5))
  {
    char got[32];
    std::snprintf(got, sizeof got, "%g", this->SequencePlacedSpheres);
    error = std::string("SequencePlacedSpheres must be a fraction in [0, 0.5] of NumberOfSpheres, "
                        "got ") + got;
  }
  if (!error.empty())
  {
    // Reported below, before any pass.
  }
  else if (this->AutomaticReferenceFrame)
  {
    if (this->GetNumberOfInputConnections(1) > 0 || !this->ReferenceMedialMeshFileName.empty())
    {
      error = "AutomaticReferenceFrame chooses the frame the filter computes the reference "
              "medial mesh on; a given reference medial mesh (input or file) is tied to the "
              "frame it was made on: set ReferenceFrame to that frame instead";
    }
    else if (in.frameCount() < 1)
    {
      error = "AutomaticReferenceFrame: the input has no time steps";
    }
  }
  else
  {
    error = referenceFrameError(this->ReferenceFrame, in.frameCount());
  }
  if (!error.empty())
  {
    // No pass runs; RequestData reports the cached error.
    this->EndFitWithError(error);
    return;
  }
  if (this->AutomaticReferenceFrame)
  {
    in.passes.referenceFrame = -1;
    for (int k = 0; k < in.frameCount(); ++k)
    {
      in.passes.order.push_back(k);
    }
    return;
  }
  in.passes.referenceFrame = this->ReferenceFrame;
  in.passes.order = dmat::fitOrder(this->ReferenceFrame, in.frameCount());
}

namespace
{
std::string sphereCount(const dmat::MedialMesh& mesh)
{
  return std::to_string(mesh.sphereCount()) + " spheres";
}

/// The reference medial mesh of a fit, and in `inUse` which it is: the
/// ReferenceMedialMesh input; without one the .ma file `fileName`; without
/// that the medial axis transform of the reference frame's surface.
dmat::MedialMesh referenceMedialMesh(vtkPolyData* referenceInput, const std::string& fileName,
  const dmat::TriangleSurface& referenceSurface, int referenceFrame, int numberOfSpheres,
  double placedFraction, const std::function<bool()>& cancelled, std::string& inUse,
  int& placedSpheres)
{
  placedSpheres = 0;
  if (referenceInput)
  {
    dmat::MedialMesh mesh;
    std::string error;
    if (!dmat_vtk::toMedialMesh(referenceInput, mesh, error))
    {
      throw std::invalid_argument("ReferenceMedialMesh: " + error);
    }
    inUse = "the connected Reference Medial Mesh (" + sphereCount(mesh) + ")" +
      (fileName.empty() ? "" : "; the file name is not used");
    return mesh;
  }
  if (!fileName.empty())
  {
    dmat::MedialMesh mesh = dmat::readMaFile(fileName); // throws, naming file and line
    inUse = std::filesystem::path(fileName).filename().string() + " (" + sphereCount(mesh) + ")";
    return mesh;
  }
  dmat::MedialAxisParameters mat;
  mat.targetSpheres = numberOfSpheres;
  const std::string spheres = dmat::targetSpheresError(numberOfSpheres);
  if (!spheres.empty())
  {
    throw std::invalid_argument("NumberOfSpheres: the medial axis transform needs " + spheres);
  }
  // The spheres placed by the sequence are split in after the fit
  // (FitToTarget); the transform makes the others.
  dmat::PlacementReference placement =
    dmat::placementReference(referenceSurface, mat, placedFraction, cancelled);
  placedSpheres = placement.placedSpheres;
  dmat::MedialMesh mesh = std::move(placement.mesh);
  inUse = "computed on time step " + std::to_string(referenceFrame) +
    " by the medial axis transform (" + sphereCount(mesh) + ")";
  if (placement.lostPart)
  {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.2f", placement.reducedError / placement.fullError);
    inUse += "; none placed by the sequence: the transform with " +
      std::to_string(placement.reducedSpheres) + " spheres lost a part of the shape (mean error " +
      ratio + "x)";
  }
  return mesh;
}

/// The vertex errors of a closed surface mean something; a surface with
/// small holes (horse-gallop's hoof: 19 of its 25,000 edges) is fitted as if
/// closed, a larger opening or a non-manifold edge is an error.
std::string closedSurfaceError(vtkPolyData* surface)
{
  const dmat_vtk::SurfaceClosure closure = dmat_vtk::surfaceClosure(surface);
  const long long edges = 3 * static_cast<long long>(surface->GetNumberOfCells()) / 2;
  if (closure.nonManifoldEdges > 0)
  {
    return "the surface is not a closed triangle surface: " +
      std::to_string(closure.nonManifoldEdges) + " edges belong to three or more triangles";
  }
  if (closure.boundaryEdges > std::max<long long>(1, edges / 100))
  {
    return "the surface is not a closed triangle surface: " +
      std::to_string(closure.boundaryEdges) + " of its about " + std::to_string(edges) +
      " edges are on a boundary (more than 1 %)";
  }
  return {};
}
} // namespace

bool vtkDeformableMedialMesh::FitCancelled()
{
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 3, 0)
  // VTK 9.3 (ParaView 5.12): CheckAbort also sees the GUI's stop button.
  if (this->CheckAbort())
  {
    return true;
  }
#endif
  if (this->GetAbortExecute() != 0)
  {
    return true;
  }
  FitPasses& passes = this->Internal->passes;
  if (this->FitTimeLimit > 0.0 &&
    std::chrono::duration<double>(std::chrono::steady_clock::now() - passes.start).count() >
      this->FitTimeLimit)
  {
    passes.timedOut = true;
    return true;
  }
  return false;
}

namespace
{
/// The triangle surface of the input at port 0 (see dmatSurfaceExtraction.h).
vtkSmartPointer<vtkPolyData> inputSurface(vtkInformationVector* input, std::string& error)
{
  vtkInformation* info = input->GetInformationObject(0);
  vtkDataObject* data = info ? info->Get(vtkDataObject::DATA_OBJECT()) : nullptr;
  bool extracted = false;
  return dmat_vtk::triangleSurfaceOf(data, extracted, error);
}
} // namespace

vtkDeformableMedialMesh::PassOutcome vtkDeformableMedialMesh::FitPass(
  vtkInformationVector** inputVector)
{
  Internals& in = *this->Internal;
  FitPasses& passes = in.passes;
  std::string error;
  vtkSmartPointer<vtkPolyData> input = inputSurface(inputVector[0], error);
  // Under MPI (pvbatch, pvserver) each rank is asked for its piece. A serial
  // reader (OBJ, .pvd of single pieces) gives rank 0 the whole surface and
  // the others nothing: they have nothing to fit and say nothing. A surface
  // split over the ranks (a distributed reader, Redistribute DataSet) is not
  // fitted piece by piece (that would be a wrong answer): on the first pass
  // every rank learns (one reduction) whether a rank after the first holds
  // points, and if one does every pass gathers the pieces whole onto the
  // first rank (SplitPass).
  const int piece = this->GetOutputInformation(0)->Get(
    vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  if (!passes.distributionChecked)
  {
    passes.distributionChecked = true;
    passes.split = dmat_vtk::isSplitOverRanks(
      vtkMultiProcessController::GetGlobalController(), piece, input);
    passes.pieces.assign(static_cast<std::size_t>(in.frameCount()), nullptr);
  }
  if (passes.split)
  {
    return this->SplitPass(input, vtkPolyData::GetData(inputVector[1], 0));
  }
  if (dmat_vtk::isEmptyLaterPiece(this->GetOutputInformation(0), input))
  {
    in.passes = FitPasses{};
    in.cache = FitCache{};
    in.cache.valid = true;
    in.cache.key = pipelineKey(this);
    in.cache.emptyPiece = true;
    return PassOutcome::Failed;
  }
  return this->FitSurface(input, error, vtkPolyData::GetData(inputVector[1], 0));
}

vtkDeformableMedialMesh::PassOutcome vtkDeformableMedialMesh::FitSurface(
  vtkPolyData* input, const std::string& inputError, vtkPolyData* referenceInput)
{
  Internals& in = *this->Internal;
  FitPasses& passes = in.passes;
  const int frame = passes.frame();
  std::string error = inputError;
  dmat::TriangleSurface surface;
  if (!input || !dmat_vtk::toTriangleSurface(input, surface, error))
  {
    this->EndFitWithError("Input time step " + std::to_string(frame) + ": " + error);
    return PassOutcome::Failed;
  }
  if (passes.next == 0)
  {
    error = closedSurfaceError(input);
    if (!error.empty())
    {
      this->EndFitWithError("Input time step " + std::to_string(frame) + ": " + error);
      return PassOutcome::Failed;
    }
  }
  const auto cancelled = [this]() { return this->FitCancelled(); };
  if (passes.surveying())
  {
    return this->SurveyPass(surface);
  }
  try
  {
    if (passes.next == 0)
    {
      // The reference frame's pass sets the fit up.
      passes.reference = referenceMedialMesh(referenceInput,
        this->ReferenceMedialMeshFileName, surface, passes.referenceFrame, this->NumberOfSpheres,
        this->PlacedSpheres() > 0 ? this->SequencePlacedSpheres : 0.0, cancelled,
        this->ReferenceInUse, passes.placedSpheres);
      if (this->AutomaticReferenceFrame)
      {
        this->ReferenceInUse += "; time step " + std::to_string(passes.referenceFrame) +
          " chosen automatically, the most extended pose";
      }
      const dmat::FitParameters parameters = this->SolverParameters();
      if (!this->Refines())
      {
        passes.sequence = std::make_unique<dmat::SequenceFit>(
          passes.reference, surface, passes.referenceFrame, in.frameCount(), parameters);
        this->WarnOfUnreferencedPoints(
          passes.sequence->result().unreferencedVertices, surface.vertices.size());
      }
    }
    if (passes.sequence)
    {
      passes.sequence->fitFrame(frame, surface, cancelled);
    }
  }
  catch (const dmat::FitCancelled&)
  {
    return this->StoppedPass(", on time step " + std::to_string(frame) + " (" +
      std::to_string(passes.next) + " of " + std::to_string(passes.order.size()) +
      " time steps fitted); raise the limit (0: none) to fit the whole sequence.");
  }
  catch (const std::exception& e)
  {
    this->EndFitWithError(e.what());
    return PassOutcome::Failed;
  }
  passes.surfaces.keep(frame, input);
  ++passes.next;
  this->UpdateProgress((this->Refines() ? kKeepingShare : 1.0) *
    static_cast<double>(passes.next) / in.frameCount());
  if (passes.next < passes.order.size())
  {
    return PassOutcome::NextPass;
  }
  return this->Refines() ? this->FitToTarget() : PassOutcome::Completed;
}

vtkDeformableMedialMesh::PassOutcome vtkDeformableMedialMesh::SplitPass(
  vtkPolyData* piece, vtkPolyData* referenceInput)
{
  Internals& in = *this->Internal;
  FitPasses& passes = in.passes;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool first = controller->GetLocalProcessId() == 0;
  const int frame = passes.frame();
  // The piece is what this rank serves of the time step once the fit is
  // done; its cells may change from frame to frame, so it is kept whole.
  auto kept = vtkSmartPointer<vtkPolyData>::New();
  if (piece)
  {
    kept->DeepCopy(piece);
  }
  passes.pieces[static_cast<std::size_t>(frame)] = kept;
  std::string error;
  vtkSmartPointer<vtkPolyData> whole = dmat_vtk::gatherWholeSurface(controller, piece, error);
  PassOutcome outcome = PassOutcome::NextPass;
  if (first)
  {
    if (whole)
    {
      outcome = this->FitSurface(whole, "", referenceInput);
    }
    else
    {
      this->EndFitWithError("Input time step " + std::to_string(frame) +
        ": the surface is split over the MPI ranks and its pieces do not join: " + error);
      outcome = PassOutcome::Failed;
    }
  }
  // Every rank runs the first rank's passes: the same time steps in the same
  // order (which the automatic reference frame changes after its survey),
  // and the same end.
  int state[3] = {static_cast<int>(outcome), passes.referenceFrame, static_cast<int>(passes.next)};
  controller->Broadcast(state, 3, 0);
  if (first)
  {
    return outcome;
  }
  outcome = static_cast<PassOutcome>(state[0]);
  switch (outcome)
  {
    case PassOutcome::NextPass:
      if (state[1] != passes.referenceFrame)
      {
        passes.referenceFrame = state[1];
        passes.order = dmat::fitOrder(state[1], in.frameCount());
      }
      passes.next = static_cast<std::size_t>(state[2]);
      break;
    case PassOutcome::Completed:
      break;
    case PassOutcome::Aborted:
      // As on the first rank (AbortFit): the next update fits again on
      // every rank, so that none waits for another in a gather.
      break;
    case PassOutcome::Failed:
      // The first rank reports why; this one ends with empty outputs.
      in.passes = FitPasses{};
      in.cache = FitCache{};
      in.cache.valid = true;
      in.cache.key = pipelineKey(this);
      in.cache.emptyPiece = true;
      break;
  }
  return outcome;
}

void vtkDeformableMedialMesh::ShareSplitResult()
{
  Internals& in = *this->Internal;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool first = controller->GetLocalProcessId() == 0;
  dmat::SequenceResult& result = in.cache.result;
  long long sizes[2] = {static_cast<long long>(result.frames.size()),
    static_cast<long long>(result.correspondences.size())};
  controller->Broadcast(sizes, 2, 0);
  const std::size_t frames = static_cast<std::size_t>(sizes[0]);
  const std::size_t vertices = static_cast<std::size_t>(sizes[1]);
  std::vector<double> errors(frames * vertices + 2);
  std::vector<int> primitives(vertices);
  if (first)
  {
    for (std::size_t k = 0; k < frames; ++k)
    {
      std::copy(result.frames[k].vertexErrors.begin(), result.frames[k].vertexErrors.end(),
        errors.begin() + static_cast<std::ptrdiff_t>(k * vertices));
    }
    errors[frames * vertices] = result.referenceDiagonal;
    errors[frames * vertices + 1] = in.cache.percentile99;
    for (std::size_t i = 0; i < vertices; ++i)
    {
      primitives[i] = result.correspondences[i].primitive;
    }
  }
  controller->Broadcast(errors.data(), static_cast<vtkIdType>(errors.size()), 0);
  controller->Broadcast(primitives.data(), static_cast<vtkIdType>(vertices), 0);
  if (first)
  {
    return;
  }
  // What a rank after the first serves: its pieces' vertex errors.
  result.frames.assign(frames, dmat::FrameResult{});
  for (std::size_t k = 0; k < frames; ++k)
  {
    const auto begin = errors.begin() + static_cast<std::ptrdiff_t>(k * vertices);
    result.frames[k].vertexErrors.assign(begin, begin + static_cast<std::ptrdiff_t>(vertices));
  }
  result.referenceDiagonal = errors[frames * vertices];
  in.cache.percentile99 = errors[frames * vertices + 1];
  result.correspondences.assign(vertices, dmat::Correspondence{});
  for (std::size_t i = 0; i < vertices; ++i)
  {
    result.correspondences[i].primitive = primitives[i];
  }
}

int vtkDeformableMedialMesh::PlacedSpheres()
{
  const bool computed = this->GetNumberOfInputConnections(1) == 0 &&
    this->ReferenceMedialMeshFileName.empty();
  if (!computed || !(this->SequencePlacedSpheres >= 0.0 && this->SequencePlacedSpheres <= 0.5) ||
    !dmat::targetSpheresError(this->NumberOfSpheres).empty())
  {
    return 0;
  }
  return dmat::sequencePlacedSpheres(this->NumberOfSpheres, this->SequencePlacedSpheres);
}

vtkDeformableMedialMesh::PassOutcome vtkDeformableMedialMesh::FitToTarget()
{
  Internals& in = *this->Internal;
  FitPasses& passes = in.passes;
  dmat::RefinementTarget target;
  target.maxError = this->TargetError;
  target.meanError = this->TargetMeanError;
  target.sequencePlacedSpheres = passes.placedSpheres;
  // 0: the refinement's default, twice the reference's spheres and the
  // placed ones (all NumberOfSpheres).
  target.maxSpheres = this->MaximumNumberOfSpheres;
  dmat::FrameSource frames;
  frames.frameCount = in.frameCount();
  frames.load = [&passes](int k) {
    dmat::TriangleSurface surface;
    std::string error;
    if (!dmat_vtk::toTriangleSurface(passes.surfaces.surface(k).Get(), surface, error))
    {
      throw std::runtime_error("Input time step " + std::to_string(k) + ": " + error);
    }
    return surface;
  };
  dmat::SequenceCallbacks callbacks;
  callbacks.cancelled = [this]() { return this->FitCancelled(); };
  callbacks.progress = [this](double fraction, const std::string&) {
    this->UpdateProgress(kKeepingShare + (1.0 - kKeepingShare) * fraction);
  };
  try
  {
    passes.refined = std::make_unique<dmat::RefinedSequence>(dmat::fitSequenceToTarget(
      frames, passes.reference, passes.referenceFrame, this->SolverParameters(), target, callbacks));
  }
  catch (const dmat::FitCancelled&)
  {
    return this->StoppedPass(" while refining towards its target; raise the limit (0: none).");
  }
  catch (const std::exception& e)
  {
    this->EndFitWithError(e.what());
    return PassOutcome::Failed;
  }
  const dmat::RefinedSequence& refined = *passes.refined;
  this->WarnOfUnreferencedPoints(
    refined.fit.unreferencedVertices, refined.fit.correspondences.size());
  if (refined.placedSpheres > 0)
  {
    this->ReferenceInUse += "; " + std::to_string(refined.placedSpheres) + " of " +
      std::to_string(this->NumberOfSpheres) + " spheres placed by the sequence";
  }
  if (target.any())
  {
    this->ReferenceInUse += "; refined to " +
      std::to_string(refined.reference.sphereCount()) + " spheres: " + refined.message;
  }
  if (!refined.targetMet)
  {
    vtkWarningMacro(<< "The refinement stopped short of its target: " << refined.message);
  }
  return PassOutcome::Completed;
}

vtkDeformableMedialMesh::PassOutcome vtkDeformableMedialMesh::StoppedPass(
  const std::string& where)
{
  if (!this->Internal->passes.timedOut)
  {
    return PassOutcome::Aborted;
  }
  this->EndFitWithError("The fit stopped at its Fit Time Limit of " +
    std::to_string(this->FitTimeLimit) + " s" + where);
  return PassOutcome::Failed;
}

dmat::FitParameters vtkDeformableMedialMesh::SolverParameters() const
{
  return dmat_vtk::fitParameters({this->ARAPWeight, this->ARAPWeightAfterUpdates,
    this->MaxIterations, this->ConvergenceTolerance, this->OptimizeRadii,
    this->CorrespondenceRule});
}

void vtkDeformableMedialMesh::WarnOfUnreferencedPoints(int unreferenced, std::size_t points)
{
  if (unreferenced > 0)
  {
    vtkWarningMacro(<< unreferenced << " of the input's " << points
                    << " points are in no triangle: they are not fitted and not in the "
                       "bounding box the errors are relative to (their errors are NaN).");
  }
}

vtkDeformableMedialMesh::PassOutcome vtkDeformableMedialMesh::SurveyPass(
  const dmat::TriangleSurface& surface)
{
  // One frame's extent; after the last, the fit's passes from the frame
  // chosen. (The requested time step's surface is copied by its fit pass.)
  Internals& in = *this->Internal;
  FitPasses& passes = in.passes;
  try
  {
    passes.extents.push_back(dmat::principalExtent(surface));
  }
  catch (const std::exception& e)
  {
    this->EndFitWithError(
      "AutomaticReferenceFrame, time step " + std::to_string(passes.frame()) + ": " + e.what());
    return PassOutcome::Failed;
  }
  if (this->FitCancelled())
  {
    return this->StoppedPass(" while choosing the reference frame; raise the limit (0: none).");
  }
  // The survey is the first tenth of the progress bar.
  this->UpdateProgress(0.1 * static_cast<double>(passes.next + 1) / in.frameCount());
  ++passes.next;
  if (passes.next < passes.order.size())
  {
    return PassOutcome::NextPass;
  }
  passes.referenceFrame = dmat::mostExtendedFrame(passes.extents);
  passes.order = dmat::fitOrder(passes.referenceFrame, in.frameCount());
  passes.next = 0;
  return PassOutcome::NextPass;
}

void vtkDeformableMedialMesh::CompleteFit()
{
  Internals& in = *this->Internal;
  in.cache = FitCache{};
  in.cache.valid = true;
  if (in.passes.refined)
  {
    in.cache.reference = std::move(in.passes.refined->reference);
    in.cache.result = std::move(in.passes.refined->fit);
    in.cache.refinementSteps = std::move(in.passes.refined->steps);
  }
  else if (in.passes.sequence)
  {
    in.cache.reference = std::move(in.passes.reference);
    in.cache.result = in.passes.sequence->takeResult();
  }
  in.cache.surfaces = std::move(in.passes.surfaces);
  in.cache.percentile99 = 100.0 * sequencePercentile99(in.cache.result);
  if (in.passes.split)
  {
    // The first rank fitted; every rank serves its own pieces.
    in.cache.split = true;
    in.cache.follower =
      vtkMultiProcessController::GetGlobalController()->GetLocalProcessId() != 0;
    in.cache.pieces = std::move(in.passes.pieces);
    this->ShareSplitResult();
  }
  in.passes = FitPasses{};
  ++this->FitCount;
  // Consumers of the ports not asked for in this update may hold what an
  // aborted or failed fit served them (ParaView's table port does not follow
  // time, so a new time step alone would not reach it): a new modification
  // time makes them ask again. It is older than this execution's outputs, so
  // it does not make this filter execute again, and the cache key includes it.
  this->Modified();
  in.cache.key = std::max(pipelineKey(this), this->GetMTime());
}

int vtkDeformableMedialMesh::AbortFit(vtkInformation* request)
{
  Internals& in = *this->Internal;
  vtkWarningMacro("The fit was aborted at time step "
    << in.passes.frame()
    << "; the outputs stay empty, and the next update (at this or any time) fits again.");
  this->SetAbortExecute(0); // an abort ends this fit, not the later ones
  in.passes = FitPasses{};
  in.cache = FitCache{};
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  request->Set(vtkMultiPassExecutive::EXECUTION_ABORTED(), 1);
  return 1;
}

void vtkDeformableMedialMesh::EndFitWithError(const std::string& message)
{
  Internals& in = *this->Internal;
  this->ReferenceInUse = "none: the fit failed";
  in.passes = FitPasses{};
  in.cache = FitCache{};
  in.cache.valid = true;
  in.cache.key = pipelineKey(this);
  in.cache.error = message;
}

void vtkDeformableMedialMesh::InputFailedDuringFit()
{
  Internals& in = *this->Internal;
  if (!in.passes.active())
  {
    return;
  }
  const int frame = in.passes.frame();
  this->EndFitWithError("The input failed to produce time step " + std::to_string(frame) +
    " (its error is above); the fit stopped there.");
  vtkErrorMacro(<< in.cache.error);
}

int vtkDeformableMedialMesh::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  if (in.passes.active())
  {
    // This pass's parallel loops only: ParaView's own OpenMP setting is
    // restored when the pass returns.
    const dmat::ScopedThreadCount threads(this->NumberOfThreads);
    if (!in.passes.threadsNoted && !threads.choice().note.empty())
    {
      vtkWarningMacro(<< "NumberOfThreads: " << threads.choice().note);
    }
    in.passes.threadsNoted = true;
    switch (this->FitPass(inputVector))
    {
      case PassOutcome::NextPass:
        request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
        return 1;
      case PassOutcome::Aborted:
        return this->AbortFit(request);
      case PassOutcome::Failed:
        break;
      case PassOutcome::Completed:
        this->CompleteFit();
        break;
    }
    request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  }
  if (in.cache.emptyPiece)
  {
    vtkPolyData::GetData(outputVector, 0)->Initialize();
    vtkPolyData::GetData(outputVector, 1)->Initialize();
    vtkTable::GetData(outputVector, 2)->Initialize();
    return 1;
  }
  if (!in.cache.error.empty())
  {
    // Empty outputs, and success for the pipeline: a failed request would
    // leave ParaView's views showing the last good fit.
    vtkErrorMacro(<< in.cache.error);
    vtkPolyData::GetData(outputVector, 0)->Initialize();
    vtkPolyData::GetData(outputVector, 1)->Initialize();
    vtkTable::GetData(outputVector, 2)->Initialize();
    return 1;
  }
  vtkSmartPointer<vtkPolyData> surface = in.cache.split
    ? in.cache.pieces.at(static_cast<std::size_t>(in.requestedIndex))
    : in.cache.surfaces.surface(in.requestedIndex);
  if (in.cache.follower)
  {
    // A split fit: the medial mesh and the table are the first rank's.
    vtkPolyData::GetData(outputVector, 0)->Initialize();
    this->FillSurfaceOutput(vtkPolyData::GetData(outputVector, 1), surface);
    vtkTable::GetData(outputVector, 2)->Initialize();
    return 1;
  }
  if (!surface)
  {
    // Every fit pass keeps its surface; not reached unless that breaks.
    vtkErrorMacro(<< "Time step " << in.requestedIndex << " has no kept surface; refit.");
    return 0;
  }
  this->FillMedialMeshOutput(vtkPolyData::GetData(outputVector, 0));
  this->FillSurfaceOutput(vtkPolyData::GetData(outputVector, 1), surface);
  this->FillFrameErrorsOutput(vtkTable::GetData(outputVector, 2));
  return 1;
}

void vtkDeformableMedialMesh::FillMedialMeshOutput(vtkPolyData* output) const
{
  const Internals& in = *this->Internal;
  const dmat::FrameResult& fitted = in.cache.result.frames.at(in.requestedIndex);
  output->ShallowCopy(dmat_vtk::toPolyData(dmat::fittedMedialMesh(in.cache.reference, fitted)));
  output->GetFieldData()->AddArray(fitCountArray(this->FitCount));
  if (!in.times.empty())
  {
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), in.times[in.requestedIndex]);
  }
}

void vtkDeformableMedialMesh::FillSurfaceOutput(vtkPolyData* output, vtkPolyData* surface) const
{
  const Internals& in = *this->Internal;
  const dmat::SequenceResult& result = in.cache.result;
  const dmat::FrameResult& fitted = result.frames.at(in.requestedIndex);
  output->ShallowCopy(surface);
  // A split fit's piece: its points' errors are those of their global ids.
  const std::vector<long long> globalIds =
    in.cache.split ? dmat_vtk::globalPointIds(surface) : std::vector<long long>{};
  const auto vertexOf = [&globalIds](vtkIdType i) {
    return globalIds.empty() ? static_cast<std::size_t>(i)
                             : static_cast<std::size_t>(globalIds[static_cast<std::size_t>(i)]);
  };
  const vtkIdType n = in.cache.split ? surface->GetNumberOfPoints()
                                     : static_cast<vtkIdType>(fitted.vertexErrors.size());
  auto absolute = vtkSmartPointer<vtkDoubleArray>::New();
  absolute->SetName("ReconstructionError");
  absolute->SetNumberOfTuples(n);
  auto relative = vtkSmartPointer<vtkDoubleArray>::New();
  relative->SetName("RelativeReconstructionError");
  relative->SetNumberOfTuples(n);
  auto percent = vtkSmartPointer<vtkDoubleArray>::New();
  percent->SetName("ReconstructionErrorPercent");
  percent->SetNumberOfTuples(n);
  auto primitive = vtkSmartPointer<vtkIntArray>::New();
  primitive->SetName("PrimitiveId");
  primitive->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const std::size_t v = vertexOf(i);
    absolute->SetValue(i, fitted.vertexErrors[v]);
    relative->SetValue(i, fitted.vertexErrors[v] / result.referenceDiagonal);
    percent->SetValue(i, 100.0 * (fitted.vertexErrors[v] / result.referenceDiagonal));
    primitive->SetValue(i, result.correspondences[v].primitive);
  }
  output->GetPointData()->AddArray(absolute);
  output->GetPointData()->AddArray(primitive);
  output->GetPointData()->AddArray(relative);
  output->GetPointData()->AddArray(percent);
  output->GetPointData()->SetActiveScalars("RelativeReconstructionError");
  output->GetFieldData()->AddArray(fitCountArray(this->FitCount));
  // One colour range for every frame: the sequence's 99th percentile.
  auto percentile = vtkSmartPointer<vtkDoubleArray>::New();
  percentile->SetName("SequenceErrorPercentile99");
  percentile->InsertNextValue(in.cache.percentile99);
  output->GetFieldData()->AddArray(percentile);
  if (!in.times.empty())
  {
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), in.times[in.requestedIndex]);
  }
}

void vtkDeformableMedialMesh::FillFrameErrorsOutput(vtkTable* output) const
{
  const Internals& in = *this->Internal;
  const int count = in.frameCount();
  output->Initialize();
  const auto column = [&](auto array, const char* name) {
    array->SetName(name);
    array->SetNumberOfTuples(count);
    output->AddColumn(array);
    return array;
  };
  auto frameColumn = column(vtkSmartPointer<vtkIntArray>::New(), "Frame");
  auto timeColumn = column(vtkSmartPointer<vtkDoubleArray>::New(), "Time");
  auto meanColumn = column(vtkSmartPointer<vtkDoubleArray>::New(), "MeanError");
  auto rmsColumn = column(vtkSmartPointer<vtkDoubleArray>::New(), "RMSError");
  auto maxColumn = column(vtkSmartPointer<vtkDoubleArray>::New(), "MaxError");
  auto iterationColumn = column(vtkSmartPointer<vtkIntArray>::New(), "Iterations");
  auto energyColumn = column(vtkSmartPointer<vtkDoubleArray>::New(), "Energy");
  // 1 where stage 2 ran away and the frame kept its stage-1 fit.
  auto droppedColumn = column(vtkSmartPointer<vtkIntArray>::New(), "Stage2Dropped");
  // How each frame was fitted (dmat-fit's errors.csv has the same): its
  // start ("transferred": the reference mesh carried to the frame, or
  // "neighbour": the neighbouring frame's fit), the footprint rounds run and
  // the one kept (0: the start itself), and the safeguards that fired.
  auto startColumn = column(vtkSmartPointer<vtkStringArray>::New(), "Start");
  auto roundsColumn = column(vtkSmartPointer<vtkIntArray>::New(), "Rounds");
  auto keptColumn = column(vtkSmartPointer<vtkIntArray>::New(), "KeptRound");
  auto strongColumn = column(vtkSmartPointer<vtkIntArray>::New(), "StrongPriorRefit");
  auto otherStartColumn = column(vtkSmartPointer<vtkIntArray>::New(), "OtherStartTaken");
  auto retriesColumn = column(vtkSmartPointer<vtkIntArray>::New(), "Stage2DampingRetries");
  // The same errors in % of the diagonal, for the chart.
  auto meanPercentColumn = column(vtkSmartPointer<vtkDoubleArray>::New(), "MeanErrorPercent");
  auto rmsPercentColumn = column(vtkSmartPointer<vtkDoubleArray>::New(), "RMSErrorPercent");
  auto maxPercentColumn = column(vtkSmartPointer<vtkDoubleArray>::New(), "MaxErrorPercent");
  for (int k = 0; k < count; ++k)
  {
    const dmat::FrameResult& f = in.cache.result.frames[k];
    frameColumn->SetValue(k, k);
    timeColumn->SetValue(k, in.times.empty() ? 0.0 : in.times[k]);
    meanColumn->SetValue(k, f.errors.mean);
    rmsColumn->SetValue(k, f.errors.rms);
    maxColumn->SetValue(k, f.errors.max);
    iterationColumn->SetValue(k, f.iterations);
    energyColumn->SetValue(k, f.energy);
    droppedColumn->SetValue(k, f.stage2Rejected ? 1 : 0);
    startColumn->SetValue(k, dmat::frameStartName(f.start));
    roundsColumn->SetValue(k, f.rounds);
    keptColumn->SetValue(k, f.keptRound + 1);
    strongColumn->SetValue(k, f.strongPriorRefit ? 1 : 0);
    otherStartColumn->SetValue(k, f.otherStartTaken ? 1 : 0);
    retriesColumn->SetValue(k, f.dampingRetries);
    meanPercentColumn->SetValue(k, 100.0 * f.errors.mean);
    rmsPercentColumn->SetValue(k, 100.0 * f.errors.rms);
    maxPercentColumn->SetValue(k, 100.0 * f.errors.max);
  }
  output->GetFieldData()->AddArray(fitCountArray(this->FitCount));
  this->AddRefinementSteps(output->GetFieldData());
}

void vtkDeformableMedialMesh::AddRefinementSteps(vtkFieldData* fieldData) const
{
  const std::vector<dmat::RefinementStep>& steps = this->Internal->cache.refinementSteps;
  if (steps.empty())
  {
    return;
  }
  const auto add = [&](auto array, const char* name, auto value) {
    array->SetName(name);
    array->SetNumberOfTuples(static_cast<vtkIdType>(steps.size()));
    for (std::size_t i = 0; i < steps.size(); ++i)
    {
      array->SetValue(static_cast<vtkIdType>(i), value(steps[i]));
    }
    fieldData->AddArray(array);
  };
  using Step = dmat::RefinementStep;
  add(vtkSmartPointer<vtkIntArray>::New(), "RefinementSpheres", [](const Step& s) { return s.spheres; });
  add(vtkSmartPointer<vtkDoubleArray>::New(), "RefinementMeanAverage",
    [](const Step& s) { return s.averageMean; });
  add(vtkSmartPointer<vtkDoubleArray>::New(), "RefinementMeanWorst",
    [](const Step& s) { return s.worstMean; });
  add(vtkSmartPointer<vtkDoubleArray>::New(), "RefinementMaxAverage",
    [](const Step& s) { return s.averageMax; });
  add(vtkSmartPointer<vtkDoubleArray>::New(), "RefinementMaxWorst",
    [](const Step& s) { return s.worstMax; });
}

void vtkDeformableMedialMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ReferenceFrame: " << this->ReferenceFrame << "\n"
     << indent << "AutomaticReferenceFrame: " << this->AutomaticReferenceFrame << "\n"
     << indent << "NumberOfSpheres: " << this->NumberOfSpheres << "\n"
     << indent << "SequencePlacedSpheres: " << this->SequencePlacedSpheres << "\n"
     << indent << "ARAPWeight: " << this->ARAPWeight << "\n"
     << indent << "ARAPWeightAfterUpdates: " << this->ARAPWeightAfterUpdates << "\n"
     << indent << "MaxIterations: " << this->MaxIterations << "\n"
     << indent << "ConvergenceTolerance: " << this->ConvergenceTolerance << "\n"
     << indent << "OptimizeRadii: " << this->OptimizeRadii << "\n"
     << indent << "CorrespondenceRule: " << this->CorrespondenceRule << "\n"
     << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n"
     << indent << "ReferenceMedialMeshFileName: " << this->ReferenceMedialMeshFileName << "\n"
     << indent << "ReferenceInUse: " << this->ReferenceInUse << "\n"
     << indent << "FitTimeLimit: " << this->FitTimeLimit << "\n"
     << indent << "FitCount: " << this->FitCount << "\n";
}
