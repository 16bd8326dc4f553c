"""Test of the MedialMeshEnvelope filter (pvpython).

Usage: PV_PLUGIN_PATH=build/lib/paraview-plugins pvpython test_envelope.py [plugin .so]

Builds small medial meshes as .ma files, reads them with the plugin's
MedialMeshReader, applies MedialMeshEnvelope and checks the geometry against
closed-form or brute-force signed distances to the envelope (METHOD.md,
"Objects": the envelope is the union of the primitives' volumes). Every check
is a plain assert: a failure exits non-zero.

The output is a union of pieces that are not clipped against each other, so a
sphere's or a slab edge's cone-side points may lie strictly inside the
envelope. What must hold is: no point outside the envelope; every point of a
cone side (capsule) or slab tangent triangle on its boundary; every sphere
point on its own sphere; outward normals and orientation; and every point of
the envelope's boundary close to the output surface (nothing missing).
"""

import math
import os
import shutil
import sys
import tempfile

import numpy as np

from paraview.simple import *  # noqa: F401,F403 (LoadPlugin, Fetch, proxies)
from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import reference, vtkCommand
from vtkmodules.vtkCommonDataModel import vtkDataObject, vtkStaticCellLocator
from vtkmodules.util.vtkConstants import VTK_STRING

# The plugin comes through PV_PLUGIN_PATH (set by ctest); a path on the
# command line loads it explicitly instead.
if len(sys.argv) >= 2:
    LoadPlugin(sys.argv[1], ns=globals())

TMP = tempfile.mkdtemp(prefix="dmat_envelope_")
SPHERE, CONE, SLAB = 0, 1, 2


# ---------------------------------------------------------------- helpers

def write_ma(name, spheres, edges=(), faces=()):
    """Writes a Q-MAT .ma file: spheres are (x, y, z, r); indices 0-based."""
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write("%d %d %d\n" % (len(spheres), len(edges), len(faces)))
        for s in spheres:
            f.write("v %.17g %.17g %.17g %.17g\n" % tuple(s))
        for e in edges:
            f.write("e %d %d\n" % tuple(e))
        for t in faces:
            f.write("f %d %d %d\n" % tuple(t))
    return path


class ErrorLog:
    """Collects the ErrorEvent messages of a VTK object (instead of stderr)."""

    def __init__(self, vtk_object):
        self.messages = []

        def on_error(obj, event, message):
            self.messages.append(str(message))

        on_error.CallDataType = VTK_STRING
        self.callback = on_error
        vtk_object.AddObserver(vtkCommand.ErrorEvent, on_error)

    def take(self):
        messages, self.messages = self.messages, []
        return messages


def envelope_of(paths, resolution):
    """The reader and envelope proxies for a .ma file (or series)."""
    reader = MedialMeshReader(FileNames=list(paths))
    envelope = MedialMeshEnvelope(Input=reader)
    envelope.Resolution = resolution
    log = ErrorLog(envelope.GetClientSideObject())
    return reader, envelope, log


def fetch(envelope, time=None):
    if time is None:
        envelope.UpdatePipeline()
    else:
        envelope.UpdatePipeline(time)
    return servermanager.Fetch(envelope)


def arrays_of(data):
    """Points, triangles, normals, PrimitiveType, SourceId as numpy arrays."""
    n_cells = data.GetNumberOfCells()
    assert data.GetNumberOfPolys() == n_cells, "only triangles are expected"
    polys = data.GetPolys()
    offsets = vtk_to_numpy(polys.GetOffsetsArray())
    assert np.all(np.diff(offsets) == 3), "every cell must be a triangle"
    triangles = vtk_to_numpy(polys.GetConnectivityArray()).reshape(-1, 3)
    points = vtk_to_numpy(data.GetPoints().GetData()).astype(float)
    normals = data.GetPointData().GetArray("Normals")
    assert normals is not None, "point array Normals missing"
    types = data.GetCellData().GetArray("PrimitiveType")
    sources = data.GetCellData().GetArray("SourceId")
    assert types is not None and sources is not None, "cell arrays missing"
    assert types.GetNumberOfTuples() == n_cells and sources.GetNumberOfTuples() == n_cells
    return (points, triangles, vtk_to_numpy(normals).astype(float), vtk_to_numpy(types),
            vtk_to_numpy(sources))


def points_of_type(triangles, types, kind):
    return np.unique(triangles[types == kind].ravel())


