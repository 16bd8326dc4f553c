#!/usr/bin/env pvpython
"""Writes Data/creature/: an animated, closed triangle mesh of a four-legged
creature walking (or, with --motion curl, Data/creature-curl/: the same
creature lying down, curling and squashed), made by this script alone (deterministic; pvpython's VTK and
numpy, nothing else).

Why: the bending tube is one tube; a fitter also has to follow a shape with
branches, flat thick parts and joints that bend and twist, as in the
third-party horse and cat sequences, but with data the project may ship and
regenerate. The creature has a flattened torso (wider than tall), flat ears
and a flat tail (medial slabs), and legs, neck and snout that are tubes
(medial cones); 23 bones move it.

How:
1. Rest shape: an implicit surface, the smooth union of signed distance
   functions of round cones (legs, paws, neck, snout, tail) and ellipsoids
   (torso, head, ears), sampled on a grid and contoured (vtkFlyingEdges3D);
   the largest piece is decimated (vtkQuadricDecimation) to about --vertices
   vertices. The cones are squashed to elliptic cross-sections: an exact
   circle (a surface of revolution, whose medial axis is degenerate, a line)
   made the project's medial axis transform unstable (forced collapses,
   max errors of 3-24% of the diagonal at 150-200 spheres, changing with
   perturbations of 1e-6 of the coordinates).
2. Remeshing: Delaunay edge flips and tangential relaxation, each vertex
   projected back onto the implicit surface, so the triangles are well shaped
   and every vertex lies on the smooth surface: closed, 2-manifold, genus 0,
   outward oriented, without self-intersections (all checked).
3. Animation: linear-blend skinning. A vertex's weights are a soft minimum of
   its distances to each bone's primitives, smoothed over the mesh, so the skin
   blends over the joints. Frame k poses the skeleton in a walk cycle (two
   cycles over the sequence): the legs swing at hip and shoulder, bend at knee
   and ankle and twist about their axes; the body arches, bends sideways,
   rolls and bobs; the neck nods and turns, the head nods, the ears flap and
   their tips flop; the tail swings, lifts and twists in a travelling wave.
   Before skinning, each thigh's muscle bulges (up to 0.08 along the normal,
   a third of the thigh's thickness) as its knee bends: the fitter follows
   articulated motion closely (without the bulges its maximum error changed
   by 1.2x over the frames), and this non-articulated part makes the error
   change visibly from frame to frame (about 2x).
   The gait fades in from the rest pose over the first sixth of the frames,
   so frame 0 is the rest mesh itself.
4. The curl (--motion curl, 3000 vertices, 24 frames by default): from the
   rest pose (frame 0) the creature folds its legs and lies down, turns its
   chest, neck and head to one side and its tail to the other, and is
   squashed to 0.6 of its height (widened by 1/sqrt(0.6) so that its volume
   stays), all growing smoothly to the last frame: poses far apart and a
   deformation no bone explains (vertices move up to 0.44 of the diagonal).

Output: creature_000.vtp ... (vtkXMLPolyDataWriter: appended raw binary,
zlib, Float32 points rounded to multiples of 2^-14, Int32 connectivity, the
same triangles in every frame) and creature.pvd, the time series ParaView
opens (time = frame index).

Usage: pvpython make_creature.py [--motion walk|curl] [--out DIR] [--vertices N]
                                 [--frames F] [--check | --check-only]
(default DIR: creature, or creature-curl for the curl, beside this script). --check, after writing, reads the
sequence back and checks it: the same points count and triangles in every
frame, closed and manifold (vtkFeatureEdges), one piece, Euler
characteristic 2, positive triangle areas, no duplicate vertices, outward
(positive signed volume), no self-intersections (frame 0 must have none); it
prints triangle quality and how far the vertices move. --check-only checks
DIR without writing it. Exit status 1 when a check fails.
"""
import argparse
import math
import os
import sys
import time
import xml.etree.ElementTree as ET

import numpy as np

from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkImageData, vtkPolyData
from vtkmodules.vtkFiltersCore import (vtkCleanPolyData, vtkFeatureEdges, vtkFlyingEdges3D,
                                       vtkPolyDataConnectivityFilter, vtkQuadricDecimation,
                                       vtkTriangleFilter)
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter

DEFAULT_VERTICES = 4400   # with 36 frames: 2.9 MB (6000 vertices: 3.9 MB)
DEFAULT_FRAMES = 36
CURL_VERTICES = 3000      # with 24 frames: about 1.3 MB
CURL_FRAMES = 24

# ---------------------------------------------------------------------------
# The creature: y up, x forward (head at +x), z to its left; 4.2 units from
# tail to snout. Bones: (name, parent, pivot); a bone rotates about its pivot
# in its parent's frame (parents come first), the root 'hips' also bobs.
# ---------------------------------------------------------------------------

REAR_X, FRONT_X, LEG_Z = -0.72, 0.70, 0.29
NECK_BASE, HEAD_BASE = np.array([0.92, 1.10, 0.0]), np.array([1.30, 1.50, 0.0])
TAIL = [np.array([-1.00, 1.06, 0.0]), np.array([-1.38, 1.08, 0.0]),
        np.array([-1.74, 1.10, 0.0]), np.array([-2.04, 1.10, 0.0])]
EAR_BASE = {"l": np.array([1.36, 1.68, 0.10]), "r": np.array([1.36, 1.68, -0.10])}
EAR_SPLIT = 0.14   # the ear tips bend at this height along the ear

SHAPE = {
    "hips": (0.66, 0.31, 0.40), "chest": (0.68, 0.35, 0.45),   # torso ellipsoids' radii (x, y, z)
    "ear": (0.055, 0.15, 0.09), "ear_blend": 0.08,              # ear ellipsoid, thin in its x
    "tail": (0.12, 0.10, 0.09, 0.075),                          # tail radii at its four joints
    # cross-sections squashed to ellipses: factor along one axis
    "tail_flat": 0.65, "leg_flat": 0.8, "paw_flat": 0.8, "neck_flat": 0.8, "snout_flat": 0.85,
}


def _leg(side, end):
    """Joints of one leg (side l/r, end h(ind)/f(ront)): hip or shoulder,
    knee, ankle, toe."""
    x0 = REAR_X if end == "h" else FRONT_X
    z = LEG_Z * (1.0 if side == "l" else -1.0)
    return (np.array([x0, 0.88, z * 0.93]), np.array([x0 + 0.06, 0.50, z]),
            np.array([x0, 0.14, z]), np.array([x0 + 0.13, 0.07, z]))


