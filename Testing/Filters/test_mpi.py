"""The filters on ParaView's MPI ranks (issue 12, item 1): `mpiexec -n 2
pvbatch` with Deformable Medial Mesh (its own reference, the automatic
reference frame, a Medial Axis Transform as its reference input), Medial Axis
Transform, Medial Mesh Envelope and Reference Frame Sweep (whose jobs must run
on both ranks, and whose rows are the fit's) on Data/creature gives the outputs of one
process, to the last digit, both for the surface on the first rank (a serial
reader) and for the surface split over the ranks (Generate Global Ids, then
Redistribute DataSet, whose pieces change from frame to frame): Frame Errors,
the medial meshes, and Surface Error, whose points carry the error of their
vertex in the whole surface (matched by global id) at the requested and at a
scrubbed time step. No rank logs an error. Split without global ids, the
pieces cannot be matched: one clear message, no hang. Every run has a
timeout. Skipped (77) without mpiexec.

    pvpython test_mpi.py            (runs pvbatch itself)
    pvbatch test_mpi.py --worker OUT.json MODE    (MODE: serial, split, split-without-ids)
"""
import json
import os
import shutil
import sys
import tempfile

import dmat_testing as t

CREATURE = os.path.join(t.SOURCE_DIR, "Data", "creature", "creature.pvd")


def surface_errors(fit, time_value):
    """Surface Error at a time step: the error of each vertex of the whole
    surface (by global id; without ids, by index), and how many points the
    ranks' pieces have together (more than the vertices where split: the
    pieces share their boundary points)."""
    from paraview import servermanager as sm
    fit.UpdatePipeline(time_value)
    surface = sm.Fetch(fit, idx=1)
    errors = surface.GetPointData().GetArray("ReconstructionError")
    ids = surface.GetPointData().GetGlobalIds()
    by_vertex = {}
    for i in range(surface.GetNumberOfPoints()):
        vertex = int(ids.GetValue(i)) if ids else i
        value = errors.GetValue(i)
        if by_vertex.get(vertex, value) != value:
            raise RuntimeError("vertex %d has two errors: %r and %r" % (vertex, by_vertex[vertex], value))
        by_vertex[vertex] = value
    return [by_vertex[k] for k in sorted(by_vertex)], surface.GetNumberOfPoints()


def table_columns(fit):
    from paraview import servermanager as sm
    table = sm.Fetch(fit, idx=2)
    rows = table.GetNumberOfRows() if table else 0
    return {name: [table.GetColumnByName(name).GetValue(k) for k in range(rows)]
            for name in ("MeanError", "MaxError", "Iterations")} if rows else {}


def points_of(data):
    return [list(data.GetPoint(i)) for i in range(data.GetNumberOfPoints())]


def worker(out, mode):
    from paraview import servermanager as sm
    from paraview.simple import (DeformableMedialMesh, GenerateGlobalIds, MedialAxisTransform,
                                 MedialMeshEnvelope, OpenDataFile, RedistributeDataSet,
                                 ReferenceFrameSweep)
    reader = OpenDataFile(CREATURE)
    times = list(reader.TimestepValues)
    if mode == "serial":
        source = reader
    elif mode == "split":
        source = RedistributeDataSet(Input=GenerateGlobalIds(Input=reader))
    else:
        source = RedistributeDataSet(Input=reader)
    result = {}
    fit = DeformableMedialMesh(Input=source, NumberOfSpheres=100)
    fit.UpdatePipeline(times[5])
    result["table"] = table_columns(fit)
    if mode != "split-without-ids":
        result["mesh"] = points_of(sm.Fetch(fit, idx=0))
        result["errors_5"], result["pieces_points"] = surface_errors(fit, times[5])
        result["errors_9"], _ = surface_errors(fit, times[9])  # scrubbed: from the cache
        auto = DeformableMedialMesh(Input=source, NumberOfSpheres=60, AutomaticReferenceFrame=1)
        auto.UpdatePipeline(times[0])
        result["auto_table"] = table_columns(auto)
        mat = MedialAxisTransform(Input=source, NumberOfSpheres=40)
        mat.UpdatePipeline(times[2])
        m = sm.Fetch(mat)
        result["mat"] = points_of(m)
        result["mat_mean"] = m.GetFieldData().GetArray("MeanError").GetValue(0)
        envelope = MedialMeshEnvelope(Input=mat)
        envelope.UpdatePipeline(times[2])
        result["envelope_points"] = sm.Fetch(envelope).GetNumberOfPoints()
        # The sweep: its jobs spread over the ranks, the rows the fit's.
        sweep = ReferenceFrameSweep(Input=source, ReferenceFrames=[0, 5], BaselineStride=12,
                                    NumberOfSpheres=100)
        sweep.UpdatePipeline()
        fits, base = sm.Fetch(sweep, idx=0), sm.Fetch(sweep, idx=1)
        result["sweep"] = [[fits.GetColumnByName(n).GetValue(i) for n in
                            ("ReferenceFrame", "Frame", "MeanError", "MaxError", "Iterations")]
                           for i in range(fits.GetNumberOfRows())]
        result["sweep_baseline"] = [[base.GetColumnByName(n).GetValue(i) for n in
                                     ("Frame", "MeanError", "MaxError", "SurfaceDiagonal")]
                                    for i in range(base.GetNumberOfRows())]
        result["sweep_ranks"] = sorted({fits.GetColumnByName("Rank").GetValue(i)
                                        for i in range(fits.GetNumberOfRows())} |
                                       {base.GetColumnByName("Rank").GetValue(i)
                                        for i in range(base.GetNumberOfRows())})
        # The transform as the fit's reference input, taken at its frame.
        given = DeformableMedialMesh(Input=source, ReferenceMedialMesh=mat, ReferenceFrame=2)
        given.UpdatePipeline(times[2])
        result["given_table"] = table_columns(given)
    with open(out, "w") as f:
        json.dump(result, f)


