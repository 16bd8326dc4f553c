"""Deformable Medial Mesh's refinement (TargetError, TargetMeanError,
MaximumNumberOfSpheres; issue 14, item 4) against dmat-fit's on the bending
tube from its 3-sphere reference: the same refined medial mesh (sphere count,
every frame's spheres) and the same frame errors, the target met on every
frame, one connectivity over the time steps, the spheres-against-error table
(field data of Frame Errors) equal to dmat-fit's, scrubbing without a refit; a
budget too small stops with a warning that says so; bad values are errors
that name the property. The spheres placed by the sequence
(SequencePlacedSpheres, with a computed reference) give dmat-fit's frame
errors and say so in Reference In Use.

    pvpython test_refinement_filter.py
"""
import csv
import os
import subprocess
import sys
import tempfile

from paraview import servermanager as sm
from paraview.simple import DeformableMedialMesh, Delete, OpenDataFile

import dmat_testing as t

DMAT_FIT = os.path.join(t.BINARY_DIR, "bin", "dmat-fit")
TARGET = 1e-2
BUDGET = 12  # the default, twice the reference's 3 spheres, stops at 6 short of it


def close(a, b, rel, absolute=1e-12):
    return abs(a - b) <= absolute + rel * max(abs(a), abs(b))


def read_ma(path):
    with open(path) as f:
        lines = [l.split() for l in f if l.strip() and not l.startswith("#")]
    return [tuple(float(x) for x in l[1:5]) for l in lines[1:] if l[0] == "v"]


def dmat_fit(frames, out, extra):
    subprocess.run([DMAT_FIT, "--frames", *frames, "--medial", t.tube_reference(), "--out", out,
                    "--quiet", *extra], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "errors.csv")) as f:
        return list(csv.DictReader(f))