def _rot(axis, degrees):
    axis = np.asarray(axis, float)
    axis = axis / np.linalg.norm(axis)
    a = math.radians(degrees)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(a) * k + (1.0 - math.cos(a)) * k @ k


def _ear_frame(side):
    """Rotation from an ear's own axes (those of its ellipsoid) to the body's:
    tilted outwards and backwards."""
    s = 1.0 if side == "l" else -1.0
    return _rot((0, 0, 1), 15.0) @ _rot((1, 0, 0), s * 25.0)


def _skeleton():
    bones = [("hips", None, (-0.20, 1.00, 0.0)), ("chest", "hips", (0.05, 1.02, 0.0))]
    for s in "lr":
        for e in "hf":
            hip, knee, ankle, _ = _leg(s, e)
            bones += [("thigh_" + s + e, "hips" if e == "h" else "chest", tuple(hip)),
                      ("shin_" + s + e, "thigh_" + s + e, tuple(knee)),
                      ("paw_" + s + e, "shin_" + s + e, tuple(ankle))]
    bones += [("neck", "chest", tuple(NECK_BASE)), ("head", "neck", tuple(HEAD_BASE))]
    for s in "lr":
        bones += [("ear_" + s, "head", tuple(EAR_BASE[s])),
                  ("eartip_" + s, "ear_" + s, tuple(EAR_BASE[s] + _ear_frame(s) @ np.array([0.0, EAR_SPLIT, 0.0])))]
    bones += [("tail1", "hips", tuple(TAIL[0])), ("tail2", "tail1", tuple(TAIL[1])),
              ("tail3", "tail2", tuple(TAIL[2]))]
    return bones


BONES = _skeleton()
BONE_INDEX = {b[0]: i for i, b in enumerate(BONES)}

# ---------------------------------------------------------------------------
# Signed distance functions (numpy; points as (n, 3) arrays)
# ---------------------------------------------------------------------------


def sd_round_cone(p, a, b, r1, r2):
    """Exact distance to the convex hull of the spheres (a, r1) and (b, r2)."""
    ba = b - a
    l2 = ba @ ba
    rr = r1 - r2
    a2 = l2 - rr * rr
    il2 = 1.0 / l2
    pa = p - a
    y = pa @ ba
    z = y - l2
    q = pa * l2 - y[:, None] * ba
    x2 = np.einsum("ij,ij->i", q, q)
    y2 = y * y * l2
    z2 = z * z * l2
    k = np.sign(rr) * rr * rr * x2
    d_b = np.sqrt(x2 + z2) * il2 - r2
    d_a = np.sqrt(x2 + y2) * il2 - r1
    d_s = (np.sqrt(x2 * a2 * il2) + y * rr) * il2 - r1
    return np.where(np.sign(z) * a2 * z2 > k, d_b, np.where(np.sign(y) * a2 * y2 < k, d_a, d_s))


def sd_squashed_cone(p, a, b, r1, r2, axis, factor):
    """A round cone squashed by factor along a coordinate axis about a: an
    elliptic cross-section."""
    if factor == 1.0:
        return sd_round_cone(p, a, b, r1, r2)
    q = p.copy()
    q[:, axis] = a[axis] + (q[:, axis] - a[axis]) / factor
    return sd_round_cone(q, a, b, r1, r2) * factor


def sd_ellipsoid(p, centre, radii, frame=None):
    """Distance estimate of an ellipsoid (exact on the surface, smooth); frame
    maps the ellipsoid's axes to the body's."""
    q = p - centre
    if frame is not None:
        q = q @ frame
    r = np.asarray(radii, float)
    k0 = np.linalg.norm(q / r, axis=1)
    k1 = np.linalg.norm(q / (r * r), axis=1)
    return k0 * (k0 - 1.0) / np.maximum(k1, 1e-12)


def smin(a, b, k):
    """Polynomial smooth minimum, blend radius k."""
    h = np.maximum(k - np.abs(a - b), 0.0) / k
    return np.minimum(a, b) - h * h * k * 0.25


FAR = 0.4   # distances are clamped to this, more than any blend radius


class Grid:
    """The points of a regular grid, x fastest (vtkImageData's order): a
    primitive is evaluated on the block of the grid near it only."""

    def __init__(self, xs, ys, zs):
        self.axes = (xs, ys, zs)
        self.shape = (len(zs), len(ys), len(xs))


def _clamped(p, lo, hi, sdf, *args):
    """sdf(p, *args) where p is within FAR of the box [lo, hi], FAR elsewhere
    (a primitive that far does not change the field near the surface)."""
    lo, hi = np.asarray(lo) - FAR, np.asarray(hi) + FAR
    if isinstance(p, Grid):
        out = np.full(p.shape, FAR)
        r = [(np.searchsorted(a, lo[i]), np.searchsorted(a, hi[i], "right")) for i, a in enumerate(p.axes)]
        xs, ys, zs = (a[r[i][0]:r[i][1]] for i, a in enumerate(p.axes))
        zz, yy, xx = np.meshgrid(zs, ys, xs, indexing="ij")
        if xx.size:
            sub = np.column_stack([xx.ravel(), yy.ravel(), zz.ravel()])
            out[r[2][0]:r[2][1], r[1][0]:r[1][1], r[0][0]:r[0][1]] = \
                np.minimum(sdf(sub, *args), FAR).reshape(zz.shape)
        return out.ravel()
    inside = np.all((p >= lo) & (p <= hi), axis=1)
    out = np.full(len(p), FAR)
    if inside.any():
        out[inside] = np.minimum(sdf(p[inside], *args), FAR)
    return out


def _cone(p, a, b, r1, r2, axis, factor):
    a, b = np.asarray(a, float), np.asarray(b, float)
    r = max(r1, r2)
    return _clamped(p, np.minimum(a, b) - r, np.maximum(a, b) + r, sd_squashed_cone, a, b, r1, r2, axis, factor)


def _ellipsoid(p, centre, radii, frame=None):
    centre = np.asarray(centre, float)
    r = max(radii)
    return _clamped(p, centre - r, centre + r, sd_ellipsoid, centre, radii, frame)


