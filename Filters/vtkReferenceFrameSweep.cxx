#include "vtkReferenceFrameSweep.h"

#include "dmatFitSettings.h"
#include "dmatPieceGathering.h"
#include "dmatSurfaceExtraction.h"
#include "dmatVTKConversion.h"
#include "vtkMultiPassExecutive.h"

#include "dmat/MedialAxisTransform.h"
#include "dmat/ReconstructionError.h"
#include "dmat/Refinement.h"
#include "dmat/SequencePlacement.h"
#include "dmat/SequenceFitter.h"
#include "dmat/Threads.h"
#include "dmat/UnreferencedVertices.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkMultiProcessController.h>
#include <vtkMultiProcessStream.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <chrono>
#include <stdexcept>
#include <string>

vtkStandardNewMacro(vtkReferenceFrameSweep);

namespace
{
using Clock = std::chrono::steady_clock;

/// One job of the sweep: a fit from a reference frame, or a frame's own
/// medial axis transform (the baseline).
struct Job
{
  bool baseline = false;
  int frame = 0; ///< the reference frame, or the baseline's frame
};

/// What a job gives (on the rank that did it, then on the first).
struct JobResult
{
  Job job;
  int rank = 0;
  double seconds = 0.0;
  int spheres = 0;
  std::string failure; ///< non-empty: the job failed with this message
  std::vector<dmat::FrameResult> frames; ///< a fit's, errors and counts only
  dmat::ErrorStats baseline;             ///< a baseline's, relative to its diagonal
  double diagonal = 0.0;
};

void write(vtkMultiProcessStream& stream, const JobResult& r)
{
  stream << r.job.baseline << r.job.frame << r.rank << r.seconds << r.spheres << r.failure
         << static_cast<int>(r.frames.size());
  for (const dmat::FrameResult& f : r.frames)
  {
    stream << f.errors.mean << f.errors.rms << f.errors.max << f.iterations << f.energy
           << f.stage2Rejected;
  }
  stream << r.baseline.mean << r.baseline.rms << r.baseline.max << r.diagonal;
}

JobResult read(vtkMultiProcessStream& stream)
{
  JobResult r;
  int frames = 0;
  stream >> r.job.baseline >> r.job.frame >> r.rank >> r.seconds >> r.spheres >> r.failure >>
    frames;
  r.frames.resize(static_cast<std::size_t>(frames));
  for (dmat::FrameResult& f : r.frames)
  {
    stream >> f.errors.mean >> f.errors.rms >> f.errors.max >> f.iterations >> f.energy >>
      f.stage2Rejected;
  }
  stream >> r.baseline.mean >> r.baseline.rms >> r.baseline.max >> r.diagonal;
  return r;
}

/// The frames from the first rank to every other (collective).
void broadcastFrames(vtkMultiProcessController* controller, std::vector<dmat::TriangleSurface>& frames)
{
  long long count = static_cast<long long>(frames.size());
  controller->Broadcast(&count, 1, 0);
  frames.resize(static_cast<std::size_t>(count));
  for (dmat::TriangleSurface& surface : frames)
  {
    long long sizes[2] = {static_cast<long long>(surface.vertices.size()),
      static_cast<long long>(surface.triangles.size())};
    controller->Broadcast(sizes, 2, 0);
    surface.vertices.resize(static_cast<std::size_t>(sizes[0]));
    surface.triangles.resize(static_cast<std::size_t>(sizes[1]));
    // Vec3 and the triangles' index triples are contiguous: sent as they are.
    controller->Broadcast(
      surface.vertices.empty() ? nullptr : surface.vertices.front().data(), 3 * sizes[0], 0);
    controller->Broadcast(
      surface.triangles.empty() ? nullptr : surface.triangles.front().data(), 3 * sizes[1], 0);
  }
}
} // namespace

