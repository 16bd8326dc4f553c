#include "vtkDeformableMedialMesh.h"

#include "dmatVTKConversion.h"
#include "vtkDeformableMedialMeshExecutive.h"

#include "dmat/MedialAxisTransform.h"
#include "dmat/SequenceFitter.h"

#include <vtkAlgorithmOutput.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkExecutive.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTable.h>

#include <algorithm>
#include <cmath>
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
} // namespace

struct vtkDeformableMedialMesh::Internals
{
  std::vector<double> times; ///< input time steps; empty: one static frame
  int requestedIndex = 0;    ///< the time step downstream asked for

  // A fit in progress: one frame per pipeline pass, in `order`.
  bool fitting = false;
  std::vector<int> order;
  std::size_t pass = 0;

  vtkSmartPointer<vtkPolyData> requestedSurface; ///< the requested frame's surface, from its pass
  dmat::MedialMesh reference;
  std::unique_ptr<dmat::SequenceFit> sequence;

  // The cached fit, valid while the pipeline's modified time is fitKey.
  bool haveFit = false;
  vtkMTimeType fitKey = 0;
  std::string fitError; ///< non-empty: the fit failed with this message
  dmat::SequenceResult result;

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

  void stopFitting()
  {
    fitting = false;
    sequence.reset();
    requestedSurface = nullptr;
    order.clear();
    pass = 0;
  }
};

vtkDeformableMedialMesh::vtkDeformableMedialMesh()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
}

vtkDeformableMedialMesh::~vtkDeformableMedialMesh() = default;

vtkExecutive* vtkDeformableMedialMesh::CreateDefaultExecutive()
{
  return vtkDeformableMedialMeshExecutive::New();
}

void vtkDeformableMedialMesh::InputFailedDuringFit()
{
  Internals& in = *this->Internal;
  if (!in.fitting)
  {
    return;
  }
  const int frame = in.order[in.pass];
  in.stopFitting();
  in.haveFit = true;
  in.fitKey = pipelineKey(this);
  in.fitError = "The input failed to produce time step " + std::to_string(frame) +
    " (its error is above); the fit stopped there.";
  vtkErrorMacro(<< in.fitError);
}

void vtkDeformableMedialMesh::SetReferenceMedialMeshConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

int vtkDeformableMedialMesh::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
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

namespace
{
/// The time a downstream consumer asked for on the medial mesh or surface port.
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

} // namespace

int vtkDeformableMedialMesh::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  double t = 0.0;
  in.requestedIndex = requestedTime(request, outputVector, t) ? in.indexOf(t) : 0;
  const vtkMTimeType key = pipelineKey(this);
  if (!in.fitting && (!in.haveFit || key != in.fitKey))
  {
    // Begin a fit: every frame once, the reference frame first. An abort
    // ended an earlier fit; VTK leaves the flag set, so clear it for this one.
    this->SetAbortExecute(0);
    in.stopFitting();
    in.fitting = true;
    in.haveFit = false;
    const int count = in.frameCount();
    const int reference = std::min(std::max(this->ReferenceFrame, 0), count - 1);
    in.order = dmat::fitOrder(reference, count);
  }
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (!in.times.empty())
  {
    const int frame = in.fitting ? in.order[in.pass] : in.requestedIndex;
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), in.times[frame]);
  }
  // A temporal reference medial mesh is taken at the reference frame's time.
  if (vtkInformation* refInfo = inputVector[1]->GetInformationObject(0))
  {
    if (refInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()) && !in.times.empty())
    {
      const int reference = std::min(std::max(this->ReferenceFrame, 0), in.frameCount() - 1);
      refInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), in.times[reference]);
    }
  }
  return 1;
}