def primitives(p):
    """{bone: signed distance of p to the bone's primitives} (p: an (n, 3)
    array or a Grid); the ear tips are part of the ears here."""
    d = {"hips": _ellipsoid(p, (-0.48, 1.00, 0.0), SHAPE["hips"]),
         "chest": _ellipsoid(p, (0.42, 1.03, 0.0), SHAPE["chest"])}
    for s in "lr":
        for e in "hf":
            hip, knee, ankle, toe = _leg(s, e)
            r0 = 0.14 if e == "h" else 0.12
            d["thigh_" + s + e] = _cone(p, hip, knee, r0, 0.075, 2, SHAPE["leg_flat"])
            d["shin_" + s + e] = _cone(p, knee, ankle, 0.075, 0.06, 2, SHAPE["leg_flat"])
            d["paw_" + s + e] = _cone(p, ankle, toe, 0.062, 0.055, 1, SHAPE["paw_flat"])
    d["neck"] = _cone(p, NECK_BASE, HEAD_BASE, 0.21, 0.13, 2, SHAPE["neck_flat"])
    d["head"] = smin(_ellipsoid(p, (1.42, 1.56, 0.0), (0.25, 0.18, 0.17)),
                     _cone(p, (1.52, 1.53, 0.0), (1.80, 1.45, 0.0), 0.12, 0.07, 1, SHAPE["snout_flat"]), 0.06)
    for s in "lr":
        centre = EAR_BASE[s] + _ear_frame(s) @ np.array([0.0, 0.12, 0.0])
        d["ear_" + s] = _ellipsoid(p, centre, SHAPE["ear"], _ear_frame(s))
    r = SHAPE["tail"]
    for i in range(3):
        d["tail%d" % (i + 1)] = _cone(p, TAIL[i], TAIL[i + 1], r[i], r[i + 1], 1, SHAPE["tail_flat"])
    return d


def field(p):
    """The creature's implicit function, < 0 inside."""
    d = primitives(p)
    f = smin(d["hips"], d["chest"], 0.30)
    for s in "lr":
        for e in "hf":
            leg = smin(smin(d["thigh_" + s + e], d["shin_" + s + e], 0.04), d["paw_" + s + e], 0.04)
            f = smin(f, leg, 0.10)
    head = smin(smin(d["head"], d["ear_l"], SHAPE["ear_blend"]), d["ear_r"], SHAPE["ear_blend"])
    f = smin(f, smin(d["neck"], head, 0.08), 0.12)
    tail = smin(smin(d["tail1"], d["tail2"], 0.04), d["tail3"], 0.04)
    return smin(f, tail, 0.10)


def bone_distances(p):
    """Distance of p to each bone's part of the body, for the skin weights:
    the primitives, with each ear split at EAR_SPLIT into base and tip."""
    d = primitives(p)
    for s in "lr":
        y = ((p - EAR_BASE[s]) @ _ear_frame(s))[:, 1]
        ear = d["ear_" + s]
        d["eartip_" + s] = ear + 2.0 * np.maximum(0.0, EAR_SPLIT - y)
        d["ear_" + s] = ear + 2.0 * np.maximum(0.0, y - EAR_SPLIT)
    return d


def project(p, steps=3):
    """Steps onto the zero set of the field along its gradient at p (Newton
    with the gradient held: the points are close to the surface already)."""
    g = np.empty_like(p)
    for i in range(3):
        e = np.zeros(3)
        e[i] = 1e-5
        g[:, i] = (field(p + e) - field(p - e)) / 2e-5
    g /= np.maximum(np.einsum("ij,ij->i", g, g), 1e-12)[:, None]
    for _ in range(steps):
        p = p - field(p)[:, None] * g
    return p


# ---------------------------------------------------------------------------
# Mesh helpers
# ---------------------------------------------------------------------------

def cell_array(triangles):
    """Triangles as a vtkCellArray with 32-bit storage (the XML writer writes
    the storage type: Int32)."""
    cells = vtkCellArray()
    offsets = np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int64)
    cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                  numpy_to_vtkIdTypeArray(np.ascontiguousarray(triangles, dtype=np.int64).ravel(), deep=True))
    cells.ConvertTo32BitStorage()
    return cells


def arrays(pd):
    """(points as float64, triangles as int64) of a triangle vtkPolyData."""
    points = vtk_to_numpy(pd.GetPoints().GetData()).astype(np.float64)
    polys = pd.GetPolys()
    offsets = vtk_to_numpy(polys.GetOffsetsArray())
    if not np.all(np.diff(offsets) == 3):
        raise ValueError("not a triangle mesh")
    return points, vtk_to_numpy(polys.GetConnectivityArray()).reshape(-1, 3).astype(np.int64)


def edges_of(triangles):
    e = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    return np.unique(np.sort(e, axis=1), axis=0)


def one_rings(triangles, n):
    """(neighbour, start): the neighbours of vertex v are
    neighbour[start[v]:start[v + 1]]."""
    e = edges_of(triangles)
    e = np.concatenate([e, e[:, ::-1]])
    e = e[np.lexsort((e[:, 1], e[:, 0]))]
    return e[:, 1], np.searchsorted(e[:, 0], np.arange(n + 1))


def triangle_angles(points, triangles):
    """(m, 3) interior angles, degrees."""
    a, b, c = (points[triangles[:, i]] for i in range(3))
    return np.degrees(np.column_stack([_angle_at(a, b, c), _angle_at(b, c, a), _angle_at(c, a, b)]))


def _angle_at(p, q, r):
    x, y = q - p, r - p
    c = np.einsum("ij,ij->i", x, y) / np.maximum(np.linalg.norm(x, axis=1) * np.linalg.norm(y, axis=1), 1e-300)
    return np.arccos(np.clip(c, -1.0, 1.0))