struct vtkReferenceFrameSweep::Internals
{
  std::vector<double> times;
  bool collecting = false; ///< passes over the time steps in progress
  std::size_t next = 0;    ///< the time step of the next pass
  bool split = false;      ///< the surface is split over the ranks
  std::vector<dmat::TriangleSurface> frames; ///< on the first rank until Sweep
  std::string error;       ///< the first rank's: the sweep cannot run

  std::size_t frameCount() const { return times.empty() ? 1 : times.size(); }
};

vtkReferenceFrameSweep::vtkReferenceFrameSweep()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(2);
}

vtkReferenceFrameSweep::~vtkReferenceFrameSweep() = default;

vtkExecutive* vtkReferenceFrameSweep::CreateDefaultExecutive()
{
  return vtkMultiPassExecutive::New();
}

void vtkReferenceFrameSweep::SetExecutive(vtkExecutive* executive)
{
  this->Superclass::SetExecutive(executive);
  if (auto* multiPass = vtkMultiPassExecutive::SafeDownCast(executive))
  {
    // The input failed on a pass (its error is above): the next update
    // starts again from the first time step.
    multiPass->SetInputFailedCallback([this]() {
      this->Internal->collecting = false;
      this->Internal->frames.clear();
    });
  }
}

void vtkReferenceFrameSweep::SetReferenceFrames(int count, const int* frames)
{
  std::vector<int> given(frames, frames + std::max(count, 0));
  if (given != this->ReferenceFrames)
  {
    this->ReferenceFrames = std::move(given);
    this->Modified();
  }
}

void vtkReferenceFrameSweep::SetNumberOfReferenceFrames(int count)
{
  if (static_cast<int>(this->ReferenceFrames.size()) != std::max(count, 0))
  {
    this->ReferenceFrames.resize(static_cast<std::size_t>(std::max(count, 0)), 0);
    this->Modified();
  }
}

void vtkReferenceFrameSweep::SetReferenceFrame(int index, int frame)
{
  if (index >= 0 && index < static_cast<int>(this->ReferenceFrames.size()) &&
    this->ReferenceFrames[static_cast<std::size_t>(index)] != frame)
  {
    this->ReferenceFrames[static_cast<std::size_t>(index)] = frame;
    this->Modified();
  }
}

int vtkReferenceFrameSweep::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

int vtkReferenceFrameSweep::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  Internals& in = *this->Internal;
  in.times.clear();
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const double* steps = inInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    in.times.assign(steps, steps + inInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  }
  // The tables hold every time step: they do not follow time.
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(port);
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  }
  return 1;
}

int vtkReferenceFrameSweep::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  Internals& in = *this->Internal;
  if (!in.times.empty())
  {
    const std::size_t step = in.collecting ? in.next : 0;
    inputVector[0]->GetInformationObject(0)->Set(
      vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), in.times[step]);
  }
  return 1;
}

namespace
{
/// The properties' errors (empty: none); the same on every rank.
std::string propertyError(const std::vector<int>& references, std::size_t frames, int stride,
  int spheres, double placedFraction, int rule, int threads)
{
  for (int r : references)
  {
    if (r < 0 || static_cast<std::size_t>(r) >= frames)
    {
      return "ReferenceFrames: " + std::to_string(r) + " is not a time step of the input (0 to " +
        std::to_string(frames - 1) + ")";
    }
  }
  if (stride < 0)
  {
    return "BaselineStride must be 0 (no baseline) or positive, not " + std::to_string(stride);
  }
  const std::string sphereError = dmat::targetSpheresError(spheres);
  if (!sphereError.empty())
  {
    return "NumberOfSpheres: the medial axis transform needs " + sphereError;
  }
  if (!(placedFraction >= 0.0 && placedFraction <= 0.5))
  {
    return "SequencePlacedSpheres must be a fraction in [0, 0.5] of NumberOfSpheres, got " +
      std::to_string(placedFraction);
  }
  if (rule != 0 && rule != 1)
  {
    return "CorrespondenceRule must be 0 (squared distance) or 1 (signed distance)";
  }
  return dmat::threadCountError("NumberOfThreads", threads);
}
} // namespace