def sd_sphere(v, c, r):
    return np.linalg.norm(v - np.asarray(c), axis=1) - r


def sd_cone(v, c0, r0, c1, r1, iterations=200):
    """min over t in [0, 1] of ||v - c(t)|| - r(t), by ternary search (convex)."""
    c0, c1 = np.asarray(c0, float), np.asarray(c1, float)

    def f(t):
        c = c0 + t[:, None] * (c1 - c0)
        return np.linalg.norm(v - c, axis=1) - (r0 + t * (r1 - r0))

    lo = np.zeros(len(v))
    hi = np.ones(len(v))
    for _ in range(iterations):
        m1 = lo + (hi - lo) / 3.0
        m2 = hi - (hi - lo) / 3.0
        left = f(m1) < f(m2)
        hi = np.where(left, m2, hi)
        lo = np.where(left, lo, m1)
    return np.minimum(f((lo + hi) / 2.0), np.minimum(f(lo), f(hi)))


def sd_slab(v, spheres, chunk=256):
    """Signed distance to a slab's volume, in chunks (bounded memory)."""
    v = np.atleast_2d(v)
    return np.concatenate([sd_slab_chunk(v[k:k + chunk], spheres)
                           for k in range(0, len(v), chunk)])


def sd_slab_chunk(v, spheres, grid=60, iterations=400):
    """min over barycentric a of ||v - c(a)|| - r(a): brute force over a grid
    of the triangle, then a compass search along the three edge directions
    (the function is convex and the directions span the triangle's tangent
    cones, so it converges to the global minimum)."""
    c = np.asarray([s[:3] for s in spheres], float)
    r = np.asarray([s[3] for s in spheres], float)

    def f(b1, b2):
        b0 = 1.0 - b1 - b2
        centre = b0[..., None] * c[0] + b1[..., None] * c[1] + b2[..., None] * c[2]
        radius = b0 * r[0] + b1 * r[1] + b2 * r[2]
        return np.linalg.norm(v[:, None, :] - centre, axis=-1) - radius

    g1, g2 = np.meshgrid(np.arange(grid + 1), np.arange(grid + 1), indexing="ij")
    keep = g1 + g2 <= grid
    g1 = g1[keep] / grid
    g2 = g2[keep] / grid
    values = f(np.broadcast_to(g1, (len(v), len(g1))), np.broadcast_to(g2, (len(v), len(g2))))
    best = np.argmin(values, axis=1)
    b = np.stack([g1[best], g2[best]], axis=1)
    fb = values[np.arange(len(v)), best]
    step = np.full(len(v), 1.0 / grid)
    directions = np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, -1], [-1, 1]], float)
    for _ in range(iterations):
        candidates = b[:, None, :] + step[:, None, None] * directions[None, :, :]
        inside = ((candidates[..., 0] >= 0) & (candidates[..., 1] >= 0)
                  & (candidates.sum(axis=-1) <= 1))
        cand = np.clip(candidates, 0.0, 1.0)
        fc = f(cand[..., 0], cand[..., 1])
        fc = np.where(inside, fc, np.inf)
        k = np.argmin(fc, axis=1)
        fk = fc[np.arange(len(v)), k]
        better = fk < fb
        b = np.where(better[:, None], cand[np.arange(len(v)), k], b)
        fb = np.where(better, fk, fb)
        step = np.where(better, step, step / 2.0)
        if np.all(step < 1e-13):
            break
    return fb


def numeric_gradient(sd, v, h):
    grad = np.zeros_like(v)
    for a in range(3):
        e = np.zeros(3)
        e[a] = h
        grad[:, a] = (sd(v + e) - sd(v - e)) / (2.0 * h)
    return grad


def fibonacci_directions(n):
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = math.pi * (1.0 + math.sqrt(5.0)) * k
    s = np.sqrt(1.0 - z * z)
    return np.stack([s * np.cos(phi), s * np.sin(phi), z], axis=1)


def check_orientation(points, triangles, normals):
    """Every triangle's winding normal agrees with its vertices' normals."""
    p0, p1, p2 = (points[triangles[:, k]] for k in range(3))
    winding = np.cross(p1 - p0, p2 - p0)
    mean_normal = normals[triangles].sum(axis=1)
    dots = np.einsum("ij,ij->i", winding, mean_normal)
    area = np.linalg.norm(winding, axis=1)
    assert np.all(area > 0), "degenerate output triangle"
    assert np.all(dots > 0), "%d triangles face inwards" % np.count_nonzero(dots <= 0)


