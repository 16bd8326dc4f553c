#ifndef dmatFrameSurfaces_h
#define dmatFrameSurfaces_h
// Every time step's surface as the fit saw it, kept so that serving a fitted
// time step (scrubbing) needs nothing from upstream: the reader is not asked
// to read that frame again. The cells are the same in every frame (the fit
// requires it), so they are kept once; each frame keeps its own points, point
// data and field data, deep-copied (a reader may reuse its arrays in place).

#include <vtkSmartPointer.h>

#include <vector>

class vtkPolyData;

namespace dmat_vtk
{
class FrameSurfaces
{
public:
  /// Forgets every frame; `frames` slots.
  void reset(int frames);
  /// Keeps frame k's surface: its points, point and field data; the cells of
  /// the first frame kept.
  void keep(int frame, vtkPolyData* surface);
  /// Frame k as it was kept (the cells shared with the other frames), or
  /// nullptr when it was not kept.
  vtkSmartPointer<vtkPolyData> surface(int frame) const;

private:
  vtkSmartPointer<vtkPolyData> cells_; ///< the cells, without points or data
  std::vector<vtkSmartPointer<vtkPolyData>> frames_; ///< points + data only
};
} // namespace dmat_vtk

#endif
