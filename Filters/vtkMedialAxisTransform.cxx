#include "vtkMedialAxisTransform.h"

#include "dmatPieceGathering.h"
#include "dmatSurfaceExtraction.h"
#include "dmatVTKConversion.h"
#include "vtkMultiPassExecutive.h"

#include "dmat/Cancellation.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/MedialMesh.h"
#include "dmat/ReconstructionError.h"
#include "dmat/Threads.h"
#include "dmat/UnreferencedVertices.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

vtkStandardNewMacro(vtkMedialAxisTransform);

vtkExecutive* vtkMedialAxisTransform::CreateDefaultExecutive()
{
  return vtkMultiPassExecutive::New();
}

int vtkMedialAxisTransform::FillInputPortInformation(int, vtkInformation* info)
{
  // A volume mesh or a multiblock gives its outer surface, as for the fit;
  // Redistribute DataSet's pieces are unstructured grids.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

int vtkMedialAxisTransform::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* data = vtkDataObject::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  std::string error;
  bool extracted = false;
  vtkSmartPointer<vtkPolyData> input = dmat_vtk::triangleSurfaceOf(data, extracted, error);
  // Under MPI a surface split over the ranks (a distributed reader,
  // Redistribute DataSet) is gathered whole onto the first rank, which
  // transforms it; the other ranks' outputs stay empty. Every rank takes part
  // in the reduction and the gather, before anything can return early.
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int piece = outputVector->GetInformationObject(0)->Get(
    vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  if (dmat_vtk::isSplitOverRanks(controller, piece, input))
  {
    input = dmat_vtk::gatherWholeSurface(controller, input, error);
    if (controller->GetLocalProcessId() != 0)
    {
      output->Initialize();
      return 1;
    }
    if (!input)
    {
      vtkErrorMacro("Input: the surface is split over the MPI ranks and its pieces do not join: "
        << error);
      output->Initialize();
      return 1;
    }
  }
  else if (dmat_vtk::isEmptyLaterPiece(outputVector->GetInformationObject(0), input))
  {
    output->Initialize();
    return 1;
  }
  dmat::TriangleSurface points;
  if (!input || !dmat_vtk::toTriangleSurface(input, points, error))
  {
    vtkErrorMacro("Input: " << error);
    return 0;
  }
  // Points in no triangle are not surface: not samples, and not in the box
  // the errors are relative to.
  const dmat::TriangleSurface surface = dmat::withoutUnreferencedVertices(points);
  if (surface.vertices.size() < points.vertices.size())
  {
    vtkWarningMacro(<< points.vertices.size() - surface.vertices.size() << " of the input's "
                    << points.vertices.size()
                    << " points are in no triangle: they are left out of the transform.");
  }
  const std::string spheres = dmat::targetSpheresError(this->NumberOfSpheres);
  if (!spheres.empty())
  {
    vtkErrorMacro(<< "NumberOfSpheres: the medial axis transform needs " << spheres);
    output->Initialize();
    return 0;
  }
  const std::string threadCount = dmat::threadCountError("NumberOfThreads", this->NumberOfThreads);
  if (!threadCount.empty())
  {
    vtkErrorMacro(<< threadCount);
    output->Initialize();
    return 0;
  }
  dmat::MedialAxisParameters parameters;
  parameters.targetSpheres = this->NumberOfSpheres;
  try
  {
    // For this transform only: ParaView's own OpenMP setting comes back after.
    const dmat::ScopedThreadCount threads(this->NumberOfThreads);
    if (!threads.choice().note.empty())
    {
      vtkWarningMacro(<< "NumberOfThreads: " << threads.choice().note);
    }
    const dmat::MedialAxisResult result = dmat::medialAxisTransform(
      surface, parameters, [this]() { return this->GetAbortExecute() != 0; },
      [this](double fraction) { this->UpdateProgress(fraction); });
    if (result.mesh.sphereCount() < this->NumberOfSpheres)
    {
      vtkWarningMacro(<< "The medial mesh has " << result.mesh.sphereCount()
                      << " spheres, fewer than the " << this->NumberOfSpheres
                      << " asked for: the surface's initial Voronoi medial mesh has "
                      << result.initialSpheres << ".");
    }
    output->ShallowCopy(dmat_vtk::toPolyData(result.mesh));
    // How well it fits its own surface (what the per-frame baseline of the
    // study reads): the vertices' distances to the envelope over the
    // surface's bounding-box diagonal.
    const double diagonal = dmat::boundingBoxDiagonal(surface.vertices);
    const dmat::ErrorStats stats = dmat::relativeErrorStats(
      dmat::envelopeDistances(surface.vertices, result.mesh.centers, result.mesh.radii,
        dmat::medialPrimitives(result.mesh)),
      diagonal);
    const auto addValue = [output](const char* name, double value) {
      vtkNew<vtkDoubleArray> array;
      array->SetName(name);
      array->InsertNextValue(value);
      output->GetFieldData()->AddArray(array);
    };
    addValue("MeanError", stats.mean);
    addValue("MaxError", stats.max);
    addValue("SurfaceDiagonal", diagonal);
  }
  catch (const dmat::FitCancelled&)
  {
    vtkWarningMacro("The medial axis transform was aborted; the output stays empty, and the "
                    "next update computes it again.");
    this->SetAbortExecute(0);
    // Without this the empty output would count as up to date.
    request->Set(vtkMultiPassExecutive::EXECUTION_ABORTED(), 1);
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

void vtkMedialAxisTransform::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfSpheres: " << this->NumberOfSpheres << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
