"""The study itself: run_study and its steps (open the input, choose the
reference frames, fit each, write the tables, the plots, the heatmaps and the
summary)."""

import contextlib
import os
import shutil
import tempfile
import time

from .heatmaps import display_problem, render_heatmaps
from .inputs import resolve_input
from .messages import Captured, StudyError, say, vtk_reason
from .options import AUTO_PARALLEL_MIN, DEFAULT_REFERENCES
from .outputs import OutputFolder
from .pipeline import (ROW_COLUMNS, Fitter, Keeper, ProxyOwner, Sequence, fetch_frame,
                       fit_parameter_limits, paraview_modules, plugin_file, sequence_stats)
from .plots import import_matplotlib, pct, plot_best_reference, plot_reference_frames
from .workers import WorkerPool, read_vtp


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
    with 'refs', 'results', 'stats', 'best', 'files', 'out', 'heatmaps',
    'timings', 'failures'. `source` is an existing pipeline proxy (the macro's
    active source) instead of options.inputs, `medial_source` an existing
    reference medial mesh proxy instead of options.medial. Everything is
    checked before any work; the outputs appear in options.out only when the
    whole study has succeeded."""
    start = time.time()
    simple, sm = paraview_modules()
    started = time.time() - start
    options.validate(fit_parameter_limits(sm))
    spec = None if source is not None else resolve_input(options.inputs)
    with OutputFolder(options.out) as out, ProxyOwner(simple) as owner, \
            contextlib.ExitStack() as processes:
        study = Study(options, sm, owner, out, processes, start)
        study.timings.append(("start paraview", started))
        return study.run(spec, source, source_name, medial_source)


class Study:
    """One run: the state its steps share. The proxies belong to `owner`, the
    worker processes to `processes`, the files to `out`."""

    def __init__(self, options, sm, owner, out, processes, start):
        self.options, self.sm, self.owner, self.out = options, sm, owner, out
        self.processes = processes
        self.start = start
        self.timings = []
        self.files = []
        self.results = {}    # ref -> {"ref", "rows", "spheres", "seconds"}
        self.failures = {}   # ref -> message
        self.fitters = {}    # ref -> a Fitter kept for its heatmaps
        self.keeper = None
        self.pool = None
        self.fitted_by = {}  # ref -> the worker process that fitted it
        self.rank_baseline = None  # the per-frame baseline the MPI ranks made

    def run(self, spec, source, source_name, medial_source):
        self.open_sequence(spec, source, source_name)
        self.choose_references()
        self.open_medial(medial_source)
        self.plan_heatmaps()
        self.fit_references(spec, source)
        self.summarise_fits()
        self.compute_baseline()
        self.write_tables()
        self.write_plots()
        heatmaps = self.write_heatmaps() if self.render else []
        self.write_summary()
        return {"refs": self.refs, "results": self.results, "stats": self.stats,
                "best": self.best, "files": self.files, "out": self.out.path,
                "heatmaps": heatmaps, "timings": self.timings, "failures": self.failures}

    # ------------------------------------------------------------ the input

    def open_sequence(self, spec, source, source_name):
        self.spec = spec
        self.sequence = Sequence(self.owner, spec, source=source, cache=self.options.cache,
                                 name=source_name)
        sequence = self.sequence
        self.timings.append(("open input%s" % (" (frames cached)" if sequence.cached else ""),
                             sequence.open_seconds))
        say("%s: %d frames, %d vertices, %d triangles%s" % (
            sequence.name, sequence.count, sequence.points, sequence.cells,
            "" if source is not None else " (%s)" % sequence.describe()))

    def choose_references(self):
        count = self.sequence.count
        self.sweep_all = self.options.references == "all"
        if self.sweep_all:
            self.refs = list(range(count))
            return
        given = self.options.references
        if given is None:
            given = [0] if self.options.medial else list(DEFAULT_REFERENCES)
        self.refs = clamp_frames(given, count, "reference frame")

    def open_medial(self, medial_source):
        """The --medial .ma (or the macro's reference medial mesh), tied to the
        one reference frame given."""
        self.medial = None
        if not self.options.medial and medial_source is None:
            return
        medial = medial_source
        if medial is None:
            medial = self.owner.own(self.owner.simple.MedialMeshReader(
                FileNames=[os.path.abspath(self.options.medial)]))
        with Captured() as captured:
            medial.UpdatePipeline()
        spheres = medial.GetDataInformation().GetNumberOfPoints()
        label = self.options.medial or "the reference medial mesh"
        if spheres == 0:
            raise StudyError("%s: %s" % (label, vtk_reason(captured.text)))
        if len(self.refs) != 1:
            raise StudyError("a reference medial mesh is tied to the frame it was built on: "
                             "give one reference frame with it", 2)
        say("reference medial mesh %s (%d spheres), made on reference frame %d"
            % (label, spheres, self.refs[0]))
        self.medial = medial

    def plan_heatmaps(self):
        """Whether heatmaps are rendered (a display), and of which reference
        frames when that is known before the fits."""
        problem = display_problem() if self.options.heatmaps else None
        if problem:
            say("note: %s: heatmaps are skipped (errors.csv and the plots are still written); "
                "run under xvfb-run -a -s \"-screen 0 1280x1024x24\" pvpython ... for them"
                % problem)
        self.render = self.options.heatmaps and problem is None
        self.heat_refs = None
        if self.options.heatmap_references is not None:
            self.heat_refs = clamp_frames(self.options.heatmap_references, self.sequence.count,
                                          "heatmap reference frame")
            missing = [k for k in self.heat_refs if k not in self.refs]
            if missing:
                raise StudyError("--heatmap-references %s: not among the reference frames %s"
                                 % (" ".join(map(str, missing)), self.refs), 2)
        elif len(self.refs) <= 4:
            self.heat_refs = list(self.refs)

    # ------------------------------------------------------------ the fits

    def jobs(self, from_proxy):
        refs = self.refs
        if str(self.options.jobs) == "auto":
            auto = len(refs) >= AUTO_PARALLEL_MIN and not from_proxy
            return min(os.cpu_count() or 1, len(refs)) if auto else 1
        jobs = min(int(self.options.jobs), len(refs))
        if jobs > 1 and from_proxy:
            say("note: --jobs %d needs files to reopen; the active source is fitted in this "
                "process" % jobs)
            return 1
        return jobs

    def report_fit(self, result):
        s = sequence_stats(result["rows"])
        say("  reference frame %3d: sequence mean %.4f %%, max %.4f %%, worst frame %d; "
            "%d spheres; %.2f s" % (result["ref"], pct(s["mean"]), pct(s["max"]), s["worst"],
                                    result["spheres"], result["seconds"]))

    def report_failure(self, ref, message):
        self.failures[ref] = message
        prefix = "the fit with reference frame %d failed: " % ref
        say("  reference frame %3d: FAILED: %s" % (ref, message[len(prefix):]
                                                  if message.startswith(prefix) else message))

    def new_fitter(self):
        return Fitter(self.owner, self.sm, self.sequence, self.options, self.medial)

    def mpi_ranks(self):
        """The MPI ranks the pipeline runs on (mpiexec -n K pvbatch, a K-rank
        pvserver); 1 in a single process."""
        try:
            return max(1, int(self.sm.ActiveConnection.GetNumberOfDataPartitions()))
        except Exception:  # noqa: BLE001
            return 1

    def fit_references(self, spec, source):
        refs = self.refs
        ranks = self.mpi_ranks() if self.medial is None else 1
        jobs = 1 if ranks > 1 else self.jobs(source is not None)
        say("fitting %d reference frame%s (%s)%s..." % (
            len(refs), "s" if len(refs) != 1 else "", " ".join(map(str, refs)) if len(refs) <= 12
            else "%d..%d" % (refs[0], refs[-1]), ", %d processes" % jobs if jobs > 1 else
            ", on %d MPI ranks" % ranks if ranks > 1 else ""))
        t = time.time()
        if ranks > 1:
            self.fit_on_ranks()
            self.timings.append(("fit %d reference frames%s on %d MPI ranks (Reference Frame "
                                 "Sweep)" % (len(refs), " and the per-frame baseline"
                                             if self.rank_baseline else "", ranks),
                                 time.time() - t))
        elif jobs > 1:
            self.fit_in_workers(spec, jobs)
            self.timings.append(("fit %d reference frames in %d processes (each opened the input "
                                 "once, %.2f s)" % (len(refs), jobs,
                                                    max(self.pool.open_seconds or [0.0])),
                                 time.time() - t))
        else:
            self.fit_here()
            self.timings.append(("fit %d reference frame%s" % (len(refs), "s" if len(refs) > 1
                                                               else ""), time.time() - t))
        if self.failures:
            say("warning: %d of %d reference frames could not be fitted (%s): left out of the "
                "outputs" % (len(self.failures), len(refs), " ".join(map(str, sorted(self.failures)))))
            self.refs = [r for r in refs if r in self.results]
            if not self.refs:
                raise StudyError("no reference frame could be fitted: %s"
                                 % self.failures[min(self.failures)])
            if self.heat_refs is not None:
                self.heat_refs = [r for r in self.heat_refs if r in self.results] or None
        if self.pool is not None and not self.render:
            self.pool.close()

    def fit_on_ranks(self):
        """Under MPI: one Reference Frame Sweep spreads the fits (and the
        per-frame baseline) over the ranks; its rows are the fits' Frame
        Errors rows, to the last digit."""
        simple = self.owner.simple
        stride = self.options.baseline_stride or 0
        sweep = self.owner.own(simple.ReferenceFrameSweep(
            Input=self.sequence.top, ReferenceFrames=self.refs, BaselineStride=stride,
            **self.options.filter_properties()))
        with Captured() as captured:
            sweep.UpdatePipeline()
            fits = self.sm.Fetch(sweep, idx=0)
            base = self.sm.Fetch(sweep, idx=1)
        if fits is None or fits.GetColumnByName("ReferenceFrame") is None:
            raise StudyError(self.sequence.explain("the fits on the MPI ranks failed: %s"
                                                   % vtk_reason(captured.text)))

        def columns(table, names):
            found = [table.GetColumnByName(n) for n in names]
            return [[c.GetValue(i) for c in found] for i in range(table.GetNumberOfRows())]

        names = ["ReferenceFrame", "Spheres", "Seconds"] + [name for _, name, _ in ROW_COLUMNS]
        for values in columns(fits, names):
            ref, spheres, seconds = int(values[0]), int(values[1]), values[2]
            result = self.results.setdefault(ref, {"ref": ref, "rows": [], "spheres": spheres,
                                                   "seconds": seconds})
            result["rows"].append({key: kind(v) for (key, _, kind), v in
                                   zip(ROW_COLUMNS, values[3:])})
        failed = fits.GetFieldData().GetArray("FailedReferenceFrames")
        messages = fits.GetFieldData().GetAbstractArray("FailureMessages")
        for i in range(failed.GetNumberOfTuples() if failed is not None else 0):
            ref = failed.GetValue(i)
            if ref >= 0:
                self.report_failure(ref, messages.GetValue(i))
            else:
                raise StudyError(self.sequence.explain(messages.GetValue(i)))
        self.results = {ref: self.results[ref] for ref in self.refs if ref in self.results}
        for ref in self.results:
            self.report_fit(self.results[ref])
        self.rank_baseline = None
        if stride and base is not None and base.GetColumnByName("Frame") is not None:
            rows = columns(base, ["Frame", "MeanError", "MaxError", "SurfaceDiagonal", "Spheres"])
            self.rank_baseline = {"spheres": {int(r[4]) for r in rows},
                                  "frames": {int(r[0]): (r[1] * r[3], r[2] * r[3]) for r in rows}}
        self.owner.release(sweep)

    def fit_in_workers(self, spec, jobs):
        self.pool = self.processes.enter_context(
            WorkerPool(spec, self.options, jobs, plugin_file(self.sm), self.sequence.count))

        def answer(message):
            if message["type"] == "result":
                self.results[message["ref"]] = message
                self.fitted_by[message["ref"]] = message["worker"]
                self.report_fit(message)
            else:
                self.report_failure(message["ref"], message["message"])

        self.pool.run([{"op": "fit", "ref": ref} for ref in self.refs], answer)
        self.results = {ref: self.results[ref] for ref in self.refs if ref in self.results}

    def fit_here(self):
        """Known heatmap references get a filter of their own; the others share
        one, except the best and the worst so far (the default heatmaps of a
        sweep), which the Keeper keeps."""
        self.keeper = Keeper(self.owner, self.new_fitter)
        for ref in self.refs:
            own = self.render and self.heat_refs is not None and ref in self.heat_refs
            fitter = self.new_fitter() if own else None
            try:
                self.results[ref] = fitter.fit(ref) if own else self.keeper.fit(ref)[0]
            except StudyError as e:  # this reference frame only: the next one refits
                self.report_failure(ref, str(e))
                if own:
                    self.owner.release(fitter.proxy)
                continue
            if own:
                self.fitters[ref] = fitter
            self.report_fit(self.results[ref])

    def summarise_fits(self):
        refs = self.refs
        self.fit_seconds = [self.results[r]["seconds"] for r in refs]
        self.stats = {ref: sequence_stats(self.results[ref]["rows"]) for ref in refs}
        self.best = min(refs, key=lambda r: (self.stats[r]["mean"], r))
        self.worst = max(refs, key=lambda r: (self.stats[r]["mean"], -r))
        counts = sorted({self.results[r]["spheres"] for r in refs})
        self.spheres_label = ("%d spheres" % counts[0] if len(counts) == 1 else
                              "%d-%d spheres" % (counts[0], counts[-1]))
        if self.options.medial:
            self.spheres_label += " (%s)" % os.path.basename(self.options.medial)

    def frame_diagonal(self, k):
        """The bounding-box diagonal of frame k's surface."""
        top = self.sequence.top
        top.UpdatePipeline(self.sequence.steps[k])
        b = top.GetDataInformation().GetBounds()
        return sum((b[2 * d + 1] - b[2 * d]) ** 2 for d in range(3)) ** 0.5

    def compute_baseline(self):
        """The per-frame baseline (issue 14): every --baseline-stride-th frame's
        own medial axis transform at the fits' sphere count, its mean and max
        error in model units ({frame: (mean, max)}); the reference frames'
        diagonals convert them ({ref: diagonal})."""
        self.baseline, self.diagonals = {}, {}
        stride = self.options.baseline_stride
        if not stride:
            return
        t = time.time()
        spheres = self.results[self.refs[0]]["spheres"]
        frames = list(range(0, self.sequence.count, stride))
        ranked = self.rank_baseline
        if ranked and ranked["spheres"] == {spheres} and sorted(ranked["frames"]) == frames:
            # Made by the sweep on the MPI ranks, at the fits' sphere count.
            self.baseline = dict(ranked["frames"])
            self.diagonals = {ref: self.frame_diagonal(ref) for ref in self.refs}
            self.timings.append(("per-frame baseline (%d frames, made with the fits)"
                                 % len(frames), time.time() - t))
            return
        mat = self.owner.own(self.owner.simple.MedialAxisTransform(
            Input=self.sequence.top, NumberOfSpheres=spheres))
        say("per-frame baseline: the medial axis transform of %d frames (one in %d), %d "
            "spheres each..." % (len(frames), stride, spheres))
        for k in frames:
            with Captured() as captured:
                mat.UpdatePipeline(self.sequence.steps[k])
                data = self.sm.Fetch(mat)
            field = data.GetFieldData() if data is not None else None
            arrays = [field.GetArray(n) if field is not None else None
                      for n in ("MeanError", "MaxError", "SurfaceDiagonal")]
            if any(a is None for a in arrays):
                raise StudyError(self.sequence.explain(
                    "the per-frame baseline of frame %d failed: %s"
                    % (k, vtk_reason(captured.text))))
            mean, top, diagonal = (a.GetValue(0) for a in arrays)
            self.baseline[k] = (mean * diagonal, top * diagonal)
        self.owner.release(mat)
        self.diagonals = {ref: self.frame_diagonal(ref) for ref in self.refs}
        self.timings.append(("per-frame baseline (%d frames)" % len(frames), time.time() - t))

    def baseline_of(self, ref):
        """{frame: (mean, max)} of the baseline as fractions of ref's diagonal."""
        d = self.diagonals.get(ref)
        return {k: (m / d, x / d) for k, (m, x) in self.baseline.items()} if d else {}

    # ------------------------------------------------------------ the outputs

    def write_tables(self):
        header = ["reference_frame", "frame", "mean", "rms", "max"]
        if self.baseline:
            header += ["baseline_mean", "baseline_max"]
        rows = []
        for ref in self.refs:
            base = self.baseline_of(ref)
            for row in self.results[ref]["rows"]:
                line = [ref, row["frame"], repr(row["mean"]), repr(row["rms"]), repr(row["max"])]
                if self.baseline:
                    b = base.get(row["frame"])
                    line += [repr(b[0]), repr(b[1])] if b else ["", ""]
                rows.append(line)
        self.files.append(self.out.write_csv("errors.csv", header, rows))
        if self.sweep_all:
            rows = [[ref, repr(self.stats[ref]["mean"]), repr(self.stats[ref]["max"])]
                    for ref in self.refs]
            self.files.append(self.out.write_csv(
                "best_reference.csv", ["reference_frame", "sequence_mean", "sequence_max"], rows))

    def write_plots(self):
        t = time.time()
        mpl = import_matplotlib()
        if mpl is None:
            return
        plot_reference_frames(mpl, self.out.file("reference_frames.png"), self.sequence.name,
                              self.results, self.refs, self.spheres_label,
                              self.baseline_of(self.refs[0]), self.refs[0])
        self.files.append(self.out.final("reference_frames.png"))
        if self.sweep_all:
            plot_best_reference(mpl, self.out.file("best_reference.png"), self.sequence.name,
                                self.stats, self.refs, self.best, self.spheres_label)
            self.files.append(self.out.final("best_reference.png"))
        self.timings.append(("plots", time.time() - t))

    def write_heatmaps(self):
        count = self.sequence.count
        refs = self.heat_refs or [self.best] + ([self.worst] if self.worst != self.best else [])
        if self.options.heatmap_frames is not None:
            frames = clamp_frames(self.options.heatmap_frames, count, "heatmap frame")
        else:
            worst_frame = max(range(count), key=lambda k: (
                max(self.results[r]["rows"][k]["mean"] for r in refs), -k))
            frames = sorted(set(refs) | {worst_frame})
        shown = self.heatmap_frames(refs, frames)
        t = time.time()
        paths = render_heatmaps(self.owner, self.out, shown, refs, frames, self.results, count,
                                self.sequence.name, self.spheres_label, self.options.color_max)
        self.files += paths
        self.timings.append(("render %d heatmaps" % max(0, len(paths) - 1), time.time() - t))
        return paths[1:]

    def fitter_for(self, ref):
        """A filter holding the fit of `ref`: its own, or the one the Keeper kept."""
        if ref in self.fitters:
            return self.fitters[ref]
        return self.keeper.kept_fit(ref)[1] if self.keeper is not None else None

    def heatmap_frames(self, refs, frames):
        """{(ref, frame): (surface, mesh)} of the heatmaps: fetched from the
        filters that hold those fits, refitting the others (in the worker
        processes when there are some), checked against the Frame Errors rows."""
        t = time.time()
        shown, repeats = {}, 0
        refit = [r for r in refs if self.fitter_for(r) is None]
        if refit and self.pool is not None:
            shown, repeats, refitted = self.dump_in_workers(refit, frames)
            self.timings.append(("heatmap frames of reference frame%s %s from the worker "
                                 "processes (%d refitted)" % ("s" if len(refit) > 1 else "",
                                                              " ".join(map(str, refit)), refitted),
                                 time.time() - t))
        elif refit:
            for ref in refit:
                self.fitters[ref] = self.new_fitter()
                again = self.fitters[ref].fit(ref)
                if again["rows"] != self.results[ref]["rows"]:
                    say("warning: the refit of reference frame %d for the heatmaps differs "
                        "from the sweep's numbers" % ref)
            self.timings.append(("refit %d reference frame%s for the heatmaps"
                                 % (len(refit), "s" if len(refit) > 1 else ""), time.time() - t))
        if self.pool is not None:
            self.pool.close()
        t = time.time()
        for ref in refs:
            for frame in frames:
                if (ref, frame) not in shown:
                    surface, mesh, tries = fetch_frame(self.sm, self.fitter_for(ref).proxy,
                                                       self.sequence.steps[frame],
                                                       self.results[ref]["rows"][frame])
                    repeats += tries - 1
                    shown[(ref, frame)] = (surface, mesh)
        self.timings.append(("fetch %d surfaces and medial meshes for the heatmaps" % len(shown),
                             time.time() - t))
        if repeats:
            say("note: %d time request%s to the fit had to be repeated (it served another "
                "time's outputs first)" % (repeats, "s" if repeats > 1 else ""))
        return shown

    def dump_in_workers(self, refit, frames):
        """The workers refit (in parallel) and write the frames shown; returns
        (shown, repeated time requests, refitted reference frames)."""
        shown, repeats, dumped = {}, 0, {}
        folder = tempfile.mkdtemp(prefix="dmat_study_heatmaps_")
        try:
            def answer(message):
                if message["type"] != "dumped":
                    raise StudyError("the refit of reference frame %d for the heatmaps "
                                     "failed: %s" % (message["ref"], message["message"]))
                dumped[message["ref"]] = message

            self.pool.run([{"op": "dump", "ref": ref, "frames": frames, "folder": folder,
                            "worker": self.fitted_by[ref]} for ref in refit], answer)
            for ref in refit:
                if dumped[ref]["rows"] != self.results[ref]["rows"]:
                    say("warning: the refit of reference frame %d for the heatmaps differs "
                        "from the sweep's numbers" % ref)
                for frame in frames:
                    surface_file, mesh_file, tries = dumped[ref]["files"][str(frame)]
                    shown[(ref, frame)] = (read_vtp(surface_file), read_vtp(mesh_file))
                    repeats += tries - 1
        finally:
            shutil.rmtree(folder, ignore_errors=True)
        return shown, repeats, sum(1 for ref in refit if dumped[ref]["refitted"])

    def write_summary(self):
        self.timings.append(("total", time.time() - self.start))
        lines = summary_lines(self)
        self.out.write_text("summary.txt", "\n".join(lines) + "\n")
        say("\n".join(lines))


def summary_lines(study):
    """The table the study prints and writes into summary.txt."""
    count, refs, results, stats = study.sequence.count, study.refs, study.results, study.stats
    lines = ["", "== %s: %d frames, %d vertices, %s; errors in %% of the reference frame's "
             "bounding-box diagonal" % (study.sequence.name, count, study.sequence.points,
                                        study.spheres_label)]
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
    if study.baseline:
        for ref in refs:
            base = study.baseline_of(ref)
            rows = results[ref]["rows"]
            frames = sorted(base)
            ratio = [rows[k]["mean"] / base[k][0] for k in frames]
            lines.append("per-frame baseline (each frame's own medial axis transform, %d of %d "
                         "frames), reference %d: mean %.4f %%, max %.4f %%; the fit's mean over "
                         "the baseline's: %.2f on average, %.2f at worst (frame %d)" % (
                             len(frames), count, ref,
                             pct(sum(base[k][0] for k in frames) / len(frames)),
                             pct(sum(base[k][1] for k in frames) / len(frames)),
                             sum(ratio) / len(ratio), max(ratio),
                             frames[max(range(len(ratio)), key=lambda i: ratio[i])]))
    for ref in sorted(study.failures):
        lines.append("%9d  FAILED: %s" % (ref, study.failures[ref]))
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
            study.best, pct(stats[study.best]["mean"]), "; worst: %d (%.4f %%)" % (
                study.worst, pct(stats[study.worst]["mean"])) if study.sweep_all else ""))
    lines.append("")
    lines.append("timings (s):")
    for label, seconds in study.timings:
        lines.append("  %-70s %8.2f" % (label, seconds))
    if study.fit_seconds:
        ordered = sorted(study.fit_seconds)
        lines.append("  %-70s %8.2f" % ("per reference frame (median; min %.2f, max %.2f)" % (
            ordered[0], ordered[-1]), ordered[len(ordered) // 2]))
    lines.append("")
    lines.append("outputs in %s:" % study.out.path)
    for path in study.files + [study.out.final("summary.txt")]:
        lines.append("  " + os.path.relpath(path, study.out.path))
    if study.options.heatmaps and not any(os.path.basename(p).startswith("heatmap_")
                                       for p in study.files):
        lines.append("  (no heatmaps)")
    return lines
