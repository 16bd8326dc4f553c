#ifndef vtkMedialMeshEnvelope_h
#define vtkMedialMeshEnvelope_h
// Turns a medial mesh (points = sphere centres, point array "Radius", polys =
// slabs, lines = cones) into a triangle surface covering its envelope, for
// rendering (METHOD.md, "Objects": the envelope is the union of the
// primitives' volumes). The output is the union of three kinds of pieces,
// none of them clipped against the others:
//   - every sphere as a latitude-longitude mesh (PrimitiveType 0, SourceId =
//     sphere index);
//   - for every edge of the mesh (cones and slab edges, dmat::allEdges), the
//     lateral surface of the truncated cone tangent to both spheres
//     (PrimitiveType 1, SourceId = index into allEdges);
//   - for every slab with a radius gradient |g| < 1, its two tangent triangles
//     (PrimitiveType 2, SourceId = triangle index).
// Pieces (or parts of them) inside the envelope are hidden when the surface
// is rendered opaque. Point normals ("Normals") are the exact outward normals
// of the envelope pieces, and every triangle is oriented outwards.

#include "dmatFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

class DMATFILTERS_EXPORT vtkMedialMeshEnvelope : public vtkPolyDataAlgorithm
{
public:
  static vtkMedialMeshEnvelope* New();
  vtkTypeMacro(vtkMedialMeshEnvelope, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Segments around each sphere and cone; spheres get Resolution/2 rings.
  /// Valid range [4, 256]. A value outside it is reported as an error when
  /// the filter runs (it is not clamped, so a wrong value is never hidden).
  vtkSetMacro(Resolution, int);
  vtkGetMacro(Resolution, int);

  static constexpr int MinimumResolution = 4;
  static constexpr int MaximumResolution = 256;

protected:
  vtkMedialMeshEnvelope();
  ~vtkMedialMeshEnvelope() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMedialMeshEnvelope(const vtkMedialMeshEnvelope&) = delete;
  void operator=(const vtkMedialMeshEnvelope&) = delete;

  int Resolution = 24;
};

#endif
