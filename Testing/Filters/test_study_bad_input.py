"""Bad input to the study command (dmat_study.py): each case exits non-zero
with one clear line 'dmat_study: error: ...' naming the problem on stderr
(no Python traceback) and leaves no output folder behind when the problem is
found before any work. Cases: no input, a missing file or folder, an empty
folder, a file that is not OBJ or .pvd, an OBJ without a frame number among
numbered frames, bad --reference-frames values, --spheres 1 and an ARAP
weight outside the filter's ranges (read from its proxy), a bad --jobs, an
option value that starts with -- (--out=--quiet), --medial with two
reference frames or a missing .ma, a malformed OBJ frame and frames with
different vertex counts (the error names the frame's file). Then
--install-macro into a temporary config folder. All cases run; failures are
listed at the end."""
import os
import shutil
import tempfile
import time

from paraview.simple import *  # noqa: F401,F403  (the plugin comes through PV_PLUGIN_PATH)

import dmat_testing as t
import study_testing as st

FAILURES = []


def case(name, args, status, *phrases, fresh_out=True, out=None):
    """Runs the study with `args` (and --out OUT, unless `out` is the --out
    value to give); checks the exit status, the one error line and its
    phrases, and that no output folder was made (fresh_out)."""
    given = out is not None
    out = out if given else os.path.join(TMP, "out-" + name.replace(" ", "-"))
    start = time.time()
    code, stdout, stderr = st.run_study(list(args) + ["--out=" + out], display=False,
                                        cwd=TMP if given else None)
    out = os.path.join(TMP, out) if given else out
    lines = [l for l in stderr.strip().splitlines() if l.startswith("dmat_study: error: ")]
    problems = []
    if code != status:
        problems.append("exit status %d, expected %d" % (code, status))
    if not lines:
        problems.append("no 'dmat_study: error:' line on stderr")
    text = " ".join(lines)
    for phrase in phrases:
        if phrase not in text:
            problems.append("the error does not say %r" % phrase)
    if "Traceback" in stderr or "Traceback" in stdout:
        problems.append("a Python traceback")
    if fresh_out and os.path.exists(out):
        problems.append("the output folder was made")
    print("-- %s (%.1f s): %s -> %s" % (name, time.time() - start, code, text or stderr[-300:]))
    if problems:
        FAILURES.append("%s: %s\n   stdout: %s\n   stderr: %s" % (
            name, "; ".join(problems), stdout[-500:], stderr[-800:]))


def main():
    global TMP
    start = time.time()
    TMP = tempfile.mkdtemp(prefix="dmat_study_bad_")
    try:
        tube = t.TUBE_DIR
        empty = os.path.join(TMP, "empty")
        os.makedirs(empty)
        case("no input", [], 2, "no input")
        case("missing folder", [os.path.join(TMP, "nowhere")], 1, "nowhere", "no such file")
        case("missing file", [os.path.join(tube, "tube_00.obj"), os.path.join(TMP, "gone.obj")], 1,
             "gone.obj", "no such file")
        case("empty folder", [empty], 1, "empty", "no .obj frames")
        case("not an OBJ", [t.tube_reference()], 2, "tube_reference.ma", "not an .obj file")
        for value in ("abc", "-1", "1.5", "0,x"):
            case("reference frames " + value, [tube, "--reference-frames", value], 2,
                 "bad --reference-frames value")
        case("reference frames all plus", [tube, "--reference-frames", "all", "3"], 2,
             "bad --reference-frames value 'all'")
        case("spheres 1", [tube, "--spheres", "1"], 2, "--spheres 1", "NumberOfSpheres",
             "at least 2")
        case("arap weight below the range", [tube, "--arap-weight", "0"], 2,
             "--arap-weight 0", "ARAPWeight", "at least 0.0001")
        case("sequence spheres above the range", [tube, "--sequence-spheres", "0.7"], 2,
             "--sequence-spheres 0.7", "SequencePlacedSpheres", "in [0.0, 0.5]")
        case("a value that starts with --", [tube], 2, "--out '--quiet'", "starts with --",
             out="--quiet")
        # An OBJ without digits in its name among numbered frames: no place in the order.
        unnumbered = os.path.join(TMP, "unnumbered")
        os.makedirs(unnumbered)
        for path in t.tube_frames()[:4]:
            shutil.copy(path, unnumbered)
        shutil.copy(t.tube_frames()[2], os.path.join(unnumbered, "rest.obj"))
        case("unnumbered frame", [unnumbered], 1, "rest.obj", "no frame number")
        case("jobs 0", [tube, "--jobs", "0"], 2, "--jobs")
        case("medial with two references", [tube, "--medial", t.tube_reference(),
                                            "--reference-frames", "0", "5"], 2,
             "tied to the frame", "one reference frame")
        case("medial missing", [tube, "--medial", os.path.join(TMP, "none.ma")], 1,
             "none.ma", "no such file")

        # A malformed OBJ frame (found by the reader or the fit, after paraview starts).
        broken = os.path.join(TMP, "broken")
        os.makedirs(broken)
        frames = t.tube_frames()
        for path in frames[:3]:
            shutil.copy(path, broken)
        with open(os.path.join(broken, "tube_01.obj"), "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nf 1 2 7\nthis is not obj\n")
        case("malformed OBJ", [broken, "--reference-frames", "0"], 1, fresh_out=False)
        # Frames with different vertex counts.
        mixed = os.path.join(TMP, "mixed")
        os.makedirs(mixed)
        shutil.copy(frames[0], mixed)
        with open(frames[1]) as f:
            lines = f.read().splitlines()
        first_v = next(i for i, l in enumerate(lines) if l.startswith("v "))
        with open(os.path.join(mixed, "tube_01.obj"), "w") as f:
            # one vertex more than frame 0 (appended, unused by any face)
            f.write("\n".join(lines[: first_v + 1] + [lines[first_v]] + lines[first_v + 1:]) + "\n")
        case("mismatched frames", [mixed, "--reference-frames", "0", "--spheres", "20"], 1,
             "frame 1 (tube_01.obj)", fresh_out=False)

        # --install-macro writes the macro (with this script's folder) into the config folder.
        config = os.path.join(TMP, "config")
        code, stdout, stderr = st.run_study(["--install-macro"],
                                            env=dict(os.environ, XDG_CONFIG_HOME=config))
        macro = os.path.join(config, "ParaView", "Macros", "DeformableMedialAxisStudy.py")
        print("-- --install-macro: %d, %s" % (code, stdout.strip().splitlines()[:1]))
        if code != 0 or not os.path.isfile(macro):
            FAILURES.append("--install-macro: status %d, %s missing: %s" % (code, macro, stderr))
        else:
            with open(macro) as f:
                text = f.read()
            folder = os.path.dirname(st.study_script())
            if "STUDY_DIR = %r" % folder not in text:
                FAILURES.append("--install-macro: the copy does not name %s" % folder)
    finally:
        shutil.rmtree(TMP, ignore_errors=True)
    if FAILURES:
        print("\n%d case(s) failed:" % len(FAILURES))
        for failure in FAILURES:
            print(" * " + failure)
        raise SystemExit(1)
    print("test_study_bad_input: all cases passed (%.1f s)" % (time.time() - start))


if __name__ == "__main__":
    main()
