"""Dense versions of the benchmarks' meshes (imported by bench_plugin.py and
bench_scale.py; needs VTK: run under pvpython or pvbatch)."""
import os

import numpy as np


def subdivided(frames, levels, folder):
    """Each frame Loop-subdivided `levels` times (the same connectivity in
    every frame: the subdivision depends on the triangles only), as OBJ."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkFiltersModeling import vtkLoopSubdivisionFilter
    from vtkmodules.vtkIOGeometry import vtkOBJReader

    out = []
    for k, path in enumerate(frames):
        r = vtkOBJReader()
        r.SetFileName(path)
        loop = vtkLoopSubdivisionFilter()
        loop.SetInputConnection(r.GetOutputPort())
        loop.SetNumberOfSubdivisions(levels)
        loop.Update()
        data = loop.GetOutput()
        points = vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)
        faces = vtk_to_numpy(data.GetPolys().GetConnectivityArray()).reshape(-1, 3) + 1
        name = os.path.join(folder, "dense_%04d.obj" % k)
        with open(name, "w") as f:
            np.savetxt(f, points, fmt="v %.9g %.9g %.9g")
            np.savetxt(f, faces, fmt="f %d %d %d")
        out.append(name)
    return out
