"""The plugin end to end in pvpython: OBJ frames and a .ma opened with
OpenDataFile, DeformableMedialMesh's three outputs checked against dmat-fit
(the solver's own command) frame by frame (Stage2Dropped too: none with the
tube's 3 spheres, some with 200 spheres on it), time steps, the cached fit
(scrubbing does not refit, a property change does, and the reader does
not read a fitted frame again), and SaveData to .ma.
Runs on Data/bending-tube, then on ../shared/data/horse-gallop when present."""
import csv
import os
import subprocess
import sys
import tempfile

from paraview.simple import *  # noqa: F401,F403  (the plugin comes through PV_PLUGIN_PATH)
from paraview import servermanager as sm

import dmat_testing as t

VTK_FLOAT, VTK_DOUBLE = 10, 11


def read_ma(path):
    with open(path) as f:
        lines = [l.split() for l in f if l.strip() and not l.startswith("#")]
    nv = int(lines[0][0])
    spheres = [tuple(float(x) for x in l[1:5]) for l in lines[1:] if l[0] == "v"]
    assert len(spheres) == nv
    return spheres


def run_dmat_fit(frames, medial, out, extra=()):
    command = [os.path.join(t.BINARY_DIR, "bin", "dmat-fit"), "--frames", *frames,
               "--medial", medial, "--out", out, "--quiet", *extra]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "errors.csv")) as f:
        return list(csv.DictReader(f))


def close(a, b, rel=1e-7, absolute=1e-12):
    return abs(a - b) <= absolute + rel * max(abs(a), abs(b))


