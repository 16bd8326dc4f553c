#!/usr/bin/env pvpython
"""dmat_study: which reference frame? The reference-frame study of the
Deformable Medial Axis plugin (Sec. 4 and Figure 2 of the appendix).

For every reference frame asked for, DeformableMedialMesh fits one medial mesh
to the whole animated surface, with the reference medial mesh built on that
frame (the medial axis transform with --spheres spheres, or the --medial .ma),
and the per-frame errors are collected. Writes into --out:

  errors.csv            reference_frame,frame,mean,rms,max (fractions of the
                        reference frame's bounding-box diagonal, full precision;
                        the filter's Frame Errors table)
  reference_frames.png  per-frame error curves, one colour per reference frame,
                        mean (solid, top) and max (dashed, bottom), in percent
  heatmap_refRR_frameFF.png  the surface coloured by RelativeReconstructionError
                        (in percent; one colour scale shared by all heatmaps,
                        0 .. the 99th percentile of their vertex errors, or
                        --color-max)
                        beside the fitted envelope (MedialMeshEnvelope); listed
                        with their numbers and the shared scale in heatmaps.csv
  best_reference.csv, best_reference.png  (with --reference-frames all) the
                        sequence mean and max error against the reference frame
  summary.txt           the summary printed at the end (with the timings)

Usage (pvpython, with the plugin found through PV_PLUGIN_PATH or next to this
script in the build or install tree):

  pvpython dmat_study.py INPUT... [--reference-frames 0 18 | all] [--spheres 200]
      [--medial REF.ma] [--arap-weight 1] [--max-iterations 50] [--tolerance 1e-6]
      [--no-radii] [--rule squared|signed] [--out out/study]
      [--heatmap-frames F...] [--heatmap-references R...] [--no-heatmaps]
      [--color-max FRACTION] [--jobs N] [--install-macro]

INPUT is a folder of OBJ frames, a list of OBJ files or a .pvd. Heatmaps need
a display (an X server): run under
  xvfb-run -a -s "-screen 0 1280x1024x24" pvpython dmat_study.py ...
on a machine without one; without it they are skipped with a message and the
rest is written.

With --medial REF.ma the .ma is the reference medial mesh of every fit; a .ma
is tied to the frame it was built on, so give that one frame
(--reference-frames K, default 0); several are refused.

--reference-frames all fits every frame as the reference (a new medial mesh
on each): with --jobs auto (the default) in as many worker pvpython processes
as there are CPUs, each reading the input once; it adds best_reference.csv and
best_reference.png and prints the best reference frame (the lowest sequence
mean of the per-frame mean error). Heatmaps then show the best and the worst
reference frame. A reference frame whose fit fails is reported and left out.

The macro: in the ParaView GUI, Macros > Import new macro... and pick
DeformableMedialAxisStudy.py (next to this file), or run
  pvpython dmat_study.py --install-macro
which copies it into ~/.config/ParaView/Macros/ (seen at the next start of
paraview). Select the animated surface in the Pipeline Browser (a reader, or
a Deformable Medial Mesh filter, whose input and parameters are then used) and
run Macros > DeformableMedialAxisStudy: it runs the study with the defaults
on it, writes into ~/dmat-study/<name>-<date>-<time>/ (or $DMAT_STUDY_OUT),
prints that folder and opens reference_frames.png in a new layout tab.
Python: import dmat_study; dmat_study.main([...]) (the command line, returns
the exit status), dmat_study.run_study(dmat_study.Options(...), source=proxy),
dmat_study.run_macro().

Exit status: 0 done, 1 bad input (files, a failed fit of every reference
frame), 2 bad arguments; the reason is one line 'dmat_study: error: ...'.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

PROG = "dmat_study"
DEFAULT_REFERENCES = (0, 18)
DEFAULT_OUT = os.path.join("out", "study")
PLOT_SIZE = (1200, 800)       # pixels of reference_frames.png and best_reference.png
HEATMAP_SIZE = (1200, 600)    # pixels of a heatmap (two views of 600 x 600)
MACRO_FILE = "DeformableMedialAxisStudy.py"
PLUGIN_NAME = "DeformableMedialAxis"
PROTOCOL = "@@dmat_study "    # prefix of the worker processes' protocol lines
AUTO_PARALLEL_MIN = 5         # --jobs auto runs worker processes from this many references on
CACHE_LIMIT_KB = 1024 * 1024  # frames are kept in memory (TemporalCache) up to 1 GB in all
ENVELOPE_RESOLUTION = 24
OUTPUT_FILES = ("errors.csv", "reference_frames.png", "best_reference.csv", "best_reference.png",
                "heatmaps.csv", "summary.txt")
HERE = os.path.dirname(os.path.abspath(__file__)) if "__file__" in globals() else os.getcwd()


class StudyError(Exception):
    """A problem with the input or the arguments: reported as one line
    'dmat_study: error: ...' and exit status `status` (2: usage, 1: the rest)."""

    def __init__(self, message, status=1):
        Exception.__init__(self, message)
        self.status = status


def say(*parts):
    print(*parts, flush=True)


# --------------------------------------------------------------------- arguments

def build_parser():
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Reference-frame study of the Deformable Medial Axis plugin: fits the "
        "animated surface with each reference frame, writes errors.csv, the per-frame error "
        "plot reference_frames.png and heatmaps of the per-vertex error.",
        epilog="A .ma (--medial) is tied to the frame it was built on: with --medial give one "
        "reference frame (the frame the .ma was made on; default 0). Heatmaps need a display: "
        "run under xvfb-run -a -s \"-screen 0 1280x1024x24\" pvpython ... without one.")
    p.add_argument("inputs", nargs="*", metavar="INPUT",
                   help="a folder of OBJ frames, OBJ files (one per frame) or a .pvd")
    p.add_argument("--reference-frames", nargs="+", metavar="K",
                   help="0-based reference frames (default: 0 18; frames past the end are "
                   "clamped to the last one, with a message), or 'all' for every frame")
    p.add_argument("--spheres", type=int, default=200,
                   help="spheres of the medial mesh built on each reference frame (default 200)")
    p.add_argument("--medial", metavar="REF.ma",
                   help="the reference medial mesh (instead of building one); made on the one "
                   "reference frame given")
    p.add_argument("--arap-weight", type=float, default=1.0, help="ARAPWeight (default 1)")
    p.add_argument("--max-iterations", type=int, default=50, help="MaxIterations (default 50)")
    p.add_argument("--tolerance", type=float, default=1e-6, help="ConvergenceTolerance (1e-6)")
    p.add_argument("--no-radii", action="store_true", help="OptimizeRadii off (stage 1 only)")
    p.add_argument("--rule", choices=("squared", "signed"), default="squared",
                   help="CorrespondenceRule (default squared, the appendix's)")
    p.add_argument("--out", default=DEFAULT_OUT, help="output folder (default out/study)")
    p.add_argument("--heatmap-frames", nargs="+", metavar="F",
                   help="frames of the heatmaps (default: the reference frames and the worst "
                   "frame, the one with the largest mean error)")
    p.add_argument("--heatmap-references", nargs="+", metavar="K",
                   help="reference frames with heatmaps (default: every reference frame when "
                   "there are at most 4, else the best and the worst)")
    p.add_argument("--no-heatmaps", action="store_true", help="no heatmaps (no display needed)")
    p.add_argument("--color-max", type=float, metavar="FRACTION",
                   help="top of the shared heatmap colour scale, a fraction of the diagonal "
                   "(default: the 99th percentile of the vertex errors shown; above it: dark red)")
    p.add_argument("--jobs", default="auto",
                   help="processes fitting reference frames in parallel: a number, or auto "
                   "(the CPU count from %d reference frames on, else 1)" % AUTO_PARALLEL_MIN)
    p.add_argument("--no-cache", action="store_true",
                   help="do not keep the frames in memory (TemporalCache) between fits")
    p.add_argument("--install-macro", action="store_true",
                   help="copy the ParaView macro %s into ~/.config/ParaView/Macros/ and exit"
                   % MACRO_FILE)
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    return p


def parse_frames(tokens, option, allow_all):
    """'0 18', '0,18' or 'all' -> list of ints / 'all' (None when not given)."""
    if tokens is None:
        return None
    items = [part for token in tokens for part in token.replace(",", " ").split()]
    if allow_all and len(items) == 1 and items[0].lower() == "all":
        return "all"
    if not items:
        raise StudyError("%s: no frame given" % option, 2)
    frames = []
    for item in items:
        if not re.fullmatch(r"[0-9]+", item):
            raise StudyError("bad %s value %r: give 0-based frame numbers%s"
                             % (option, item, " or 'all'" if allow_all else ""), 2)
        frames.append(int(item))
    return frames


class Options:
    """The study's settings (parsed arguments, or the macro's defaults)."""

    def __init__(self, **kw):
        self.inputs = []
        self.references = None          # list of ints, 'all' or None (default)
        self.spheres = 200
        self.medial = None
        self.arap_weight = 1.0
        self.max_iterations = 50
        self.tolerance = 1e-6
        self.optimize_radii = True
        self.rule = "squared"
        self.out = DEFAULT_OUT
        self.heatmap_frames = None
        self.heatmap_references = None
        self.heatmaps = True
        self.color_max = None
        self.jobs = "auto"
        self.cache = True
        for key, value in kw.items():
            if not hasattr(self, key):
                raise TypeError("unknown study option %r" % key)
            setattr(self, key, value)

    @classmethod
    def from_args(cls, a):
        return cls(inputs=list(a.inputs),
                   references=parse_frames(a.reference_frames, "--reference-frames", True),
                   spheres=a.spheres, medial=a.medial, arap_weight=a.arap_weight,
                   max_iterations=a.max_iterations, tolerance=a.tolerance,
                   optimize_radii=not a.no_radii, rule=a.rule, out=a.out,
                   heatmap_frames=parse_frames(a.heatmap_frames, "--heatmap-frames", False),
                   heatmap_references=parse_frames(a.heatmap_references,
                                                   "--heatmap-references", False),
                   heatmaps=not a.no_heatmaps, color_max=a.color_max, jobs=a.jobs,
                   cache=not a.no_cache)

    def validate(self):
        """The filter's own ranges (DeformableMedialMesh.xml), checked before any work."""
        if not (2 <= self.spheres <= 5000):
            raise StudyError("--spheres %d: the medial mesh needs 2 to 5000 spheres" % self.spheres, 2)
        if not (1e-4 <= self.arap_weight <= 1e4) or not math.isfinite(self.arap_weight):
            raise StudyError("--arap-weight %g: must be in [0.0001, 10000]" % self.arap_weight, 2)
        if not (1 <= self.max_iterations <= 1000):
            raise StudyError("--max-iterations %d: must be in [1, 1000]" % self.max_iterations, 2)
        if not (0.0 <= self.tolerance <= 0.1):
            raise StudyError("--tolerance %g: must be in [0, 0.1]" % self.tolerance, 2)
        if self.rule not in ("squared", "signed"):
            raise StudyError("--rule %r: squared or signed" % self.rule, 2)
        if self.color_max is not None and not (self.color_max > 0 and math.isfinite(self.color_max)):
            raise StudyError("--color-max %g: must be a positive fraction" % self.color_max, 2)
        if str(self.jobs) != "auto":
            try:
                jobs = int(self.jobs)
            except ValueError:
                jobs = 0
            if jobs < 1:
                raise StudyError("--jobs %r: a positive number or auto" % (self.jobs,), 2)
        if self.medial is not None:
            if not os.path.isfile(self.medial):
                raise StudyError("--medial %s: no such file" % self.medial)
            if self.references == "all" or (self.references is not None and len(self.references) > 1):
                raise StudyError(
                    "--medial %s: a .ma is tied to the frame it was built on, so only one "
                    "reference frame makes sense with it (give --reference-frames K, the frame "
                    "the .ma was made on; without --medial the study builds a medial mesh on "
                    "every reference frame)" % self.medial, 2)

    def filter_properties(self):
        return dict(NumberOfSpheres=self.spheres, ARAPWeight=self.arap_weight,
                    MaxIterations=self.max_iterations, ConvergenceTolerance=self.tolerance,
                    OptimizeRadii=1 if self.optimize_radii else 0,
                    CorrespondenceRule=0 if self.rule == "squared" else 1)