def check_coverage(data, sd, inside_point, scale, tolerance, n=400):
    """Boundary points of the envelope (by bisection along rays from an
    interior point; the volume is convex) must be close to the output."""
    origin = np.asarray(inside_point, float)
    assert sd(origin[None, :])[0] < 0
    directions = fibonacci_directions(n)
    lo = np.zeros(n)
    hi = np.full(n, 100.0 * scale)
    assert np.all(sd(origin + hi[:, None] * directions) > 0)
    for _ in range(50):
        mid = (lo + hi) / 2.0
        out = sd(origin + mid[:, None] * directions) > 0
        hi = np.where(out, mid, hi)
        lo = np.where(out, lo, mid)
    boundary = origin + ((lo + hi) / 2.0)[:, None] * directions
    locator = vtkStaticCellLocator()
    locator.SetDataSet(data)
    locator.BuildLocator()
    closest = [0.0, 0.0, 0.0]
    cell, sub, dist2 = reference(0), reference(0), reference(0.0)
    worst = 0.0
    for q in boundary:
        locator.FindClosestPoint(list(q), closest, cell, sub, dist2)
        worst = max(worst, math.sqrt(dist2.get()))
    assert worst < tolerance * scale, "envelope not covered: gap %g (scale %g)" % (worst, scale)
    return worst


def check_common(data, spheres, resolution, expected_cones, expected_slabs):
    """Counts and per-sphere geometry; returns the numpy arrays."""
    points, triangles, normals, types, sources = arrays_of(data)
    bands = resolution // 2
    n_sphere_cells = 2 * resolution * (bands - 1)
    assert np.count_nonzero(types == SPHERE) == len(spheres) * n_sphere_cells
    assert np.count_nonzero(types == CONE) == 2 * resolution * expected_cones
    assert np.count_nonzero(types == SLAB) == 2 * expected_slabs
    assert data.GetNumberOfPoints() == (len(spheres) * (2 + resolution * (bands - 1))
                                        + 2 * resolution * expected_cones + 6 * expected_slabs)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6), "normals not unit"
    check_orientation(points, triangles, normals)
    # Every sphere point lies on its own sphere, with the radial normal.
    for l, s in enumerate(spheres):
        ids = np.unique(triangles[(types == SPHERE) & (sources == l)].ravel())
        assert len(ids) == 2 + resolution * (bands - 1)
        offset = points[ids] - np.asarray(s[:3])
        dist = np.linalg.norm(offset, axis=1)
        assert np.max(np.abs(dist - s[3])) <= 1e-9 * s[3], "sphere %d point off its sphere" % l
        assert np.allclose(offset / dist[:, None], normals[ids], atol=1e-6)
    return points, triangles, normals, types, sources


def check_on_envelope(points, triangles, normals, types, kinds, sd, scale, tolerance):
    """No point outside; points of the given kinds on the boundary with the
    envelope's outward normal (the gradient of the signed distance)."""
    all_sd = sd(points)
    assert np.max(all_sd) < tolerance * scale, "a point lies outside the envelope: %g" % np.max(all_sd)
    for kind in kinds:
        ids = points_of_type(triangles, types, kind)
        assert len(ids) > 0
        worst = np.max(np.abs(all_sd[ids]))
        assert worst < tolerance * scale, "kind %d off the envelope by %g" % (kind, worst)
        gradient = numeric_gradient(sd, points[ids], 1e-4 * scale)
        assert np.allclose(gradient, normals[ids], atol=1e-3), "kind %d normals not outward" % kind


def expect_failure(envelope, log, fragment):
    data = fetch(envelope)
    messages = log.take()
    assert data.GetNumberOfPoints() == 0 and data.GetNumberOfCells() == 0, "output not empty"
    assert any(fragment in m for m in messages), "no error %r in %r" % (fragment, messages)


# ---------------------------------------------------------------- (a) one sphere

def test_single_sphere():
    sphere = (0.3, -1.2, 2.5, 1.7)
    path = write_ma("sphere.ma", [sphere])
    reader, envelope, log = envelope_of([path], 24)
    for resolution in (4, 5, 24, 256):
        envelope.Resolution = resolution
        data = fetch(envelope)
        assert not log.take()
        points, triangles, normals, types, sources = check_common(data, [sphere], resolution, 0, 0)
        assert np.all(sources == 0)
        dist = np.linalg.norm(points - np.asarray(sphere[:3]), axis=1)
        assert np.max(np.abs(dist - sphere[3])) <= 1e-9 * sphere[3]
    envelope.Resolution = 48
    data = fetch(envelope)
    check_coverage(data, lambda v: sd_sphere(v, sphere[:3], sphere[3]), sphere[:3], sphere[3], 0.01)
    Delete(envelope)
    Delete(reader)


