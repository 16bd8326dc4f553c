"""Bad inputs and parameters of DeformableMedialMesh (and the plugin's readers)
in pvpython: for each, ParaView survives (the script goes on), the error text
names the problem, the outputs are empty, and once the input or parameter is
fixed the same filter fits again (its FitCount goes up): errors do not stick.

Every case runs even when an earlier one fails; the failures are listed at the
end and make the test fail. A case that could hang the pipeline runs in a
child pvpython with a timeout. Runs on Data/bending-tube only (12 frames of
626 vertices, a reference medial mesh of 3 spheres).
"""
import atexit
import math
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import time
import traceback

from paraview.simple import *  # noqa: F401,F403  (the plugin comes through PV_PLUGIN_PATH)
from paraview import servermanager as sm
from vtkmodules.vtkCommonCore import vtkLogger

import dmat_testing as t

FRAMES = t.tube_frames()
NFRAMES = len(FRAMES)
TMP = tempfile.mkdtemp(prefix="dmat_bad_input_")
atexit.register(shutil.rmtree, TMP, True)  # also when the script stops early
FAILURES = []


# ---------------------------------------------------------------- helpers

class quiet:
    """Captures the VTK error/warning text of a block (dmat_testing.CapturedErrors)
    and keeps it off stderr too (VTK also logs it there): the cases print what
    matters. The text is in .text after the block."""

    def __enter__(self):
        vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
        self.captured = t.CapturedErrors().__enter__()
        return self

    def __exit__(self, *exc):
        try:
            self.captured.__exit__(*exc)
            self.text = self.captured.text
        finally:
            vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_INFO)
        return False


def update(proxy, time_value=0.0):
    """proxy.UpdatePipeline(time); returns the VTK error/warning text."""
    with quiet() as block:
        proxy.UpdatePipeline(time_value)
    return block.text


def messages(text):
    """The message lines of captured VTK output (without the 'ERROR: In file,
    line' headers and the executive's request dumps)."""
    return [l.strip() for l in text.splitlines() if "(0x" in l and "returned failure" not in l]


def first_message(text):
    found = messages(text)
    return found[0] if found else "(no message)"


def fit_count(data):
    array = data.GetFieldData().GetArray("FitCount")
    return array.GetValue(0) if array else None


def fetch(proxy, idx=0):
    """servermanager.Fetch, quietly: a failing pipeline repeats its error on
    every fetch (already captured by the update)."""
    with quiet():
        return sm.Fetch(proxy, idx=idx)


def fetch_all(fit):
    return fetch(fit, 0), fetch(fit, 1), fetch(fit, 2)


def expect_error(fit, text, *phrases, any_of=()):
    """The update failed: every phrase (and one of any_of) is in the error
    text, and all three outputs are empty."""
    assert "ERROR" in text, "no error reported; captured: %r" % text
    for phrase in phrases:
        assert phrase in text, "%r not in the error text:\n%s" % (phrase, text)
    if any_of:
        assert any(p in text for p in any_of), "none of %r in the error text:\n%s" % (any_of, text)
    mesh, surface, table = fetch_all(fit)
    assert mesh.GetNumberOfPoints() == 0 and mesh.GetNumberOfCells() == 0, \
        "medial mesh output not empty: %d points" % mesh.GetNumberOfPoints()
    assert surface.GetNumberOfPoints() == 0, \
        "surface output not empty: %d points" % surface.GetNumberOfPoints()
    assert table.GetNumberOfRows() == 0, "table output not empty: %d rows" % table.GetNumberOfRows()
    print("   error as expected: %s" % first_message(text))


class Fit:
    """One DeformableMedialMesh kept across cases, with the FitCount it must
    report after its next successful fit."""

    def __init__(self, surface, reference):
        self.proxy = DeformableMedialMesh(Input=surface, ReferenceMedialMesh=reference)
        self.fits = 0

    def works(self, time_value=None, frames=NFRAMES, surface_points=626, spheres=3):
        """Updates and checks a successful (re)fit: no error, outputs filled,
        FitCount one more than before."""
        text = update(self.proxy, TIMES[-1] if time_value is None else time_value)
        assert "ERROR" not in text, "the fixed pipeline still fails:\n%s" % text
        mesh, surface, table = fetch_all(self.proxy)
        self.fits += 1
        assert mesh.GetNumberOfPoints() == spheres, mesh.GetNumberOfPoints()
        assert mesh.GetPointData().GetArray("Radius") is not None
        assert surface.GetNumberOfPoints() == surface_points, surface.GetNumberOfPoints()
        assert surface.GetPointData().GetArray("RelativeReconstructionError") is not None
        assert table.GetNumberOfRows() == frames, (table.GetNumberOfRows(), frames)
        for data in (mesh, surface, table):
            assert fit_count(data) == self.fits, \
                "FitCount %s, expected %d (no refit?)" % (fit_count(data), self.fits)
        print("   works again (FitCount %d)" % self.fits)

    def reset(self):
        """Back to the good pipeline and default parameters after a failed
        case, so that the next case starts from a working filter."""
        self.proxy.GetClientSideObject().SetAbortExecute(0)
        self.proxy.Input = READER
        self.proxy.ReferenceMedialMesh = MEDIAL
        for name, value in (("ReferenceFrame", 0), ("ARAPWeight", 1.0),
                            ("ARAPWeightAfterUpdates", 0.01), ("MaxIterations", 50),
                            ("ConvergenceTolerance", 1e-6), ("OptimizeRadii", 1),
                            ("CorrespondenceRule", 0)):
            setattr(self.proxy, name, value)
        update(self.proxy, TIMES[-1])
        self.fits = fit_count(fetch(self.proxy, idx=0)) or self.fits

    def fails(self, time_value=None, *phrases, any_of=()):
        text = update(self.proxy, TIMES[-1] if time_value is None else time_value)
        expect_error(self.proxy, text, *phrases, any_of=any_of)
        return text