# ------------------------------------------------------------------------- input

def numbered(names):
    """Ordered by the integer the digits of each name form, as the reader and dmat-fit do."""
    def key(path):
        digits = "".join(re.findall(r"\d", os.path.basename(path)))
        return (int(digits) if digits else -1, os.path.basename(path))
    return sorted(names, key=key)


def resolve_input(inputs):
    """INPUT... -> {'kind': 'obj'|'pvd', 'files': [...], 'name': ...}; StudyError if unusable."""
    if not inputs:
        raise StudyError("no input: give a folder of OBJ frames, OBJ files or a .pvd", 2)
    for path in inputs:
        if not os.path.exists(path):
            raise StudyError("%s: no such file or folder" % path)
    if len(inputs) == 1 and os.path.isdir(inputs[0]):
        folder = os.path.abspath(inputs[0])
        names = os.listdir(folder)
        objs = [os.path.join(folder, n) for n in names if n.lower().endswith(".obj")]
        pvds = [os.path.join(folder, n) for n in names if n.lower().endswith(".pvd")]
        if objs:
            return {"kind": "obj", "files": numbered(objs), "name": os.path.basename(folder)}
        if len(pvds) == 1:
            return {"kind": "pvd", "files": pvds, "name": os.path.basename(folder)}
        raise StudyError("%s: no .obj frames in this folder%s" % (
            inputs[0], " (and %d .pvd files: give one)" % len(pvds) if pvds else ""))
    for path in inputs:
        if os.path.isdir(path):
            raise StudyError("%s is a folder: give one folder, or files" % path, 2)
    if len(inputs) == 1 and inputs[0].lower().endswith(".pvd"):
        path = os.path.abspath(inputs[0])
        return {"kind": "pvd", "files": [path], "name": os.path.splitext(os.path.basename(path))[0]}
    bad = [p for p in inputs if not p.lower().endswith(".obj")]
    if bad:
        raise StudyError("%s: not an .obj file (give OBJ frames, one folder of them or one .pvd)"
                         % bad[0], 2)
    files = [os.path.abspath(p) for p in inputs]
    if len(set(files)) != len(files):
        raise StudyError("the same OBJ file is given twice", 2)
    folder = os.path.basename(os.path.dirname(files[0]))
    return {"kind": "obj", "files": files, "name": folder or "mesh"}


def timesteps(proxy):
    values = proxy.TimestepValues
    if values is None:
        return []
    if isinstance(values, (int, float)):
        return [float(values)]
    return [float(v) for v in values]


class Captured:
    """Collects VTK's error and warning text during a block (and keeps it off stderr)."""

    def __enter__(self):
        from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow

        self.previous = vtkOutputWindow.GetInstance()
        self.previous.Register(None)
        self.window = vtkStringOutputWindow()
        vtkOutputWindow.SetInstance(self.window)
        try:
            from vtkmodules.vtkCommonCore import vtkLogger
            self.verbosity = vtkLogger.GetCurrentVerbosityCutoff()
            vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
        except Exception:  # noqa: BLE001
            self.verbosity = None
        return self

    def __exit__(self, *exc):
        from vtkmodules.vtkCommonCore import vtkOutputWindow

        self.text = self.window.GetOutput()
        vtkOutputWindow.SetInstance(self.previous)
        self.previous.UnRegister(None)
        if self.verbosity is not None:
            from vtkmodules.vtkCommonCore import vtkLogger
            vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_INFO)
        return False


def vtk_reason(text):
    """The useful lines of VTK error output (without the file:line preamble)."""
    lines = []
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith(("ERROR: In", "Warning: In", "Generic Warning")):
            continue
        line = re.sub(r"^(vtk\w+ \(0x[0-9a-f]+\): )", "", line)
        if re.match(r"(Algorithm \w+ \(0x[0-9a-f]+\) returned failure|Debug:|Modified Time:|"
                    r"Reference Count:|Registered Events:|Request:|FROM_OUTPUT_PORT:|"
                    r"ALGORITHM_AFTER_FORWARD:|FORWARD_DIRECTION:)", line):
            continue
        if line not in lines:
            lines.append(line)
    return "; ".join(lines) if lines else "(no message)"


# --------------------------------------------------------------------- paraview

def paraview_modules():
    """paraview.simple and servermanager, with the plugin's proxies: through
    PV_PLUGIN_PATH, else loaded from next to this script (build or install tree)."""
    from paraview import simple
    from paraview import servermanager as sm

    if not hasattr(simple, "DeformableMedialMesh"):
        candidates = [os.path.join(HERE, "..", PLUGIN_NAME + ".so"),
                      os.path.join(HERE, "..", PLUGIN_NAME + ".dll"),
                      os.path.join(HERE, "..", PLUGIN_NAME + ".dylib"),
                      os.environ.get("DMAT_PLUGIN_FILE", "")]
        for path in candidates:
            if path and os.path.isfile(path):
                with Captured():
                    simple.LoadPlugin(os.path.abspath(path), ns=vars(simple))
                if hasattr(simple, "DeformableMedialMesh"):
                    break
    if not hasattr(simple, "DeformableMedialMesh"):
        raise StudyError("the Deformable Medial Axis plugin is not loaded: set PV_PLUGIN_PATH to "
                         "the build's lib/paraview-plugins (or load it in ParaView)")
    return simple, sm


def plugin_file(sm):
    """The loaded plugin's shared library, or None."""
    try:
        info = sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
        for i in range(info.GetNumberOfPlugins()):
            if info.GetPluginName(i) == PLUGIN_NAME and info.GetPluginLoaded(i):
                return info.GetPluginFileName(i)
    except Exception:  # noqa: BLE001
        pass
    return None


