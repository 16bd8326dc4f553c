"""NumberOfThreads of Deformable Medial Mesh and Medial Axis Transform (issue
12): any count gives the same outputs, bit for bit (1, 2, all cores, the
environment's default, and a count above the cores, which is used as the
cores with a warning); a count below -1 is an error that names the property,
with empty outputs, and the filter works again once it is fixed.

On Data/creature-curl (3000 vertices, 24 frames), the filter computing its
own 60-sphere reference medial mesh, so the transform's parallel loops run
too.

    pvpython test_threads.py
"""
import os
import sys

import numpy as np
from paraview import servermanager as sm
from paraview.simple import DeformableMedialMesh, Delete, MedialAxisTransform, OpenDataFile
from vtkmodules.util.numpy_support import vtk_to_numpy

import dmat_testing as t

CURL = os.path.join(t.SOURCE_DIR, "Data", "creature-curl", "creature.pvd")
TOO_MANY = 4096  # more than any CI machine's cores


def arrays(data):
    """Every point, cell-connectivity, point-data and column array of a
    fetched output, as numpy arrays by name."""
    out = {}
    if hasattr(data, "GetPoints") and data.GetPoints() is not None:
        out["points"] = vtk_to_numpy(data.GetPoints().GetData()).copy()
        for kind in ("Polys", "Lines"):
            cells = getattr(data, "Get" + kind)()
            out[kind] = vtk_to_numpy(cells.GetConnectivityArray()).copy()
        attributes = data.GetPointData()
        for i in range(attributes.GetNumberOfArrays()):
            out["point:" + attributes.GetArrayName(i)] = vtk_to_numpy(attributes.GetArray(i)).copy()
    if hasattr(data, "GetNumberOfColumns"):
        for i in range(data.GetNumberOfColumns()):
            column = data.GetColumn(i)
            if column.IsA("vtkStringArray"):  # Frame Errors' Start
                values = [column.GetValue(k) for k in range(column.GetNumberOfValues())]
                out["column:" + data.GetColumnName(i)] = np.array(values)
            else:
                out["column:" + data.GetColumnName(i)] = vtk_to_numpy(column).copy()
    return out


def outputs(proxy, ports):
    return [arrays(sm.Fetch(proxy, idx=port)) for port in ports]


def expect_identical(got, expected, what):
    for port, (a, b) in enumerate(zip(got, expected)):
        assert sorted(a) == sorted(b), (what, port, sorted(a), sorted(b))
        for name in a:
            assert a[name].shape == b[name].shape and np.array_equal(a[name], b[name]), \
                "%s: port %d's %s differs from one thread's" % (what, port, name)


def check_fit(source, last):
    print("== Deformable Medial Mesh: outputs for any NumberOfThreads", flush=True)
    fit = DeformableMedialMesh(Input=source, NumberOfSpheres=60, NumberOfThreads=1)
    text = t.captured_update(fit, last)
    assert "ERROR" not in text and "Warning" not in text, text
    one = outputs(fit, (0, 1, 2))
    assert len(one[0]["points"]) == 60 and len(one[2]["column:MeanError"]) == 24, \
        (len(one[0]["points"]), len(one[2]["column:MeanError"]))
    for threads in (2, 0, -1):
        fit.NumberOfThreads = threads
        text = t.captured_update(fit, last)
        assert "ERROR" not in text and "Warning" not in text, (threads, text)
        expect_identical(outputs(fit, (0, 1, 2)), one, "NumberOfThreads %d" % threads)
        print("   NumberOfThreads %d: identical to 1 thread" % threads)
    fit.NumberOfThreads = TOO_MANY
    text = t.captured_update(fit, last)
    assert "ERROR" not in text, text
    assert "NumberOfThreads: %d threads were asked for, more than the" % TOO_MANY in text, text
    assert text.count("threads were asked for") == 1, text  # once a fit, not once a frame
    expect_identical(outputs(fit, (0, 1, 2)), one, "NumberOfThreads %d" % TOO_MANY)
    print("   NumberOfThreads %d: identical, warned once" % TOO_MANY)
    fit.NumberOfThreads = -2
    text = t.captured_update(fit, last)
    assert "NumberOfThreads must be -1 (OMP_NUM_THREADS, or all cores), 0 (all cores) or a " \
           "positive count, got -2" in text, text
    assert sm.Fetch(fit, idx=0).GetNumberOfPoints() == 0
    assert sm.Fetch(fit, idx=1).GetNumberOfPoints() == 0
    assert sm.Fetch(fit, idx=2).GetNumberOfRows() == 0
    print("   NumberOfThreads -2: the error names it, the outputs are empty")
    fit.NumberOfThreads = 2
    text = t.captured_update(fit, last)
    assert "ERROR" not in text, text
    expect_identical(outputs(fit, (0, 1, 2)), one, "NumberOfThreads 2 after the error")
    print("   fixed: identical again")
    Delete(fit)


def check_transform(source, last):
    print("== Medial Axis Transform: the medial mesh for any NumberOfThreads", flush=True)
    transform = MedialAxisTransform(Input=source, NumberOfSpheres=60, NumberOfThreads=1)
    text = t.captured_update(transform, last)
    assert "ERROR" not in text, text
    data = sm.Fetch(transform)
    one = [arrays(data)]
    assert len(one[0]["points"]) == 60, len(one[0]["points"])
    mean = data.GetFieldData().GetArray("MeanError").GetValue(0)
    for threads in (2, 0, TOO_MANY):
        transform.NumberOfThreads = threads
        text = t.captured_update(transform, last)
        assert "ERROR" not in text, (threads, text)
        assert ("more than the" in text) == (threads == TOO_MANY), (threads, text)
        data = sm.Fetch(transform)
        expect_identical([arrays(data)], one, "NumberOfThreads %d" % threads)
        assert data.GetFieldData().GetArray("MeanError").GetValue(0) == mean
        print("   NumberOfThreads %d: identical to 1 thread" % threads)
    transform.NumberOfThreads = -7
    text = t.captured_update(transform, last)
    assert "NumberOfThreads must be -1" in text and "got -7" in text, text
    print("   NumberOfThreads -7: the error names it")
    Delete(transform)


def main():
    source = OpenDataFile(CURL)
    times = list(source.TimestepValues)
    assert len(times) == 24, len(times)
    check_fit(source, times[-1])
    check_transform(source, times[-1])
    Delete(source)
    print("test_threads: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
