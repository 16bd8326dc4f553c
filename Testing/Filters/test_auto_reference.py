"""`dmat-fit --reference-frame auto` against the full sweep of reference
frames (issue 14, item 3): on Data/creature (36 frames), Data/creature-curl
(24 frames, poses far apart) and, where
../shared/data is present, cat-poses (9 poses), the automatic reference's
sequence mean error lands within 10 % of the best reference frame's, each fit
with its own 200-sphere medial mesh. Errors are compared in model units (each
fit reports fractions of its own reference frame's diagonal, and a frame with
a larger box would look better by that alone).

    pvpython test_auto_reference.py
"""
import os
import re
import subprocess
import sys
import tempfile

import dmat_testing as t
from paraview import servermanager as sm
from paraview.simple import OpenDataFile

DMAT_FIT = os.path.join(t.BINARY_DIR, "bin", "dmat-fit")


def fit(frames, reference, means_out=None):
    """(chosen reference frame, sequence mean error in model units); the
    frames' mean errors (fractions of the diagonal) appended to means_out."""
    command = [DMAT_FIT, "--frames", *frames, "--spheres", "200",
               "--reference-frame", str(reference)]
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    diagonal = float(re.search(r"bounding-box diagonal ([0-9.eE+-]+)", out).group(1))
    chosen = int(re.search(r"reference frame (\d+),", out).group(1))
    means = [float(line.split()[1]) for line in out.splitlines()
             if re.match(r"^\s+\d+\s+[0-9.]+e[+-]\d+.*\s(kept|dropped)\s", line)]
    assert len(means) == len(frames), (len(means), len(frames))
    auto = re.search(r"automatic reference frame: (\d+)", out)
    if reference == "auto":
        assert auto and int(auto.group(1)) == chosen, out[:400]
    if means_out is not None:
        means_out.extend(means)
    return chosen, diagonal * sum(means) / len(means)


def check_sequence(name, frames):
    print("== %s: %d frames, every reference frame against auto" % (name, len(frames)))
    sweep = [fit(frames, k)[1] for k in range(len(frames))]
    chosen, automatic = fit(frames, "auto")
    best = min(range(len(sweep)), key=lambda k: sweep[k])
    worst = max(range(len(sweep)), key=lambda k: sweep[k])
    print("   sweep: best reference %d (%.4e), worst %d (%.4e); auto chose %d: %.4e (%+.1f %%)"
          % (best, sweep[best], worst, sweep[worst], chosen, automatic,
             100.0 * (automatic / sweep[best] - 1.0)))
    # The automatic fit is the sweep's fit of the frame it chose.
    assert abs(automatic - sweep[chosen]) <= 1e-12 * sweep[chosen], (automatic, sweep[chosen])
    assert automatic <= 1.10 * sweep[best], (automatic, sweep[best])


def check_filter(pvd, frames):
    """The filter's Automatic Reference Frame chooses the frame dmat-fit's
    'auto' does and gives its errors; with a given reference it is an error."""
    print("== the filter's AutomaticReferenceFrame on %s" % os.path.basename(pvd))
    from paraview.simple import DeformableMedialMesh, Delete
    expected = []
    chosen, _ = fit(frames, "auto", expected)
    source = OpenDataFile(pvd)
    times = list(source.TimestepValues)
    f = DeformableMedialMesh(Input=source, AutomaticReferenceFrame=1, ReferenceFrame=5)
    f.UpdatePipeline(times[3])
    f.UpdatePropertyInformation()
    in_use = f.GetProperty("ReferenceInUse").GetElement(0)
    print("   Reference In Use: %s" % in_use)
    assert "time step %d chosen automatically" % chosen in in_use, (in_use, chosen)
    table = sm.Fetch(f, idx=2)
    means = [table.GetColumnByName("MeanError").GetValue(k)
             for k in range(table.GetNumberOfRows())]
    worst = max(abs(a - b) / b for a, b in zip(means, expected))
    print("   frame mean errors against dmat-fit's: worst relative difference %.2e" % worst)
    # dmat-fit prints 5 significant digits.
    assert len(means) == len(expected) and worst < 1e-4, (len(means), worst)
    # A given reference medial mesh is tied to its frame: an error, empty outputs.
    f.ReferenceMedialMeshFileName = t.tube_reference()
    f.UpdatePipeline(times[3])
    assert sm.Fetch(f, idx=2).GetNumberOfRows() == 0
    f.UpdatePropertyInformation()
    assert "failed" in f.GetProperty("ReferenceInUse").GetElement(0)
    Delete(f)
    Delete(source)


def main():
    with tempfile.TemporaryDirectory(prefix="dmat_auto_reference_") as folder:
        frames = t.write_obj_frames(
            os.path.join(t.SOURCE_DIR, "Data", "creature", "creature.pvd"), folder)
        check_filter(os.path.join(t.SOURCE_DIR, "Data", "creature", "creature.pvd"), frames)
        check_sequence("creature", frames)
    with tempfile.TemporaryDirectory(prefix="dmat_auto_reference_") as folder:
        frames = t.write_obj_frames(
            os.path.join(t.SOURCE_DIR, "Data", "creature-curl", "creature.pvd"), folder)
        check_sequence("creature-curl", frames)
    cat = os.path.join(t.SHARED_DATA_DIR, "cat-poses")
    if not os.path.isdir(cat):
        print("cat-poses skipped: %s is absent (third-party data in ../shared/data)" % cat)
    else:
        check_sequence("cat-poses", t.numbered_files(cat))
    print("test_auto_reference: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