def signed_volume(points, triangles):
    a, b, c = (points[triangles[:, i]] for i in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def face_normals(points, triangles):
    a, b, c = (points[triangles[:, i]] for i in range(3))
    return np.cross(b - a, c - a)


def vertex_normals(points, triangles):
    fn = face_normals(points, triangles)
    n = np.zeros_like(points)
    for i in range(3):
        n += np.column_stack([np.bincount(triangles[:, i], fn[:, j], len(points)) for j in range(3)])
    return n / np.linalg.norm(n, axis=1)[:, None]


def half_edge_pairs(triangles):
    """Every edge of a closed, consistently oriented mesh as its two half
    edges: (u, v, t0, t1, c, d) with u -> v in triangle t0 = (u, v, c) and
    v -> u in t1 = (v, u, d); None if some edge is not shared by exactly two
    triangles in opposite directions."""
    n = int(triangles.max()) + 1
    u = triangles.ravel()
    v = triangles[:, [1, 2, 0]].ravel()
    opp = triangles[:, [2, 0, 1]].ravel()
    tri = np.repeat(np.arange(len(triangles)), 3)
    key = np.minimum(u, v) * n + np.maximum(u, v)
    order = np.argsort(key * 2 + (u > v), kind="stable")
    if len(order) % 2:
        return None
    h0, h1 = order[0::2], order[1::2]
    if not (np.all(key[h0] == key[h1]) and np.all(u[h0] == v[h1]) and np.all(v[h0] == u[h1])):
        return None
    if len(h0) > 1 and np.any(key[h0][1:] == key[h0][:-1]):
        return None
    return u[h0], v[h0], tri[h0], tri[h1], opp[h0], opp[h1]


# ---------------------------------------------------------------------------
# Rest mesh
# ---------------------------------------------------------------------------

def contour(spacing):
    """The zero set of the field on a grid, largest piece, triangles."""
    lo = np.array([-2.20, -0.06, -0.62])
    hi = np.array([1.98, 2.02, 0.62])
    dims = np.ceil((hi - lo) / spacing).astype(int) + 1
    xs = [lo[i] + spacing * np.arange(dims[i]) for i in range(3)]
    image = vtkImageData()
    image.SetDimensions(*dims)
    image.SetOrigin(*lo)
    image.SetSpacing(spacing, spacing, spacing)
    image.GetPointData().SetScalars(numpy_to_vtk(field(Grid(*xs)), deep=True))
    iso = vtkFlyingEdges3D()
    iso.SetInputData(image)
    iso.SetValue(0, 0.0)
    iso.ComputeNormalsOff()
    iso.ComputeGradientsOff()
    iso.ComputeScalarsOff()
    largest = vtkPolyDataConnectivityFilter()
    largest.SetInputConnection(iso.GetOutputPort())
    largest.SetExtractionModeToLargestRegion()
    tri = vtkTriangleFilter()
    tri.SetInputConnection(largest.GetOutputPort())
    clean = vtkCleanPolyData()
    clean.SetInputConnection(tri.GetOutputPort())
    clean.PointMergingOn()
    clean.SetTolerance(0.0)
    clean.Update()
    return clean.GetOutput()


def decimate(pd, vertices):
    dec = vtkQuadricDecimation()
    dec.SetInputData(pd)
    dec.SetTargetReduction(max(0.0, min(0.99, 1.0 - (2.0 * vertices - 4.0) / pd.GetNumberOfPolys())))
    dec.VolumePreservationOn()
    dec.Update()
    return arrays(dec.GetOutput())


def flip_edges(points, triangles, max_dihedral=25.0):
    """Delaunay flips: an edge whose two opposite angles sum to more than 180
    degrees is flipped when its triangles are nearly coplanar (normals within
    max_dihedral), the new edge is not there yet, no vertex drops to valence 3
    and the new triangles face the same way. Passes until none is left, a
    triangle in at most one flip a pass. Returns the new triangles."""
    triangles = triangles.copy()
    n = len(points)
    cos_max = math.cos(math.radians(max_dihedral))
    for _ in range(50):
        u, v, t0, t1, c, d = half_edge_pairs(triangles)
        pu, pv, pc, pd = points[u], points[v], points[c], points[d]
        n0 = np.cross(pv - pu, pc - pu)       # t0 = (u, v, c)
        n1 = np.cross(pu - pv, pd - pv)       # t1 = (v, u, d)
        m0 = np.cross(pd - pc, pv - pc)       # new t0 = (c, d, v)
        m1 = np.cross(pc - pd, pu - pd)       # new t1 = (d, c, u)
        ref = n0 + n1
        excess = _angle_at(pc, pu, pv) + _angle_at(pd, pu, pv) - math.pi
        ok = ((excess > 1e-9)
              & (np.einsum("ij,ij->i", n0, n1) >= cos_max * np.linalg.norm(n0, axis=1) * np.linalg.norm(n1, axis=1))
              & (np.einsum("ij,ij->i", m0, ref) > 0) & (np.einsum("ij,ij->i", m1, ref) > 0) & (c != d))
        existing = set((np.minimum(u, v) * n + np.maximum(u, v)).tolist())
        valence = np.bincount(np.concatenate([u, v]), minlength=n)
        used = np.zeros(len(triangles), bool)
        done = 0
        for e in np.flatnonzero(ok)[np.argsort(-excess[ok], kind="stable")]:
            a, b, x, y, s, t = int(u[e]), int(v[e]), int(c[e]), int(d[e]), int(t0[e]), int(t1[e])
            k = min(x, y) * n + max(x, y)
            if used[s] or used[t] or k in existing or valence[a] <= 3 or valence[b] <= 3:
                continue
            triangles[s] = (x, y, b)
            triangles[t] = (y, x, a)
            used[s] = used[t] = True
            existing.add(k)
            existing.discard(min(a, b) * n + max(a, b))
            valence[[a, b]] -= 1
            valence[[x, y]] += 1
            done += 1
        if not done:
            break
    return triangles


def relax(points, triangles, rate=0.5):
    """One step of tangential relaxation towards the area-weighted centroid
    of the one-ring, then projection onto the implicit surface."""
    n = len(points)
    a, b, c = (points[triangles[:, i]] for i in range(3))
    fn = np.cross(b - a, c - a)
    area = 0.5 * np.linalg.norm(fn, axis=1)
    weighted = (a + b + c) / 3.0 * area[:, None]
    acc, normal, wsum = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n)
    for i in range(3):
        t = triangles[:, i]
        wsum += np.bincount(t, area, n)
        for j in range(3):
            acc[:, j] += np.bincount(t, weighted[:, j], n)
            normal[:, j] += np.bincount(t, fn[:, j], n)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    move = acc / wsum[:, None] - points
    move -= np.einsum("ij,ij->i", move, normal)[:, None] * normal
    return project(points + rate * move)


def renumber(points, triangles):
    """Vertices in breadth-first order over the mesh from the rearmost one
    (the tail's tip), neighbours in order of x; each triangle starting at its
    largest index, the triangles sorted. Neighbouring entries are then close,
    which zlib packs about 10% smaller, and the order depends on the mesh
    alone."""
    n = len(points)
    rank = np.empty(n, np.int64)
    rank[np.lexsort((points[:, 2], points[:, 1], points[:, 0]))] = np.arange(n)
    neighbour, start = one_rings(triangles, n)
    order = [int(np.argmin(rank))]
    seen = np.zeros(n, bool)
    seen[order[0]] = True
    head = 0
    while head < len(order):
        v = order[head]
        head += 1
        ring = neighbour[start[v]:start[v + 1]]
        for w in ring[np.argsort(rank[ring])].tolist():
            if not seen[w]:
                seen[w] = True
                order.append(w)
    if len(order) != n:
        raise RuntimeError("the rest mesh is not connected")
    order = np.array(order)
    new = np.empty(n, np.int64)
    new[order] = np.arange(n)
    t = new[triangles]
    t = np.take_along_axis(t, (np.argmax(t, axis=1)[:, None] + np.arange(3)) % 3, axis=1)
    return points[order], t[np.lexsort((t[:, 2], t[:, 1], t[:, 0]))]