def case(function):
    """Runs one case; an assertion failure (or any exception) is recorded and
    the next case runs."""
    name = function.__name__
    print("== %s: %s" % (name, (function.__doc__ or "").strip().splitlines()[0]), flush=True)
    start = time.time()
    try:
        function()
        print("   PASS (%.1f s)" % (time.time() - start), flush=True)
    except Exception:  # noqa: BLE001  (a failing case must not stop the others)
        FAILURES.append(name)
        print("   FAIL: %s" % name)
        traceback.print_exc(file=sys.stdout)
        sys.stdout.flush()
        FIT.reset()
    return function


class main_globals_restored:
    """ParaView (builtin session) runs ProgrammableSource/ProgrammableFilter
    scripts in __main__'s namespace after `from numpy import *`, which shadows
    this script's max, min, sum, any, all and abs (and adds 600 names): the
    globals are put back when the block ends."""

    def __enter__(self):
        self.saved = dict(globals())
        return self

    def __exit__(self, *exc):
        names = globals()
        for name in [n for n in names if n not in self.saved]:
            del names[name]
        names.update(self.saved)
        return False


def copy_frames(name):
    folder = os.path.join(TMP, name)
    os.makedirs(folder)
    copies = []
    for path in FRAMES:
        shutil.copy(path, folder)
        copies.append(os.path.join(folder, os.path.basename(path)))
    return copies


def read_lines(path):
    with open(path) as f:
        return f.read().splitlines()


def write_lines(path, lines):
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def drop_last_vertex(path):
    """Removes the last vertex of an OBJ file and every face using it."""
    lines = read_lines(path)
    count = sum(1 for l in lines if l.startswith("v "))
    kept = [l for l in lines
            if not (l.startswith("f ") and count in [int(w.split("/")[0]) for w in l.split()[1:]])]
    last = max(i for i, l in enumerate(kept) if l.startswith("v "))
    del kept[last]
    write_lines(path, kept)
    return count - 1


def swap_face_indices(path):
    """Swaps the first two indices of the first face of an OBJ file."""
    lines = read_lines(path)
    i = next(i for i, l in enumerate(lines) if l.startswith("f "))
    words = lines[i].split()
    words[1], words[2] = words[2], words[1]
    lines[i] = " ".join(words)
    write_lines(path, lines)


def put_nan_vertex(path, vertex=3):
    """Replaces a vertex of an OBJ file by 'v nan 0 0'; returns its 1-based line."""
    lines = read_lines(path)
    i = [i for i, l in enumerate(lines) if l.startswith("v ")][vertex]
    lines[i] = "v nan 0 0"
    write_lines(path, lines)
    return i + 1


def write_ma(name, text):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(textwrap.dedent(text).lstrip())
    return path


GOOD_MA_BODY = """\
    v -1.5 0 0 0.4
    v 0 0 0 0.5
    v 1.5 0 0 0.35
"""


# ---------------------------------------------------------------- setup

READER = TriangleOBJSeriesReader(FileNames=FRAMES)
TIMES = list(READER.TimestepValues)
assert len(TIMES) == NFRAMES == 12, (len(TIMES), NFRAMES)
MEDIAL = MedialMeshReader(FileNames=[t.tube_reference()])
FIT = Fit(READER, MEDIAL)
print("== baseline: the good pipeline fits", flush=True)
FIT.works()


# ---------------------------------------------------------------- surface cases

@case
def point_count_differs():
    """frame 3 has one vertex less than the reference frame"""
    frames = copy_frames("point_count")
    remaining = drop_last_vertex(frames[3])
    reader = TriangleOBJSeriesReader(FileNames=frames)
    FIT.proxy.Input = reader
    FIT.fails(None, "%d vertices" % remaining, any_of=("frame 3", "time step 3"))
    # Fix the file on disk and reload it.
    shutil.copy(FRAMES[3], frames[3])
    assert ReloadFiles(reader)
    FIT.works()
    FIT.proxy.Input = READER
    FIT.works()
    Delete(reader)


