#include "vtkDeformableMedialMeshExecutive.h"

#include "vtkDeformableMedialMesh.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkDeformableMedialMeshExecutive);

int vtkDeformableMedialMeshExecutive::UpdateData(int outputPort)
{
  const int result = this->Superclass::UpdateData(outputPort);
  if (!result && this->ContinueExecuting)
  {
    // The input failed during a multi-pass fit: stop iterating.
    this->ContinueExecuting = 0;
    if (auto* filter = vtkDeformableMedialMesh::SafeDownCast(this->GetAlgorithm()))
    {
      filter->InputFailedDuringFit();
    }
  }
  return result;
}

void vtkDeformableMedialMeshExecutive::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
