"""The study's heatmaps (run under xvfb): dmat_study.py with reference frames
0 and the last frame on Data/creature/creature.pvd when it exists, else the
bending tube. The heatmaps are the expected files (both reference frames x
their own frames and the worst frame, the one with the largest mean error in
errors.csv), PNGs 1200 wide and as high as the surface's shape asks (the
surface filling the room between label and colour bar), not blank, with the Cool to Warm colour map on
the surface (blue pixels in the left view above the colour bar of every heatmap, red ones in
the worst), the
grey envelope in the right view, and one colour scale for all of them (the
colour bar's pixels are the same in every heatmap; heatmaps.csv gives one
range). Then the ParaView macro: --install-macro copies it into a temporary
~/.config/ParaView/Macros, and that copy, run in this pvpython on the active
source, writes the study of that source (with heatmaps) into $DMAT_STUDY_OUT.
Heatmap copies are left in $DMAT_BINARY_DIR/Testing/study/ for humans."""
import os
import shutil
import tempfile
import time

import numpy

from paraview.simple import *  # noqa: F401,F403  (the plugin comes through PV_PLUGIN_PATH)

import dmat_testing as t
import study_testing as st

WIDTH = 1200  # two views; the height follows the surface's shape (heatmaps.py)
HEIGHTS = (360, 900)
LABEL_BAND, BAR_BAND = 72, 110  # pixels of the label lines and of the colour bar (heatmaps.py)
BAR_ROWS = 60  # the colour bar's own bottom rows of the left view (its labels and title are above)


def classify(pixels):
    """Masks of the two ends of Cool to Warm (shaded): blue-ish and red-ish."""
    r, g, b = (pixels[:, :, i].astype(int) for i in range(3))
    blue = (b > r + 50) & (b > g + 25)
    red = (r > g + 60) & (r > b + 50)
    return blue, red


def check_framing(path, left, height):
    """The surface fills the room between the label and the colour bar (it
    once left the lower half of the image empty): its pixels span at least
    85 % of the room's width or height, centred in it within 8 % of the room."""
    room = left[LABEL_BAND: height - BAR_BAND]
    drawn = ~(room >= 250).all(axis=2)
    rows, columns = numpy.nonzero(drawn)
    assert rows.size > 0, (path, "nothing drawn between the label and the colour bar")
    span_y = (rows.max() - rows.min() + 1) / room.shape[0]
    span_x = (columns.max() - columns.min() + 1) / room.shape[1]
    centre_y = (rows.max() + rows.min()) / 2.0 / room.shape[0]
    centre_x = (columns.max() + columns.min()) / 2.0 / room.shape[1]
    print("   %s: %d x %d, the surface spans %.0f %% x %.0f %% of its room, centre at "
          "(%.2f, %.2f)" % (os.path.basename(path), left.shape[1] * 2, height, 100 * span_x,
                            100 * span_y, centre_x, centre_y))
    assert max(span_x, span_y) >= 0.85, (path, span_x, span_y)
    assert abs(centre_x - 0.5) <= 0.08 and abs(centre_y - 0.5) <= 0.08, (path, centre_x, centre_y)