class Sequence:
    """The animated surface, opened once: reader (-> surface extraction for a
    non-polydata .pvd) -> TemporalCache (every frame read once, kept between fits)."""

    def __init__(self, simple, spec=None, source=None, cache=True, name=None):
        self.simple = simple
        self.created = []
        start = time.time()
        if source is not None:
            self.spec = {"kind": "proxy"}
            self.name = name or "source"
            top = source
        else:
            self.spec = spec
            self.name = spec["name"]
            with Captured() as captured:
                if spec["kind"] == "obj":
                    top = simple.TriangleOBJSeriesReader(FileNames=spec["files"])
                else:
                    top = simple.PVDReader(FileName=spec["files"][0])
                self.created.append(top)
                top.UpdatePipelineInformation()
            if "rror" in captured.text:
                raise StudyError("%s: could not be read: %s"
                                 % (spec["files"][0], vtk_reason(captured.text)))
        self.steps = timesteps(top)
        first = self.steps[0] if self.steps else 0.0
        with Captured() as captured:
            top.UpdatePipeline(first)
        info = top.GetDataInformation()
        if info.GetNumberOfPoints() == 0:
            raise StudyError("%s: no points in the first frame%s" % (
                self.describe(), (": " + vtk_reason(captured.text)) if captured.text.strip() else ""))
        if info.GetDataSetTypeAsString() != "vtkPolyData":
            # e.g. a .pvd of .vtu or .vtm frames: the triangle surface of each.
            merged = simple.MergeBlocks(Input=top)
            top = simple.ExtractSurface(Input=merged)
            self.created += [merged, top]
            top.UpdatePipeline(first)
            info = top.GetDataInformation()
        self.points = info.GetNumberOfPoints()
        self.cells = info.GetNumberOfCells()
        self.count = max(1, len(self.steps))
        if not self.steps:
            self.steps = [0.0]
        self.cached = False
        if cache and self.count > 1 and info.GetMemorySize() * self.count <= CACHE_LIMIT_KB:
            top = simple.TemporalCache(Input=top, CacheSize=self.count)
            self.created.append(top)
            self.cached = True
        self.top = top
        self.open_seconds = time.time() - start

    def describe(self):
        if self.spec.get("kind") == "proxy":
            return "the active source"
        files = self.spec["files"]
        return files[0] if len(files) == 1 else os.path.dirname(files[0])

    def delete(self):
        for proxy in reversed(self.created):
            self.simple.Delete(proxy)
        self.created = []


class Fitter:
    """One DeformableMedialMesh on the sequence; fit(ref) refits with another
    reference frame (a new medial mesh on that frame) and returns its rows."""

    def __init__(self, simple, sm, sequence, options, medial_proxy=None):
        self.simple, self.sm, self.sequence = simple, sm, sequence
        props = options.filter_properties()
        if medial_proxy is not None:
            props["ReferenceMedialMesh"] = medial_proxy
        self.proxy = simple.DeformableMedialMesh(Input=sequence.top, **props)
        self.reference = None
        self.spheres = None

    def fit(self, ref):
        start = time.time()
        self.proxy.ReferenceFrame = ref
        with Captured() as captured:
            self.proxy.UpdatePipeline(self.sequence.steps[ref])
            table = self.sm.Fetch(self.proxy, idx=2)
            mesh = self.sm.Fetch(self.proxy, idx=0)
        rows = table.GetNumberOfRows() if table is not None else 0
        if rows != self.sequence.count:
            raise StudyError("the fit with reference frame %d failed: %s"
                             % (ref, vtk_reason(captured.text)))
        columns = {name: table.GetColumnByName(name) for name in
                   ("Frame", "Time", "MeanError", "RMSError", "MaxError", "Iterations", "Energy")}
        result = []
        for k in range(rows):
            result.append({"frame": int(columns["Frame"].GetValue(k)),
                           "time": float(columns["Time"].GetValue(k)),
                           "mean": float(columns["MeanError"].GetValue(k)),
                           "rms": float(columns["RMSError"].GetValue(k)),
                           "max": float(columns["MaxError"].GetValue(k)),
                           "iterations": int(columns["Iterations"].GetValue(k))})
        self.reference = ref
        self.spheres = mesh.GetNumberOfPoints()
        return {"ref": ref, "rows": result, "spheres": self.spheres,
                "seconds": time.time() - start}

    def delete(self):
        self.simple.Delete(self.proxy)


class Keeper:
    """Fits reference frames one after the other on a reused filter, but keeps
    the filters holding the best and the worst fit so far (lowest / highest
    sequence mean; the lower frame on ties, as the study picks them), so the
    heatmaps of the best and the worst reference frame need no refit. At most
    three filters are alive."""

    def __init__(self, make_fitter):
        self.make_fitter = make_fitter
        self.sweeper = None
        self.kept = {}  # "best" / "worst" -> (key, result, fitter)

    def fit(self, ref):
        """Returns (result, fitter holding it); StudyError when the fit fails."""
        if self.sweeper is None:
            self.sweeper = self.make_fitter()
        fitter = self.sweeper
        result = fitter.fit(ref)
        mean = sequence_stats(result["rows"])["mean"]
        released = []
        for role, key in (("best", (mean, ref)), ("worst", (-mean, ref))):
            old = self.kept.get(role)
            if old is None or key < old[0]:
                self.kept[role] = (key, result, fitter)
                self.sweeper = None
                if old is not None:
                    released.append(old[2])
        for old in released:
            if all(kept[2] is not old for kept in self.kept.values()):
                old.delete()
        return result, fitter

    def fitter_of(self, ref):
        for _, result, fitter in self.kept.values():
            if result["ref"] == ref:
                return fitter
        return None

    def delete(self):
        fitters = [kept[2] for kept in self.kept.values()] + [self.sweeper]
        done = []
        for fitter in fitters:
            if fitter is not None and all(fitter is not d for d in done):
                fitter.delete()
                done.append(fitter)
        self.kept, self.sweeper = {}, None


# ---------------------------------------------------------------- parallel sweep

def find_pvpython():
    names = ["pvpython"]
    folders = []
    try:
        from paraview import servermanager as sm
        folders.append(sm.vtkProcessModule.GetProcessModule().GetSelfDir())
    except Exception:  # noqa: BLE001
        pass
    folders.append(os.path.dirname(sys.executable))
    for folder in folders:
        for name in names:
            path = os.path.join(folder, name)
            if folder and os.path.isfile(path) and os.access(path, os.X_OK):
                return path
    return shutil.which("pvpython")


def send(stream, message):
    stream.write(PROTOCOL + json.dumps(message) + "\n")
    stream.flush()


def worker_main():
    """`dmat_study.py --worker`: reads the study spec (one JSON line) from stdin,
    opens the sequence once, then does the tasks it is sent, one JSON line each:
    {"op": "fit", "ref": K} answers with the Frame Errors rows (floats exact);
    {"op": "dump", "ref": K, "frames": [...], "folder": D} fits K (unless it is
    the last one fitted) and writes the surface and medial mesh of those frames
    as .vtp files (for the heatmaps); {"op": "quit"} ends it."""
    protocol = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)  # anything else printed goes to stderr
    sys.stdout = sys.stderr
    # The raw file descriptor: pvpython's sys.stdin reads word by word.
    requests = os.fdopen(os.dup(0), "rb")
    try:
        spec = json.loads(requests.readline().decode())
        options = Options(**spec["options"])
        simple, sm = paraview_modules()
        sequence = Sequence(simple, spec["input"], cache=options.cache)
        medial = simple.MedialMeshReader(FileNames=[options.medial]) if options.medial else None
        keeper = Keeper(lambda: Fitter(simple, sm, sequence, options, medial))
        send(protocol, {"type": "ready", "frames": sequence.count,
                        "open_seconds": sequence.open_seconds})
        last = {}  # ref -> (result, fitter) of the last fit
        for line in requests:
            task = json.loads(line.decode()) if line.strip() else {"op": "quit"}
            if task["op"] == "quit":
                break
            ref = task["ref"]
            try:
                if task["op"] == "fit":
                    result, fitter = keeper.fit(ref)
                    last = {ref: (result, fitter)}
                    send(protocol, dict(result, type="result"))
                elif task["op"] == "dump":
                    start = time.time()
                    fitter = keeper.fitter_of(ref)
                    refitted = fitter is None and ref not in last
                    if fitter is not None:
                        result = next(kept[1] for kept in keeper.kept.values()
                                      if kept[1]["ref"] == ref)
                    elif ref in last:
                        result, fitter = last[ref]
                    else:
                        result, fitter = keeper.fit(ref)
                    files = dump_frames(sm, fitter.proxy, sequence.steps, result["rows"], ref,
                                        task["frames"], task["folder"])
                    send(protocol, {"type": "dumped", "ref": ref, "rows": result["rows"],
                                    "files": files, "refitted": refitted,
                                    "seconds": time.time() - start})
            except StudyError as e:  # this task only: the next one refits
                last = {}
                send(protocol, {"type": "failed", "ref": ref, "message": str(e)})
    except StudyError as e:
        send(protocol, {"type": "error", "message": str(e)})
        return 1
    except Exception as e:  # noqa: BLE001
        import traceback
        traceback.print_exc()
        send(protocol, {"type": "error", "message": "%s: %s" % (type(e).__name__, e)})
        return 1
    return 0


