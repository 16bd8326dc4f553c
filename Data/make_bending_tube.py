#!/usr/bin/env python3
"""Writes Data/bending-tube/: a small animated closed triangle mesh and its
reference medial mesh, made by this script alone (deterministic, standard
library only).

The rest shape is the envelope of a medial mesh of three spheres joined by two
cones, sampled as a surface of revolution: every rest vertex lies on the
envelope (to the profile's sampling accuracy), so the reference medial mesh
fits frame 0 almost exactly. Frame k bends the tube at its middle sphere by
k * 6 degrees with a smooth blend of the skin over the joint, and twists the
far half a little: a deformation no medial mesh of this connectivity follows
exactly, so the errors vary over the frames and over the surface.

Usage: make_bending_tube.py [OUTPUT_DIR]   (default: bending-tube beside it)
"""
import math
import os
import sys

SPHERES = [((-1.5, 0.0, 0.0), 0.40), ((0.0, 0.0, 0.0), 0.50), ((1.5, 0.0, 0.0), 0.35)]
EDGES = [(0, 1), (1, 2)]
FRAMES = 12
RINGS = 40      # axial rings between the two poles
SEGMENTS = 16   # vertices around each ring


def profile_radius(x):
    """Radius of the envelope's cross-section at axial position x (straight
    pose): the widest interpolated sphere of either cone covering x."""
    best = 0.0
    for a, b in EDGES:
        (ca, ra), (cb, rb) = SPHERES[a], SPHERES[b]
        for i in range(2001):
            t = i / 2000.0
            c = ca[0] + t * (cb[0] - ca[0])
            r = ra + t * (rb - ra)
            d2 = r * r - (x - c) ** 2
            if d2 > best * best:
                best = math.sqrt(d2)
    return best


def rest_surface():
    x0 = SPHERES[0][0][0] - SPHERES[0][1]
    x1 = SPHERES[2][0][0] + SPHERES[2][1]
    vertices = [(x0, 0.0, 0.0)]
    for k in range(1, RINGS):
        # Cosine spacing: denser rings near the poles, where the caps curve.
        x = x0 + (x1 - x0) * 0.5 * (1.0 - math.cos(math.pi * k / RINGS))
        rho = profile_radius(x)
        for m in range(SEGMENTS):
            phi = 2.0 * math.pi * m / SEGMENTS
            vertices.append((x, rho * math.cos(phi), rho * math.sin(phi)))
    vertices.append((x1, 0.0, 0.0))
    last = len(vertices) - 1

    def ring(k, m):
        return 1 + (k - 1) * SEGMENTS + (m % SEGMENTS)

    triangles = []
    for m in range(SEGMENTS):
        triangles.append((0, ring(1, m + 1), ring(1, m)))
        triangles.append((last, ring(RINGS - 1, m), ring(RINGS - 1, m + 1)))
    for k in range(1, RINGS - 1):
        for m in range(SEGMENTS):
            triangles.append((ring(k, m), ring(k, m + 1), ring(k + 1, m + 1)))
            triangles.append((ring(k, m), ring(k + 1, m + 1), ring(k + 1, m)))
    return vertices, triangles


def smoothstep(a, b, x):
    t = min(1.0, max(0.0, (x - a) / (b - a)))
    return t * t * (3.0 - 2.0 * t)


def deformed(vertices, frame):
    bend = math.radians(6.0 * frame)
    twist = math.radians(2.5 * frame)
    out = []
    for x, y, z in vertices:
        w = smoothstep(-0.4, 0.6, x)
        # Twist about the tube's axis, then bend about z through the middle sphere.
        ct, st = math.cos(twist * w), math.sin(twist * w)
        y, z = ct * y - st * z, st * y + ct * z
        cb, sb = math.cos(bend * w), math.sin(bend * w)
        out.append((cb * x - sb * y, sb * x + cb * y, z))
    return out


def write_obj(path, vertices, triangles):
    with open(path, "w", newline="\n") as f:
        f.write("# bending tube, made by Data/make_bending_tube.py\n")
        for v in vertices:
            f.write("v %.9g %.9g %.9g\n" % v)
        for t in triangles:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def write_ma(path):
    with open(path, "w", newline="\n") as f:
        f.write("%d %d 0\n" % (len(SPHERES), len(EDGES)))
        for (c, r) in SPHERES:
            f.write("v %.17g %.17g %.17g %.17g\n" % (c[0], c[1], c[2], r))
        for a, b in EDGES:
            f.write("e %d %d\n" % (a, b))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "bending-tube")
    os.makedirs(out, exist_ok=True)
    vertices, triangles = rest_surface()
    for k in range(FRAMES):
        write_obj(os.path.join(out, "tube_%02d.obj" % k), deformed(vertices, k), triangles)
    write_ma(os.path.join(out, "tube_reference.ma"))
    print("wrote %d frames of %d vertices and %d triangles to %s"
          % (FRAMES, len(vertices), len(triangles), out))


if __name__ == "__main__":
    main()
