"""The reference-frame study command (Plugin/Python/dmat_study.py, run from
the build tree with pvpython) without a display:

1. two reference frames, 0 and one past the end (clamped to the last frame,
   with a message), on Data/creature/creature.pvd when it exists, else the
   bending tube's OBJ folder: errors.csv has exactly one row per (reference,
   frame), its numbers equal DeformableMedialMesh's Frame Errors table computed
   here with a fresh reader and filter per reference frame; the heatmaps are
   skipped with a message (no DISPLAY) while reference_frames.png is written:
   1200 x 800, not blank, both reference colours drawn.
2. `--reference-frames all` on the bending tube (12 frames), once in worker
   processes (--jobs 2) and once in one (--jobs 1): the same errors.csv; the
   printed best reference frame is the one with the lowest sequence mean
   recomputed from errors.csv, best_reference.csv agrees, best_reference.png
   is 1200 x 800 and not blank."""
import os
import shutil
import tempfile
import time

from paraview.simple import *  # noqa: F401,F403  (the plugin comes through PV_PLUGIN_PATH)

import dmat_testing as t
import study_testing as st

PLOT = (1200, 800)
TAB_BLUE, TAB_RED = (31, 119, 180), (214, 39, 40)  # reference colours 1 and 2 of the plot


def check_two_references(tmp):
    name, inputs, extra, make_reader = st.study_data()
    reader = make_reader()
    count = len(reader.TimestepValues)
    Delete(reader)
    beyond = count + 6
    print("== %s (%d frames): reference frames 0 and %d" % (name, count, beyond))
    out = os.path.join(tmp, "two")
    status, stdout, stderr = st.run_study(
        inputs + ["--reference-frames", "0", str(beyond), "--out", out] + extra, display=False)
    print(stdout)
    assert status == 0, (status, stderr)
    message = ("reference frame %d is beyond this %d-frame sequence (frames 0..%d): using %d"
               % (beyond, count, count - 1, count - 1))
    assert message in stdout, "no clamping message %r" % message
    assert "heatmaps are skipped" in stdout and "no display" in stdout, "no heatmap message"
    assert not [n for n in os.listdir(out) if n.startswith("heatmap")], os.listdir(out)

    header, rows = st.read_csv(os.path.join(out, "errors.csv"))
    assert header == ["reference_frame", "frame", "mean", "rms", "max"], header
    keys = [(int(r[0]), int(r[1])) for r in rows]
    expected = [(ref, k) for ref in (0, count - 1) for k in range(count)]
    assert keys == expected, "errors.csv rows are not one per (reference, frame): %s" % keys[:5]
    spheres = int(extra[extra.index("--spheres") + 1]) if "--spheres" in extra else 200
    start = time.time()
    reference = st.independent_errors(make_reader, [0, count - 1], spheres)
    print("   independent fits: %.1f s" % (time.time() - start))
    worst = 0.0
    for r in rows:
        ref, k = int(r[0]), int(r[1])
        frame, mean, rms, largest = reference[ref][k]
        assert frame == k
        for got, want, what in ((float(r[2]), mean, "mean"), (float(r[3]), rms, "rms"),
                                (float(r[4]), largest, "max")):
            assert st.close(got, want), (ref, k, what, got, want)
            worst = max(worst, abs(got - want) / max(abs(want), 1e-300))
        # Full precision: the text reads back to the same double.
        assert repr(float(r[2])) == r[2], r
    print("   errors.csv: %d rows, equal to the filter's Frame Errors (largest relative "
          "difference %.3g)" % (len(rows), worst))

    width, height, pixels = st.read_png(os.path.join(out, "reference_frames.png"))
    assert (width, height) == PLOT, (width, height)
    st.check_not_blank("reference_frames.png", pixels)
    blue, red = st.count_near(pixels, TAB_BLUE, 30), st.count_near(pixels, TAB_RED, 30)
    print("   reference_frames.png: %d pixels of reference 0's colour, %d of reference %d's"
          % (blue, red, count - 1))
    assert blue >= 500 and red >= 500, (blue, red)
    assert os.path.isfile(os.path.join(out, "summary.txt"))
    assert "timings (s):" in stdout and "seq. mean" in stdout


def check_all(tmp):
    print("== bending tube: --reference-frames all")
    outputs = {}
    for jobs in ("2", "1"):
        out = os.path.join(tmp, "all-jobs%s" % jobs)
        start = time.time()
        status, stdout, stderr = st.run_study(
            [t.TUBE_DIR, "--reference-frames", "all", "--spheres", "20", "--jobs", jobs,
             "--out", out], display=False)
        print(stdout if jobs == "2" else stdout[-600:])
        print("   --jobs %s: %.1f s" % (jobs, time.time() - start))
        assert status == 0, (status, stderr)
        assert "could not be fitted" not in stdout, "a reference frame failed"
        outputs[jobs] = (out, stdout)
    with open(os.path.join(outputs["1"][0], "errors.csv")) as a, \
            open(os.path.join(outputs["2"][0], "errors.csv")) as b:
        assert a.read() == b.read(), "errors.csv differs between --jobs 1 and --jobs 2"
    out, stdout = outputs["2"]
    assert "2 processes" in stdout, "--jobs 2 did not use worker processes"

    header, rows = st.read_csv(os.path.join(out, "errors.csv"))
    count = len(t.tube_frames())
    assert len(rows) == count * count, len(rows)
    means = {}
    maxima = {}
    for r in rows:
        means.setdefault(int(r[0]), []).append(float(r[2]))
        maxima.setdefault(int(r[0]), []).append(float(r[4]))
    assert sorted(means) == list(range(count)) and all(len(v) == count for v in means.values())
    sequence_mean = {ref: sum(v) / len(v) for ref, v in means.items()}
    best = min(sequence_mean, key=lambda ref: (sequence_mean[ref], ref))
    line = "best reference frame (lowest sequence mean): %d" % best
    assert line in stdout, "expected %r in the output" % line
    print("   best reference frame %d (sequence mean %.4f %%), as printed"
          % (best, 100 * sequence_mean[best]))

    header, rows = st.read_csv(os.path.join(out, "best_reference.csv"))
    assert header == ["reference_frame", "sequence_mean", "sequence_max"], header
    assert [int(r[0]) for r in rows] == list(range(count))
    for r in rows:
        ref = int(r[0])
        assert st.close(float(r[1]), sequence_mean[ref], 1e-14), r
        assert float(r[2]) == max(maxima[ref]), r
    width, height, pixels = st.read_png(os.path.join(out, "best_reference.png"))
    assert (width, height) == PLOT, (width, height)
    st.check_not_blank("best_reference.png", pixels)
    assert st.count_near(pixels, TAB_BLUE, 30) >= 300 and st.count_near(pixels, TAB_RED, 30) >= 300
    width, height, pixels = st.read_png(os.path.join(out, "reference_frames.png"))
    assert (width, height) == PLOT
    st.check_not_blank("reference_frames.png (all)", pixels)


def main():
    start = time.time()
    tmp = tempfile.mkdtemp(prefix="dmat_study_")
    try:
        check_two_references(tmp)
        check_all(tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("test_study: all checks passed (%.1f s)" % (time.time() - start))


if __name__ == "__main__":
    main()