bool vtkReferenceFrameSweep::CollectFrame(vtkInformationVector** inputVector)
{
  Internals& in = *this->Internal;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool first = !controller || controller->GetLocalProcessId() == 0;
  const std::size_t frame = in.next;
  std::string error;
  bool extracted = false;
  vtkSmartPointer<vtkPolyData> input = dmat_vtk::triangleSurfaceOf(
    vtkDataObject::GetData(inputVector[0], 0), extracted, error);
  if (frame == 0)
  {
    const int piece = this->GetOutputInformation(0)->Get(
      vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
    in.split = dmat_vtk::isSplitOverRanks(controller, piece, input);
  }
  if (in.split)
  {
    input = dmat_vtk::gatherWholeSurface(controller, input, error);
  }
  if (first && in.error.empty())
  {
    dmat::TriangleSurface surface;
    if (!input || !dmat_vtk::toTriangleSurface(input, surface, error))
    {
      in.error = "Input time step " + std::to_string(frame) + ": " + error;
    }
    in.frames.push_back(std::move(surface));
  }
  // Every pass runs on every rank, also after an error: the ranks stay in step.
  this->UpdateProgress(0.2 * static_cast<double>(frame + 1) / in.frameCount());
  ++in.next;
  return in.next >= in.frameCount();
}

int vtkReferenceFrameSweep::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  if (!in.collecting)
  {
    in.collecting = true;
    in.next = 0;
    in.frames.clear();
    in.error.clear();
  }
  if (!this->CollectFrame(inputVector))
  {
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return 1;
  }
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  in.collecting = false;
  this->Sweep(outputVector);
  in.frames.clear();
  return 1;
}

