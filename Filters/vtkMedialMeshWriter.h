#ifndef vtkMedialMeshWriter_h
#define vtkMedialMeshWriter_h
// Writes a medial-mesh vtkPolyData (points, "Radius", polys = slabs, lines =
// edges) as a Q-MAT .ma file, every edge listed (slab edges included).

#include "dmatFiltersModule.h"

#include <vtkWriter.h>

#include <string>

class vtkPolyData;

class DMATFILTERS_EXPORT vtkMedialMeshWriter : public vtkWriter
{
public:
  static vtkMedialMeshWriter* New();
  vtkTypeMacro(vtkMedialMeshWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);

protected:
  vtkMedialMeshWriter() = default;
  ~vtkMedialMeshWriter() override = default;

  void WriteData() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

private:
  vtkMedialMeshWriter(const vtkMedialMeshWriter&) = delete;
  void operator=(const vtkMedialMeshWriter&) = delete;

  std::string FileName;
};

#endif