def rest_mesh(vertices, spacing=0.02):
    """The rest shape, remeshed: (points, triangles), outward oriented."""
    points, triangles = decimate(contour(spacing), vertices)
    if signed_volume(points, triangles) < 0:
        triangles = triangles[:, ::-1].copy()
    points = project(points)
    for _ in range(8):
        triangles = flip_edges(points, triangles)
        points = relax(relax(points, triangles), triangles)
    return renumber(points, flip_edges(points, triangles))


# ---------------------------------------------------------------------------
# Skinning and the walk
# ---------------------------------------------------------------------------

SOFTNESS = 0.03   # soft minimum of the bones' distances (model units)
SMOOTHING = 8     # weight-smoothing passes over the one-rings

# Amplitudes of the walk, degrees (bob: model units).
GAIT = {"hips_pitch": 2.0, "hips_roll": 2.5, "bob": 0.03,
        "chest_yaw": 7.0, "chest_pitch": 5.0,
        "neck_yaw": 10.0, "neck_pitch": 12.0, "head_pitch": 8.0,
        "ear_swing": 12.0, "ear_flap": 18.0, "ear_flop": 40.0,
        "swing_h": 32.0, "swing_f": 28.0,                        # hip / shoulder swing
        "knee_h": 80.0, "knee_f": 75.0,                          # knee bend in the swing phase
        "abduct": 6.0, "thigh_twist": 14.0, "shin_twist": 10.0, "paw": 0.6, "paw_swing": 10.0,
        "tail_yaw": 16.0, "tail_pitch": 6.0, "tail_twist": 20.0}

# The thighs' muscles: bump height, radius, place along the thigh (0 hip, 1 knee).
MUSCLE = {"amplitude": 0.09, "radius": 0.18, "at": 0.55}


def skin_weights(points, triangles):
    """(n, bones) weights, rows summing to 1: a soft minimum of the distances
    to each bone's part (cut off smoothly at 6 x SOFTNESS), then averaged over
    the one-rings SMOOTHING times."""
    d = bone_distances(points)
    dist = np.column_stack([d[name] for name, _, _ in BONES])
    x = (dist - dist.min(axis=1, keepdims=True)) / SOFTNESS
    w = np.maximum(np.exp(-x) - math.exp(-6.0), 0.0)
    w /= w.sum(axis=1, keepdims=True)
    neighbour, start = one_rings(triangles, len(points))
    degree = np.diff(start).astype(float)[:, None]
    for _ in range(SMOOTHING):
        w = 0.5 * w + 0.5 * np.add.reduceat(w[neighbour], start[:-1], axis=0) / degree
    return w / w.sum(axis=1, keepdims=True)


def muscles(points, triangles, weights):
    """{thigh bone: (n, 3) rest-pose displacement of its muscle at full
    contraction}: a smooth bump along the normal, behind the rear thighs and
    in front of the front ones, confined to the thigh by its skin weight."""
    normals = vertex_normals(points, triangles)
    out = {}
    for s in "lr":
        for e in "hf":
            hip, knee, _, _ = _leg(s, e)
            at = MUSCLE["at"]
            r0 = 0.14 if e == "h" else 0.12
            direction = np.array([-1.0 if e == "h" else 1.0, 0.0, 0.6 if s == "l" else -0.6])
            centre = hip + at * (knee - hip) + (r0 + at * (0.075 - r0)) * direction / np.linalg.norm(direction)
            x = np.einsum("ij,ij->i", points - centre, points - centre) / MUSCLE["radius"] ** 2
            profile = np.maximum(1.0 - x, 0.0) ** 2 * weights[:, BONE_INDEX["thigh_" + s + e]]
            out["thigh_" + s + e] = MUSCLE["amplitude"] * profile[:, None] * normals
    return out


def _smoothstep(a, b, x):
    t = min(1.0, max(0.0, (x - a) / (b - a)))
    return t * t * (3.0 - 2.0 * t)


def pose(frame, frames):
    """Frame k of the walk: ({bone: [(axis, degrees), ...]}, the root's
    offset, {thigh: muscle contraction 0..1}). The rotations are about the
    bone's pivot in its parent's frame, the last applied first (the twists,
    about the bone's rest axis, come last). Two cycles over the sequence,
    faded in from the rest pose over the first sixth."""
    g = GAIT
    env = _smoothstep(0.0, frames / 6.0, frame)
    ph = 4.0 * math.pi * frame / frames

    def S(degrees, shift=0.0, mult=1.0):
        return env * degrees * math.sin(mult * ph + shift)
    r = {"hips": [((0, 0, 1), S(g["hips_pitch"], 0.5)), ((1, 0, 0), S(g["hips_roll"]))],
         "chest": [((0, 1, 0), S(g["chest_yaw"])), ((0, 0, 1), S(g["chest_pitch"], 0.0, 2.0))],
         "neck": [((0, 1, 0), S(g["neck_yaw"], 0.8)), ((0, 0, 1), S(g["neck_pitch"], 0.0, 2.0))],
         "head": [((0, 0, 1), S(-g["head_pitch"], 0.7, 2.0))]}
    flex = {}
    for side, sgn in (("l", 1.0), ("r", -1.0)):
        r["ear_" + side] = [((0, 0, 1), S(g["ear_swing"], 1.0)), ((1, 0, 0), sgn * S(g["ear_flap"], 0.3, 2.0))]
        r["eartip_" + side] = [(tuple(_ear_frame(side)[:, 2]), S(g["ear_flop"], 0.5 + 0.4 * sgn, 2.0))]
        for end, offset in (("h", 0.0), ("f", 0.25)):   # walk: left hind, left fore, right hind, right fore
            swing, bend = g["swing_" + end], g["knee_" + end]
            psi = ph - 2.0 * math.pi * (offset + (0.5 if side == "r" else 0.0))
            lift = env * ((1.0 + math.cos(psi)) / 2.0) ** 2     # the swing phase: leg moving forwards
            hip, knee, ankle, _ = _leg(side, end)
            r["thigh_" + side + end] = [((0, 0, 1), env * swing * math.sin(psi)),
                                        ((1, 0, 0), sgn * g["abduct"] * lift),
                                        (tuple(knee - hip), env * g["thigh_twist"] * math.cos(psi))]
            r["shin_" + side + end] = [((0, 0, 1), -bend * lift),
                                       (tuple(ankle - knee), env * g["shin_twist"] * math.sin(psi))]
            r["paw_" + side + end] = [((0, 0, 1), -g["paw"] * bend * lift + env * g["paw_swing"] * math.sin(psi))]
            flex["thigh_" + side + end] = lift
    for i in range(3):
        r["tail%d" % (i + 1)] = [((0, 1, 0), S(g["tail_yaw"], -0.8 * i)),
                                 ((0, 0, 1), S(g["tail_pitch"], -0.5 * i, 2.0)),
                                 (tuple(TAIL[i + 1] - TAIL[i]), S(g["tail_twist"], 1.2 - 0.6 * i))]
    return r, np.array([0.0, env * g["bob"] * math.sin(2.0 * ph), 0.0]), flex