@case
def faces_differ():
    """frame 5 has a face with two indices swapped"""
    frames = copy_frames("faces")
    swap_face_indices(frames[5])
    reader = TriangleOBJSeriesReader(FileNames=frames)
    FIT.proxy.Input = reader
    FIT.fails(None, "different triangles", any_of=("frame 5", "time step 5"))
    shutil.copy(FRAMES[5], frames[5])
    assert ReloadFiles(reader)
    FIT.works()
    FIT.proxy.Input = READER
    Delete(reader)
    FIT.works()


@case
def not_polydata():
    """image data (Wavelet) as Input: VTK's input type error"""
    wavelet = Wavelet()
    FIT.proxy.Input = wavelet
    FIT.fails(None, "vtkImageData, but a vtkPolyData is required")
    FIT.proxy.Input = READER
    FIT.works()
    Delete(wavelet)


@case
def no_triangles():
    """a polydata with lines only (Line source) as the surface"""
    line = Line()
    FIT.proxy.Input = line
    FIT.fails(0.0, "no triangles")
    FIT.proxy.Input = READER
    FIT.works()
    Delete(line)


@case
def empty_surface_clip():
    """an empty surface: everything clipped away"""
    clip = Clip(Input=READER, ClipType="Plane")
    clip.ClipType.Origin = [100.0, 0.0, 0.0]
    clip.ClipType.Normal = [1.0, 0.0, 0.0]
    clip.Invert = 0
    surface = ExtractSurface(Input=clip)
    surface.UpdatePipeline(TIMES[0])
    assert fetch(surface).GetNumberOfPoints() == 0
    FIT.proxy.Input = surface
    FIT.fails(None, "no points")
    # Fixed: the clip keeps everything.
    clip.Invert = 1
    FIT.proxy.Input = surface
    FIT.works()
    FIT.proxy.Input = READER
    FIT.works()
    Delete(surface)
    Delete(clip)


@case
def empty_surface_source():
    """an empty polydata from a ProgrammableSource"""
    with main_globals_restored():
        empty = ProgrammableSource(OutputDataSetType="vtkPolyData", Script="pass")
        FIT.proxy.Input = empty
        FIT.fails(0.0, "no points")
        FIT.proxy.Input = READER
        FIT.works()
        Delete(empty)


@case
def single_time_step():
    """one OBJ file: a static surface fits as one frame, no error"""
    one = TriangleOBJSeriesReader(FileNames=[FRAMES[0]], ReadWholeSeries=0)
    FIT.proxy.Input = one
    FIT.works(0.0, frames=1)
    FIT.proxy.UpdatePipelineInformation()
    assert list(FIT.proxy.TimestepValues) == [], list(FIT.proxy.TimestepValues)
    table = fetch(FIT.proxy, idx=2)
    assert table.GetColumnByName("Frame").GetValue(0) == 0
    assert table.GetColumnByName("Time").GetValue(0) == 0.0
    # ReferenceFrame 1 of 1 time step is out of range.
    FIT.proxy.ReferenceFrame = 1
    FIT.fails(0.0, "out of range", "1 time steps")
    FIT.proxy.ReferenceFrame = 0
    FIT.works(0.0, frames=1)
    FIT.proxy.Input = READER
    FIT.works()
    FIT.proxy.UpdatePipelineInformation()
    assert list(FIT.proxy.TimestepValues) == TIMES
    Delete(one)


@case
def nan_vertex_in_reference_frame():
    """an OBJ frame 0 with 'v nan 0 0': the reader's error names file and line"""
    frames = copy_frames("nan0")
    line = put_nan_vertex(frames[0])
    reader = TriangleOBJSeriesReader(FileNames=frames)
    FIT.proxy.Input = reader
    FIT.fails(TIMES[0], "tube_00.obj:%d:" % line, "non-finite")
    shutil.copy(FRAMES[0], frames[0])
    assert ReloadFiles(reader)
    FIT.works()
    FIT.proxy.Input = READER
    FIT.works()
    Delete(reader)


@case
def nan_coordinates_from_a_filter():
    """a ProgrammableFilter making point 7 NaN from time step 4 on"""
    script = textwrap.dedent("""\
        import math
        from vtkmodules.vtkCommonCore import vtkPoints
        from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
        info = self.GetOutputInformation(0)
        now = info.Get(sddp.UPDATE_TIME_STEP()) if info.Has(sddp.UPDATE_TIME_STEP()) else 0.0
        out = self.GetOutput()
        out.ShallowCopy(self.GetInput())
        if now >= %r:
            points = vtkPoints()
            points.DeepCopy(self.GetInput().GetPoints())
            points.SetPoint(7, math.nan, 0.0, 0.0)
            out.SetPoints(points)
        """) % TIMES[4]
    with main_globals_restored():
        nan = ProgrammableFilter(Input=READER, Script=script)
        FIT.proxy.Input = nan
        FIT.fails(None, "time step 4", "not finite")
        nan.Script = "self.GetOutput().ShallowCopy(self.GetInput())"
        FIT.works()
        FIT.proxy.Input = READER
        FIT.works()
        Delete(nan)