def check_sequence(name, frames, medial, reference_frame=0, weight=1.0):
    print("== %s: %d frames, reference frame %d" % (name, len(frames), reference_frame))
    reader = OpenDataFile(frames)
    assert reader.GetXMLName() == "TriangleOBJSeriesReader", reader.GetXMLName()
    steps = list(reader.TimestepValues)
    assert len(steps) == len(frames), (len(steps), len(frames))
    ma = OpenDataFile(medial)
    assert ma.GetXMLName() == "MedialMeshReader", ma.GetXMLName()
    fit = DeformableMedialMesh(Input=reader, ReferenceMedialMesh=ma,
                               ReferenceFrame=reference_frame, ARAPWeight=weight)
    # Defaults as documented.
    assert fit.MaxIterations == 50 and abs(fit.ConvergenceTolerance - 1e-6) < 1e-18
    assert fit.OptimizeRadii == 1 and fit.NumberOfSpheres == 200
    assert abs(fit.ARAPWeightAfterUpdates - 0.01) < 1e-15, fit.ARAPWeightAfterUpdates

    with tempfile.TemporaryDirectory() as out:
        rows = run_dmat_fit(frames, medial, out,
                            ["--reference-frame", str(reference_frame), "--arap-weight", str(weight)])
        reference_spheres = read_ma(medial)
        for k in range(len(frames)):
            fit.UpdatePipeline(steps[k])
            mesh = sm.Fetch(fit, idx=0)
            surface = sm.Fetch(fit, idx=1)
            table = sm.Fetch(fit, idx=2)
            # The first update fitted once; every later time step is served from the cache.
            for data in (mesh, surface, table):
                assert data.GetFieldData().GetArray("FitCount").GetValue(0) == 1
            # Output 0: the fitted medial mesh equals dmat-fit's frame_k.ma.
            spheres = read_ma(os.path.join(out, "frame_%04d.ma" % k))
            assert mesh.GetNumberOfPoints() == len(spheres) == len(reference_spheres)
            radius = mesh.GetPointData().GetArray("Radius")
            for l, (x, y, z, r) in enumerate(spheres):
                p = mesh.GetPoint(l)
                assert close(p[0], x) and close(p[1], y) and close(p[2], z), (k, l, p, (x, y, z))
                assert close(radius.GetValue(l), r), (k, l)
            # Output 1: the surface at this time with its error arrays.
            arrays = surface.GetPointData()
            absolute = arrays.GetArray("ReconstructionError")
            relative = arrays.GetArray("RelativeReconstructionError")
            primitive = arrays.GetArray("PrimitiveId")
            assert arrays.GetScalars().GetName() == "RelativeReconstructionError"
            n = surface.GetNumberOfPoints()
            assert absolute.GetNumberOfTuples() == n and relative.GetNumberOfTuples() == n
            primitives = mesh.GetNumberOfPolys() + mesh.GetNumberOfLines()
            lo, hi = primitive.GetRange()
            assert 0 <= lo and hi < primitives, (lo, hi, primitives)
            ratio = None
            total = 0.0
            largest = 0.0
            for i in range(n):
                a, b = absolute.GetValue(i), relative.GetValue(i)
                assert a >= 0.0
                if a > 0.0:
                    ratio = ratio or a / b
                    assert close(a / b, ratio, 1e-12)
                total += b
                largest = max(largest, b)
            # Output 2: one row per frame, the same numbers as dmat-fit.
            assert table.GetNumberOfRows() == len(frames)
            row = rows[k]
            for column, key in (("MeanError", "mean"), ("RMSError", "rms"), ("MaxError", "max"),
                                ("Energy", "energy")):
                got = table.GetColumnByName(column).GetValue(k)
                assert close(got, float(row[key]), 1e-7), (k, column, got, row[key])
            assert table.GetColumnByName("Iterations").GetValue(k) == int(row["iterations"])
            dropped = table.GetColumnByName("Stage2Dropped").GetValue(k)
            assert dropped == int(row["stage2_dropped"]), (k, dropped, row["stage2_dropped"])
            # How the frame was fitted: the same start, rounds and safeguards.
            assert table.GetColumnByName("Start").GetValue(k) == row["start"], (k, row["start"])
            for column, key in (("Rounds", "rounds"), ("KeptRound", "kept_round"),
                                ("StrongPriorRefit", "strong_prior_refit"),
                                ("OtherStartTaken", "other_start"),
                                ("Stage2DampingRetries", "damping_retries")):
                got = table.GetColumnByName(column).GetValue(k)
                assert got == int(row[key]), (k, column, got, row[key])
            assert table.GetColumnByName("Frame").GetValue(k) == k
            assert table.GetColumnByName("Time").GetValue(k) == steps[k]
            # The table's mean and max are the surface arrays' own.
            assert close(total / n, float(row["mean"]), 1e-7)
            assert close(largest, float(row["max"]), 1e-7)
        print("   outputs equal dmat-fit on every frame; FitCount stayed 1 over %d time steps"
              % len(frames))

    # MedialMeshEnvelope follows the fitted medial mesh through time: its
    # points lie within the spheres' reach and change with the time step.
    envelope = MedialMeshEnvelope(Input=OutputPort(fit, 0), Resolution=12)
    previous = None
    for k in (0, len(steps) - 1):
        envelope.UpdatePipeline(steps[k])
        shell = sm.Fetch(envelope)
        mesh = sm.Fetch(fit, idx=0)
        assert shell.GetNumberOfPolys() > 0 and shell.GetNumberOfPoints() > 0
        assert shell.GetInformation().Get(shell.DATA_TIME_STEP()) == steps[k]
        radius = mesh.GetPointData().GetArray("Radius")
        reach = max(radius.GetValue(l) for l in range(mesh.GetNumberOfPoints()))
        lo = [min(mesh.GetPoint(l)[d] for l in range(mesh.GetNumberOfPoints())) - reach for d in range(3)]
        hi = [max(mesh.GetPoint(l)[d] for l in range(mesh.GetNumberOfPoints())) + reach for d in range(3)]
        b = shell.GetBounds()
        for d in range(3):
            assert lo[d] - 1e-9 <= b[2 * d] and b[2 * d + 1] <= hi[d] + 1e-9, (k, d, b, lo, hi)
        assert previous is None or previous != b
        previous = b
    Delete(envelope)

    # Time: the medial mesh and the surface carry the input's time steps.
    assert list(fit.TimestepValues) == steps
    # Changing a property refits; so does changing it back.
    fit.ARAPWeight = weight * 2.0
    fit.UpdatePipeline(steps[-1])
    assert sm.Fetch(fit, idx=0).GetFieldData().GetArray("FitCount").GetValue(0) == 2
    fit.ARAPWeight = weight
    fit.UpdatePipeline(steps[0])
    assert sm.Fetch(fit, idx=0).GetFieldData().GetArray("FitCount").GetValue(0) == 3
    # So does the weight after footprint updates, and it reaches the solver:
    # the last frame's errors change with it.
    def last_frame_mean():
        table = sm.Fetch(fit, idx=2)
        return table.GetColumnByName("MeanError").GetValue(table.GetNumberOfRows() - 1)
    default_mean = last_frame_mean()
    fit.ARAPWeightAfterUpdates = 0.1
    fit.UpdatePipeline(steps[0])
    assert sm.Fetch(fit, idx=0).GetFieldData().GetArray("FitCount").GetValue(0) == 4
    assert last_frame_mean() != default_mean, default_mean
    fit.ARAPWeightAfterUpdates = 0.01
    fit.UpdatePipeline(steps[0])

    # SaveData writes the fitted medial mesh as .ma; it reads back unchanged.
    with tempfile.TemporaryDirectory() as out:
        path = os.path.join(out, "fitted.ma")
        SaveData(path, proxy=OutputPort(fit, 0))
        back = sm.Fetch(OpenDataFile(path))
        mesh = sm.Fetch(fit, idx=0)
        assert back.GetNumberOfPoints() == mesh.GetNumberOfPoints()
        assert back.GetNumberOfPolys() == mesh.GetNumberOfPolys()
        assert back.GetNumberOfLines() == mesh.GetNumberOfLines()
        for l in range(mesh.GetNumberOfPoints()):
            assert back.GetPoint(l) == mesh.GetPoint(l)
    for proxy in (fit, ma, reader):
        Delete(proxy)