# The curl (--motion curl): the creature lies down, curls its neck and tail to
# one side and is squashed to SQUASH of its height (its width growing so that
# the volume stays), monotonically from the rest pose (frame 0) to the last
# frame: poses far apart, with a deformation no bone explains, the hard case
# of issue 14 (a consistent medial mesh against a per-frame one).
CURL = {"thigh_h": 30.0, "shin_h": -85.0, "paw_h": 30.0,      # hind legs fold under
        "thigh_f": 50.0, "shin_f": -60.0, "paw_f": 20.0,      # fore legs reach forward
        "chest_yaw": 22.0, "neck_yaw": 40.0, "neck_pitch": -15.0, "head_yaw": 25.0,
        "tail_yaw": -35.0, "tail_pitch": -8.0, "drop": 0.42}
SQUASH = 0.6


def curl_pose(frame, frames):
    """Frame k of the curl, in the form of pose(): its amount t goes from 0
    (rest) to 1 (curled and squashed) over the frames, smoothly."""
    c = CURL
    t = _smoothstep(0.0, max(frames - 1, 1), frame)
    r = {"chest": [((0, 1, 0), t * c["chest_yaw"])],
         "neck": [((0, 1, 0), t * c["neck_yaw"]), ((0, 0, 1), t * c["neck_pitch"])],
         "head": [((0, 1, 0), t * c["head_yaw"])]}
    flex = {}
    for side in "lr":
        for end in "hf":
            r["thigh_" + side + end] = [((0, 0, 1), t * c["thigh_" + end])]
            r["shin_" + side + end] = [((0, 0, 1), t * c["shin_" + end])]
            r["paw_" + side + end] = [((0, 0, 1), t * c["paw_" + end])]
            flex["thigh_" + side + end] = t
    for i in range(3):
        r["tail%d" % (i + 1)] = [((0, 1, 0), t * c["tail_yaw"]), ((0, 0, 1), t * c["tail_pitch"])]
    return r, np.array([0.0, -t * c["drop"], 0.0]), flex


def squashed(points, amount):
    """The posed points squashed towards their lowest point to 1 - amount *
    (1 - SQUASH) of their height, widened by the inverse square root about
    their centre (volume kept): an affine map, so no new self-intersection."""
    h = 1.0 - amount * (1.0 - SQUASH)
    low = points[:, 1].min()
    centre = points.mean(axis=0)
    out = points.copy()
    out[:, 1] = low + (points[:, 1] - low) * h
    for axis in (0, 2):
        out[:, axis] = centre[axis] + (points[:, axis] - centre[axis]) / math.sqrt(h)
    return out


def bone_transforms(rotations, offset):
    """(bones, 3, 3) rotations and (bones, 3) translations, rest coordinates
    to posed."""
    R = np.empty((len(BONES), 3, 3))
    t = np.empty((len(BONES), 3))
    for i, (name, parent, pivot) in enumerate(BONES):
        local = np.eye(3)
        for axis, degrees in rotations.get(name, []):
            local = local @ _rot(axis, degrees)
        pivot = np.asarray(pivot)
        lt = pivot - local @ pivot
        if parent is None:
            R[i], t[i] = local, lt + offset
        else:
            j = BONE_INDEX[parent]
            R[i], t[i] = R[j] @ local, R[j] @ lt + t[j]
    return R, t


def posed(points, weights, bulges, frame, frames, motion="walk"):
    """Frame k: the muscles' bulges added to the rest pose, then linear-blend
    skinning (and, for the curl, the squash)."""
    rotations, offset, flex = (pose if motion == "walk" else curl_pose)(frame, frames)
    R, t = bone_transforms(rotations, offset)
    points = points + sum(flex[name] * bump for name, bump in sorted(bulges.items()))
    A = (weights @ R.reshape(len(BONES), 9)).reshape(-1, 3, 3)
    skinned = np.einsum("nij,nj->ni", A, points) + weights @ t
    if motion == "walk":
        return skinned
    return squashed(skinned, _smoothstep(0.0, max(frames - 1, 1), frame))


# ---------------------------------------------------------------------------
# Output
# ---------------------------------------------------------------------------

QUANTUM = 2.0 ** -14   # the points are rounded to multiples of this


def frame_name(k):
    return "creature_%03d.vtp" % k


def write_frame(path, points, cells):
    """One frame: appended raw binary, zlib. The points are Float32, rounded to
    multiples of QUANTUM (6.1e-5, 1.4e-5 of the bounding-box diagonal): their
    low mantissa bits are then zero and zlib packs them 30% smaller."""
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk((np.round(points / QUANTUM) * QUANTUM).astype(np.float32), deep=True))
    pd.SetPoints(pts)
    pd.SetPolys(cells)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(pd)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.SetCompressorTypeToZLib()
    w.SetCompressionLevel(6)     # level 9 is 15x slower for 0.4%
    w.SetHeaderTypeToUInt32()
    if not w.Write():
        raise RuntimeError("could not write " + path)


MOTIONS = {"walk": "a walking creature, made by Data/make_creature.py",
           "curl": "a creature lying down, curling and squashed: the curl motion of "
                   "Data/make_creature.py"}