CHILD_TIMEOUT = 30  # s; the child needs about 2 s when the pipeline does not hang
CHILD_NAN_LATER_FRAME = r"""
import os, shutil, sys, tempfile
from paraview.simple import *
from paraview import servermanager as sm
import dmat_testing as t
folder = sys.argv[1]  # in the parent's temp dir: removed by the parent, even after a hang
frames = []
for path in t.tube_frames():
    shutil.copy(path, folder)
    frames.append(os.path.join(folder, os.path.basename(path)))
with open(frames[4]) as f:
    lines = f.read().splitlines()
i = [i for i, l in enumerate(lines) if l.startswith("v ")][3]
lines[i] = "v nan 0 0"
with open(frames[4], "w") as f:
    f.write("\n".join(lines) + "\n")
reader = TriangleOBJSeriesReader(FileNames=frames)
fit = DeformableMedialMesh(Input=reader,
                           ReferenceMedialMesh=MedialMeshReader(FileNames=[t.tube_reference()]))
print("LINE %d" % (i + 1), flush=True)
with t.CapturedErrors() as captured:
    fit.UpdatePipeline(reader.TimestepValues[-1])
print("POINTS %d" % sm.Fetch(fit, idx=0).GetNumberOfPoints())
print("ERRORS<<" + captured.text + ">>ERRORS")
"""


@case
def nan_vertex_in_later_frame():
    """frame 4 unreadable ('v nan 0 0'): the fit must stop with the reader's error, not hang"""
    # Run in a child pvpython: a pipeline that loops forever must not hang this test.
    pvpython = os.environ.get("DMAT_PVPYTHON") or shutil.which("pvpython") or "/usr/bin/pvpython"
    script = os.path.join(TMP, "child_nan_later_frame.py")
    child_dir = os.path.join(TMP, "child_frames")
    os.makedirs(child_dir)
    with open(script, "w") as f:
        f.write(CHILD_NAN_LATER_FRAME)
    start = time.time()
    try:
        child = subprocess.run([pvpython, "--force-offscreen-rendering", script, child_dir],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                               text=True, timeout=CHILD_TIMEOUT)
    except subprocess.TimeoutExpired:
        raise AssertionError(
            "DeformableMedialMesh hangs (UpdatePipeline did not return in %d s) when the input "
            "fails upstream (reader error) on a frame after the reference frame" % CHILD_TIMEOUT) from None
    output = child.stdout
    assert child.returncode == 0, "child pvpython exited %d:\n%s" % (child.returncode, output)
    line = int(output.split("LINE ")[1].split()[0])
    text = output.split("ERRORS<<")[1].split(">>ERRORS")[0]
    assert "tube_04.obj:%d:" % line in text and "non-finite" in text, text
    assert "POINTS 0" in output, output
    print("   error as expected in %.1f s: %s" % (time.time() - start, first_message(text)))


# ---------------------------------------------------------------- reference medial mesh cases

@case
def reference_without_radius():
    """a Sphere source (no Radius array) as ReferenceMedialMesh"""
    sphere = Sphere()
    FIT.proxy.ReferenceMedialMesh = sphere
    FIT.fails(None, "Radius")
    FIT.proxy.ReferenceMedialMesh = MEDIAL
    FIT.works()
    Delete(sphere)


@case
def reference_invalid_index():
    """a .ma file with an edge to sphere 9 of 3: the reader names file and line"""
    path = write_ma("bad_index.ma", "3 2 0\n" + GOOD_MA_BODY + "    e 0 1\n    e 1 9\n")
    reader = MedialMeshReader(FileNames=[path])
    FIT.proxy.ReferenceMedialMesh = reader
    FIT.fails(None, "bad_index.ma:6:", "sphere index 9")
    write_ma("bad_index.ma", "3 2 0\n" + GOOD_MA_BODY + "    e 0 1\n    e 1 2\n")
    assert ReloadFiles(reader)
    FIT.works()
    FIT.proxy.ReferenceMedialMesh = MEDIAL
    FIT.works()
    Delete(reader)


@case
def reference_zero_radius():
    """a .ma file with a sphere of radius 0"""
    path = write_ma("zero_radius.ma", """\
        3 2 0
        v -1.5 0 0 0.4
        v 0 0 0 0
        v 1.5 0 0 0.35
        e 0 1
        e 1 2
        """)
    reader = MedialMeshReader(FileNames=[path])
    FIT.proxy.ReferenceMedialMesh = reader
    FIT.fails(None, "zero_radius.ma", "non-positive radius")
    FIT.proxy.ReferenceMedialMesh = MEDIAL
    FIT.works()
    Delete(reader)