int vtkDeformableMedialMesh::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* meshOutput = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* surfaceOutput = vtkPolyData::GetData(outputVector, 1);
  vtkTable* tableOutput = vtkTable::GetData(outputVector, 2);
  const int count = in.frameCount();

  // Ends the fit in progress with an error that stays until the next refit.
  const auto fail = [&](const std::string& message) {
    vtkErrorMacro(<< message);
    in.stopFitting();
    in.haveFit = true;
    in.fitKey = pipelineKey(this);
    in.fitError = message;
    request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
    return 0;
  };

  vtkPolyData* surfaceAtOutputTime = input;
  if (in.fitting)
  {
    const int frame = in.order[in.pass];
    const std::string frameName = "time step " + std::to_string(frame);
    dmat::TriangleSurface surface;
    std::string error;
    if (!dmat_vtk::toTriangleSurface(input, surface, error))
    {
      return fail("Input " + frameName + ": " + error);
    }
    try
    {
      if (in.pass == 0)
      {
        if (this->ReferenceFrame < 0 || this->ReferenceFrame >= count)
        {
          return fail("ReferenceFrame " + std::to_string(this->ReferenceFrame) +
            " is out of range: the input has " + std::to_string(count) + " time steps");
        }
        vtkPolyData* referenceInput = vtkPolyData::GetData(inputVector[1], 0);
        if (referenceInput)
        {
          if (!dmat_vtk::toMedialMesh(referenceInput, in.reference, error))
          {
            return fail("ReferenceMedialMesh: " + error);
          }
        }
        else
        {
          // No reference medial mesh: the medial axis transform of the
          // reference frame, with NumberOfSpheres spheres.
          dmat::MedialAxisParameters mat;
          mat.targetSpheres = this->NumberOfSpheres;
          in.reference = dmat::medialAxisTransform(surface, mat,
            [this]() { return this->GetAbortExecute() != 0; })
                           .mesh;
        }
        dmat::FitParameters parameters;
        parameters.arapWeight = this->ARAPWeight;
        parameters.maxIterations = this->MaxIterations;
        parameters.tolerance = this->ConvergenceTolerance;
        parameters.optimizeRadii = this->OptimizeRadii;
        if (this->CorrespondenceRule != 0 && this->CorrespondenceRule != 1)
        {
          return fail("CorrespondenceRule must be 0 (squared distance) or 1 (signed distance)");
        }
        parameters.correspondenceRule = this->CorrespondenceRule == 0
          ? dmat::CorrespondenceRule::SquaredDistance
          : dmat::CorrespondenceRule::SignedDistance;
        in.sequence = std::make_unique<dmat::SequenceFit>(
          in.reference, surface, this->ReferenceFrame, count, parameters);
      }
      in.sequence->fitFrame(frame, surface, [this]() { return this->GetAbortExecute() != 0; });
    }
    catch (const dmat::FitCancelled&)
    {
      vtkWarningMacro("The fit was aborted; Apply again or change a property to fit.");
      this->SetAbortExecute(0); // an abort ends this fit, not the later ones
      in.stopFitting();
      in.haveFit = false; // the next execution fits
      request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
      return 1;
    }
    catch (const std::exception& e)
    {
      return fail(e.what());
    }
    if (frame == in.requestedIndex)
    {
      in.requestedSurface = vtkSmartPointer<vtkPolyData>::New();
      in.requestedSurface->DeepCopy(input);
    }
    ++in.pass;
    this->UpdateProgress(static_cast<double>(in.pass) / count);
    if (in.pass < in.order.size())
    {
      request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
      return 1;
    }
    // The last frame: the fit is complete and becomes the cache.
    request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
    in.result = in.sequence->takeResult();
    in.haveFit = true;
    in.fitKey = pipelineKey(this);
    in.fitError.clear();
    ++this->FitCount;
    surfaceAtOutputTime = in.requestedSurface;
  }
  else if (!in.fitError.empty())
  {
    vtkErrorMacro(<< in.fitError);
    return 0;
  }
  const vtkSmartPointer<vtkPolyData> keepAlive = surfaceAtOutputTime; // outlives stopFitting
  in.stopFitting();
  const int frame = in.requestedIndex;
  const dmat::SequenceResult& result = in.result;
  const dmat::FrameResult& fitted = result.frames.at(frame);

  auto fitCount = vtkSmartPointer<vtkIntArray>::New();
  fitCount->SetName("FitCount");
  fitCount->InsertNextValue(this->FitCount);

  // Output 0: the fitted medial mesh at this time.
  meshOutput->ShallowCopy(dmat_vtk::toPolyData(dmat::fittedMedialMesh(in.reference, fitted)));
  meshOutput->GetFieldData()->AddArray(fitCount);

  // Output 1: the surface with its per-vertex errors.
  surfaceOutput->ShallowCopy(keepAlive);
  const vtkIdType n = static_cast<vtkIdType>(fitted.vertexErrors.size());
  auto absolute = vtkSmartPointer<vtkDoubleArray>::New();
  absolute->SetName("ReconstructionError");
  absolute->SetNumberOfTuples(n);
  auto relative = vtkSmartPointer<vtkDoubleArray>::New();
  relative->SetName("RelativeReconstructionError");
  relative->SetNumberOfTuples(n);
  auto primitive = vtkSmartPointer<vtkIntArray>::New();
  primitive->SetName("PrimitiveId");
  primitive->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    absolute->SetValue(i, fitted.vertexErrors[i]);
    relative->SetValue(i, fitted.vertexErrors[i] / result.referenceDiagonal);
    primitive->SetValue(i, result.correspondences[i].primitive);
  }
  surfaceOutput->GetPointData()->AddArray(absolute);
  surfaceOutput->GetPointData()->AddArray(primitive);
  surfaceOutput->GetPointData()->AddArray(relative);
  surfaceOutput->GetPointData()->SetActiveScalars("RelativeReconstructionError");
  surfaceOutput->GetFieldData()->AddArray(fitCount);

  if (!in.times.empty())
  {
    meshOutput->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), in.times[frame]);
    surfaceOutput->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), in.times[frame]);
  }

  // Output 2: one row per time step.
  tableOutput->Initialize();
  const auto column = [&](auto array, const char* name) {
    array->SetName(name);
    array->SetNumberOfTuples(count);
    tableOutput->AddColumn(array);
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
  for (int k = 0; k < count; ++k)
  {
    const dmat::FrameResult& f = result.frames[k];
    frameColumn->SetValue(k, k);
    timeColumn->SetValue(k, in.times.empty() ? 0.0 : in.times[k]);
    meanColumn->SetValue(k, f.errors.mean);
    rmsColumn->SetValue(k, f.errors.rms);
    maxColumn->SetValue(k, f.errors.max);
    iterationColumn->SetValue(k, f.iterations);
    energyColumn->SetValue(k, f.energy);
    droppedColumn->SetValue(k, f.stage2Rejected ? 1 : 0);
  }
  tableOutput->GetFieldData()->AddArray(fitCount);
  return 1;
}

void vtkDeformableMedialMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ReferenceFrame: " << this->ReferenceFrame << "\n"
     << indent << "NumberOfSpheres: " << this->NumberOfSpheres << "\n"
     << indent << "ARAPWeight: " << this->ARAPWeight << "\n"
     << indent << "MaxIterations: " << this->MaxIterations << "\n"
     << indent << "ConvergenceTolerance: " << this->ConvergenceTolerance << "\n"
     << indent << "OptimizeRadii: " << this->OptimizeRadii << "\n"
     << indent << "CorrespondenceRule: " << this->CorrespondenceRule << "\n"
     << indent << "FitCount: " << this->FitCount << "\n";
}