# ---------------------------------------------------------------- (b) capsule

def test_capsule():
    s0 = (0.0, 0.0, 0.0, 1.0)
    s1 = (3.0, 1.0, -0.5, 0.5)
    path = write_ma("capsule.ma", [s0, s1], edges=[(0, 1)])
    reader, envelope, log = envelope_of([path], 48)
    data = fetch(envelope)
    assert not log.take()
    points, triangles, normals, types, sources = check_common(data, [s0, s1], 48, 1, 0)
    assert np.all(sources[types == CONE] == 0)

    def sd(v):
        return sd_cone(v, s0[:3], s0[3], s1[:3], s1[3])

    check_on_envelope(points, triangles, normals, types, [CONE], sd, 1.0, 1e-6)
    middle = (np.asarray(s0[:3]) + np.asarray(s1[:3])) / 2.0
    check_coverage(data, sd, middle, 1.0, 0.01)
    Delete(envelope)
    Delete(reader)


def test_contained_and_coincident():
    # Sphere 1 lies inside sphere 0 (d_r^2 >= 1) and sphere 2 has sphere 0's
    # centre: neither edge has a tangent cone.
    spheres = [(0.0, 0.0, 0.0, 2.0), (0.5, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 1.0)]
    path = write_ma("contained.ma", spheres, edges=[(0, 1), (0, 2)])
    reader, envelope, log = envelope_of([path], 16)
    data = fetch(envelope)
    assert not log.take()
    check_common(data, spheres, 16, 0, 0)
    Delete(envelope)
    Delete(reader)


# ---------------------------------------------------------------- (c) slab

def test_slab():
    spheres = [(0.0, 0.0, 0.0, 0.5), (2.0, 0.2, 0.1, 0.7), (0.3, 2.0, -0.2, 0.6)]
    # Edges listed as Q-MAT does (they are slab edges, not cones).
    path = write_ma("slab.ma", spheres, edges=[(0, 1), (1, 2), (0, 2)], faces=[(0, 1, 2)])
    reader, envelope, log = envelope_of([path], 48)
    data = fetch(envelope)
    assert not log.take()
    # Three slab edges get cone sides; one slab, two tangent triangles.
    points, triangles, normals, types, sources = check_common(data, spheres, 48, 3, 1)
    assert np.count_nonzero(types == SLAB) == 2
    assert np.all(sources[types == SLAB] == 0)
    assert sorted(set(sources[types == CONE].tolist())) == [0, 1, 2]

    def sd(v):
        return sd_slab(v, spheres)

    check_on_envelope(points, triangles, normals, types, [SLAB], sd, 1.0, 1e-3)
    # The outer half of each slab edge's cone side is on the boundary too.
    cone_ids = points_of_type(triangles, types, CONE)
    on_boundary = np.abs(sd(points[cone_ids])) < 1e-3
    assert 0 < np.count_nonzero(on_boundary) < len(cone_ids)
    # The two tangent triangles lie on opposite sides of the slab's plane.
    slab_tris = triangles[types == SLAB]
    n_pair = normals[slab_tris[:, 0]]
    c = np.asarray([s[:3] for s in spheres])
    plane_normal = np.cross(c[1] - c[0], c[2] - c[0])
    assert (n_pair[0] @ plane_normal) * (n_pair[1] @ plane_normal) < 0
    centroid = c.mean(axis=0)
    check_coverage(data, sd, centroid, 0.7, 0.01, n=200)

    # A slab with |g| >= 1 has no tangent triangles: only spheres and cones.
    steep = [(0.0, 0.0, 0.0, 0.2), (1.0, 0.0, 0.0, 1.5), (0.0, 1.0, 0.0, 0.2)]
    path = write_ma("steep.ma", steep, faces=[(0, 1, 2)])
    reader2, envelope2, log2 = envelope_of([path], 12)
    data = fetch(envelope2)
    assert not log2.take()
    # Edge (0,1) has d_r^2 = 1.3^2 >= 1 (no cone); (1,2) has (1.3/sqrt 2)^2 =
    # 0.845 and (0,2) has 0: two cones.
    check_common(data, steep, 12, 2, 0)
    for proxy in (envelope, reader, envelope2, reader2):
        Delete(proxy)