@case
def reference_negative_radius():
    """a valid .ma through Calculator(Radius = -1)"""
    negative = Calculator(Input=MEDIAL, ResultArrayName="Radius", Function="-1")
    FIT.proxy.ReferenceMedialMesh = negative
    FIT.fails(None, "non-positive radius")
    negative.Function = "Radius"
    FIT.works()
    FIT.proxy.ReferenceMedialMesh = MEDIAL
    FIT.works()
    Delete(negative)


@case
def reference_malformed():
    """a .ma file with a non-numeric token: 'file.ma:LINE:'"""
    path = write_ma("malformed.ma", """\
        3 2 0
        v -1.5 0 0 0.4
        v 0 abc 0 0.5
        v 1.5 0 0 0.35
        e 0 1
        e 1 2
        """)
    reader = MedialMeshReader(FileNames=[path])
    FIT.proxy.ReferenceMedialMesh = reader
    FIT.fails(None, "malformed.ma:3:", "'abc'")
    FIT.proxy.ReferenceMedialMesh = MEDIAL
    FIT.works()
    Delete(reader)


@case
def medial_axis_transform_and_no_reference():
    """MedialAxisTransform works; without ReferenceMedialMesh the fit computes one; bad counts fail"""
    transform = MedialAxisTransform(Input=READER, NumberOfSpheres=8)
    text = update(transform, TIMES[0])
    assert "ERROR" not in text, text
    mesh = fetch(transform)
    assert mesh.GetNumberOfPoints() == 8 and mesh.GetPointData().GetArray("Radius") is not None
    # Its output as the reference works like a .ma file would.
    FIT.proxy.ReferenceMedialMesh = transform
    FIT.works(spheres=8)
    FIT.proxy.ReferenceMedialMesh = MEDIAL
    FIT.works()
    Delete(transform)
    # A DeformableMedialMesh made without a reference computes one on the
    # reference frame; NumberOfSpheres below 2 is an error.
    lone = DeformableMedialMesh(Input=READER, NumberOfSpheres=8)
    text = update(lone, TIMES[0])
    assert "ERROR" not in text, text
    mesh = fetch(lone, idx=0)
    assert mesh.GetNumberOfPoints() == 8 and fit_count(mesh) == 1
    # One rule for both filters and both tools (issue 11: MedialAxisTransform
    # once turned 0 and -5 into 2 silently): 2 to 100000, else an error.
    for bad in (1, 0, -5, 100001):
        lone.NumberOfSpheres = bad
        text = update(lone, TIMES[0])
        expect_error(lone, text, "NumberOfSpheres",
                     "at least 2 and at most 100000 spheres, got %d" % bad)
        transform = MedialAxisTransform(Input=READER, NumberOfSpheres=bad)
        text = update(transform, TIMES[0])
        assert "NumberOfSpheres" in text and \
            "at least 2 and at most 100000 spheres, got %d" % bad in text, text
        assert fetch(transform).GetNumberOfPoints() == 0
        transform.NumberOfSpheres = 8
        assert "ERROR" not in update(transform, TIMES[0])
        assert fetch(transform).GetNumberOfPoints() == 8
        Delete(transform)
    lone.ReferenceMedialMesh = MEDIAL
    assert "ERROR" not in update(lone, TIMES[0])
    assert fit_count(fetch(lone, idx=0)) == 2
    Delete(lone)


@case
def reference_removed():
    """ReferenceMedialMesh cleared on a working filter: it refits with a computed reference"""
    FIT.proxy.ReferenceMedialMesh = []
    connections = FIT.proxy.GetClientSideObject().GetNumberOfInputConnections(1)
    try:
        assert connections == 0, (
            "clearing the ReferenceMedialMesh property leaves the VTK input connected "
            "(%d connection): the InputProperty needs null_on_empty=\"1\"; the filter silently "
            "keeps its fit made with the old reference (no refit, no error)" % connections)
        # Without a reference the fit computes one (NumberOfSpheres spheres).
        FIT.proxy.NumberOfSpheres = 6
        text = update(FIT.proxy, TIMES[-1])
        assert "ERROR" not in text, text
        assert fetch(FIT.proxy, idx=0).GetNumberOfPoints() == 6
    finally:
        FIT.proxy.ReferenceMedialMesh = MEDIAL
        # Reconnecting may or may not refit (no refit when the old connection stayed).
        update(FIT.proxy, TIMES[-1])
        FIT.fits = fit_count(fetch(FIT.proxy, idx=0)) or FIT.fits
    FIT.proxy.ARAPWeight = 2.0
    FIT.works()
    FIT.proxy.ARAPWeight = 1.0
    FIT.works()


# ---------------------------------------------------------------- parameter cases

