#include "vtkTriangleOBJReader.h"

#include "dmat/ObjFile.h"

#include <vtkCellArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

vtkStandardNewMacro(vtkTriangleOBJReader);

vtkTriangleOBJReader::vtkTriangleOBJReader()
{
  this->SetNumberOfInputPorts(0);
}

int vtkTriangleOBJReader::CanReadFile(const char* fileName)
{
  if (!fileName)
  {
    return 0;
  }
  const std::filesystem::path path(fileName);
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  std::error_code ec;
  return ext == ".obj" && std::filesystem::is_regular_file(path, ec) ? 1 : 0;
}

int vtkTriangleOBJReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  if (this->FileName.empty())
  {
    vtkErrorMacro("No file name set.");
    return 0;
  }
  dmat::TriangleSurface surface;
  try
  {
    surface = dmat::readObjFile(this->FileName);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(surface.vertices.size()));
  for (std::size_t i = 0; i < surface.vertices.size(); ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), surface.vertices[i].data());
  }
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->AllocateExact(static_cast<vtkIdType>(surface.triangles.size()),
    3 * static_cast<vtkIdType>(surface.triangles.size()));
  for (const dmat::Triangle& t : surface.triangles)
  {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }
  output->SetPoints(points);
  output->SetPolys(polys);
  return 1;
}

void vtkTriangleOBJReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}