# ---------------------------------------------------------------- (d), (e) errors

def test_errors():
    sphere = (0.0, 0.0, 0.0, 1.0)
    path = write_ma("good.ma", [sphere])
    reader, envelope, log = envelope_of([path], 24)
    assert fetch(envelope).GetNumberOfCells() > 0
    for bad in (3, 257, -1):
        envelope.Resolution = bad
        expect_failure(envelope, log, "Resolution %d is out of range" % bad)
    # ParaView survives and the filter recovers.
    envelope.Resolution = 8
    assert fetch(envelope).GetNumberOfCells() == 2 * 8 * 3
    assert not log.take()
    Delete(envelope)
    Delete(reader)

    # (e) A zero radius: the reader rejects the file, the envelope gets an
    # empty medial mesh.
    path = write_ma("zero.ma", [sphere, (1.0, 0.0, 0.0, 0.0)], edges=[(0, 1)])
    reader, envelope, log = envelope_of([path], 24)
    expect_failure(envelope, log, "empty medial mesh")
    Delete(envelope)
    Delete(reader)

    # The filter's own checks on poly data that did not come through the
    # reader (toMedialMesh's messages).
    scripts = {
        "non-positive radius": "radius = [1.0, 0.0]\nedges = [(0, 1)]\n",
        'no point array "Radius"': "radius = None\nedges = [(0, 1)]\n",
        "refers to sphere 5": "radius = [1.0, 1.0]\nedges = [(0, 5)]\n",
    }
    body = (
        "from vtkmodules.vtkCommonCore import vtkPoints, vtkDoubleArray\n"
        "from vtkmodules.vtkCommonDataModel import vtkCellArray\n"
        "out = self.GetOutput()\n"
        "pts = vtkPoints()\n"
        "pts.InsertNextPoint(0, 0, 0)\n"
        "pts.InsertNextPoint(2, 0, 0)\n"
        "out.SetPoints(pts)\n"
        "if radius is not None:\n"
        "    r = vtkDoubleArray()\n"
        "    r.SetName('Radius')\n"
        "    for x in radius:\n"
        "        r.InsertNextValue(x)\n"
        "    out.GetPointData().AddArray(r)\n"
        "lines = vtkCellArray()\n"
        "for e in edges:\n"
        "    lines.InsertNextCell(2)\n"
        "    lines.InsertCellPoint(e[0])\n"
        "    lines.InsertCellPoint(e[1])\n"
        "out.SetLines(lines)\n"
    )
    for fragment, setup in scripts.items():
        source = ProgrammableSource(OutputDataSetType="vtkPolyData", Script=setup + body)
        envelope = MedialMeshEnvelope(Input=source)
        log = ErrorLog(envelope.GetClientSideObject())
        expect_failure(envelope, log, fragment)
        Delete(envelope)
        Delete(source)

    # An empty poly data (no points) straight into the filter.
    source = ProgrammableSource(OutputDataSetType="vtkPolyData", Script="pass")
    envelope = MedialMeshEnvelope(Input=source)
    log = ErrorLog(envelope.GetClientSideObject())
    expect_failure(envelope, log, "empty medial mesh")
    Delete(envelope)
    Delete(source)


# ---------------------------------------------------------------- time

def test_time():
    paths = [write_ma("series_%04d.ma" % k, [(0.0, 0.0, 0.0, 1.0 + k)]) for k in range(3)]
    reader, envelope, log = envelope_of(paths, 8)
    assert list(reader.TimestepValues) == [0.0, 1.0, 2.0]
    for k in (2, 1):
        data = fetch(envelope, float(k))
        out = envelope.GetClientSideObject().GetOutputDataObject(0)
        info = out.GetInformation()
        assert info.Has(vtkDataObject.DATA_TIME_STEP()), "DATA_TIME_STEP not passed"
        assert info.Get(vtkDataObject.DATA_TIME_STEP()) == float(k)
        points = vtk_to_numpy(data.GetPoints().GetData())
        assert np.allclose(np.linalg.norm(points, axis=1), 1.0 + k)
    assert not log.take()
    Delete(envelope)
    Delete(reader)


def main():
    try:
        for test in (test_single_sphere, test_capsule, test_contained_and_coincident, test_slab,
                     test_errors, test_time):
            test()
            print("ok", test.__name__)
    finally:
        shutil.rmtree(TMP, ignore_errors=True)


main()
