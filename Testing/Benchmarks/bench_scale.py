"""Benchmark of the scale table (not a test): the medial axis transform on
dense meshes and the fit against sphere count, as medians.

  pvpython Testing/Benchmarks/bench_scale.py [--repeats 3] [--levels 1 2 3]
      [--spheres 100 1000 2000] [--threads N]

Part 1: horse-gallop frame 0001 (../shared/data) Loop-subdivided L times
(L = 1, 2, 3: 33.7k, 134.8k, 539k vertices), `dmat-mat --spheres 200` on
each: wall time, dmat-mat's own time_total_s (reading + transform), peak
memory of the process, the mean surface-to-envelope error and the forced
collapses. Part 2: `dmat-fit --spheres N` on the 48 horse-gallop frames:
the per-frame fit time (median over the frames, then over the repeats),
the sequence's mean of the per-frame mean error and the median
iterations a frame (both stages, every round). Each
figure is the median over the repeats; the runs alternate between the
cases, so a slow spell of the machine does not fall on one case only.
"""
import argparse
import csv
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from dense_meshes import subdivided  # noqa: E402

root = os.path.abspath(os.path.join(here, "..", ".."))
parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("--repeats", type=int, default=3)
parser.add_argument("--levels", type=int, nargs="*", default=[1, 2, 3])
parser.add_argument("--spheres", type=int, nargs="*", default=[100, 1000, 2000])
parser.add_argument("--threads", type=int, default=0, help="threads of each run (0: all cores)")
parser.add_argument("--bin", default=os.path.join(root, "build", "bin"))
args = parser.parse_args()
horse = os.path.join(root, "..", "shared", "data", "horse-gallop")
if not os.path.isdir(horse):
    sys.exit("bench_scale: %s is missing (the third-party data in ../shared/data): skipped" % horse)
for tool in ("dmat-mat", "dmat-fit"):
    if not os.access(os.path.join(args.bin, tool), os.X_OK):
        sys.exit("bench_scale: %s is missing: build first" % os.path.join(args.bin, tool))


# Runs a command and reports its peak memory. Through this small
# interpreter (the system's python3), because a child forked from pvpython
# itself counts pvpython's resident pages (about 340 MB) until its exec.
PEAK = ("import os, subprocess, sys\n"
        "p = subprocess.Popen(sys.argv[1:])\n"
        "_, status, usage = os.wait4(p.pid, 0)\n"
        "print('peak_kib %d' % usage.ru_maxrss, flush=True)\n"
        "sys.exit(os.waitstatus_to_exitcode(status))\n")


def run(command):
    """(wall seconds, peak resident MiB, output) of one run of `command`."""
    start = time.perf_counter()
    done = subprocess.run([shutil.which("python3") or "/usr/bin/python3", "-c", PEAK] + command,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit("bench_scale: %s failed (%d):\n%s" % (" ".join(command), done.returncode,
                                                        done.stdout))
    return wall, field(r"peak_kib (\d+)", done.stdout, int) / 1024.0, done.stdout


def field(pattern, text, kind=float):
    m = re.search(pattern, text)
    if not m:
        sys.exit("bench_scale: %r not in the output:\n%s" % (pattern, text))
    return kind(m.group(1))


def median(values):
    return statistics.median(values)


scratch = tempfile.mkdtemp(prefix="dmat_bench_scale_")
try:
    threads = ["--threads", str(args.threads)]
    dense = {}
    for level in args.levels:
        folder = os.path.join(scratch, "x%d" % 4 ** level)
        os.mkdir(folder)
        dense[level] = subdivided([os.path.join(horse, "0001.obj")], level, folder)[0]
    mat = {level: [] for level in args.levels}
    fit = {n: [] for n in args.spheres}
    for _ in range(args.repeats):
        for level in args.levels:
            wall, peak, out = run([os.path.join(args.bin, "dmat-mat"), "--surface", dense[level],
                                   "--spheres", "200", "--out",
                                   os.path.join(scratch, "x.ma"), "--no-envelope-check"]
                                  + threads)
            mat[level].append({
                "wall": wall, "peak": peak, "total": field(r"time_total_s ([0-9.]+)", out),
                "mean": field(r"surface_to_envelope mean ([0-9.eE+-]+)", out),
                "forced": field(r"forced collapses (\d+)", out, int),
                "samples": field(r"samples (\d+)", out, int)})
        for n in args.spheres:
            folder = os.path.join(scratch, "fit%d" % n)
            shutil.rmtree(folder, ignore_errors=True)
            wall, peak, out = run([os.path.join(args.bin, "dmat-fit"), "--frames-dir", horse,
                                   "--spheres", str(n), "--out", folder, "--quiet"] + threads)
            with open(os.path.join(folder, "errors.csv")) as f:
                rows = list(csv.DictReader(f))
            fit[n].append({
                "frame": field(r"time_fit_frame_median_s ([0-9.]+)", out),
                "mat": field(r"time_medial_axis_s ([0-9.]+)", out),
                "mean": statistics.fmean(float(r["mean"]) for r in rows),
                "iterations": median([int(r["iterations"]) for r in rows])})

    print("bench_scale: medians of %d runs, %s threads" % (
        args.repeats, args.threads if args.threads else "all"))
    print("\nmedial axis transform, 200 spheres, horse-gallop 0001 Loop-subdivided:")
    print("%10s %9s %8s %8s %9s %11s %7s" % ("vertices", "samples", "wall s", "total s",
                                             "peak MiB", "mean error", "forced"))
    for level in args.levels:
        runs = mat[level]
        vertices = sum(1 for line in open(dense[level]) if line.startswith("v "))
        print("%10d %9d %8.2f %8.2f %9.0f %11.4g %7d" % (
            vertices, runs[0]["samples"], median([r["wall"] for r in runs]),
            median([r["total"] for r in runs]), median([r["peak"] for r in runs]),
            median([r["mean"] for r in runs]), median([r["forced"] for r in runs])))
    print("\nfit against sphere count, horse-gallop (48 frames), its own medial mesh:")
    print("%8s %12s %10s %11s %18s" % ("spheres", "ms / frame", "MAT s", "mean error",
                                       "iterations / frame"))
    for n in args.spheres:
        runs = fit[n]
        print("%8d %12.1f %10.2f %11.4g %18.0f" % (
            n, 1e3 * median([r["frame"] for r in runs]), median([r["mat"] for r in runs]),
            median([r["mean"] for r in runs]), median([r["iterations"] for r in runs])))
finally:
    shutil.rmtree(scratch, ignore_errors=True)
