"""pvbatch benchmark of the plugin end to end (not a test).

  PV_PLUGIN_PATH=build/lib/paraview-plugins pvbatch Testing/Benchmarks/bench_plugin.py \
      [FRAMES_DIR] [REFERENCE.ma] [REPEATS] [--loop-levels L] [--frames K]

Opens the OBJ frames (default ../shared/data/horse-gallop) with OpenDataFile,
fits them with the reference medial mesh (default the 200-sphere Q-MAT mesh),
fetches all three outputs at every time step, and prints: the time of the
first update (reading every frame + the fit), the median time to serve one
scrubbed time step afterwards (all three outputs fetched), and dmat-fit's own
total on the same input for the ratio. --loop-levels L first Loop-subdivides
the first K frames (--frames, default all) L times into a temporary folder
(horse-gallop: 8431 vertices, L = 2: 134.8k, the dense case of issue 12).
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from dense_meshes import subdivided  # noqa: E402
root = os.path.abspath(os.path.join(here, "..", ".."))
parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("frames_dir", nargs="?",
                    default=os.path.join(root, "..", "shared", "data", "horse-gallop"))
parser.add_argument("medial", nargs="?", default=os.path.join(
    root, "..", "shared", "data", "medial", "horse-gallop_0001_qmat_n200.ma"))
parser.add_argument("repeats", nargs="?", type=int, default=3)
parser.add_argument("--loop-levels", type=int, default=0)
parser.add_argument("--frames", type=int, default=0, help="the first K frames (0: all)")
args = parser.parse_args()
frames_dir, medial, repeats = args.frames_dir, args.medial, args.repeats
if not os.path.isdir(frames_dir) or not os.path.isfile(medial):
    sys.exit("bench_plugin: %s or %s is missing (the third-party data in ../shared/data)"
             % (frames_dir, medial))
if not hasattr(sys.modules[__name__], "DeformableMedialMesh"):
    # Not found through PV_PLUGIN_PATH: the build tree's plugin.
    plugin = os.path.join(root, "build", "lib", "paraview-plugins", "DeformableMedialAxis",
                          "DeformableMedialAxis.so")
    if not os.path.isfile(plugin):
        sys.exit("bench_plugin: the plugin is not loaded and %s is missing: build first" % plugin)
    LoadPlugin(plugin, ns=globals())


names = [n for n in os.listdir(frames_dir) if n.endswith(".obj")]
frames = [os.path.join(frames_dir, n) for n in
          sorted(names, key=lambda n: (int("".join(re.findall(r"\d", n)) or -1), n))]
frames = frames[:args.frames] if args.frames > 0 else frames
scratch = None
if args.loop_levels > 0:
    scratch = tempfile.mkdtemp(prefix="dmat_bench_dense_")
    frames = subdivided(frames, args.loop_levels, scratch)

first, scrub, serve = [], [], []
for r in range(repeats):
    start = time.perf_counter()
    reader = OpenDataFile(frames)
    ma = OpenDataFile(medial)
    fit = DeformableMedialMesh(Input=reader, ReferenceMedialMesh=ma)
    steps = list(reader.TimestepValues)
    fit.UpdatePipeline(steps[0])
    outputs = [sm.Fetch(fit, idx=port) for port in range(3)]
    vertices = outputs[1].GetNumberOfPoints()
    first.append(time.perf_counter() - start)
    for t in steps[1:]:
        s = time.perf_counter()
        fit.UpdatePipeline(t)
        updated = time.perf_counter()
        for port in range(3):
            sm.Fetch(fit, idx=port)
        scrub.append(time.perf_counter() - s)
        serve.append(updated - s)
    assert sm.Fetch(fit, idx=0).GetFieldData().GetArray("FitCount").GetValue(0) == 1
    for proxy in (fit, ma, reader):
        Delete(proxy)

fit_bin = os.path.join(root, "build", "bin", "dmat-fit")
solver = []
for r in range(repeats):
    out = subprocess.run([fit_bin, "--frames", *frames, "--medial", medial, "--quiet"],
                         check=True, capture_output=True, text=True).stdout
    solver.append(float(re.search(r"time_total_s (\S+)", out).group(1)))

if scratch:
    shutil.rmtree(scratch, True)
print("frames %d, vertices %d, repeats %d" % (len(frames), vertices, repeats))
print("plugin_first_update_s %.3f   (open + read every frame + fit + fetch 3 outputs; median)"
      % statistics.median(first))
print("plugin_scrub_step_median_s %.4f   (UpdatePipeline + fetch 3 outputs, %d steps)"
      % (statistics.median(scrub), len(scrub)))
print("plugin_scrub_update_median_s %.4f   (UpdatePipeline of the 3 outputs alone: what the "
      "pipeline costs a view)" % statistics.median(serve))
print("dmat_fit_total_s %.3f   (read + fit + errors; median)" % statistics.median(solver))
print("ratio_plugin_to_dmat_fit %.2f" % (statistics.median(first) / statistics.median(solver)))
