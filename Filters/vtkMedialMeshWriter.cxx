#include "vtkMedialMeshWriter.h"

#include "dmatVTKConversion.h"

#include "dmat/MaFile.h"

#include <vtkErrorCode.h>
#include <vtkInformation.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkMedialMeshWriter);

int vtkMedialMeshWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

void vtkMedialMeshWriter::WriteData()
{
  if (this->FileName.empty())
  {
    vtkErrorMacro("No file name set.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return;
  }
  vtkPolyData* input = vtkPolyData::SafeDownCast(this->GetInput());
  dmat::MedialMesh mesh;
  std::string error;
  if (!dmat_vtk::toMedialMesh(input, mesh, error))
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": " << error);
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return;
  }
  try
  {
    dmat::writeMaFile(this->FileName, mesh);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
  }
}

void vtkMedialMeshWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}