def dump_frames(sm, proxy, steps, rows, ref, frames, folder):
    """Writes the fit's surface and medial mesh at `frames` as .vtp files;
    returns {frame: [surface file, mesh file, tries]}."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    files = {}
    for frame in frames:
        surface, mesh, tries = fetch_frame(sm, proxy, steps[frame], rows[frame])
        names = []
        for data, kind in ((surface, "surface"), (mesh, "mesh")):
            path = os.path.join(folder, "ref%d_frame%d_%s.vtp" % (ref, frame, kind))
            writer = vtkXMLPolyDataWriter()
            writer.SetFileName(path)
            writer.SetInputData(data)
            writer.SetDataModeToBinary()
            if not writer.Write():
                raise StudyError("could not write %s" % path)
            names.append(path)
        files[str(frame)] = names + [tries]
    return files


def read_vtp(path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


class WorkerPool:
    """`jobs` worker pvpython processes (worker_main), each with the input
    opened once, handed tasks one at a time until none is left."""

    def __init__(self, spec, options, jobs, plugin, frames):
        import selectors

        executable = find_pvpython()
        if executable is None:
            raise StudyError("pvpython not found for --jobs %d: use --jobs 1" % jobs)
        env = os.environ.copy()
        if plugin:
            folder = os.path.dirname(os.path.dirname(os.path.abspath(plugin)))
            env["PV_PLUGIN_PATH"] = os.pathsep.join(
                p for p in (folder, env.get("PV_PLUGIN_PATH")) if p)
            env["DMAT_PLUGIN_FILE"] = plugin
        env["OMP_NUM_THREADS"] = str(max(1, (os.cpu_count() or 1) // jobs))
        payload = json.dumps({"input": spec, "options": vars(options)}) + "\n"
        self.frames = frames
        self.open_seconds = []
        self.workers = []
        self.selector = selectors.DefaultSelector()
        try:
            for j in range(jobs):
                log = tempfile.TemporaryFile()
                process = subprocess.Popen(
                    [executable, os.path.abspath(__file__), "--worker"], stdin=subprocess.PIPE,
                    stdout=subprocess.PIPE, stderr=log, env=env)
                process.stdin.write(payload.encode())
                process.stdin.flush()
                worker = {"process": process, "log": log, "buffer": b"", "task": None,
                          "ready": False, "index": j, "open": True}
                self.workers.append(worker)
                self.selector.register(process.stdout, selectors.EVENT_READ, worker)
        except Exception:
            self.close()
            raise

    def failure(self, worker, message):
        worker["log"].seek(0)
        tail = worker["log"].read().decode(errors="replace").strip().splitlines()[-15:]
        task = worker["task"]
        return StudyError("worker %d (%s): %s%s" % (
            worker["index"], "reference frame %s" % task["ref"] if task else "starting", message,
            ("\n  " + "\n  ".join(tail)) if tail else ""))

    def run(self, tasks, answer):
        """Does `tasks` (dicts with op and ref); calls answer(message) for each
        reply (result, dumped or failed), as they come."""
        pending = list(tasks)
        busy = 0

        def hand_out(worker):
            # The first task for any worker or for this one ("worker": its index).
            for i, task in enumerate(pending):
                if task.get("worker", worker["index"]) == worker["index"]:
                    worker["task"] = pending.pop(i)
                    worker["process"].stdin.write((json.dumps(worker["task"]) + "\n").encode())
                    worker["process"].stdin.flush()
                    return 1
            worker["task"] = None
            return 0

        for worker in self.workers:
            if worker["ready"] and worker["open"]:
                busy += hand_out(worker)
        while busy or (pending and any(not w["ready"] for w in self.workers if w["open"])):
            for key, _ in self.selector.select():
                worker = key.data
                chunk = os.read(key.fileobj.fileno(), 65536)
                if not chunk:
                    self.selector.unregister(key.fileobj)
                    worker["open"] = False
                    raise self.failure(worker, "ended unexpectedly")
                worker["buffer"] += chunk
                while b"\n" in worker["buffer"]:
                    line, worker["buffer"] = worker["buffer"].split(b"\n", 1)
                    line = line.decode(errors="replace")
                    if not line.startswith(PROTOCOL):
                        continue
                    message = json.loads(line[len(PROTOCOL):])
                    if message["type"] == "error":
                        raise self.failure(worker, message["message"])
                    if message["type"] == "ready":
                        if message["frames"] != self.frames:
                            raise self.failure(worker, "sees %d frames, not %d"
                                               % (message["frames"], self.frames))
                        self.open_seconds.append(message["open_seconds"])
                        worker["ready"] = True
                    else:
                        busy -= 1
                        message["worker"] = worker["index"]
                        answer(message)
                    busy += hand_out(worker)
        if pending:
            raise StudyError("%d task(s) were not done by the worker processes" % len(pending))

    def close(self):
        for worker in self.workers:
            process = worker["process"]
            try:
                if worker["open"]:
                    process.stdin.write(b'{"op": "quit"}\n')
                process.stdin.close()
            except Exception:  # noqa: BLE001
                pass
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
            worker["log"].close()
        self.workers = []
        self.selector.close()


# -------------------------------------------------------------------- summaries

def sequence_stats(rows):
    means = [r["mean"] for r in rows]
    worst = max(range(len(rows)), key=lambda k: (means[k], -k))
    return {"mean": sum(means) / len(means), "max": max(r["max"] for r in rows),
            "worst": rows[worst]["frame"], "worst_mean": means[worst]}


def pct(x):
    return 100.0 * x


# ------------------------------------------------------------------------ plots

def import_matplotlib():
    try:
        import matplotlib  # noqa: F401
        from matplotlib.figure import Figure
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        return Figure, FigureCanvasAgg
    except Exception as e:  # noqa: BLE001
        say("note: matplotlib is not available (%s): no plots (errors.csv is written)" % e)
        return None


def new_figure(mpl, size):
    Figure, Canvas = mpl
    figure = Figure(figsize=(size[0] / 100.0, size[1] / 100.0), dpi=100)
    Canvas(figure)
    return figure


def reference_colours(refs):
    import matplotlib.cm as cm
    if len(refs) <= 10:
        cycle = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                 "#7f7f7f", "#bcbd22", "#17becf"]
        return {ref: cycle[i] for i, ref in enumerate(refs)}, None
    cmap = cm.get_cmap("viridis")
    top = max(refs) or 1
    return {ref: cmap(ref / top) for ref in refs}, cmap


def plot_reference_frames(mpl, path, name, results, refs, spheres_label):
    figure = new_figure(mpl, PLOT_SIZE)
    top, bottom = figure.subplots(2, 1, sharex=True)
    colours, cmap = reference_colours(refs)
    many = cmap is not None
    for ref in refs:
        rows = results[ref]["rows"]
        frames = [r["frame"] for r in rows]
        width = 1.0 if many else 1.8
        top.plot(frames, [pct(r["mean"]) for r in rows], "-", color=colours[ref], lw=width,
                 label=None if many else "reference frame %d" % ref)
        bottom.plot(frames, [pct(r["max"]) for r in rows], "--", color=colours[ref], lw=width)
        for axes, key in ((top, "mean"), (bottom, "max")):
            axes.plot([ref], [pct(rows[ref][key])], "o", color=colours[ref], ms=4 if many else 7,
                      mec="black", mew=0.6)
    top.set_ylabel("mean error (% of diagonal)")
    bottom.set_ylabel("max error (% of diagonal)")
    bottom.set_xlabel("frame  (dots: the reference frame itself)")
    for axes in (top, bottom):
        axes.grid(True, alpha=0.3)
        axes.set_xlim(-0.5, len(results[refs[0]]["rows"]) - 0.5)
    top.set_title("mean error (solid)", fontsize=10, loc="left")
    bottom.set_title("max error (dashed)", fontsize=10, loc="left")
    if many:
        import matplotlib.cm as cm
        import matplotlib.colors as colors
        mappable = cm.ScalarMappable(norm=colors.Normalize(0, max(refs)), cmap=cmap)
        figure.colorbar(mappable, ax=[top, bottom], label="reference frame")
    else:
        top.legend(loc="upper left", fontsize=9, ncol=min(4, len(refs)))
    figure.suptitle("%s: per-frame reconstruction error by reference frame, %s"
                    % (name, spheres_label))
    figure.savefig(path, dpi=100)


def plot_best_reference(mpl, path, name, stats, refs, best, spheres_label):
    figure = new_figure(mpl, PLOT_SIZE)
    top, bottom = figure.subplots(2, 1, sharex=True)
    top.plot(refs, [pct(stats[r]["mean"]) for r in refs], "-o", color="#1f77b4", ms=4,
             label="sequence mean of the per-frame mean error")
    bottom.plot(refs, [pct(stats[r]["max"]) for r in refs], "--o", color="#d62728", ms=4,
                label="sequence max of the per-frame max error")
    top.plot([best], [pct(stats[best]["mean"])], "*", color="gold", ms=18, mec="black",
             label="best: reference frame %d (%.4f %%)" % (best, pct(stats[best]["mean"])))
    bottom.plot([best], [pct(stats[best]["max"])], "*", color="gold", ms=18, mec="black")
    top.set_ylabel("sequence mean error (%)")
    bottom.set_ylabel("sequence max error (%)")
    bottom.set_xlabel("reference frame")
    for axes in (top, bottom):
        axes.grid(True, alpha=0.3)
        axes.legend(loc="upper left", fontsize=9)
    figure.suptitle("%s: error of the whole sequence against the reference frame, %s "
                    "(%% of diagonal)" % (name, spheres_label))
    figure.savefig(path, dpi=100)


# --------------------------------------------------------------------- heatmaps

def display_problem():
    """None when ParaView can render here, else why not (no X server)."""
    try:
        from vtkmodules.vtkRenderingCore import vtkRenderWindow
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
        window = vtkRenderWindow()
        kind = window.GetClassName()
    except Exception as e:  # noqa: BLE001
        return "no render window (%s)" % e
    if not kind.startswith("vtkX"):
        return None  # EGL, OSMesa, Cocoa or Win32: no X server needed
    display = os.environ.get("DISPLAY")
    if not display:
        return "no display (DISPLAY is not set)"
    try:
        import ctypes
        import ctypes.util
        x11 = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6")
        x11.XOpenDisplay.restype = ctypes.c_void_p
        x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
        x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
        handle = x11.XOpenDisplay(display.encode())
        if not handle:
            return "cannot open display %s" % display
        x11.XCloseDisplay(handle)
    except OSError:
        pass  # no libX11 to ask: let ParaView try
    return None


def view_direction(bounds):
    """Look along the thinnest axis of the bounds (a side view of an animal),
    with +y up (+z when y is the thinnest)."""
    extents = [bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]]
    axis = min(range(3), key=lambda d: extents[d])
    direction = [0.0, 0.0, 0.0]
    direction[axis] = 1.0
    up = [0.0, 0.0, 1.0] if axis == 1 else [0.0, 1.0, 0.0]
    return direction, up


def fetch_frame(sm, proxy, step, row):
    """Copies of the fit's surface (port 1) and medial mesh (port 0) at `step`,
    checked against the Frame Errors row (the surface's largest error is the
    row's, the spheres lie around the surface); returns (surface, mesh, tries)."""
    from vtkmodules.vtkCommonDataModel import vtkPolyData

    for attempt in range(1, 4):
        proxy.UpdatePipeline(step)
        surface, mesh = vtkPolyData(), vtkPolyData()
        surface.DeepCopy(sm.Fetch(proxy, idx=1))
        mesh.DeepCopy(sm.Fetch(proxy, idx=0))
        array = surface.GetPointData().GetArray("RelativeReconstructionError")
        largest = array.GetRange()[1] if array is not None and array.GetNumberOfTuples() else -1.0
        a = surface.GetBounds()
        radius = mesh.GetPointData().GetArray("Radius")
        b = [math.inf, -math.inf] * 3
        for i in range(mesh.GetNumberOfPoints()):
            c, r = mesh.GetPoint(i), radius.GetValue(i)
            for d in range(3):
                b[2 * d] = min(b[2 * d], c[d] - r)
                b[2 * d + 1] = max(b[2 * d + 1], c[d] + r)
        diagonal = math.sqrt(sum((a[2 * d + 1] - a[2 * d]) ** 2 for d in range(3))) or 1.0
        if (abs(largest - row["max"]) <= 1e-9 * max(row["max"], 1e-300)
                and all(abs(a[i] - b[i]) <= 0.25 * diagonal for i in range(6))):
            return surface, mesh, attempt
    say("warning: frame %d: the fit's outputs at time %g do not match its Frame Errors row "
        "(largest surface error %.6g, table %.6g)" % (row["frame"], step, largest, row["max"]))
    return surface, mesh, 3


class HeatmapRenderer:
    """Two render views side by side in one layout: the surface coloured by the
    relative error (percent, the shared scale) and the fitted envelope."""

    ARRAY = "RelativeErrorPercent"

    def __init__(self, simple, name, color_range, size, spheres_label, scale_note):
        self.simple = simple
        self.scale_note = scale_note
        self.name = name
        self.size = size
        self.spheres_label = spheres_label
        self.layout = simple.CreateLayout("DMAT study heatmaps")
        self.left = simple.CreateView("RenderView")
        simple.AssignViewToLayout(view=self.left, layout=self.layout, hint=0)
        self.layout.SplitHorizontal(0, 0.5)
        self.right = simple.CreateView("RenderView")
        simple.AssignViewToLayout(view=self.right, layout=self.layout, hint=2)
        for view in (self.left, self.right):
            view.OrientationAxesVisibility = 0
            try:
                view.UseColorPaletteForBackground = 0
            except AttributeError:
                pass
            view.Background = [1.0, 1.0, 1.0]
        self.lut = simple.GetColorTransferFunction(self.ARRAY)
        self.lut.ApplyPreset("Cool to Warm", True)
        self.lut.AutomaticRescaleRangeMode = "Never"
        self.range = (pct(color_range[0]), pct(color_range[1]))
        self.lut.RescaleTransferFunction(*self.range)
        simple.GetOpacityTransferFunction(self.ARRAY).RescaleTransferFunction(*self.range)
        self.direction = None

    def build(self, surface_data, mesh_data):
        """The pipeline, made once: two static sources (the fetched surface and
        medial mesh of the frame being drawn) -> percent calculator / envelope,
        shown in the two views with their labels and the colour bar."""
        simple = self.simple
        self.created = []

        def producer(data):
            proxy = simple.PVTrivialProducer()
            proxy.GetClientSideObject().SetOutput(data)
            proxy.UpdatePipeline()
            self.created.append(proxy)
            return proxy

        # (with data from the start: the GUI checks the Calculator's properties
        # against its input's arrays)
        self.surface_source = producer(surface_data)
        self.mesh_source = producer(mesh_data)
        self.calc = simple.Calculator(Input=self.surface_source, ResultArrayName=self.ARRAY,
                                      Function="RelativeReconstructionError*100")
        self.envelope = simple.MedialMeshEnvelope(Input=self.mesh_source,
                                                  Resolution=ENVELOPE_RESOLUTION)
        self.label = simple.Text(Text="")
        self.label_right = simple.Text(Text="fitted envelope (MedialMeshEnvelope)\n%s"
                                       % self.spheres_label)
        self.created += [self.calc, self.envelope, self.label, self.label_right]

    def show(self):
        simple = self.simple
        surface = simple.Show(self.calc, self.left)
        simple.ColorBy(surface, ("POINTS", self.ARRAY))
        self.lut.AutomaticRescaleRangeMode = "Never"
        self.lut.RescaleTransferFunction(*self.range)
        surface.SetScalarBarVisibility(self.left, True)
        bar = simple.GetScalarBar(self.lut, self.left)
        bar.Title = "relative error (% of diagonal)"
        bar.ComponentTitle = ""
        bar.Orientation = "Horizontal"
        bar.WindowLocation = "Lower Center"
        bar.ScalarBarLength = 0.7
        bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
        bar.TitleFontSize = 11
        bar.LabelFontSize = 10
        bar.RangeLabelFormat = "%-#.3f"
        bar.AddRangeLabels = 1
        shell = simple.Show(self.envelope, self.right)
        simple.ColorBy(shell, None)
        shell.DiffuseColor = shell.AmbientColor = [0.72, 0.74, 0.78]
        shell.Specular = 0.2
        for text, view in ((self.label, self.left), (self.label_right, self.right)):
            shown = simple.Show(text, view)
            shown.WindowLocation = "Upper Left Corner"
            shown.FontSize = 10
            shown.Color = [0.0, 0.0, 0.0]

    def render_frame(self, surface_data, mesh_data, ref, frame, row, count, out):
        """One heatmap: the fetched surface (with its error arrays) and medial mesh of
        `frame` fitted with reference frame `ref`, as static data (so no time
        request can bring another frame); returns the PNG's path."""
        simple = self.simple
        first = not hasattr(self, "created")
        if first:
            self.build(surface_data, mesh_data)
        for source, data in ((self.surface_source, surface_data), (self.mesh_source, mesh_data)):
            source.GetClientSideObject().SetOutput(data)
            source.SMProxy.MarkModified(source.SMProxy)
        self.label.Text = (
            "%s: reference frame %d, frame %d (0..%d)\nmean %.3f %%, max %.3f %% of the diagonal\n"
            "shared colour scale%s"
            % (self.name, ref, frame, count - 1, pct(row["mean"]), pct(row["max"]), self.scale_note))
        for proxy in (self.calc, self.envelope):
            proxy.UpdatePipeline()
        if first:
            self.show()
        self.left.Update()
        self.right.Update()
        self.place_camera(surface_data.GetBounds())
        path = os.path.join(out, "heatmap_ref%02d_frame%02d.png" % (ref, frame))
        simple.SaveScreenshot(path, self.layout, ImageResolution=list(self.size))
        return path

    def place_camera(self, bounds):
        if self.direction is None:
            self.direction = view_direction(bounds)
        direction, up = self.direction
        centre = [(bounds[2 * d] + bounds[2 * d + 1]) / 2.0 for d in range(3)]
        view = self.left
        view.CameraFocalPoint = centre
        view.CameraPosition = [c + 10.0 * d for c, d in zip(centre, direction)]
        view.CameraViewUp = up
        view.CameraParallelProjection = 0
        view.ResetCamera(False)
        camera = view.GetActiveCamera()
        camera.Dolly(0.9)  # a margin around the surface
        # Room below the surface for the colour bar.
        shift = 0.08 * camera.GetDistance()
        position, focal = list(camera.GetPosition()), list(camera.GetFocalPoint())
        camera.SetPosition(*[p - shift * u for p, u in zip(position, up)])
        camera.SetFocalPoint(*[f - shift * u for f, u in zip(focal, up)])
        for prop in ("CameraPosition", "CameraFocalPoint", "CameraViewUp", "CameraViewAngle"):
            setattr(self.right, prop, getattr(view, prop))
        self.right.CameraParallelScale = view.CameraParallelScale

    def close(self):
        simple = self.simple
        for proxy in reversed(getattr(self, "created", [])):
            for view in (self.left, self.right):
                simple.Hide(proxy, view)
        for proxy in reversed(getattr(self, "created", [])):
            simple.Delete(proxy)
        for view in (self.right, self.left):
            simple.Delete(view)
        try:
            simple.RemoveLayout(self.layout)
        except Exception:  # noqa: BLE001
            pass


# ------------------------------------------------------------------------ study

def clamp_frames(frames, count, what):
    """Frames past the end -> the last frame, with a message; duplicates dropped."""
    out = []
    for k in frames:
        if k >= count:
            say("note: %s %d is beyond this %d-frame sequence (frames 0..%d): using %d, the last frame"
                % (what, k, count, count - 1, count - 1))
            k = count - 1
        if k not in out:
            out.append(k)
        else:
            say("note: %s %d is given twice: fitted once" % (what, k))
    return out


def run_study(options, source=None, source_name=None, medial_source=None):
    """Runs the study (the command line's main and the macro's): returns a dict
    with 'refs', 'results', 'stats', 'best', 'files', 'out'. `source` is an
    existing pipeline proxy (the macro's active source) instead of options.inputs,
    `medial_source` an existing reference medial mesh proxy instead of options.medial."""
    start = time.time()
    options.validate()
    spec = None if source is not None else resolve_input(options.inputs)
    out = os.path.abspath(options.out)
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise StudyError("--out %s: %s" % (options.out, e.strerror))
    # A study's own files from an earlier run there would mix with this one's.
    for old in os.listdir(out):
        if old in OUTPUT_FILES or re.fullmatch(r"heatmap_ref\d+_frame\d+\.png", old):
            os.remove(os.path.join(out, old))
    timings = []

    t = time.time()
    simple, sm = paraview_modules()
    timings.append(("start paraview", time.time() - t))
    proxies = []        # Sequence / Fitter objects to delete at the end
    fitters = {}        # ref -> Fitter kept for the heatmaps
    borrowed = []       # those of them the sweep's Keeper owns (and deletes)
    medial_proxy = None
    pool = None         # worker processes (--jobs > 1)
    try:
        sequence = Sequence(simple, spec, source=source, cache=options.cache, name=source_name)
        proxies.append(sequence)
        timings.append(("open input%s" % (" (frames cached)" if sequence.cached else ""),
                        sequence.open_seconds))
        count = sequence.count
        say("%s: %d frames, %d vertices, %d triangles%s" % (
            sequence.name, count, sequence.points, sequence.cells,
            "" if source is not None else " (%s)" % sequence.describe()))
        if options.references == "all":
            refs = list(range(count))
            sweep_all = True
        else:
            sweep_all = False
            given = options.references
            if given is None:
                given = [0] if options.medial else list(DEFAULT_REFERENCES)
            refs = clamp_frames(given, count, "reference frame")
        if options.medial or medial_source is not None:
            if medial_source is not None:
                medial = medial_source
            else:
                medial = medial_proxy = simple.MedialMeshReader(
                    FileNames=[os.path.abspath(options.medial)])
            with Captured() as captured:
                medial.UpdatePipeline()
            medial_spheres = medial.GetDataInformation().GetNumberOfPoints()
            label = options.medial or "the reference medial mesh"
            if medial_spheres == 0:
                raise StudyError("%s: %s" % (label, vtk_reason(captured.text)))
            if len(refs) != 1:
                raise StudyError("a reference medial mesh is tied to the frame it was built on: "
                                 "give one reference frame with it", 2)
            say("reference medial mesh %s (%d spheres), made on reference frame %d"
                % (label, medial_spheres, refs[0]))
        else:
            medial = None

        # Which reference frames get heatmaps (known now unless chosen by the sweep).
        heat_problem = None
        if options.heatmaps:
            heat_problem = display_problem()
            if heat_problem:
                say("note: %s: heatmaps are skipped (errors.csv and the plots are still written); "
                    "run under xvfb-run -a -s \"-screen 0 1280x1024x24\" pvpython ... for them"
                    % heat_problem)
        render = options.heatmaps and heat_problem is None
        heat_refs = None
        if options.heatmap_references is not None:
            heat_refs = [k for k in clamp_frames(options.heatmap_references, count,
                                                 "heatmap reference frame")]
            missing = [k for k in heat_refs if k not in refs]
            if missing:
                raise StudyError("--heatmap-references %s: not among the reference frames %s"
                                 % (" ".join(map(str, missing)), refs), 2)
        elif len(refs) <= 4:
            heat_refs = list(refs)

        # Jobs.
        cpus = os.cpu_count() or 1
        if str(options.jobs) == "auto":
            jobs = min(cpus, len(refs)) if (len(refs) >= AUTO_PARALLEL_MIN and source is None) else 1
        else:
            jobs = min(int(options.jobs), len(refs))
        if jobs > 1 and source is not None:
            say("note: --jobs %d needs files to reopen; the active source is fitted in this process"
                % jobs)
            jobs = 1

        results = {}
        fitted_by = {}  # ref -> the worker process that fitted it

        def progress(result):
            rows = result["rows"]
            s = sequence_stats(rows)
            say("  reference frame %3d: sequence mean %.4f %%, max %.4f %%, worst frame %d; "
                "%d spheres; %.2f s" % (result["ref"], pct(s["mean"]), pct(s["max"]), s["worst"],
                                        result["spheres"], result["seconds"]))

        failures = {}

        def failed(ref, message):
            prefix = "the fit with reference frame %d failed: " % ref
            say("  reference frame %3d: FAILED: %s" % (ref, message[len(prefix):]
                                                      if message.startswith(prefix) else message))

        say("fitting %d reference frame%s (%s)%s..." % (
            len(refs), "s" if len(refs) != 1 else "", " ".join(map(str, refs)) if len(refs) <= 12
            else "%d..%d" % (refs[0], refs[-1]),
            ", %d processes" % jobs if jobs > 1 else ""))
        t = time.time()
        if jobs > 1:
            pool = WorkerPool(spec, options, jobs, plugin_file(sm), count)

            def answer(message):
                if message["type"] == "result":
                    results[message["ref"]] = message
                    fitted_by[message["ref"]] = message["worker"]
                    progress(message)
                else:
                    failures[message["ref"]] = message["message"]
                    failed(message["ref"], message["message"])

            pool.run([{"op": "fit", "ref": ref} for ref in refs], answer)
            results = {ref: results[ref] for ref in refs if ref in results}
            timings.append(("fit %d reference frames in %d processes (each opened the input "
                            "once, %.2f s)" % (len(refs), jobs, max(pool.open_seconds or [0.0])),
                            time.time() - t))
        else:
            # Known heatmap references get their own filter; the others share one,
            # except the best and worst so far (the default heatmaps of a sweep).
            keeper = Keeper(lambda: Fitter(simple, sm, sequence, options, medial))
            proxies.append(keeper)
            for ref in refs:
                try:
                    if render and heat_refs is not None and ref in heat_refs:
                        fitters[ref] = Fitter(simple, sm, sequence, options, medial)
                        results[ref] = fitters[ref].fit(ref)
                    else:
                        results[ref] = keeper.fit(ref)[0]
                except StudyError as e:  # this reference frame only: the next one refits
                    failures[ref] = str(e)
                    failed(ref, str(e))
                    if ref in fitters:
                        fitters.pop(ref).delete()
                    continue
                progress(results[ref])
            timings.append(("fit %d reference frame%s" % (len(refs), "s" if len(refs) > 1 else ""),
                            time.time() - t))
        if failures:
            say("warning: %d of %d reference frames could not be fitted (%s): left out of the "
                "outputs" % (len(failures), len(refs), " ".join(map(str, sorted(failures)))))
            refs = [r for r in refs if r in results]
            if not refs:
                raise StudyError("no reference frame could be fitted: %s"
                                 % failures[min(failures)])
            if heat_refs is not None:
                heat_refs = [r for r in heat_refs if r in results] or None
        fit_seconds = [results[r]["seconds"] for r in refs]
        if pool is not None and not render:
            pool.close()
            pool = None

        stats = {ref: sequence_stats(results[ref]["rows"]) for ref in refs}
        best = min(refs, key=lambda r: (stats[r]["mean"], r))
        worst_ref = max(refs, key=lambda r: (stats[r]["mean"], -r))
        sphere_counts = sorted({results[r]["spheres"] for r in refs})
        spheres_label = ("%d spheres" % sphere_counts[0] if len(sphere_counts) == 1 else
                         "%d-%d spheres" % (sphere_counts[0], sphere_counts[-1]))
        if options.medial:
            spheres_label += " (%s)" % os.path.basename(options.medial)

        # errors.csv
        files = []
        path = os.path.join(out, "errors.csv")
        with open(path, "w", newline="") as f:
            writer = csv.writer(f, lineterminator="\n")
            writer.writerow(["reference_frame", "frame", "mean", "rms", "max"])
            for ref in refs:
                for row in results[ref]["rows"]:
                    writer.writerow([ref, row["frame"], repr(row["mean"]), repr(row["rms"]),
                                     repr(row["max"])])
        files.append(path)
        if sweep_all:
            path = os.path.join(out, "best_reference.csv")
            with open(path, "w", newline="") as f:
                writer = csv.writer(f, lineterminator="\n")
                writer.writerow(["reference_frame", "sequence_mean", "sequence_max"])
                for ref in refs:
                    writer.writerow([ref, repr(stats[ref]["mean"]), repr(stats[ref]["max"])])
            files.append(path)

        # Plots.
        t = time.time()
        mpl = import_matplotlib()
        if mpl is not None:
            path = os.path.join(out, "reference_frames.png")
            plot_reference_frames(mpl, path, sequence.name, results, refs, spheres_label)
            files.append(path)
            if sweep_all:
                path = os.path.join(out, "best_reference.png")
                plot_best_reference(mpl, path, sequence.name, stats, refs, best, spheres_label)
                files.append(path)
            timings.append(("plots", time.time() - t))

        # Heatmaps.
        heatmaps = []
        if render:
            if heat_refs is None:
                heat_refs = [best] + ([worst_ref] if worst_ref != best else [])
            if options.heatmap_frames is not None:
                heat_frames = clamp_frames(options.heatmap_frames, count, "heatmap frame")
            else:
                worst_frame = max(range(count), key=lambda k: (
                    max(results[r]["rows"][k]["mean"] for r in heat_refs), -k))
                heat_frames = sorted(set(heat_refs) | {worst_frame})
            t = time.time()
            if pool is None:
                for ref in heat_refs:  # kept by the sweep (best and worst so far)
                    if ref not in fitters and keeper.fitter_of(ref) is not None:
                        fitters[ref] = keeper.fitter_of(ref)
                        borrowed.append(fitters[ref])
            refit = [r for r in heat_refs if r not in fitters]
            shown, values, repeats = {}, [], 0
            if refit and pool is not None:
                # The workers refit (in parallel) and write the frames shown.
                folder = tempfile.mkdtemp(prefix="dmat_study_heatmaps_")
                try:
                    dumped = {}

                    def answer(message):
                        if message["type"] != "dumped":
                            raise StudyError("the refit of reference frame %d for the heatmaps "
                                             "failed: %s" % (message["ref"], message["message"]))
                        dumped[message["ref"]] = message

                    pool.run([{"op": "dump", "ref": ref, "frames": heat_frames, "folder": folder,
                               "worker": fitted_by[ref]} for ref in refit], answer)
                    refitted = [ref for ref in refit if dumped[ref]["refitted"]]
                    for ref in refit:
                        if dumped[ref]["rows"] != results[ref]["rows"]:
                            say("warning: the refit of reference frame %d for the heatmaps "
                                "differs from the sweep's numbers" % ref)
                        for frame in heat_frames:
                            surface_file, mesh_file, tries = dumped[ref]["files"][str(frame)]
                            shown[(ref, frame)] = (read_vtp(surface_file), read_vtp(mesh_file))
                            repeats += tries - 1
                finally:
                    shutil.rmtree(folder, ignore_errors=True)
                timings.append(("heatmap frames of reference frame%s %s from the worker "
                                "processes (%d refitted)"
                                % ("s" if len(refit) > 1 else "", " ".join(map(str, refit)),
                                   len(refitted)), time.time() - t))
            else:
                for ref in refit:
                    fitter = Fitter(simple, sm, sequence, options, medial)
                    fitters[ref] = fitter
                    again = fitter.fit(ref)
                    if again["rows"] != results[ref]["rows"]:
                        say("warning: the refit of reference frame %d for the heatmaps differs "
                            "from the sweep's numbers" % ref)
                if refit:
                    timings.append(("refit %d reference frame%s for the heatmaps"
                                    % (len(refit), "s" if len(refit) > 1 else ""), time.time() - t))
            if pool is not None:
                pool.close()
                pool = None
            t = time.time()
            # The surfaces and medial meshes shown, fetched once (checked against the table).
            for ref in heat_refs:
                for frame in heat_frames:
                    if (ref, frame) not in shown:
                        row = results[ref]["rows"][frame]
                        surface, mesh, tries = fetch_frame(sm, fitters[ref].proxy,
                                                           sequence.steps[frame], row)
                        repeats += tries - 1
                        shown[(ref, frame)] = (surface, mesh)
                    array = shown[(ref, frame)][0].GetPointData().GetArray(
                        "RelativeReconstructionError")
                    values += [array.GetValue(i) for i in range(array.GetNumberOfTuples())]
            timings.append(("fetch %d surfaces and medial meshes for the heatmaps" % len(shown),
                            time.time() - t))
            t = time.time()
            if repeats:
                say("note: %d time request%s to the fit had to be repeated (it served another "
                    "time's outputs first)" % (repeats, "s" if repeats > 1 else ""))
            # One colour scale for every heatmap: 0 .. the 99th percentile of the
            # vertex errors of all of them (larger errors in the top colour).
            values.sort()
            if options.color_max:
                color_range = (0.0, options.color_max)
                scale_note = "--color-max"
            else:
                top = values[max(0, int(math.ceil(0.99 * len(values))) - 1)] if values else 0.0
                color_range = (0.0, top if top > 0 else (values[-1] if values and values[-1] > 0
                                                         else 1e-12))
                scale_note = "99th percentile of the vertex errors shown"
            scale_note += "; largest %.4f %%" % (pct(values[-1]) if values else 0.0)
            say("heatmaps: reference frames %s x frames %s, one colour scale %.4f .. %.4f %% of "
                "the diagonal (%s)" % (heat_refs, heat_frames, pct(color_range[0]),
                                       pct(color_range[1]), scale_note))
            try:
                renderer = HeatmapRenderer(
                    simple, sequence.name, color_range, HEATMAP_SIZE, spheres_label,
                    "; above %.3f %%: dark red" % pct(color_range[1]))
                # One viewing direction for all: along the thinnest axis of all surfaces shown.
                union = [math.inf, -math.inf] * 3
                for surface, _ in shown.values():
                    b = surface.GetBounds()
                    for d in range(3):
                        union[2 * d] = min(union[2 * d], b[2 * d])
                        union[2 * d + 1] = max(union[2 * d + 1], b[2 * d + 1])
                renderer.direction = view_direction(union)
                try:
                    for ref in heat_refs:
                        for frame in heat_frames:
                            surface, mesh = shown[(ref, frame)]
                            path = renderer.render_frame(surface, mesh, ref, frame,
                                                         results[ref]["rows"][frame], count, out)
                            heatmaps.append((path, ref, frame))
                finally:
                    renderer.close()
            except StudyError:
                raise
            except Exception as e:  # noqa: BLE001
                say("note: rendering the heatmaps failed (%s: %s): skipped" % (type(e).__name__, e))
            if heatmaps:
                path = os.path.join(out, "heatmaps.csv")
                with open(path, "w", newline="") as f:
                    writer = csv.writer(f, lineterminator="\n")
                    writer.writerow(["file", "reference_frame", "frame", "mean", "max",
                                     "color_min", "color_max"])
                    for png, ref, frame in heatmaps:
                        row = results[ref]["rows"][frame]
                        writer.writerow([os.path.basename(png), ref, frame, repr(row["mean"]),
                                         repr(row["max"]), repr(color_range[0]),
                                         repr(color_range[1])])
                files.append(path)
                files += [h[0] for h in heatmaps]
            timings.append(("render %d heatmaps" % len(heatmaps), time.time() - t))

        # Summary.
        timings.append(("total", time.time() - start))
        lines = summary_lines(sequence.name, count, sequence.points, refs, results, stats, best,
                              sweep_all, spheres_label, fit_seconds, timings, out, files, options,
                              failures)
        path = os.path.join(out, "summary.txt")
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        say("\n".join(lines))
        return {"refs": refs, "results": results, "stats": stats, "best": best, "files": files,
                "out": out, "heatmaps": heatmaps, "timings": timings, "failures": failures}
    finally:
        if pool is not None:
            pool.close()
        for fitter in fitters.values():
            if all(fitter is not b for b in borrowed):
                fitter.delete()
        for item in reversed(proxies):
            item.delete()
        if medial_proxy is not None:
            simple.Delete(medial_proxy)


def summary_lines(name, count, points, refs, results, stats, best, sweep_all, spheres_label,
                  fit_seconds, timings, out, files, options, failures):
    lines = ["", "== %s: %d frames, %d vertices, %s; errors in %% of the reference frame's "
             "bounding-box diagonal" % (name, count, points, spheres_label)]
    lines.append("%9s %10s %10s %6s %10s %15s %15s %7s" % (
        "reference", "seq. mean", "seq. max", "worst", "worst mean", "own mean > n", "own max > n",
        "fit s"))
    for ref in refs:
        s = stats[ref]
        rows = results[ref]["rows"]
        own_mean, own_max = rows[ref]["mean"], rows[ref]["max"]
        below_mean = sum(1 for r in rows if r["frame"] != ref and r["mean"] < own_mean)
        below_max = sum(1 for r in rows if r["frame"] != ref and r["max"] < own_max)
        lines.append("%9d %10.4f %10.4f %6d %10.4f %9.4f >%3d %9.4f >%3d %7.2f" % (
            ref, pct(s["mean"]), pct(s["max"]), s["worst"], pct(s["worst_mean"]), pct(own_mean),
            below_mean, pct(own_max), below_max, results[ref]["seconds"]))
    lines.append("(worst: the frame with the largest mean error; own mean/max > n: the reference "
                 "frame's own error, higher than that of n of the other %d frames)" % (count - 1))
    for ref in sorted(failures):
        lines.append("%9d  FAILED: %s" % (ref, failures[ref]))
    if 2 <= len(refs) <= 4:
        for i, a in enumerate(refs):
            for b in refs[i + 1:]:
                ra, rb = results[a]["rows"], results[b]["rows"]
                a_lower = sum(1 for x, y in zip(ra, rb) if x["mean"] < y["mean"])
                b_lower = sum(1 for x, y in zip(ra, rb) if y["mean"] < x["mean"])
                verdict = ("neither is lower on every frame" if a_lower and b_lower else
                           "reference %d is lower (or equal) on every frame" % (a if a_lower else b))
                lines.append("reference %d vs %d: lower mean error on %d vs %d of %d frames: %s"
                             % (a, b, a_lower, b_lower, count, verdict))
    if len(refs) > 1:
        lines.append("best reference frame (lowest sequence mean): %d (%.4f %%)%s" % (
            best, pct(stats[best]["mean"]), "; worst: %d (%.4f %%)" % (
                max(refs, key=lambda r: stats[r]["mean"]),
                pct(max(stats[r]["mean"] for r in refs))) if sweep_all else ""))
    lines.append("")
    lines.append("timings (s):")
    for label, seconds in timings:
        lines.append("  %-70s %8.2f" % (label, seconds))
    if fit_seconds:
        ordered = sorted(fit_seconds)
        lines.append("  %-70s %8.2f" % ("per reference frame (median; min %.2f, max %.2f)" % (
            ordered[0], ordered[-1]), ordered[len(ordered) // 2]))
    lines.append("")
    lines.append("outputs in %s:" % out)
    for path in files:
        lines.append("  " + os.path.relpath(path, out))
    if options.heatmaps and not any(os.path.basename(p).startswith("heatmap_") for p in files):
        lines.append("  (no heatmaps)")
    return lines


# ---------------------------------------------------------------------- macro

def macro_folder():
    base = os.environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return os.path.join(base, "ParaView", "Macros")


def install_macro():
    """Copies the macro into ParaView's macro folder, with this script's folder
    written into it (so the copy finds dmat_study.py); returns its path."""
    source = os.path.join(HERE, MACRO_FILE)
    if not os.path.isfile(source):
        raise StudyError("%s is not next to %s" % (MACRO_FILE, os.path.abspath(__file__)))
    with open(source) as f:
        text = f.read()
    marker = "STUDY_DIR = None"
    if marker not in text:
        raise StudyError("%s has no '%s' line to fill in" % (source, marker))
    text = text.replace(marker, "STUDY_DIR = %r" % HERE, 1)
    folder = macro_folder()
    os.makedirs(folder, exist_ok=True)
    target = os.path.join(folder, MACRO_FILE)
    with open(target, "w") as f:
        f.write(text)
    say("installed the ParaView macro %s\n(it appears in the GUI's Macros menu at the next start "
        "of paraview, or after Macros > Import new macro... on it)" % target)
    return target


def run_macro(out=None, show=True):
    """The macro's body: the study, with the defaults, on the active source of
    the ParaView GUI (or pvpython). A DeformableMedialMesh as the active source
    lends its input and its parameters. Prints the output folder; in the GUI
    opens reference_frames.png in a new layout."""
    from paraview import simple

    source = active = simple.GetActiveSource()
    if source is None:
        say("Deformable Medial Axis study: select the animated surface (e.g. the OBJ series "
            "reader) in the Pipeline Browser first")
        return None
    options = Options(jobs=1)
    name = None
    try:
        key = simple.GetSources()
        name = next((n for (n, _), p in key.items() if p == source), None)
    except Exception:  # noqa: BLE001
        pass
    medial_source = None
    if source.GetXMLName() == "DeformableMedialMesh":
        fit = source
        source = fit.Input
        if source is None:
            say("Deformable Medial Axis study: the selected Deformable Medial Mesh has no input")
            return None
        options.spheres = fit.NumberOfSpheres
        options.arap_weight = fit.ARAPWeight
        options.max_iterations = fit.MaxIterations
        options.tolerance = fit.ConvergenceTolerance
        options.optimize_radii = bool(fit.OptimizeRadii)
        rule = fit.CorrespondenceRule
        options.rule = "squared" if rule in (0, "0") or str(rule).lower().startswith("squared") \
            else "signed"
        if fit.ReferenceMedialMesh is not None:
            # A reference medial mesh is tied to its frame: that frame only.
            medial_source = fit.ReferenceMedialMesh
            options.references = [int(fit.ReferenceFrame)]
        name = next((n for (n, _), p in simple.GetSources().items() if p == source), name)
    name = source_label(source) or name
    name = re.sub(r"[^A-Za-z0-9_.-]+", "_", os.path.splitext(name or "source")[0]) or "source"
    if out is None:
        out = os.environ.get("DMAT_STUDY_OUT") or os.path.join(
            os.path.expanduser("~"), "dmat-study", "%s-%s" % (name, time.strftime("%Y%m%d-%H%M%S")))
    options.out = out
    say("Deformable Medial Axis study of %s: writing to %s" % (name, out))
    try:
        result = run_study(options, source=source, source_name=name, medial_source=medial_source)
    except StudyError as e:
        say("%s: error: %s" % (PROG, e))
        return None
    finally:
        try:
            simple.SetActiveSource(active)
        except Exception:  # noqa: BLE001
            pass
    plot = os.path.join(result["out"], "reference_frames.png")
    if show and os.path.isfile(plot) and in_gui():
        try:
            show_image(simple, plot)
        except Exception as e:  # noqa: BLE001
            say("(could not show %s: %s)" % (plot, e))
    say("Deformable Medial Axis study: results in %s" % result["out"])
    return result


def source_label(source):
    """A reader's data name: the folder of its OBJ frames, or the .pvd's stem."""
    for prop in ("FileNames", "FileName"):
        try:
            value = source.GetPropertyValue(prop)
        except Exception:  # noqa: BLE001
            continue
        files = [value] if isinstance(value, str) else list(value or [])
        if not files or not files[0]:
            continue
        if len(files) > 1:
            return os.path.basename(os.path.dirname(os.path.abspath(files[0])))
        return os.path.splitext(os.path.basename(files[0]))[0]
    return None


def in_gui():
    """True inside the paraview GUI (its Python shell or a macro)."""
    program = ""
    try:
        program = os.path.realpath("/proc/self/exe")
    except OSError:
        pass
    if not program or not os.path.exists(program):
        program = sys.argv[0] if sys.argv and sys.argv[0] else sys.executable
    name = os.path.basename(program).lower()
    return name.startswith("paraview") and not name.startswith(("pvpython", "pvbatch"))


def show_image(simple, path):
    """Opens a PNG in a new layout with a 2D render view (the GUI's result view)."""
    image = simple.PNGSeriesReader(FileNames=[path])
    simple.RenameSource(os.path.basename(path), image)
    layout = simple.CreateLayout("DMAT study: " + os.path.basename(os.path.dirname(path)))
    view = simple.CreateView("RenderView")
    simple.AssignViewToLayout(view=view, layout=layout, hint=0)
    view.InteractionMode = "2D"
    view.OrientationAxesVisibility = 0
    shown = simple.Show(image, view)
    try:
        shown.MapScalars = 0  # the PNG's own colours
    except AttributeError:
        pass
    image.UpdatePipeline()
    bounds = image.GetDataInformation().GetBounds()
    view.ResetCamera(False)
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.52 * (bounds[3] - bounds[2])
    simple.Render(view)


# ----------------------------------------------------------------------- main

def main(argv=None):
    """The command line; returns the exit status (0, 1 for bad input, 2 for bad arguments)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return int(e.code or 0)
    if args.worker:
        return worker_main()
    try:
        if args.install_macro:
            install_macro()
            return 0
        options = Options.from_args(args)
        run_study(options)
    except StudyError as e:
        print("%s: error: %s" % (PROG, e), file=sys.stderr, flush=True)
        return e.status
    except KeyboardInterrupt:
        print("%s: interrupted" % PROG, file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
