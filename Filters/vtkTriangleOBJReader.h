#ifndef vtkTriangleOBJReader_h
#define vtkTriangleOBJReader_h
// Reads the vertices and faces of a Wavefront OBJ file into a triangle
// vtkPolyData (polygons fan-triangulated), with the solver's fast parser and
// its line-numbered errors. ParaView's plugin XML wraps it in a
// vtkFileSeriesReader, so numbered frames open as one temporal dataset.

#include "dmatFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <string>

class DMATFILTERS_EXPORT vtkTriangleOBJReader : public vtkPolyDataAlgorithm
{
public:
  static vtkTriangleOBJReader* New();
  vtkTypeMacro(vtkTriangleOBJReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);

  /// 1 if the file exists and has an ".obj" extension (any case).
  static int CanReadFile(const char* fileName);

protected:
  vtkTriangleOBJReader();
  ~vtkTriangleOBJReader() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkTriangleOBJReader(const vtkTriangleOBJReader&) = delete;
  void operator=(const vtkTriangleOBJReader&) = delete;

  std::string FileName;
};

#endif