def write_pvd(path, frames, motion="walk"):
    with open(path, "w", newline="\n") as f:
        f.write('<?xml version="1.0"?>\n')
        f.write("<!-- %s -->\n" % MOTIONS[motion])
        f.write('<VTKFile type="Collection" version="1.0" byte_order="LittleEndian">\n  <Collection>\n')
        for k in range(frames):
            f.write('    <DataSet timestep="%d" part="0" file="%s"/>\n' % (k, frame_name(k)))
        f.write("  </Collection>\n</VTKFile>\n")


def generate(out, vertices, frames, motion="walk"):
    """Writes the sequence to out; returns (vertices, triangles)."""
    points, triangles = rest_mesh(vertices)
    weights = skin_weights(points, triangles)
    bulges = muscles(points, triangles, weights)
    cells = cell_array(triangles)
    os.makedirs(out, exist_ok=True)
    for old in sorted(os.listdir(out)):
        if old.startswith("creature_") and old.endswith(".vtp"):
            os.remove(os.path.join(out, old))
    for k in range(frames):
        write_frame(os.path.join(out, frame_name(k)),
                    posed(points, weights, bulges, k, frames, motion), cells)
    write_pvd(os.path.join(out, "creature.pvd"), frames, motion)
    return len(points), len(triangles)


# ---------------------------------------------------------------------------
# Checks of a written sequence
# ---------------------------------------------------------------------------

def read_sequence(out):
    """[(time, points, triangles, vtkPolyData)] of out/creature.pvd."""
    frames = []
    for ds in ET.parse(os.path.join(out, "creature.pvd")).getroot().iter("DataSet"):
        r = vtkXMLPolyDataReader()
        r.SetFileName(os.path.join(out, ds.get("file")))
        r.Update()
        pd = r.GetOutput()
        if pd.GetNumberOfVerts() or pd.GetNumberOfLines() or pd.GetNumberOfStrips():
            raise ValueError(ds.get("file") + ": cells other than polygons")
        points, triangles = arrays(pd)
        frames.append((float(ds.get("timestep")), points, triangles, pd))
    return frames


