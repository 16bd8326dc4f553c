"""The README's Accuracy table (issue 14): the consistent fit against the
per-frame baseline, on horse-gallop and cat-poses (when ../shared/data is
there), Data/creature, Data/creature-curl and Data/bending-tube. A benchmark, not a test: it
prints numbers and times.

For each sequence and reference frame: `dmat-fit --spheres N` (this fit),
`dmat-fit --spheres N --sequence-spheres 0` (every sphere from the reference
frame's medial axis transform, none placed by the sequence) and `dmat-fit
--spheres N --footprint-updates 0 --arap-weight 1 --sequence-spheres 0` (the
appendix's fit), against the better per frame of `dmat-mat --spheres N` of that frame and,
for the cat, Q-MAT's mesh of that pose (`dmat-mat --evaluate`). Every error is
converted to the reference frame's bounding-box diagonal.

`--variant "LABEL=ARGS"` (repeatable) adds a row "LABEL" after "this fit" for
every reference: this fit with those further `dmat-fit` arguments (e.g.
`--variant "longer search=--update-patience 1 --update-tolerance 0.003"`);
`--no-comparison-rows` leaves out the "all spheres from the reference frame"
and "appendix" rows.

    pvpython Testing/Benchmarks/accuracy_table.py [--spheres 200] [--only creature,curl,tube]
        [--variant "LABEL=ARGS" ...] [--no-comparison-rows]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
BIN = os.path.join(os.environ.get("DMAT_BINARY_DIR", os.path.join(SOURCE, "build")), "bin")
SHARED = os.environ.get("DMAT_SHARED_DATA_DIR", os.path.join(SOURCE, "..", "shared", "data"))
ROW = re.compile(r"^\s+(\d+)\s+([0-9.]+e[+-]\d+)\s+([0-9.]+e[+-]\d+)\s+([0-9.]+e[+-]\d+)"
                 r".*\s(?:kept|dropped)\s")  # the frame table, not the refinement table


def numbered(folder):
    names = [n for n in os.listdir(folder) if n.endswith(".obj")]
    return [os.path.join(folder, n)
            for n in sorted(names, key=lambda n: int(re.findall(r"\d+", n)[-1]))]


def diagonal(path):
    """The bounding-box diagonal of an OBJ's vertices that faces use."""
    vertices, used = [], set()
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                vertices.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                used.update(int(x.split("/")[0]) - 1 for x in line.split()[1:])
    points = [vertices[i] for i in used]
    return sum((max(p[a] for p in points) - min(p[a] for p in points)) ** 2
               for a in range(3)) ** 0.5


def creature_frames(data, folder):
    """Data/<data> (creature or creature-curl) as OBJ frames (dmat-fit and
    dmat-mat read OBJ)."""
    sys.path.insert(0, os.path.join(SOURCE, "Testing", "Filters"))
    import dmat_testing

    return dmat_testing.write_obj_frames(
        os.path.join(SOURCE, "Data", data, "creature.pvd"), folder, "creature_%03d.obj")


