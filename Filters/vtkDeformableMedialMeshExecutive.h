#ifndef vtkDeformableMedialMeshExecutive_h
#define vtkDeformableMedialMeshExecutive_h
// The executive of vtkDeformableMedialMesh: ParaView's composite-data pipeline
// with one fix. The filter fits a sequence one time step per pass
// (CONTINUE_EXECUTING); when the input fails on one of those passes, VTK 9.2's
// vtkStreamingDemandDrivenPipeline::Update keeps looping without calling the
// filter again (its retval stays 0 while ContinueExecuting stays 1), which
// hangs pvpython and the GUI. This executive ends the loop and tells the
// filter, which reports the failed time step.

#include "dmatFiltersModule.h"

#include <vtkPVCompositeDataPipeline.h>

class DMATFILTERS_EXPORT vtkDeformableMedialMeshExecutive : public vtkPVCompositeDataPipeline
{
public:
  static vtkDeformableMedialMeshExecutive* New();
  vtkTypeMacro(vtkDeformableMedialMeshExecutive, vtkPVCompositeDataPipeline);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkDeformableMedialMeshExecutive() = default;
  ~vtkDeformableMedialMeshExecutive() override = default;

  int UpdateData(int outputPort) override;


private:
  vtkDeformableMedialMeshExecutive(const vtkDeformableMedialMeshExecutive&) = delete;
  void operator=(const vtkDeformableMedialMeshExecutive&) = delete;
};

#endif