def vertex_fans(triangles):
    """The number of triangle fans around each vertex (1 on a 2-manifold
    everywhere), as the cycles of 'next half edge around the same origin'."""
    m = len(triangles)
    n = int(triangles.max()) + 1
    he = np.arange(3 * m)                      # half edge 3t+i: triangles[t, i] -> triangles[t, i+1]
    origin = triangles.ravel()
    target = triangles[:, [1, 2, 0]].ravel()
    directed = origin * n + target
    order = np.argsort(directed)
    twin = order[np.searchsorted(directed[order], target * n + origin)]
    nxt = twin[(he // 3) * 3 + (he % 3 + 2) % 3]   # twin of the half edge coming into the origin
    label, step = he.copy(), nxt.copy()
    for _ in range(int(math.ceil(math.log2(max(2, 3 * m)))) + 1):
        label = np.minimum(label, label[step])
        step = step[step]
    return np.bincount(origin[label == he], minlength=n)


def _orient(a, b, c, d):
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)


def _segment_hits(points, seg, tri):
    """Whether each segment crosses the interior of its triangle."""
    p, q = points[seg[:, 0]], points[seg[:, 1]]
    a, b, c = points[tri[:, 0]], points[tri[:, 1]], points[tri[:, 2]]
    dp, dq = _orient(a, b, c, p), _orient(a, b, c, q)
    s1, s2, s3 = _orient(p, q, a, b), _orient(p, q, b, c), _orient(p, q, c, a)
    return (dp * dq < 0) & (((s1 > 0) & (s2 > 0) & (s3 > 0)) | ((s1 < 0) & (s2 < 0) & (s3 < 0)))


def self_intersections(points, triangles, chunk=2000000):
    """The number of intersecting pairs of triangles: pairs sharing no vertex
    where an edge of one crosses the other, and pairs sharing one vertex where
    the opposite edge of one crosses the other (pairs sharing an edge: see the
    fold angle). Sweep along x, bounding boxes, exact orientation tests."""
    lo = points[triangles].min(axis=1)
    hi = points[triangles].max(axis=1)
    order = np.argsort(lo[:, 0], kind="stable")
    lo, hi, tri = lo[order], hi[order], triangles[order]
    end = np.searchsorted(lo[:, 0], hi[:, 0], side="right")
    counts = np.maximum(end - np.arange(len(tri)) - 1, 0)
    starts = np.cumsum(counts) - counts
    total = int(counts.sum())
    hits = 0
    for c0 in range(0, total, chunk):
        idx = np.arange(c0, min(total, c0 + chunk))
        i = np.searchsorted(starts, idx, side="right") - 1
        j = i + 1 + (idx - starts[i])
        keep = np.all((lo[i] <= hi[j]) & (lo[j] <= hi[i]), axis=1)
        A, B = tri[i[keep]], tri[j[keep]]
        shared = A[:, :, None] == B[:, None, :]
        nshared = shared.sum(axis=(1, 2))
        A0, B0 = A[nshared == 0], B[nshared == 0]
        hit = np.zeros(len(A0), bool)
        for e in ((0, 1), (1, 2), (2, 0)):
            hit |= _segment_hits(points, A0[:, e], B0) | _segment_hits(points, B0[:, e], A0)
        hits += int(np.count_nonzero(hit))
        one = nshared == 1
        A1, B1, S1 = A[one], B[one], shared[one]
        ia = np.argmax(S1.any(axis=2), axis=1)
        ib = np.argmax(S1.any(axis=1), axis=1)
        r = np.arange(len(A1))
        ea = np.column_stack([A1[r, (ia + 1) % 3], A1[r, (ia + 2) % 3]])
        eb = np.column_stack([B1[r, (ib + 1) % 3], B1[r, (ib + 2) % 3]])
        hits += int(np.count_nonzero(_segment_hits(points, ea, B1) | _segment_hits(points, eb, A1)))
    return hits


def check(out):
    """Checks the sequence in out, prints what it finds; True when it passes."""
    t_start = time.time()
    frames = read_sequence(out)
    problems = []

    def need(ok, what):
        if not ok:
            problems.append(what)
    times, p0, tri0 = [f[0] for f in frames], frames[0][1], frames[0][2]
    need(len(frames) >= 2, "fewer than 2 frames")
    need(times == [float(k) for k in range(len(frames))], "time steps are not 0, 1, 2, ...")
    for k, (_, p, t, _) in enumerate(frames):
        need(p.shape == p0.shape, "frame %d: %d points, frame 0 has %d" % (k, len(p), len(p0)))
        need(t.shape == tri0.shape and np.array_equal(t, tri0), "frame %d: other triangles than frame 0" % k)
    if problems:
        print("check FAILED: " + "; ".join(problems))
        return False
    nv, nt = len(p0), len(tri0)
    ne = len(edges_of(tri0))
    euler = nv - ne + nt
    need(euler == 2, "Euler characteristic %d" % euler)
    pairs = half_edge_pairs(tri0)
    need(pairs is not None, "some edge is not shared by two oppositely oriented triangles")
    if pairs is not None:
        fans = vertex_fans(tri0)
        need(np.all(fans == 1), "%d vertices are not manifold or unused" % np.count_nonzero(fans != 1))
    conn = vtkPolyDataConnectivityFilter()
    conn.SetInputData(frames[0][3])
    conn.SetExtractionModeToAllRegions()
    conn.Update()
    pieces = conn.GetNumberOfExtractedRegions()
    need(pieces == 1, "%d connected pieces" % pieces)
    diag = float(np.linalg.norm(p0.max(axis=0) - p0.min(axis=0)))
    min_area, min_angle, max_angle, max_fold = np.inf, 180.0, 0.0, 0.0
    min_volume, bad_edges, intersecting = np.inf, 0, []
    for k, (_, p, t, pd) in enumerate(frames):
        fe = vtkFeatureEdges()
        fe.SetInputData(pd)
        fe.BoundaryEdgesOn()
        fe.NonManifoldEdgesOn()
        fe.FeatureEdgesOff()
        fe.ManifoldEdgesOff()
        fe.Update()
        bad_edges += fe.GetOutput().GetNumberOfCells()
        fn = face_normals(p, t)
        area = 0.5 * np.linalg.norm(fn, axis=1)
        ang = triangle_angles(p, t)
        min_area = min(min_area, float(area.min() / area.mean()))
        min_angle, max_angle = min(min_angle, float(ang.min())), max(max_angle, float(ang.max()))
        if pairs is not None:
            n0, n1 = fn[pairs[2]], fn[pairs[3]]
            cos = np.einsum("ij,ij->i", n0, n1) / np.maximum(
                np.linalg.norm(n0, axis=1) * np.linalg.norm(n1, axis=1), 1e-300)
            max_fold = max(max_fold, float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))).max()))
        min_volume = min(min_volume, signed_volume(p, t))
        need(len(np.unique(p, axis=0)) == len(p), "frame %d: duplicate vertices" % k)
        intersecting.append(self_intersections(p, t))
    need(bad_edges == 0, "%d boundary or non-manifold edges (vtkFeatureEdges)" % bad_edges)
    need(min_area > 0, "a triangle of zero area")
    need(min_volume > 0, "signed volume %.4g: not outward oriented" % min_volume)
    need(max_fold < 150.0, "adjacent triangles fold by %.0f degrees" % max_fold)
    need(intersecting[0] == 0, "frame 0 intersects itself (%d pairs of triangles)" % intersecting[0])
    rest_ang = triangle_angles(p0, tri0)
    e = edges_of(tri0)
    length = np.linalg.norm(p0[e[:, 0]] - p0[e[:, 1]], axis=1)
    disp = np.array([np.linalg.norm(f[1] - p0, axis=1).max() for f in frames]) / diag
    print("%s: %d frames of %d vertices, %d triangles, %d edges: the same in every frame; Euler "
          "characteristic %d, %d piece(s), 2-manifold, boundary + non-manifold edges (vtkFeatureEdges, "
          "all frames) %d" % (out, len(frames), nv, nt, ne, euler, pieces, bad_edges))
    print("bounding-box diagonal of frame 0 %.4f; edge lengths %.4f .. %.4f (mean %.4f)"
          % (diag, length.min(), length.max(), length.mean()))
    print("triangle angles: frame 0 %.1f .. %.1f degrees (%d triangles with one under 25), all frames "
          "%.1f .. %.1f; largest fold between neighbours %.1f degrees"
          % (rest_ang.min(), rest_ang.max(), np.count_nonzero(rest_ang.min(axis=1) < 25), min_angle,
             max_angle, max_fold))
    print("smallest triangle area / mean area, all frames %.3f; signed volume: frame 0 %.4f, smallest %.4f"
          % (min_area, signed_volume(p0, tri0), min_volume))
    print("self-intersecting pairs of triangles per frame: %s" % " ".join(str(x) for x in intersecting))
    print("max vertex displacement from frame 0 / diagonal, per frame: %s" % " ".join("%.3f" % x for x in disp))
    print("check %s (%.1f s)" % ("passed" if not problems else "FAILED: " + "; ".join(problems),
                                 time.time() - t_start))
    return not problems


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description="Writes an animated closed triangle mesh of a walking "
                                 "four-legged creature (creature.pvd + creature_NNN.vtp).")
    ap.add_argument("--motion", choices=sorted(MOTIONS), default="walk",
                    help="walk (Data/creature) or curl (Data/creature-curl); default %(default)s")
    ap.add_argument("--out", help="output folder (default: creature or creature-curl beside "
                    "this script)")
    ap.add_argument("--vertices", type=int, help="about this many vertices (default %d for the "
                    "walk, %d for the curl)" % (DEFAULT_VERTICES, CURL_VERTICES))
    ap.add_argument("--frames", type=int, help="frames (default %d for the walk, %d for the curl)"
                    % (DEFAULT_FRAMES, CURL_FRAMES))
    ap.add_argument("--check", action="store_true", help="check the sequence after writing it")
    ap.add_argument("--check-only", action="store_true", help="check the sequence in --out, write nothing")
    args = ap.parse_args()
    walk = args.motion == "walk"
    args.out = args.out or os.path.join(here, "creature" if walk else "creature-curl")
    args.vertices = args.vertices or (DEFAULT_VERTICES if walk else CURL_VERTICES)
    args.frames = args.frames or (DEFAULT_FRAMES if walk else CURL_FRAMES)
    if args.check_only:
        return 0 if check(args.out) else 1
    if not 1000 <= args.vertices <= 100000 or not 2 <= args.frames <= 1000:
        ap.error("--vertices must be in [1000, 100000] and --frames in [2, 1000]")
    t = time.time()
    nv, nt = generate(args.out, args.vertices, args.frames, args.motion)
    names = ["creature.pvd"] + [frame_name(k) for k in range(args.frames)]
    size = sum(os.path.getsize(os.path.join(args.out, f)) for f in names)
    print("wrote %d frames of %d vertices and %d triangles to %s (%.2f MB) in %.1f s"
          % (args.frames, nv, nt, args.out, size / 1e6, time.time() - t))
    if args.check:
        return 0 if check(args.out) else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
