"""The reference-frame study on K MPI ranks (issue 12, item 2): a benchmark,
not a test.

  python3 Testing/Benchmarks/bench_study_mpi.py [INPUT] [--ranks 1 2] [--repeats 3]
      [--threads 1] [-- STUDY OPTIONS]

Runs `mpiexec -n K pvbatch dmat_study.py INPUT --reference-frames all
--no-heatmaps` (K = 1: plain pvbatch with --jobs 1, the study in one process)
with OMP_NUM_THREADS=--threads per rank, --repeats times for each K in turn,
and prints each run's wall time, the median per K, its ratio to K = 1, and
whether every run's errors.csv is byte for byte K = 1's. INPUT defaults to
../shared/data/horse-gallop (48 OBJ frames); study options after `--` are
passed on (for example --baseline-stride 4). Needs the build's plugin
(PV_PLUGIN_PATH is set to build/lib/paraview-plugins when unset).
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.abspath(os.path.join(here, "..", ".."))


def main():
    argv = sys.argv[1:]
    passed = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("input", nargs="?",
                        default=os.path.join(root, "..", "shared", "data", "horse-gallop"))
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=1, help="OpenMP threads per rank")
    args = parser.parse_args(argv)
    if not os.path.exists(args.input):
        print("SKIP: %s is absent" % args.input)
        return 0
    mpiexec, pvbatch = shutil.which("mpiexec"), shutil.which("pvbatch")
    if not mpiexec or not pvbatch:
        print("SKIP: mpiexec or pvbatch not found")
        return 0
    script = os.path.join(root, "build", "lib", "paraview-plugins", "DeformableMedialAxis",
                          "python", "dmat_study.py")
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    env.setdefault("PV_PLUGIN_PATH", os.path.join(root, "build", "lib", "paraview-plugins"))
    env.pop("DISPLAY", None)
    times, same = {k: [] for k in args.ranks}, True
    reference = None
    print("study of %s, every reference frame, %d OpenMP thread%s per rank %s"
          % (args.input, args.threads, "s" if args.threads > 1 else "", " ".join(passed)))
    with tempfile.TemporaryDirectory(prefix="dmat_bench_study_") as tmp:
        for repeat in range(args.repeats):
            for k in args.ranks:
                out = os.path.join(tmp, "k%d_%d" % (k, repeat))
                command = ([pvbatch] if k == 1 else
                           [mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", str(k),
                            pvbatch])
                command += [script, args.input, "--reference-frames", "all", "--no-heatmaps",
                            "--out", out] + (["--jobs", "1"] if k == 1 else []) + passed
                start = time.time()
                done = subprocess.run(command, capture_output=True, text=True, env=env)
                seconds = time.time() - start
                if done.returncode != 0:
                    print("K=%d failed (exit %d):\n%s" % (k, done.returncode,
                                                         (done.stdout + done.stderr)[-1500:]))
                    return 1
                with open(os.path.join(out, "errors.csv"), "rb") as f:
                    errors = f.read()
                reference = errors if reference is None else reference
                same = same and errors == reference
                times[k].append(seconds)
                print("  run %d, K=%d: %.1f s" % (repeat + 1, k, seconds), flush=True)
    base = statistics.median(times[args.ranks[0]])
    print("\n| ranks K | wall time, median of %d (s) | runs (s) | ratio to K=%d |"
          % (args.repeats, args.ranks[0]))
    print("|---|---|---|---|")
    for k in args.ranks:
        median = statistics.median(times[k])
        print("| %d | %.1f | %s | %.2f |" % (k, median, " ".join("%.1f" % s for s in times[k]),
                                             median / base))
    print("\nerrors.csv byte for byte the same in every run: %s" % same)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