def main():
    frames = t.tube_frames()
    reader, ma = OpenDataFile(frames), OpenDataFile(t.tube_reference())
    steps = list(reader.TimestepValues)
    fit = DeformableMedialMesh(Input=reader, ReferenceMedialMesh=ma, TargetError=TARGET,
                               MaximumNumberOfSpheres=BUDGET)

    print("== TargetError %g, MaximumNumberOfSpheres %d against dmat-fit" % (TARGET, BUDGET),
          flush=True)
    text = t.captured_update(fit, steps[4])
    assert "ERROR" not in text and "Warning" not in text, text
    with tempfile.TemporaryDirectory() as out:
        rows = dmat_fit(frames, out, ["--target-error", str(TARGET), "--max-spheres", str(BUDGET)])
        table = sm.Fetch(fit, idx=2)
        assert table.GetNumberOfRows() == len(frames)
        counts = set()
        for k, step in enumerate(steps):
            fit.UpdatePipeline(step)
            mesh = sm.Fetch(fit, idx=0)
            want = read_ma(os.path.join(out, "frame_%04d.ma" % k))
            counts.add((mesh.GetNumberOfPoints(), mesh.GetNumberOfPolys(), mesh.GetNumberOfLines()))
            assert mesh.GetNumberOfPoints() == len(want), (k, mesh.GetNumberOfPoints(), len(want))
            radius = mesh.GetPointData().GetArray("Radius")
            for l, (x, y, z, r) in enumerate(want):
                got = mesh.GetPoint(l) + (radius.GetValue(l),)
                # The same computation: equal to the .ma's 17 digits. (A
                # cache that kept the frames' points as floats once moved
                # these by 1e-6.)
                assert all(close(a, b, 1e-15, 1e-15) for a, b in zip(got, (x, y, z, r))), \
                    (k, l, got, (x, y, z, r))
            for column, key in (("MeanError", "mean"), ("MaxError", "max")):
                value = table.GetColumnByName(column).GetValue(k)
                # errors.csv has 8 significant digits.
                assert close(value, float(rows[k][key]), 1e-7), (k, column, value, rows[k][key])
            assert table.GetColumnByName("MaxError").GetValue(k) <= TARGET, k
            assert mesh.GetFieldData().GetArray("FitCount").GetValue(0) == 1
        assert len(counts) == 1, counts  # one connectivity over the time steps
    # The spheres-against-error table, as field data of Frame Errors, is
    # dmat-fit's refinement table (printed to 5 significant digits).
    out = subprocess.run([DMAT_FIT, "--frames", *frames, "--medial", t.tube_reference(),
                          "--target-error", str(TARGET), "--max-spheres", str(BUDGET)],
                         check=True, capture_output=True, text=True).stdout
    printed = out[out.index("refinement (errors"):].splitlines()[2:]
    printed = [l.split() for l in printed if l.strip() and l.split()[0].isdigit()]
    fields = table.GetFieldData()
    rounds = fields.GetArray("RefinementSpheres")
    assert rounds is not None and rounds.GetNumberOfTuples() == len(printed) >= 2, printed
    for i, row in enumerate(printed):
        assert rounds.GetValue(i) == int(row[0]), (i, rounds.GetValue(i), row)
        for column, name in enumerate(("RefinementMeanAverage", "RefinementMeanWorst",
                                       "RefinementMaxAverage", "RefinementMaxWorst"), start=1):
            got = fields.GetArray(name).GetValue(i)
            assert close(got, float(row[column]), 1e-4), (i, name, got, row)
    print("   refinement table (%d rounds, spheres %s) equal to dmat-fit's"
          % (len(printed), [int(r[0]) for r in printed]))
    spheres = counts.pop()[0]
    assert spheres > 3, spheres
    fit.UpdatePropertyInformation()
    in_use = fit.GetProperty("ReferenceInUse").GetElement(0)
    assert "refined to %d spheres: target met" % spheres in in_use, in_use
    print("   %d spheres, every frame's max <= %g, equal to dmat-fit; Reference In Use: %s"
          % (spheres, TARGET, in_use))

    print("== a budget too small for the target", flush=True)
    fit.TargetError = 1e-3
    fit.MaximumNumberOfSpheres = 5
    text = t.captured_update(fit, steps[0])
    assert "ERROR" not in text, text
    assert "The refinement stopped short of its target: the sphere budget (5)" in text, text
    mesh = sm.Fetch(fit, idx=0)
    assert 3 < mesh.GetNumberOfPoints() <= 5, mesh.GetNumberOfPoints()
    print("   %d spheres, warned: %s" % (mesh.GetNumberOfPoints(),
                                        text[text.index("The refinement"):].splitlines()[0]))

    fit.TargetError, fit.MaximumNumberOfSpheres = TARGET, BUDGET
    print("== bad values are errors that name the property", flush=True)
    for name, value, phrase in (("TargetError", -0.5, "TargetError must be 0 (no refinement)"),
                                ("TargetMeanError", float("nan"), "TargetMeanError must be 0"),
                                ("MaximumNumberOfSpheres", 1,
                                 "MaximumNumberOfSpheres must be 0 (twice the reference's "
                                 "spheres) or at least 2 and at most 100000 spheres, got 1")):
        setattr(fit, name, value)
        text = t.captured_update(fit, steps[0])
        assert phrase in text, (name, text)
        assert sm.Fetch(fit, idx=2).GetNumberOfRows() == 0
        setattr(fit, name, {"TargetError": TARGET, "TargetMeanError": 0.0,
                            "MaximumNumberOfSpheres": BUDGET}[name])
        print("   %s = %r: %s" % (name, value, phrase))
    text = t.captured_update(fit, steps[0])
    assert "ERROR" not in text and sm.Fetch(fit, idx=0).GetNumberOfPoints() == spheres, text

    print("== no target: no refinement (the reference's 3 spheres)", flush=True)
    fit.TargetError = 0.0
    fit.UpdatePipeline(steps[0])
    assert sm.Fetch(fit, idx=0).GetNumberOfPoints() == 3
    assert sm.Fetch(fit, idx=2).GetFieldData().GetArray("RefinementSpheres") is None
    fit.UpdatePropertyInformation()
    assert "refined" not in fit.GetProperty("ReferenceInUse").GetElement(0)

    print("== spheres placed by the sequence (SequencePlacedSpheres) against dmat-fit", flush=True)
    placed = DeformableMedialMesh(Input=reader, NumberOfSpheres=30)
    text = t.captured_update(placed, steps[4])
    assert "ERROR" not in text and "Warning" not in text, text
    placed.UpdatePropertyInformation()
    in_use = placed.GetProperty("ReferenceInUse").GetElement(0)
    assert "(27 spheres)" in in_use and "3 of 30 spheres placed by the sequence" in in_use, in_use
    assert sm.Fetch(placed, idx=0).GetNumberOfPoints() == 30
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([DMAT_FIT, "--frames", *frames, "--spheres", "30", "--out", out, "--quiet"],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(out, "errors.csv")) as f:
            rows = list(csv.DictReader(f))
    table = sm.Fetch(placed, idx=2)
    means = [table.GetColumnByName("MeanError").GetValue(k) for k in range(table.GetNumberOfRows())]
    assert len(means) == len(rows) == len(frames), (len(means), len(rows))
    assert all(close(m, float(r["mean"]), 1e-6) for m, r in zip(means, rows)), (means, rows)
    print("   Reference In Use: %s; frame means equal to dmat-fit --spheres 30" % in_use)
    placed.SequencePlacedSpheres = 0.7
    text = t.captured_update(placed, steps[0])
    assert "SequencePlacedSpheres must be a fraction in [0, 0.5] of NumberOfSpheres, got 0.7" in text, text
    assert sm.Fetch(placed, idx=2).GetNumberOfRows() == 0
    placed.SequencePlacedSpheres = 0.0
    text = t.captured_update(placed, steps[0])
    assert "ERROR" not in text, text
    placed.UpdatePropertyInformation()
    in_use = placed.GetProperty("ReferenceInUse").GetElement(0)
    assert "(30 spheres)" in in_use and "placed" not in in_use, in_use
    assert sm.Fetch(placed, idx=0).GetNumberOfPoints() == 30
    print("   0.7: an error naming the property; 0: all 30 from the reference frame")
    for proxy in (placed, fit, ma, reader):
        Delete(proxy)
    print("test_refinement_filter: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
