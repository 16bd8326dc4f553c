"""The ParaView side of the study: the plugin, the filter's parameter
ranges, the one owner of every proxy the study makes, the animated surface
opened once, and the DeformableMedialMesh filters that fit it."""

import math
import os
import time

from .messages import Captured, StudyError, say, vtk_reason, with_file_names
from .options import FIT_PARAMETERS

PLUGIN_NAME = "DeformableMedialAxis"
FILTER = "DeformableMedialMesh"
CACHE_LIMIT_KB = 1024 * 1024  # frames are kept in memory (TemporalCache) up to 1 GB in all
HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the python/ folder


def paraview_modules():
    """paraview.simple and servermanager, with the plugin's proxies: through
    PV_PLUGIN_PATH, else loaded from next to the study (build or install tree)."""
    from paraview import simple
    from paraview import servermanager as sm

    if not hasattr(simple, FILTER):
        candidates = [os.path.join(HERE, "..", PLUGIN_NAME + ext) for ext in (".so", ".dll", ".dylib")]
        candidates.append(os.environ.get("DMAT_PLUGIN_FILE", ""))
        for path in candidates:
            if path and os.path.isfile(path):
                with Captured():
                    simple.LoadPlugin(os.path.abspath(path), ns=vars(simple))
                if hasattr(simple, FILTER):
                    break
    if not hasattr(simple, FILTER):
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


def fit_parameter_limits(sm):
    """{property: (default, minimum, maximum)} of the study's fit parameters,
    read from the filter's proxy definition (its XML); None where a bound is
    not given."""
    manager = sm.vtkSMProxyManager.GetProxyManager().GetActiveSessionProxyManager()
    prototype = manager.GetPrototypeProxy("filters", FILTER)
    limits = {}
    for _, _, name in FIT_PARAMETERS:
        prop = prototype.GetProperty(name)
        domain = prop.GetDomain("range")
        low = domain.GetMinimum(0) if domain and domain.GetMinimumExists(0) else None
        high = domain.GetMaximum(0) if domain and domain.GetMaximumExists(0) else None
        limits[name] = (prop.GetElement(0), low, high)
    return limits


def timesteps(proxy):
    """The time steps of `proxy`'s output: a reader's own; a filter without
    them of its own (Redistribute DataSet, Generate Global Ids, a Transform)
    passes on its first input's."""
    seen = set()
    while "TimestepValues" not in proxy.ListProperties():
        inputs = proxy.Input if "Input" in proxy.ListProperties() else None
        inputs = inputs if isinstance(inputs, list) else [inputs]
        if inputs[0] is None or id(inputs[0]) in seen:
            return []
        seen.add(id(inputs[0]))
        proxy = inputs[0]
    values = proxy.TimestepValues
    if values is None:
        return []
    if isinstance(values, (int, float)):
        return [float(values)]
    return [float(v) for v in values]


class ProxyOwner:
    """The one owner of the proxies (and views and layouts) a study makes:
    each is handed over when made and deleted, newest first, when the owner
    closes (the end of the study, also after an error), or earlier by
    release()."""

    def __init__(self, simple):
        self.simple = simple
        self.items = []  # (object, how to delete it)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def own(self, proxy, shown_in=()):
        """Takes `proxy` (a source or filter; Hide()n in the views `shown_in` first)."""
        views = list(shown_in)

        def delete():
            for view in views:
                try:
                    self.simple.Hide(proxy, view)
                except Exception:  # noqa: BLE001
                    pass
            self.simple.Delete(proxy)

        self.items.append((proxy, delete))
        return proxy

    def own_view(self, view):
        self.items.append((view, lambda: self.simple.Delete(view)))
        return view

    def own_layout(self, layout):
        self.items.append((layout, lambda: self.simple.RemoveLayout(layout)))
        return layout

    def release(self, *objects):
        """Deletes these now (newest first)."""
        for item in [i for i in reversed(self.items) if any(i[0] is o for o in objects)]:
            self.items.remove(item)
            item[1]()

    def close(self):
        while self.items:
            _, delete = self.items.pop()
            try:
                delete()
            except Exception:  # noqa: BLE001  (the rest must still go)
                pass