def fit(frames, reference, spheres, extra):
    """Per frame (mean, max) as fractions of the reference diagonal, the
    reference frame used, stage-2 drops and seconds."""
    start = time.time()
    run = subprocess.run([os.path.join(BIN, "dmat-fit"), "--frames", *frames, "--spheres",
                          str(spheres), "--reference-frame", str(reference), *extra],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit("dmat-fit %s failed: %s" % (" ".join(extra), run.stderr.strip()))
    out = run.stdout
    rows = [ROW.match(l) for l in out.splitlines()]
    errors = [(float(m.group(2)), float(m.group(4))) for m in rows if m]
    used = int(re.search(r"reference frame (\d+),", out).group(1))
    return errors, used, out.count(" dropped "), time.time() - start


def surface_errors(output):
    m = re.search(r"surface_to_envelope mean (\S+) rms \S+ max (\S+)", output)
    return float(m.group(1)), float(m.group(2))


def baseline(frames, spheres, qmat_folder, scratch):
    """Per frame (mean, max) in model units: the better of dmat-mat's and Q-MAT's."""
    result = []
    for k, path in enumerate(frames):
        d = diagonal(path)
        out = subprocess.run([os.path.join(BIN, "dmat-mat"), "--surface", path, "--spheres",
                              str(spheres), "--out", os.path.join(scratch, "f.ma"),
                              "--no-envelope-check"], check=True, capture_output=True,
                             text=True).stdout
        mean, top = surface_errors(out)
        if qmat_folder:
            ma = os.path.join(qmat_folder, os.path.basename(path)[:-4] + ".ma")
            out = subprocess.run([os.path.join(BIN, "dmat-mat"), "--surface", path, "--evaluate",
                                  ma, "--no-envelope-check"], check=True, capture_output=True,
                                 text=True).stdout
            q_mean, q_top = surface_errors(out)
            mean, top = min(mean, q_mean), min(top, q_top)
        result.append((mean * d, top * d))
    return result


def report(name, label, errors, base, ref_diagonal, drops, seconds):
    n = len(errors)
    mean_ratio = [e[0] * ref_diagonal / b[0] for e, b in zip(errors, base)]
    max_ratio = [e[1] * ref_diagonal / b[1] for e, b in zip(errors, base)]
    print("| %s | %s | %.3e | %.3e | %d / %d | %.2f / %.2f | %d | %.1f s |" % (
        name, label, sum(e[0] for e in errors) / n, sum(e[1] for e in errors) / n,
        sum(r > 1.3 for r in mean_ratio), sum(r > 1.5 for r in max_ratio),
        max(mean_ratio), max(max_ratio), drops, seconds))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--spheres", type=int, default=200)
    parser.add_argument("--only", default="horse,cat,creature,curl,tube")
    parser.add_argument("--variant", action="append", default=[], metavar="LABEL=ARGS",
                        help="a further row: this fit with these dmat-fit arguments")
    parser.add_argument("--no-comparison-rows", action="store_true",
                        help="leave out the 'all spheres' and 'appendix' rows")
    args = parser.parse_args()
    wanted = args.only.split(",")
    variants = []
    for v in args.variant:
        label, sep, extra = v.partition("=")
        if not sep or not label.strip() or not extra.split():
            parser.error("--variant takes LABEL=ARGS, e.g. 'longer search=--update-tolerance "
                         "0.003', not %r" % v)
        variants.append((label.strip(), extra.split()))
    with tempfile.TemporaryDirectory(prefix="dmat_accuracy_") as scratch:
        sequences = []
        horse = os.path.join(SHARED, "horse-gallop")
        cat = os.path.join(SHARED, "cat-poses")
        if "horse" in wanted and os.path.isdir(horse):
            sequences.append(("horse-gallop", numbered(horse), [0, "auto"], None))
        if "cat" in wanted and os.path.isdir(cat):
            sequences.append(("cat-poses", numbered(cat), [0, 3, "auto"],
                              os.path.join(SHARED, "medial", "cat-poses_qmat_n200")))
        for data in ("creature", "creature-curl"):
            if data.replace("creature-", "") in wanted:
                os.makedirs(os.path.join(scratch, data))
                sequences.append((data, creature_frames(data, os.path.join(scratch, data)),
                                  [0, "auto"] if data == "creature-curl" else [0], None))
        if "tube" in wanted:
            sequences.append(("bending-tube", numbered(os.path.join(SOURCE, "Data",
                                                                    "bending-tube")), [0], None))
        if not os.path.isdir(horse) or not os.path.isdir(cat):
            print("note: %s is absent: horse-gallop and cat-poses are left out" % SHARED)
        print("| sequence, reference | fit | mean | max | frames over 1.3x mean / 1.5x max "
              "| worst ratio mean / max | stage 2 dropped | time |")
        print("|---|---|---|---|---|---|---|---|")
        for name, frames, references, qmat in sequences:
            start = time.time()
            base = baseline(frames, args.spheres, qmat, scratch)
            base_seconds = time.time() - start
            for reference in references:
                errors, used, drops, seconds = fit(frames, reference, args.spheres, [])
                d = diagonal(frames[used])
                label = "%s (%d), %s" % (name, len(frames), "auto = %d" % used
                                         if reference == "auto" else "frame %d" % used)
                report(label, "this fit", errors, base, d, drops, seconds)
                for variant, extra in variants:
                    errors, _, drops, seconds = fit(frames, reference, args.spheres, extra)
                    report(label, variant, errors, base, d, drops, seconds)
                if reference != "auto" and not args.no_comparison_rows:
                    errors, _, drops, seconds = fit(
                        frames, reference, args.spheres, ["--sequence-spheres", "0"])
                    report(label, "all spheres from the reference frame", errors, base, d,
                           drops, seconds)
                    errors, _, drops, seconds = fit(
                        frames, reference, args.spheres,
                        ["--footprint-updates", "0", "--arap-weight", "1",
                         "--sequence-spheres", "0"])
                    report(label, "appendix", errors, base, d, drops, seconds)
                n = len(base)
                print("| %s | baseline | %.3e | %.3e | | | | %.1f s |" % (
                    label, sum(b[0] for b in base) / n / d, sum(b[1] for b in base) / n / d,
                    base_seconds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