def stage2_dropped(fit):
    table = sm.Fetch(fit, idx=2)
    column = table.GetColumnByName("Stage2Dropped")
    return [column.GetValue(k) for k in range(table.GetNumberOfRows())]


def check_stage2_dropped():
    """Stage2Dropped says which frames kept their stage-1 fit, the same frames
    as dmat-fit's stage2_dropped: none with the tube's 3-sphere reference
    mesh, and none with 200 spheres built on frame 7 either (few vertices per
    slab, where the appendix's stage 2 once ran away: the damped stage 2
    with footprint updates does not, issue 14)."""
    print("== Stage2Dropped: none with 3 or with 200 spheres on the tube")
    frames = t.tube_frames()
    reader = OpenDataFile(frames)
    ma = OpenDataFile(t.tube_reference())
    steps = list(reader.TimestepValues)
    few = DeformableMedialMesh(Input=reader, ReferenceMedialMesh=ma)
    few.UpdatePipeline(steps[0])
    assert stage2_dropped(few) == [0] * len(frames), stage2_dropped(few)
    many = DeformableMedialMesh(Input=reader, NumberOfSpheres=200, ReferenceFrame=7)
    many.UpdatePipeline(steps[7])
    dropped = stage2_dropped(many)
    with tempfile.TemporaryDirectory() as out:
        command = [os.path.join(t.BINARY_DIR, "bin", "dmat-fit"), "--frames", *frames,
                   "--spheres", "200", "--reference-frame", "7", "--out", out, "--quiet"]
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "errors.csv")) as f:
            expected = [int(row["stage2_dropped"]) for row in csv.DictReader(f)]
    print("   dropped frames with 200 spheres: %s (dmat-fit: %s)"
          % ([k for k, d in enumerate(dropped) if d], [k for k, d in enumerate(expected) if d]))
    assert dropped == expected, (dropped, expected)
    assert sum(dropped) == 0, dropped
    for proxy in (many, few, ma, reader):
        Delete(proxy)