class Sequence:
    """The animated surface, opened once: reader (-> surface extraction for a
    non-polydata .pvd) -> TemporalCache (every frame read once, kept between fits)."""

    def __init__(self, owner, spec=None, source=None, cache=True, name=None):
        simple = owner.simple
        start = time.time()
        self.files = spec["files"] if spec and spec["kind"] == "obj" else None
        if source is not None:
            self.spec = {"kind": "proxy"}
            self.name = name or "source"
            top = source
        else:
            self.spec = spec
            self.name = spec["name"]
            with Captured() as captured:
                if spec["kind"] == "obj":
                    top = owner.own(simple.TriangleOBJSeriesReader(FileNames=spec["files"]))
                else:
                    top = owner.own(simple.PVDReader(FileName=spec["files"][0]))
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
            merged = owner.own(simple.MergeBlocks(Input=top))
            top = owner.own(simple.ExtractSurface(Input=merged))
            top.UpdatePipeline(first)
            info = top.GetDataInformation()
        self.points = info.GetNumberOfPoints()
        self.cells = info.GetNumberOfCells()
        self.count = max(1, len(self.steps))
        if not self.steps:
            self.steps = [0.0]
        self.cached = False
        if cache and self.count > 1 and info.GetMemorySize() * self.count <= CACHE_LIMIT_KB:
            top = owner.own(simple.TemporalCache(Input=top, CacheSize=self.count))
            self.cached = True
        self.top = top
        self.open_seconds = time.time() - start

    def describe(self):
        if self.spec.get("kind") == "proxy":
            return "the active source"
        files = self.spec["files"]
        return files[0] if len(files) == 1 else os.path.dirname(files[0])

    def explain(self, message):
        """A message about frames, with the file of every frame it names."""
        return with_file_names(message, self.files)


ROW_COLUMNS = (("frame", "Frame", int), ("time", "Time", float), ("mean", "MeanError", float),
               ("rms", "RMSError", float), ("max", "MaxError", float),
               ("iterations", "Iterations", int))


class Fitter:
    """One DeformableMedialMesh on the sequence; fit(ref) refits with another
    reference frame (a new medial mesh on that frame) and returns its rows."""

    def __init__(self, owner, sm, sequence, options, medial_proxy=None):
        self.sm, self.sequence = sm, sequence
        props = options.filter_properties()
        if medial_proxy is not None:
            props["ReferenceMedialMesh"] = medial_proxy
        self.proxy = owner.own(owner.simple.DeformableMedialMesh(Input=sequence.top, **props))

    def fit(self, ref):
        start = time.time()
        self.proxy.ReferenceFrame = ref
        with Captured() as captured:
            self.proxy.UpdatePipeline(self.sequence.steps[ref])
            table = self.sm.Fetch(self.proxy, idx=2)
            mesh = self.sm.Fetch(self.proxy, idx=0)
        rows = table.GetNumberOfRows() if table is not None else 0
        if rows != self.sequence.count:
            raise StudyError(self.sequence.explain("the fit with reference frame %d failed: %s"
                                                   % (ref, vtk_reason(captured.text))))
        columns = {key: (table.GetColumnByName(name), kind) for key, name, kind in ROW_COLUMNS}
        result = [{key: kind(column.GetValue(k)) for key, (column, kind) in columns.items()}
                  for k in range(rows)]
        return {"ref": ref, "rows": result, "spheres": mesh.GetNumberOfPoints(),
                "seconds": time.time() - start}


def sequence_stats(rows):
    means = [r["mean"] for r in rows]
    worst = max(range(len(rows)), key=lambda k: (means[k], -k))
    return {"mean": sum(means) / len(means), "max": max(r["max"] for r in rows),
            "worst": rows[worst]["frame"], "worst_mean": means[worst]}


class Keeper:
    """Fits reference frames one after the other on a reused filter, but keeps
    the filters holding the best and the worst fit so far (lowest / highest
    sequence mean; the lower frame on ties, as the study picks them), so the
    heatmaps of the best and the worst reference frame need no refit. At most
    three filters are alive; the owner deletes the ones let go."""

    def __init__(self, owner, make_fitter):
        self.owner = owner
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
                self.owner.release(old.proxy)
        return result, fitter

    def kept_fit(self, ref):
        """(result, fitter) of a kept fit of `ref`, or (None, None)."""
        for _, result, fitter in self.kept.values():
            if result["ref"] == ref:
                return result, fitter
        return None, None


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