void vtkReferenceFrameSweep::Sweep(vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  vtkTable* fits = vtkTable::GetData(outputVector, 0);
  vtkTable* baseline = vtkTable::GetData(outputVector, 1);
  fits->Initialize();
  baseline->Initialize();
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  const int rank = controller ? controller->GetLocalProcessId() : 0;
  std::string error = in.error.empty()
    ? propertyError(this->ReferenceFrames, in.frameCount(), this->BaselineStride,
        this->NumberOfSpheres, this->SequencePlacedSpheres, this->CorrespondenceRule,
        this->NumberOfThreads)
    : in.error;
  // The first rank's verdict is every rank's; then its frames go to all.
  int failed = error.empty() ? 0 : 1;
  if (ranks > 1)
  {
    controller->Broadcast(&failed, 1, 0);
  }
  if (failed)
  {
    if (rank == 0)
    {
      vtkErrorMacro(<< error);
    }
    return;
  }
  if (ranks > 1)
  {
    broadcastFrames(controller, in.frames);
  }
  std::vector<Job> jobs;
  std::vector<int> references = this->ReferenceFrames;
  if (references.empty())
  {
    for (std::size_t k = 0; k < in.frameCount(); ++k)
    {
      references.push_back(static_cast<int>(k));
    }
  }
  for (int r : references)
  {
    jobs.push_back({false, r});
  }
  for (std::size_t k = 0; this->BaselineStride > 0 && k < in.frameCount();
       k += static_cast<std::size_t>(this->BaselineStride))
  {
    jobs.push_back({true, static_cast<int>(k)});
  }
  // Checked with the other properties in RequestInformation.
  const dmat::FitParameters parameters = dmat_vtk::fitParameters({this->ARAPWeight,
    this->ARAPWeightAfterUpdates, this->MaxIterations, this->ConvergenceTolerance,
    this->OptimizeRadii, this->CorrespondenceRule});
  dmat::MedialAxisParameters mat;
  mat.targetSpheres = this->NumberOfSpheres;
  // This rank's jobs: every K-th of the list, from its own index.
  vtkMultiProcessStream mine;
  {
    const dmat::ScopedThreadCount threads(this->NumberOfThreads);
    for (std::size_t j = static_cast<std::size_t>(rank); j < jobs.size();
         j += static_cast<std::size_t>(ranks))
    {
      JobResult result;
      result.job = jobs[j];
      result.rank = rank;
      const auto start = Clock::now();
      try
      {
        const dmat::TriangleSurface& surface = in.frames.at(static_cast<std::size_t>(jobs[j].frame));
        if (jobs[j].baseline)
        {
          // As Medial Axis Transform makes it (the study's baseline).
          const dmat::TriangleSurface used = dmat::withoutUnreferencedVertices(surface);
          const dmat::MedialMesh mesh = dmat::medialAxisTransform(used, mat).mesh;
          result.spheres = mesh.sphereCount();
          result.diagonal = dmat::boundingBoxDiagonal(used.vertices);
          result.baseline = dmat::relativeErrorStats(dmat::envelopeDistances(used.vertices,
                                                       mesh.centers, mesh.radii,
                                                       dmat::medialPrimitives(mesh)),
            result.diagonal);
        }
        else
        {
          // As Deformable Medial Mesh fits it: the reference frame's own
          // medial axis transform, the chain of frames, and the spheres
          // placed by the sequence.
          const dmat::PlacementReference reference =
            dmat::placementReference(surface, mat, this->SequencePlacedSpheres);
          dmat::RefinementTarget placement;
          placement.sequencePlacedSpheres = reference.placedSpheres;
          dmat::RefinedSequence fit = dmat::fitSequenceToTarget(dmat::framesInMemory(in.frames),
            reference.mesh, jobs[j].frame, parameters, placement);
          result.spheres = fit.reference.sphereCount();
          result.frames = std::move(fit.fit.frames);
        }
      }
      catch (const std::exception& e)
      {
        result.failure = e.what();
      }
      result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      write(mine, result);
      this->UpdateProgress(0.2 + 0.8 * static_cast<double>(j + 1) / jobs.size());
    }
  }
  std::vector<JobResult> results;
  std::vector<vtkMultiProcessStream> gathered(1, mine);
  if (ranks > 1)
  {
    controller->Gather(mine, gathered, 0);
    if (rank != 0)
    {
      return;
    }
  }
  for (vtkMultiProcessStream& stream : gathered)
  {
    while (!stream.Empty())
    {
      results.push_back(read(stream));
    }
  }
  // The rows in the order of the jobs, whichever rank did them.
  std::stable_sort(results.begin(), results.end(), [&jobs](const JobResult& a, const JobResult& b) {
    const auto index = [&jobs](const Job& job) {
      for (std::size_t j = 0; j < jobs.size(); ++j)
      {
        if (jobs[j].baseline == job.baseline && jobs[j].frame == job.frame)
        {
          return j;
        }
      }
      return jobs.size();
    };
    return index(a.job) < index(b.job);
  });
  const auto column = [](vtkTable* table, auto array, const char* name) {
    array->SetName(name);
    table->AddColumn(array);
    return array;
  };
  auto referenceColumn = column(fits, vtkSmartPointer<vtkIntArray>::New(), "ReferenceFrame");
  auto frameColumn = column(fits, vtkSmartPointer<vtkIntArray>::New(), "Frame");
  auto timeColumn = column(fits, vtkSmartPointer<vtkDoubleArray>::New(), "Time");
  auto meanColumn = column(fits, vtkSmartPointer<vtkDoubleArray>::New(), "MeanError");
  auto rmsColumn = column(fits, vtkSmartPointer<vtkDoubleArray>::New(), "RMSError");
  auto maxColumn = column(fits, vtkSmartPointer<vtkDoubleArray>::New(), "MaxError");
  auto iterationColumn = column(fits, vtkSmartPointer<vtkIntArray>::New(), "Iterations");
  auto energyColumn = column(fits, vtkSmartPointer<vtkDoubleArray>::New(), "Energy");
  auto droppedColumn = column(fits, vtkSmartPointer<vtkIntArray>::New(), "Stage2Dropped");
  auto spheresColumn = column(fits, vtkSmartPointer<vtkIntArray>::New(), "Spheres");
  auto secondsColumn = column(fits, vtkSmartPointer<vtkDoubleArray>::New(), "Seconds");
  auto rankColumn = column(fits, vtkSmartPointer<vtkIntArray>::New(), "Rank");
  auto baseFrame = column(baseline, vtkSmartPointer<vtkIntArray>::New(), "Frame");
  auto baseMean = column(baseline, vtkSmartPointer<vtkDoubleArray>::New(), "MeanError");
  auto baseMax = column(baseline, vtkSmartPointer<vtkDoubleArray>::New(), "MaxError");
  auto baseDiagonal = column(baseline, vtkSmartPointer<vtkDoubleArray>::New(), "SurfaceDiagonal");
  auto baseSpheres = column(baseline, vtkSmartPointer<vtkIntArray>::New(), "Spheres");
  auto baseSeconds = column(baseline, vtkSmartPointer<vtkDoubleArray>::New(), "Seconds");
  auto baseRank = column(baseline, vtkSmartPointer<vtkIntArray>::New(), "Rank");
  auto failedReferences = vtkSmartPointer<vtkIntArray>::New();
  failedReferences->SetName("FailedReferenceFrames");
  auto failureMessages = vtkSmartPointer<vtkStringArray>::New();
  failureMessages->SetName("FailureMessages");
  for (const JobResult& r : results)
  {
    if (!r.failure.empty())
    {
      failedReferences->InsertNextValue(r.job.baseline ? -1 - r.job.frame : r.job.frame);
      failureMessages->InsertNextValue(
        (r.job.baseline ? "the per-frame baseline of frame " : "the fit with reference frame ") +
        std::to_string(r.job.frame) + " failed: " + r.failure);
      continue;
    }
    if (r.job.baseline)
    {
      baseFrame->InsertNextValue(r.job.frame);
      baseMean->InsertNextValue(r.baseline.mean);
      baseMax->InsertNextValue(r.baseline.max);
      baseDiagonal->InsertNextValue(r.diagonal);
      baseSpheres->InsertNextValue(r.spheres);
      baseSeconds->InsertNextValue(r.seconds);
      baseRank->InsertNextValue(r.rank);
      continue;
    }
    for (std::size_t k = 0; k < r.frames.size(); ++k)
    {
      const dmat::FrameResult& f = r.frames[k];
      referenceColumn->InsertNextValue(r.job.frame);
      frameColumn->InsertNextValue(static_cast<int>(k));
      timeColumn->InsertNextValue(in.times.empty() ? 0.0 : in.times[k]);
      meanColumn->InsertNextValue(f.errors.mean);
      rmsColumn->InsertNextValue(f.errors.rms);
      maxColumn->InsertNextValue(f.errors.max);
      iterationColumn->InsertNextValue(f.iterations);
      energyColumn->InsertNextValue(f.energy);
      droppedColumn->InsertNextValue(f.stage2Rejected ? 1 : 0);
      spheresColumn->InsertNextValue(r.spheres);
      secondsColumn->InsertNextValue(r.seconds);
      rankColumn->InsertNextValue(r.rank);
    }
  }
  fits->GetFieldData()->AddArray(failedReferences);
  fits->GetFieldData()->AddArray(failureMessages);
}

void vtkReferenceFrameSweep::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ReferenceFrames: " << this->ReferenceFrames.size() << "\n";
  os << indent << "BaselineStride: " << this->BaselineStride << "\n";
  os << indent << "NumberOfSpheres: " << this->NumberOfSpheres << "\n";
  os << indent << "SequencePlacedSpheres: " << this->SequencePlacedSpheres << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
