"""The study on ParaView's MPI ranks (issue 12, item 2): `mpiexec -n 2 pvbatch
dmat_study.py` on Data/creature spreads the fits and the per-frame baseline
over both ranks (one Reference Frame Sweep) and writes the outputs of one
process, with the input read on the first rank and with it split over the
ranks (Generate Global Ids, Redistribute DataSet, given to run_study as its
source: this script, run with --split-driver): errors.csv and heatmaps.csv byte for byte, the same best reference
frame, the same heatmaps (the first rank renders them with the other rank's
empty pieces composited in: the pixels of one process, up to compositing's
rounding); it exits 0 and no rank logs an error. A bad option still exits 2
under mpiexec, with its message. Every run has a timeout; skipped (77)
without mpiexec. Registered with a display (Xvfb)."""
import os
import shutil
import sys
import tempfile

import dmat_testing as t
import study_testing as st

ARGS = ["--reference-frames", "0", "9", "18", "27", "--baseline-stride", "9", "--spheres", "60",
        "--heatmap-references", "0", "18", "--heatmap-frames", "5", "20"]
HEATMAPS = ["heatmap_ref%02d_frame%02d.png" % (r, f) for r in (0, 18) for f in (5, 20)]
ONE_THREAD = {"OMP_NUM_THREADS": "1"}  # one thread per rank, as on a cluster


def compare_heatmaps(one, two):
    """The same picture: the same size, and the pixels of one process up to
    compositing's rounding (mean difference under 1 of 255, 99.5 % of the
    pixels within 8); not blank. Returns the failures."""
    import numpy

    if not (os.path.isfile(one) and os.path.isfile(two)):
        return []  # reported as missing
    w1, h1, p1 = st.read_png(one)
    w2, h2, p2 = st.read_png(two)
    if (w1, h1) != (w2, h2):
        return ["%s: %dx%d in 1 process, %dx%d on 2 ranks" % (os.path.basename(one), w1, h1,
                                                              w2, h2)]
    st.check_not_blank(two, p2)
    difference = numpy.abs(p1.astype(int) - p2.astype(int)).max(axis=2)
    mean, near = difference.mean(), (difference <= 8).mean()
    print("   %s: mean pixel difference %.3f, %.2f %% within 8" % (os.path.basename(one), mean,
                                                                   100 * near))
    if mean >= 1.0 or near < 0.995:
        return ["%s differs: mean %.3f, %.2f %% within 8" % (os.path.basename(one), mean,
                                                             100 * near)]
    return []


def split_driver(argv):
    """Under mpiexec pvbatch: the study of Data/creature split over the ranks,
    with the study's command-line options `argv`."""
    sys.path.insert(0, os.path.dirname(st.study_script()))
    from paraview import simple
    import dmat_study
    from dmat_study.options import Options, build_parser

    options = Options.from_args(build_parser().parse_args(argv))
    reader = simple.OpenDataFile(st.CREATURE)
    split = simple.RedistributeDataSet(Input=simple.GenerateGlobalIds(Input=reader))
    dmat_study.run_study(options, source=split, source_name="creature")
    return 0


def main():
    mpiexec, pvbatch = shutil.which("mpiexec"), shutil.which("pvbatch")
    if not mpiexec or not pvbatch:
        print("SKIP: mpiexec or pvbatch not found")
        return t.SKIP
    if not os.path.isfile(st.CREATURE):
        print("SKIP: %s is absent" % st.CREATURE)
        return t.SKIP
    mpi = [mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", "2"]
    script = st.study_script()
    failures = []
    with tempfile.TemporaryDirectory(prefix="dmat_study_mpi_") as tmp:
        outs = {}
        runs = (("1 process", [pvbatch, script, st.CREATURE, "--jobs", "1"]),
                ("2 ranks", mpi + [pvbatch, script, st.CREATURE]),
                ("2 ranks, split input", mpi + [pvbatch, os.path.abspath(__file__),
                                                "--split-driver", st.CREATURE]))
        for label, command in runs:
            out = os.path.join(tmp, label.replace(" ", "_").replace(",", ""))
            code, text = t.run_child(command + ARGS + ["--out", out], timeout=600, env=ONE_THREAD)
            errors = [l for l in text.splitlines() if "ERR|" in l or "Traceback" in l]
            print("== %s: exit %s, %d error lines" % (label, code, len(errors)))
            for line in [l for l in text.splitlines() if "MPI ranks" in l or "best reference" in l]:
                print("   " + line.strip())
            if code != 0 or errors:
                failures.append("%s: exit %s %s %s" % (label, code, errors[:2], text[-400:]))
                continue
            if label != "1 process" and "on 2 MPI ranks" not in text:
                failures.append("2 ranks: the study did not use the ranks:\n" + text[-600:])
            missing = [n for n in HEATMAPS if not os.path.isfile(os.path.join(out, n))]
            if missing or "heatmaps are skipped" in text:
                failures.append("%s: heatmaps missing: %s\n%s" % (label, missing, text[-600:]))
            outs[label] = (out, text)
        for other in [k for k in outs if k != "1 process"] if "1 process" in outs else []:
            one, two = outs["1 process"][0], outs[other][0]
            for name in ("errors.csv", "heatmaps.csv"):
                with open(os.path.join(one, name), "rb") as a, open(os.path.join(two, name), "rb") as b:
                    same = a.read() == b.read()
                print("   %s, %s: the same bytes as 1 process: %s" % (other, name, same))
                if not same:
                    failures.append("%s differs between 1 process and %s" % (name, other))
            for name in HEATMAPS:
                failures += compare_heatmaps(os.path.join(one, name), os.path.join(two, name))
        if len(outs) == 3:
            header, rows = st.read_csv(os.path.join(outs["1 process"][0], "errors.csv"))
            if "baseline_mean" not in header or len(rows) != 4 * 36:
                failures.append("errors.csv: %d rows, header %s" % (len(rows), header))
            best = [[l for l in outs[k][1].splitlines() if l.startswith("best reference")]
                    for k in outs]
            if len(set(map(tuple, best))) != 1 or not best[0]:
                failures.append("the best reference frames differ: %s" % best)
        # A bad option under mpiexec: exit 2 with the message, no hang.
        code, text = t.run_child(mpi + [pvbatch, script, st.CREATURE, "--spheres", "1", "--out",
                                        os.path.join(tmp, "bad")], env=ONE_THREAD)
        said = "--spheres" in text
        print("== bad option under mpiexec: exit %s, message: %s" % (code, said))
        if code in (0, None) or not said:
            failures.append("bad option: exit %s (%s)" % (code, text[-300:]))
    if failures:
        print("FAILED:\n * " + "\n * ".join(failures))
        return 1
    print("test_study_mpi: passed")
    return 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["--split-driver"]:
        split_driver(sys.argv[2:])  # no sys.exit: MPI finalizes (see dmat_study.py)
    else:
        sys.exit(main())