@case
def reference_frame_out_of_range():
    """ReferenceFrame 12 and -1 on 12 frames: 'out of range'"""
    FIT.proxy.ReferenceFrame = NFRAMES
    FIT.fails(None, "out of range", "ReferenceFrame %d" % NFRAMES)
    # The error stays while nothing changes, at any time, and does not refit.
    FIT.fails(TIMES[2], "out of range")
    FIT.proxy.ReferenceFrame = -1
    FIT.fails(None, "out of range")
    FIT.proxy.ReferenceFrame = NFRAMES - 1
    FIT.works()
    FIT.proxy.ReferenceFrame = 0
    FIT.works()


def bad_parameter(name, bad_values, good_value, *phrases):
    for value in bad_values:
        setattr(FIT.proxy, name, value)
        FIT.fails(None, *phrases)
        FIT.fails(TIMES[0], *phrases)  # still failing at another time: the error stays
    setattr(FIT.proxy, name, good_value)
    FIT.works()


@case
def arap_weight_not_positive():
    """ARAPWeight 0 and -1: 'ARAP weight'"""
    bad_parameter("ARAPWeight", (0.0, -1.0), 1.0, "ARAP weight")


@case
def update_arap_weight_not_positive():
    """ARAPWeightAfterUpdates 0 and -1: 'ARAP weight after footprint updates'"""
    bad_parameter("ARAPWeightAfterUpdates", (0.0, -1.0), 0.01, "ARAP weight after footprint updates")


@case
def max_iterations_zero():
    """MaxIterations 0"""
    bad_parameter("MaxIterations", (0, -3), 50, "max iterations")


@case
def tolerance_negative():
    """ConvergenceTolerance -1"""
    bad_parameter("ConvergenceTolerance", (-1.0,), 1e-6, "tolerance")


@case
def correspondence_rule_unknown():
    """CorrespondenceRule 5"""
    bad_parameter("CorrespondenceRule", (5, -1), 0, "CorrespondenceRule")
    FIT.proxy.CorrespondenceRule = 1
    FIT.works()
    FIT.proxy.CorrespondenceRule = 0
    FIT.works()


# ---------------------------------------------------------------- aborting

class abort_once:
    """Aborts `proxy`'s algorithm once, when its progress passes `at` (as a
    user pressing the progress bar's stop button once would); records the
    progress values seen."""

    def __init__(self, proxy, at=0.2):
        self.algorithm = proxy.GetClientSideObject()
        self.at = at
        self.progress = []
        self.aborted = False

    def __enter__(self):
        def abort(caller, event):
            self.progress.append(caller.GetProgress())
            if caller.GetProgress() > self.at and not self.aborted:
                self.aborted = True
                caller.SetAbortExecute(1)

        self.tag = self.algorithm.AddObserver("ProgressEvent", abort)
        return self

    def __exit__(self, *exc):
        self.algorithm.RemoveObserver(self.tag)
        return False


def own_outputs(proxy):
    """The algorithm's own output data objects (no pipeline request)."""
    algorithm = proxy.GetClientSideObject()
    return [algorithm.GetOutputDataObject(port) for port in range(algorithm.GetNumberOfOutputPorts())]


ABORTS = []


def aborted_fit(time_value):
    """Aborts a refit of FIT (a new ARAPWeight) part way at `time_value`:
    a warning and no error, the abort flag cleared, every output empty (the
    algorithm's own, and ports 1 and 2 as downstream sees them)."""
    ABORTS.append(time_value)
    FIT.proxy.ARAPWeight = 1.5 + 0.01 * len(ABORTS)  # a new weight: something to fit
    with abort_once(FIT.proxy) as watch:
        text = update(FIT.proxy, time_value)
    assert watch.aborted, watch.progress
    assert "aborted" in text and "ERROR" not in text, text
    # Stopped part way: a few frames' progress, then the executive's final 1.
    assert len(watch.progress) >= 2 and 0.2 < watch.progress[-2] < 0.5, watch.progress
    assert FIT.proxy.GetClientSideObject().GetAbortExecute() == 0
    mesh, surface, table = own_outputs(FIT.proxy)
    assert mesh.GetNumberOfPoints() == 0 and surface.GetNumberOfPoints() == 0
    assert table.GetNumberOfRows() == 0
    # The rest of the update that was aborted is served consistently: empty.
    assert fetch(FIT.proxy, idx=1).GetNumberOfPoints() == 0
    assert fetch(FIT.proxy, idx=2).GetNumberOfRows() == 0
    print("   aborted as expected: %s" % first_message(text))


def csv_rows(port):
    """The rows ParaView's CSV writer writes for an output port."""
    path = os.path.join(TMP, "frame_errors_%d.csv" % len(os.listdir(TMP)))
    writer = CSVWriter(Input=port, FileName=path)
    with quiet():
        writer.UpdatePipeline()
    Delete(writer)
    with open(path) as f:
        return len(f.read().splitlines()) - 1  # the header


