#include "vtkMedialAxisTransform.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkMedialAxisTransform);

int vtkMedialAxisTransform::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector*)
{
  vtkErrorMacro("The medial axis transform is not available yet: give DeformableMedialMesh a "
                "ReferenceMedialMesh (a .ma file, e.g. from Q-MAT) instead.");
  return 0;
}

void vtkMedialAxisTransform::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfSpheres: " << this->NumberOfSpheres << "\n";
}