def check_heatmap(path, size=None):
    width, height, pixels = st.read_png(path)
    assert width == WIDTH and HEIGHTS[0] <= height <= HEIGHTS[1], (path, width, height)
    assert size is None or (width, height) == size, (path, (width, height), size)
    st.check_not_blank(path, pixels, min_colours=100)
    left, right = pixels[:, : width // 2], pixels[:, width // 2:]
    check_framing(path, left, height)
    bar_top = height - BAR_ROWS
    surface = left[LABEL_BAND: height - BAR_BAND]  # below the label, above the bar
    blue, red = classify(surface)
    white = (right == 255).all(axis=2)
    grey = (numpy.abs(right.astype(int) - right[:, :, :1].astype(int)).max(axis=2) <= 12) & ~white
    print("   %s: surface %d blue-ish, %d red-ish pixels; envelope %d grey pixels"
          % (os.path.basename(path), blue.sum(), red.sum(), grey.sum()))
    assert blue.sum() >= 2000, (path, blue.sum())
    assert grey.sum() >= 0.03 * right.shape[0] * right.shape[1], (path, grey.sum())
    bar_blue, bar_red = classify(left[bar_top:])
    assert bar_blue.sum() >= 200 and bar_red.sum() >= 200, (path, bar_blue.sum(), bar_red.sum())
    return left[bar_top:], int(red.sum()), (width, height)


def check_study(tmp):
    name, inputs, extra, make_reader = st.study_data()
    reader = make_reader()
    count = len(reader.TimestepValues)
    Delete(reader)
    last = count - 1
    out = os.path.join(tmp, "study")
    print("== %s (%d frames): heatmaps of reference frames 0 and %d" % (name, count, last))
    start = time.time()
    status, stdout, stderr = st.run_study(
        inputs + ["--reference-frames", "0", str(last), "--out", out] + extra)
    print(stdout)
    print("   study: %.1f s" % (time.time() - start))
    assert status == 0, (status, stderr)
    assert "heatmaps are skipped" not in stdout, "no display under xvfb?"

    header, rows = st.read_csv(os.path.join(out, "errors.csv"))
    mean = {(int(r[0]), int(r[1])): float(r[2]) for r in rows}
    worst = max(range(count), key=lambda k: (max(mean[(0, k)], mean[(last, k)]), -k))
    frames = sorted({0, last, worst})
    expected = ["heatmap_ref%02d_frame%02d.png" % (ref, k) for ref in (0, last) for k in frames]
    found = sorted(n for n in os.listdir(out) if n.startswith("heatmap_") and n.endswith(".png"))
    assert found == sorted(expected), (found, expected)
    print("   heatmaps: %s (worst frame %d)" % (", ".join(expected), worst))

    header, listed = st.read_csv(os.path.join(out, "heatmaps.csv"))
    assert header == ["file", "reference_frame", "frame", "mean", "max", "color_min", "color_max"]
    assert sorted(r[0] for r in listed) == sorted(expected)
    assert len({(r[5], r[6]) for r in listed}) == 1, "more than one colour scale"
    top = float(listed[0][6])
    assert 0 < top <= max(float(r[4]) for r in listed), top

    keep = os.path.join(t.BINARY_DIR, "Testing", "study")
    shutil.rmtree(keep, ignore_errors=True)
    os.makedirs(keep, exist_ok=True)
    bars, reds, size = [], [], None
    for file_name in expected:
        shutil.copy(os.path.join(out, file_name), keep)
        # Every heatmap of a study has the same size.
        bar, red, size = check_heatmap(os.path.join(out, file_name), size)
        bars.append(bar)
        reds.append(red)
    # The top of the shared scale is the 99th percentile of all the vertex
    # errors shown: the worst heatmap has its top colour on the surface.
    assert max(reds) >= 20, "no heatmap shows the top (red) end of the colour map: %s" % reds
    for file_name, bar in zip(expected[1:], bars[1:]):
        assert numpy.array_equal(bar, bars[0]), \
            "the colour bar of %s differs from %s's: not one colour scale" % (file_name, expected[0])
    print("   the colour bar is the same in all %d heatmaps (one scale, 0 .. %.4f %%)"
          % (len(expected), 100 * top))
    return name, count, make_reader


def check_macro(tmp, make_reader, count):
    print("== the macro: --install-macro, then the installed copy on the active source")
    config = os.path.join(tmp, "config")
    env = dict(os.environ, XDG_CONFIG_HOME=config)
    status, stdout, stderr = st.run_study(["--install-macro"], env=env)
    print(stdout)
    assert status == 0, (status, stderr)
    macro = os.path.join(config, "ParaView", "Macros", "DeformableMedialAxisStudy.py")
    assert os.path.isfile(macro), macro
    with open(macro) as f:
        text = f.read()
    folder = os.path.dirname(st.study_script())
    assert "STUDY_DIR = %r" % folder in text, "the installed macro does not name %s" % folder

    reader = make_reader()
    SetActiveSource(reader)
    out = os.path.join(tmp, "macro")
    os.environ["DMAT_STUDY_OUT"] = out
    start = time.time()
    namespace = {"__name__": "__main__", "__file__": macro}
    with open(macro) as f:
        exec(compile(f.read(), macro, "exec"), namespace)
    print("   macro: %.1f s" % (time.time() - start))
    header, rows = st.read_csv(os.path.join(out, "errors.csv"))
    refs = sorted({int(r[0]) for r in rows})
    assert refs == sorted({0, min(18, count - 1)}), refs
    assert len(rows) == len(refs) * count
    pngs = [n for n in os.listdir(out) if n.endswith(".png")]
    assert "reference_frames.png" in pngs and any(n.startswith("heatmap_") for n in pngs), pngs
    assert GetActiveSource() == reader, "the macro changed the active source"
    leftovers = [k[0] for k in GetSources() if GetSources()[k] != reader]
    assert not leftovers, "the macro left proxies behind: %s" % leftovers
    print("   the macro wrote %s (reference frames %s) and cleaned up" % (", ".join(sorted(pngs)),
                                                                      refs))


def main():
    start = time.time()
    tmp = tempfile.mkdtemp(prefix="dmat_study_render_")
    try:
        name, count, make_reader = check_study(tmp)
        check_macro(tmp, make_reader, count)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("test_study_render: all checks passed (%.1f s)" % (time.time() - start))


if __name__ == "__main__":
    main()