def expect_fitted_everywhere(time_value, what):
    """After a refit: FitCount one more on all three ports as Fetch sees them,
    the table's rows reach Fetch and the CSV writer, and outputs 0 and 1 are
    the frame asked for."""
    FIT.fits += 1
    mesh, surface, table = fetch_all(FIT.proxy)
    counts = [fit_count(d) for d in (mesh, surface, table)]
    assert counts == [FIT.fits] * 3, "%s: FitCount %s, expected %d on all ports" % (
        what, counts, FIT.fits)
    assert mesh.GetNumberOfPoints() == 3 and surface.GetNumberOfPoints() == 626, what
    assert table.GetNumberOfRows() == NFRAMES, "%s: %d table rows" % (what, table.GetNumberOfRows())
    assert csv_rows(OutputPort(FIT.proxy, 2)) == NFRAMES, "%s: CSV writer rows" % what
    k = TIMES.index(time_value)
    errors = surface.GetPointData().GetArray("RelativeReconstructionError")
    largest = errors.GetRange()[1]
    assert abs(largest - table.GetColumnByName("MaxError").GetValue(k)) <= 1e-12, (what, k)
    print("   %s: refitted (FitCount %d), %d rows through Fetch and the CSV writer"
          % (what, FIT.fits, NFRAMES))


@case
def abort_then_update_at_the_same_time():
    """Abort during the fit; UpdatePipeline at the same time fits again, all three ports"""
    aborted_fit(TIMES[3])
    text = update(FIT.proxy, TIMES[3])
    assert "aborted" not in text and "ERROR" not in text, first_message(text)
    expect_fitted_everywhere(TIMES[3], "the same time")


@case
def abort_then_scrub():
    """Abort during the fit; UpdatePipeline at another time fits again and Frame Errors has its rows"""
    aborted_fit(TIMES[3])
    text = update(FIT.proxy, TIMES[8])
    assert "aborted" not in text and "ERROR" not in text, first_message(text)
    expect_fitted_everywhere(TIMES[8], "another time")
    # Scrubbing on serves the cache: no refit.
    update(FIT.proxy, TIMES[1])
    assert [fit_count(d) for d in fetch_all(FIT.proxy)] == [FIT.fits] * 3


@case
def abort_then_scrub_the_surface_port():
    """Abort; a filter on Surface Error asks for another time: the refit reaches the table too"""
    aborted_fit(TIMES[2])
    calc = Calculator(Input=OutputPort(FIT.proxy, 1), ResultArrayName="twice",
                      Function="RelativeReconstructionError*2")
    with quiet() as block:
        calc.UpdatePipeline(TIMES[6])
    assert "ERROR" not in block.text, block.text
    assert fetch(calc).GetNumberOfPoints() == 626
    # The table port was served empty before this refit; it has rows now.
    table = fetch(FIT.proxy, idx=2)
    assert table.GetNumberOfRows() == NFRAMES, table.GetNumberOfRows()
    FIT.fits += 1
    assert fit_count(table) == FIT.fits, (fit_count(table), FIT.fits)
    Delete(calc)


@case
def abort_then_property_change():
    """Abort during the fit; a property change then fits again"""
    aborted_fit(TIMES[-1])
    FIT.proxy.ARAPWeight = 1.25
    FIT.works()


def table_column(proxy, name):
    table = fetch(proxy, idx=2)
    column = table.GetColumnByName(name)
    return [column.GetValue(i) for i in range(column.GetNumberOfTuples())]


def field_value(data, name):
    return data.GetFieldData().GetArray(name).GetValue(0)


@case
def stray_vertex_is_not_surface():
    """A vertex in no triangle (a stray 'v' line) is left out with a warning: the clean fit's errors"""
    # It once counted as surface: the diagonal grew, so the errors looked
    # better than the clean run's while the fit was worse (issue 11).
    folder = os.path.join(TMP, "stray")
    os.makedirs(folder)
    stray_frames = []
    for path in FRAMES:
        target = os.path.join(folder, os.path.basename(path))
        write_lines(target, read_lines(path) + ["v 1000 0 0"])
        stray_frames.append(target)
    stray = TriangleOBJSeriesReader(FileNames=stray_frames)
    clean = DeformableMedialMesh(Input=READER, ReferenceMedialMesh=MEDIAL)
    fit = DeformableMedialMesh(Input=stray, ReferenceMedialMesh=MEDIAL)
    transform = MedialAxisTransform(Input=stray, NumberOfSpheres=8)
    clean_transform = MedialAxisTransform(Input=READER, NumberOfSpheres=8)
    try:
        assert "ERROR" not in update(clean, TIMES[3])
        text = update(fit, TIMES[3])
        assert "ERROR" not in text, text
        assert "1 of the input's 627 points are in no triangle" in text, text
        print("   warning: %s" % first_message(text))
        for column in ("MeanError", "MaxError"):
            got, want = table_column(fit, column), table_column(clean, column)
            assert got == want, (column, got[:3], want[:3])
        surface = fetch(fit, idx=1)
        assert surface.GetNumberOfPoints() == 627, surface.GetNumberOfPoints()
        errors = surface.GetPointData().GetArray("RelativeReconstructionError")
        assert math.isnan(errors.GetValue(626)), errors.GetValue(626)
        clean_errors = fetch(clean, idx=1).GetPointData().GetArray("RelativeReconstructionError")
        assert all(errors.GetValue(i) == clean_errors.GetValue(i) for i in range(626))
        print("   frame errors equal the clean surface's; the stray point's error is NaN")
        text = update(transform, TIMES[0])
        assert "ERROR" not in text and "in no triangle" in text, text
        assert "ERROR" not in update(clean_transform, TIMES[0])
        got, want = fetch(transform), fetch(clean_transform)
        for name in ("MeanError", "MaxError", "SurfaceDiagonal"):
            assert field_value(got, name) == field_value(want, name), name
        print("   MedialAxisTransform: the clean surface's medial mesh and errors")
    finally:
        for proxy in (transform, clean_transform, fit, clean, stray):
            Delete(proxy)