def check_downstream_of_the_surface_port():
    """A filter on port 1 (Surface Error) asking for time t gets frame t,
    even after port 0 was last updated at another time (the filter once read
    port 0's stale UPDATE_TIME_STEP first)."""
    print("== a Calculator on Surface Error follows its own time requests")
    reader = OpenDataFile(t.tube_frames())
    ma = OpenDataFile(t.tube_reference())
    fit = DeformableMedialMesh(Input=reader, ReferenceMedialMesh=ma)
    calc = Calculator(Input=OutputPort(fit, 1), ResultArrayName="twice",
                      Function="RelativeReconstructionError*2")
    steps = list(reader.TimestepValues)
    fit.UpdatePipeline(steps[2])
    table = sm.Fetch(fit, idx=2)
    for k in (5, 9, 0, 11):
        calc.UpdatePipeline(steps[k])
        out = sm.Fetch(calc)
        errors = out.GetPointData().GetArray("RelativeReconstructionError")
        n = out.GetNumberOfPoints()
        mean = sum(errors.GetValue(i) for i in range(n)) / n
        want = table.GetColumnByName("MeanError").GetValue(k)
        assert close(mean, want, 1e-9), (k, mean, want)
        twice = out.GetPointData().GetArray("twice")
        assert close(twice.GetValue(n // 2), 2.0 * errors.GetValue(n // 2), 1e-12)
    for proxy in (calc, fit, ma, reader):
        Delete(proxy)


def obj_points(path):
    with open(path) as f:
        return [tuple(float(x) for x in l.split()[1:4]) for l in f if l.startswith("v ")]


def vtp_points(path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    data = r.GetOutput()
    return [data.GetPoint(i) for i in range(data.GetNumberOfPoints())]


def check_scrubbing_reads_nothing(name, reader, frame_points, point_type, **fit_properties):
    """After the fit every time step is served from the filter's cache: the
    reader does not execute again, whatever time it holds (another view may
    have moved it), and Surface Error carries that frame's own points."""
    print("== scrubbing %s reads no frame again" % name)
    steps = list(reader.TimestepValues)
    fit = DeformableMedialMesh(Input=reader, **fit_properties)
    runs = []
    reader.GetClientSideObject().AddObserver("EndEvent", lambda *a: runs.append(1))
    fit.UpdatePipeline(steps[0])
    assert len(runs) >= len(steps), (len(runs), len(steps))
    del runs[:]
    order = list(range(len(steps)))[::-1] + [len(steps) // 2, 0]
    for k in order:
        fit.UpdatePipeline(steps[k])
        surface = sm.Fetch(fit, idx=1)
        want = frame_points(k)
        assert surface.GetNumberOfPoints() == len(want), (k, surface.GetNumberOfPoints())
        # Bit for bit: the frame's own points, in the reader's precision.
        assert surface.GetPoints().GetDataType() == point_type, surface.GetPoints().GetDataType()
        for i in range(len(want)):
            assert surface.GetPoint(i) == want[i], (k, i, surface.GetPoint(i), want[i])
        assert surface.GetInformation().Get(surface.DATA_TIME_STEP()) == steps[k]
        assert surface.GetFieldData().GetArray("FitCount").GetValue(0) == 1
    assert not runs, "the reader executed %d times while %d fitted steps were served" % (
        len(runs), len(order))
    # The reader moved by someone else (its own view): the filter takes the
    # time it holds; one read, the reader's own.
    reader.UpdatePipeline(steps[3])
    assert len(runs) == 1, len(runs)
    fit.UpdatePipeline(steps[-2])
    surface = sm.Fetch(fit, idx=1)
    assert surface.GetPoint(5) == frame_points(len(steps) - 2)[5]
    assert len(runs) == 1, "the filter made the reader execute: %d runs" % len(runs)
    print("   %d time steps served, %d frames read again by the filter" % (len(order), len(runs) - 1))
    Delete(fit)


def main():
    frames = t.tube_frames()
    reader, ma = OpenDataFile(frames), OpenDataFile(t.tube_reference())
    check_scrubbing_reads_nothing("Data/bending-tube (OBJ)", reader,
                                  lambda k: obj_points(frames[k]), VTK_DOUBLE,
                                  ReferenceMedialMesh=ma)
    Delete(ma)
    Delete(reader)
    curl = os.path.join(t.SOURCE_DIR, "Data", "creature-curl")
    reader = OpenDataFile(os.path.join(curl, "creature.pvd"))
    check_scrubbing_reads_nothing(
        "Data/creature-curl (.pvd)", reader,
        lambda k: vtp_points(os.path.join(curl, "creature_%03d.vtp" % k)), VTK_FLOAT,
        NumberOfSpheres=40)
    Delete(reader)
    check_stage2_dropped()
    check_downstream_of_the_surface_port()
    check_sequence("Data/bending-tube", t.tube_frames(), t.tube_reference())
    check_sequence("Data/bending-tube, w 0.5", t.tube_frames(), t.tube_reference(), weight=0.5)
    horse = t.shared_data("horse-gallop")
    medial = t.shared_data("medial", "horse-gallop_0001_qmat_n200.ma")
    check_sequence("horse-gallop", t.numbered_files(horse), medial)
    print("test_pipeline: all checks passed")


if __name__ == "__main__":
    main()
