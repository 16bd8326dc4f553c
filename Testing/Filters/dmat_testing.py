"""Shared helpers of the pvpython tests: paths, skipping, output-window capture.

ctest runs every test with PV_PLUGIN_PATH set to the build's plugin folder,
so `from paraview.simple import *` already sees the plugin's proxies, and
with DMAT_SOURCE_DIR, DMAT_BINARY_DIR and DMAT_SHARED_DATA_DIR set.
"""
import os
import sys

SKIP = 77  # ctest's SKIP_RETURN_CODE for these tests

SOURCE_DIR = os.environ.get("DMAT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY_DIR = os.environ.get("DMAT_BINARY_DIR", os.path.join(SOURCE_DIR, "build"))
SHARED_DATA_DIR = os.environ.get("DMAT_SHARED_DATA_DIR", os.path.join(SOURCE_DIR, "..", "shared", "data"))
TUBE_DIR = os.path.join(SOURCE_DIR, "Data", "bending-tube")


def shared_data(*parts):
    """A path under ../shared/data; exits with SKIP (and says why) when absent."""
    path = os.path.join(SHARED_DATA_DIR, *parts)
    if not os.path.exists(path):
        print("SKIP: %s is absent (third-party data in ../shared/data)" % path)
        sys.exit(SKIP)
    return path


def numbered_files(folder, extension=".obj"):
    """The files of a folder ordered by the digits in their names."""
    import re

    names = [n for n in os.listdir(folder) if n.lower().endswith(extension)]
    key = lambda n: (int("".join(re.findall(r"\d", n)) or -1), n)
    return [os.path.join(folder, n) for n in sorted(names, key=key)]


def write_obj_frames(pvd, folder, name="frame_%03d.obj"):
    """The time steps of a .pvd (or any temporal surface file ParaView opens)
    as numbered OBJ files in `folder`, for dmat-fit and dmat-mat, which read
    OBJ; returns their paths in time order."""
    from paraview import servermanager as sm
    from paraview.simple import Delete, ExtractSurface, OpenDataFile, Triangulate

    source = OpenDataFile(pvd)
    extracted = ExtractSurface(Input=source)
    surface = Triangulate(Input=extracted)
    paths = []
    for k, time in enumerate(source.TimestepValues):
        surface.UpdatePipeline(time)
        data = sm.Fetch(surface)
        path = os.path.join(folder, name % k)
        with open(path, "w") as f:
            points = data.GetPoints()
            for i in range(data.GetNumberOfPoints()):
                f.write("v %.17g %.17g %.17g\n" % points.GetPoint(i))
            for c in range(data.GetNumberOfCells()):
                ids = data.GetCell(c).GetPointIds()
                f.write("f %d %d %d\n" % tuple(ids.GetId(j) + 1 for j in range(3)))
        paths.append(path)
    for proxy in (surface, extracted, source):
        Delete(proxy)
    return paths


def tube_frames():
    return numbered_files(TUBE_DIR)


def tube_reference():
    return os.path.join(TUBE_DIR, "tube_reference.ma")


class CapturedErrors:
    """Collects VTK error and warning text while in a `with` block, so tests
    can assert on the message of a failing filter (ParaView keeps running)."""

    def __enter__(self):
        from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow

        self._previous = vtkOutputWindow.GetInstance()
        self._previous.Register(None)
        self.window = vtkStringOutputWindow()
        vtkOutputWindow.SetInstance(self.window)
        return self

    def __exit__(self, *exc):
        from vtkmodules.vtkCommonCore import vtkOutputWindow

        self.text = self.window.GetOutput()
        vtkOutputWindow.SetInstance(self._previous)
        self._previous.UnRegister(None)
        return False

    def output(self):
        return self.window.GetOutput()


def captured_update(proxy, time_value):
    """proxy.UpdatePipeline(time_value), kept off stderr; returns the VTK
    error and warning text it produced."""
    from vtkmodules.vtkCommonCore import vtkLogger

    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    try:
        with CapturedErrors() as captured:
            proxy.UpdatePipeline(time_value)
    finally:
        vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_INFO)
    return captured.text


def run_child(command, timeout=300, env=None):
    """Runs `command` (mpiexec, pvbatch) with a timeout; returns (exit status,
    stdout + stderr), the status None when it timed out. The OMPI_/PMIX_
    variables of this process (pvpython may have started MPI as a singleton)
    are left out: they would make a child mpiexec fail."""
    import subprocess

    clean = {k: v for k, v in os.environ.items()
             if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}
    clean.update(env or {})
    print("$ " + " ".join(command), flush=True)
    try:
        p = subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=clean)
    except subprocess.TimeoutExpired:
        return None, "timed out after %d s" % timeout
    return p.returncode, p.stdout + p.stderr
