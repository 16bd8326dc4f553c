#include "dmatFrameSurfaces.h"

#include <vtkCellArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>

namespace dmat_vtk
{
void FrameSurfaces::reset(int frames)
{
  cells_ = nullptr;
  frames_.assign(static_cast<std::size_t>(std::max(frames, 0)), nullptr);
}

void FrameSurfaces::keep(int frame, vtkPolyData* surface)
{
  if (!surface || frame < 0 || frame >= static_cast<int>(frames_.size()))
  {
    return;
  }
  if (!cells_)
  {
    cells_ = vtkSmartPointer<vtkPolyData>::New();
    cells_->DeepCopy(surface);
    cells_->SetPoints(nullptr);
    cells_->GetPointData()->Initialize();
    cells_->GetFieldData()->Initialize();
  }
  auto kept = vtkSmartPointer<vtkPolyData>::New();
  if (surface->GetPoints())
  {
    auto points = vtkSmartPointer<vtkPoints>::New();
    // vtkPoints::DeepCopy converts to the copy's type (float by default).
    points->SetDataType(surface->GetPoints()->GetDataType());
    points->DeepCopy(surface->GetPoints());
    kept->SetPoints(points);
  }
  kept->GetPointData()->DeepCopy(surface->GetPointData());
  kept->GetFieldData()->DeepCopy(surface->GetFieldData());
  frames_[static_cast<std::size_t>(frame)] = kept;
}

vtkSmartPointer<vtkPolyData> FrameSurfaces::surface(int frame) const
{
  if (!cells_ || frame < 0 || frame >= static_cast<int>(frames_.size()) ||
    !frames_[static_cast<std::size_t>(frame)])
  {
    return nullptr;
  }
  vtkPolyData* kept = frames_[static_cast<std::size_t>(frame)];
  auto out = vtkSmartPointer<vtkPolyData>::New();
  // Shallow: the output shares the kept arrays; VTK's consumers do not write
  // into their input, and the next fit replaces (not edits) what is kept.
  out->ShallowCopy(cells_);
  out->SetPoints(kept->GetPoints());
  out->GetPointData()->ShallowCopy(kept->GetPointData());
  out->GetFieldData()->ShallowCopy(kept->GetFieldData());
  return out;
}
} // namespace dmat_vtk
