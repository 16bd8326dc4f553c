#ifndef vtkMedialMeshReader_h
#define vtkMedialMeshReader_h
// Reads a Q-MAT medial mesh file (.ma) into a medial-mesh vtkPolyData
// (points = sphere centres, point array "Radius", polys = slabs, lines =
// cones). A malformed file is reported with its name and line.

#include "dmatFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <string>

class DMATFILTERS_EXPORT vtkMedialMeshReader : public vtkPolyDataAlgorithm
{
public:
  static vtkMedialMeshReader* New();
  vtkTypeMacro(vtkMedialMeshReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);

  /// 1 if the file starts like a .ma file (a "nv ne nf" header line).
  static int CanReadFile(const char* fileName);

protected:
  vtkMedialMeshReader();
  ~vtkMedialMeshReader() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMedialMeshReader(const vtkMedialMeshReader&) = delete;
  void operator=(const vtkMedialMeshReader&) = delete;

  std::string FileName;
};

#endif