def error_lines(text):
    return [l for l in text.splitlines() if "ERR|" in l or "Traceback" in l]


def main():
    mpiexec = shutil.which("mpiexec")
    pvbatch = shutil.which("pvbatch")
    if not mpiexec or not pvbatch:
        print("SKIP: mpiexec or pvbatch not found")
        return t.SKIP
    me = os.path.abspath(__file__)
    mpi = [mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", "2"]
    failures = []
    with tempfile.TemporaryDirectory(prefix="dmat_mpi_") as tmp:
        results = {}
        for label, prefix, mode in (("1 process", [], "serial"), ("2 ranks, input on rank 0", mpi, "serial"),
                                    ("2 ranks, input split", mpi, "split")):
            out = os.path.join(tmp, mode + str(len(prefix)) + ".json")
            code, text = t.run_child(prefix + [pvbatch, me, "--worker", out, mode])
            errors = error_lines(text)
            print("== %s: exit %s, %d error lines" % (label, code, len(errors)))
            for line in errors[:5]:
                print("   " + line[:300])
            if code != 0 or errors:
                failures.append("%s: exit %s, errors %s %s" % (label, code, errors[:2], text[-300:] if code is None else ""))
                continue
            with open(out) as f:
                results[label] = json.load(f)
        one = results.get("1 process")
        if one:
            vertices = len(one["errors_5"])
            print("   1 process: %d rows, mean[0] %r, %d spheres, %d vertices, MAT %d spheres (mean %r), "
                  "auto %d rows, given %d rows"
                  % (len(one["table"]["MeanError"]), one["table"]["MeanError"][0], len(one["mesh"]),
                     vertices, len(one["mat"]), one["mat_mean"], len(one["auto_table"]["MeanError"]),
                     len(one["given_table"]["MeanError"])))
            if (len(one["table"]["MeanError"]) != 36 or len(one["mesh"]) != 100 or len(one["mat"]) != 40
                    or len(one["given_table"]["MeanError"]) != 36):
                failures.append("unexpected one-process outputs")
            # The sweep's rows from reference frame 0 are the fit's Frame Errors.
            sweep0 = [row for row in one["sweep"] if row[0] == 0]
            if ([row[2] for row in sweep0] != one["table"]["MeanError"]
                    or [row[3] for row in sweep0] != one["table"]["MaxError"]
                    or len(one["sweep"]) != 72 or len(one["sweep_baseline"]) != 3):
                failures.append("the sweep's rows are not the fit's (%d rows, %d baseline)"
                                % (len(one["sweep"]), len(one["sweep_baseline"])))
            for label in ("2 ranks, input on rank 0", "2 ranks, input split"):
                other = results.get(label)
                if not other:
                    continue
                differ = sorted(k for k in one if k not in ("pieces_points", "sweep_ranks")
                                and one[k] != other.get(k))
                if other["sweep_ranks"] != [0, 1]:
                    failures.append("%s: the sweep's jobs ran on ranks %s, not on both"
                                    % (label, other["sweep_ranks"]))
                print("   %s: %d points in the ranks' Surface Error pieces (%d vertices); outputs "
                      "differing from one process: %s" % (label, other["pieces_points"], vertices, differ))
                if differ:
                    failures.append("%s: outputs differ from one process's: %s" % (label, differ))
            split = results.get("2 ranks, input split")
            if split and split["pieces_points"] <= vertices:
                failures.append("the split input was not split (%d points in the pieces, %d vertices)"
                                % (split["pieces_points"], vertices))
        # Split without global ids: one message that says what to do, no hang.
        out = os.path.join(tmp, "without_ids.json")
        code, text = t.run_child(mpi + [pvbatch, me, "--worker", out, "split-without-ids"])
        said = "has no global point ids" in text and "Generate Global Ids" in text
        table = {}
        if code == 0 and os.path.exists(out):
            with open(out) as f:
                table = json.load(f)["table"]
        print("== split without global ids: exit %s, the reason given: %s, %d table rows"
              % (code, said, len(table.get("MeanError", []))))
        if code != 0 or not said or table:
            failures.append("split without ids: exit %s, said %s, rows %d (%s)"
                            % (code, said, len(table.get("MeanError", [])), text[-300:]))
    if failures:
        print("FAILED:\n * " + "\n * ".join(failures))
        return 1
    print("test_mpi: passed")
    return 0


if __name__ == "__main__":
    if "--worker" in sys.argv:
        # No sys.exit here: under mpiexec pvbatch must end the script normally
        # (an exit skips MPI's finalize and mpiexec reports an abort).
        at = sys.argv.index("--worker")
        worker(sys.argv[at + 1], sys.argv[at + 2])
    else:
        sys.exit(main())