@case
def coordinates_of_1e130():
    """A surface at 1e130: MedialAxisTransform works, the fit refuses it with a message"""
    # Qhull once segfaulted on it and killed pvpython (issue 11).
    folder = os.path.join(TMP, "huge")
    os.makedirs(folder)
    huge_frames = []
    for path in FRAMES[:3]:
        lines = []
        for line in read_lines(path):
            if line.startswith("v "):
                line = "v " + " ".join(repr(float(w) * 1e130) for w in line.split()[1:4])
            lines.append(line)
        target = os.path.join(folder, os.path.basename(path))
        write_lines(target, lines)
        huge_frames.append(target)
    huge = TriangleOBJSeriesReader(FileNames=huge_frames)
    transform = MedialAxisTransform(Input=huge, NumberOfSpheres=8)
    unit = MedialAxisTransform(Input=READER, NumberOfSpheres=8)
    fit = DeformableMedialMesh(Input=huge, NumberOfSpheres=8)
    try:
        text = update(transform, 0.0)
        assert "ERROR" not in text, text
        mesh = fetch(transform)
        assert mesh.GetNumberOfPoints() == 8, mesh.GetNumberOfPoints()
        assert "ERROR" not in update(unit, 0.0)
        reference = fetch(unit)
        mean, want = field_value(mesh, "MeanError"), field_value(reference, "MeanError")
        assert abs(mean - want) <= 0.25 * want, (mean, want)
        radius = mesh.GetPointData().GetArray("Radius").GetRange()[1]
        want = reference.GetPointData().GetArray("Radius").GetRange()[1] * 1e130
        assert abs(radius - want) <= 0.1 * want, (radius, want)
        print("   MedialAxisTransform: 8 spheres, mean error %.3g (unit surface %.3g)"
              % (mean, field_value(reference, "MeanError")))
        text = update(fit, 0.0)
        expect_error(fit, text, "diagonals from 1e-100 to 1e100", "rescale the input")
        fit.Input = READER
        assert "ERROR" not in update(fit, TIMES[0])
        assert fetch(fit, idx=0).GetNumberOfPoints() == 8
        print("   the same filter fits once the input is of ordinary size")
    finally:
        for proxy in (fit, unit, transform, huge):
            Delete(proxy)


@case
def medial_axis_transform_abort_then_update():
    """Abort MedialAxisTransform; the next UpdatePipeline computes it again, as the warning says"""
    transform = MedialAxisTransform(Input=READER, NumberOfSpheres=8)
    try:
        with abort_once(transform, at=0.1) as watch:
            text = update(transform, TIMES[0])
        assert watch.aborted, watch.progress
        assert "aborted" in text and "ERROR" not in text, text
        assert own_outputs(transform)[0].GetNumberOfPoints() == 0
        assert transform.GetClientSideObject().GetAbortExecute() == 0
        print("   aborted as expected: %s" % first_message(text))
        text = update(transform, TIMES[0])
        assert "aborted" not in text and "ERROR" not in text, first_message(text)
        mesh = fetch(transform)
        assert mesh.GetNumberOfPoints() == 8, mesh.GetNumberOfPoints()
        assert mesh.GetPointData().GetArray("Radius") is not None
        print("   computed again on the next update: 8 spheres")
    finally:
        Delete(transform)


# ---------------------------------------------------------------- the end

print("== the filter still works after all cases: a property change refits, scrubbing does not",
      flush=True)
try:
    FIT.proxy.ARAPWeight = 0.75
    FIT.works(TIMES[0])
    for step in (TIMES[5], TIMES[-1]):
        assert "ERROR" not in update(FIT.proxy, step)
        assert fit_count(fetch(FIT.proxy, idx=0)) == FIT.fits
    print("   PASS")
except Exception:  # noqa: BLE001
    FAILURES.append("final_check")
    traceback.print_exc(file=sys.stdout)
if FAILURES:
    print("test_bad_input: %d case(s) failed: %s" % (len(FAILURES), ", ".join(FAILURES)))
    sys.exit(1)
print("test_bad_input: all checks passed")
