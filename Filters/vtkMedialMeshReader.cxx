#include "vtkMedialMeshReader.h"

#include "dmatVTKConversion.h"

#include "dmat/MaFile.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <fstream>
#include <sstream>

vtkStandardNewMacro(vtkMedialMeshReader);

vtkMedialMeshReader::vtkMedialMeshReader()
{
  this->SetNumberOfInputPorts(0);
}

int vtkMedialMeshReader::CanReadFile(const char* fileName)
{
  if (!fileName)
  {
    return 0;
  }
  std::ifstream in(fileName);
  std::string line;
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    std::istringstream header(line);
    long nv = -1, ne = -1, nf = -1;
    std::string rest;
    return (header >> nv >> ne >> nf) && !(header >> rest) && nv >= 0 && ne >= 0 && nf >= 0;
  }
  return 0;
}

int vtkMedialMeshReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  if (this->FileName.empty())
  {
    vtkErrorMacro("No file name set.");
    return 0;
  }
  try
  {
    output->ShallowCopy(dmat_vtk::toPolyData(dmat::readMaFile(this->FileName)));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

void vtkMedialMeshReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}
