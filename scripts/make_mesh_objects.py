#!/usr/bin/env python3
"""Writes the bundled meshes of scenes/objects/ (our own, generated here; no third-party data).

Grasp targets (closed surfaces, frame at the bottom centre, z up, sizes of everyday objects):
- mug.obj: a cup of outer radius 0.036 m, height 0.095 m, wall 5 mm, bottom 6 mm, with a C-shaped handle on +x
  (non-convex: the cavity and the handle).
- bottle.obj: radius 0.032 m body to 0.13 m, a shoulder to a neck of radius 0.012 m, 0.21 m tall (non-convex
  where the neck meets the shoulder).
- soap.obj: a rounded bar 0.09 x 0.06 x 0.035 m (a superellipsoid with exponent 4, convex).
- scanned_can.obj: a can of radius 0.033 m and height 0.12 m whose vertices carry 0.5 mm Gaussian noise (seed 7),
  as a scan gives (nearly convex).

Point clouds (grasp targets given as points; the scene takes their convex hull):
- juice_box.xyz: 2000 points on a 0.06 x 0.04 x 0.1 m box with 1 mm Gaussian noise (seed 11), its bottom face
  missing (as a camera above the table sees it); frame at the bottom centre.

l_bracket.obj: a closed L-shaped bracket (non-convex), 0.25 m x 0.25 m x 0.25 m, plates 0.05 m thick: its
cross-section in x-z is an L (a vertical plate at -x and a horizontal plate at the bottom), extruded along y.
The mesh frame is the centre of its bounding box. Usage: scripts/make_mesh_objects.py [OUT_DIR]
"""
import os
import sys

SIZE = 0.25
THICK = 0.05


def extrude(poly, quads, y0, y1):
    """A closed prism: the polygon \a poly in x-z (counter-clockwise with x right and z up), split into the convex
    \a quads (vertex indices), extruded from y = y0 to y = y1."""
    n = len(poly)
    verts = [(x, y, z) for y in (y0, y1) for x, z in poly]
    faces = []
    for a, b, c, d in quads:
        faces += [(a, b, c), (a, c, d)]                          # y = y0, normal -y
        faces += [(a + n, c + n, b + n), (a + n, d + n, c + n)]  # y = y1, normal +y
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, j + n, j), (i, i + n, j + n)]
    return verts, faces


def l_bracket():
    h = SIZE / 2
    # the L polygon in x-z, counter-clockwise with x right and z up (so its normal x cross z is -y)
    poly = [(-h, -h), (h, -h), (h, -h + THICK), (-h + THICK, -h + THICK), (-h + THICK, h), (-h, h)]
    verts = []
    for y in (-h, h):
        for x, z in poly:
            verts.append((x, y, z))
    n = len(poly)
    faces = []
    # the caps (y = -h and y = +h): the L split into two convex quads (0 1 2 3) and (0 3 4 5)
    for quad in ((0, 1, 2, 3), (0, 3, 4, 5)):
        a, b, c, d = quad
        faces += [(a, b, c), (a, c, d)]                          # y = -h, normal -y
        faces += [(a + n, c + n, b + n), (a + n, d + n, c + n)]  # y = +h, normal +y
    # the sides
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, j + n, j), (i, i + n, j + n)]  # outward: counter-clockwise seen from outside
    return verts, faces


def revolve(profile, segments=48):
    """A closed surface of revolution about z from a profile [(r, z), ...] whose first and last points are on the axis
    (r = 0), ordered so that the surface's outside is on the right when walking the profile upward."""
    import math
    verts = [(0.0, 0.0, profile[0][1])]
    rings = profile[1:-1]
    for r, z in rings:
        for k in range(segments):
            a = 2 * math.pi * k / segments
            verts.append((r * math.cos(a), r * math.sin(a), z))
    verts.append((0.0, 0.0, profile[-1][1]))
    top = len(verts) - 1
    faces = []
    ring = lambda i, k: 1 + i * segments + k % segments
    for k in range(segments):
        faces.append((0, ring(0, k + 1), ring(0, k)))
    for i in range(len(rings) - 1):
        for k in range(segments):
            a, b = ring(i, k), ring(i, k + 1)
            c, d = ring(i + 1, k + 1), ring(i + 1, k)
            faces += [(a, b, c), (a, c, d)]
    last = len(rings) - 1
    for k in range(segments):
        faces.append((top, ring(last, k), ring(last, k + 1)))
    return verts, faces


def box(cx, cy, cz, sx, sy, sz):
    """A closed axis-aligned box (8 vertices, 12 outward triangles)."""
    verts = [(cx + sx / 2 * i, cy + sy / 2 * j, cz + sz / 2 * k) for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    faces = []
    for a, b, c, d in quads:
        faces += [(a, b, c), (a, c, d)]
    return verts, faces


def merge(*parts):
    verts, faces = [], []
    for v, f in parts:
        base = len(verts)
        verts += v
        faces += [(a + base, b + base, c + base) for a, b, c in f]
    return verts, faces


def mug():
    r, h, wall, bottom = 0.036, 0.095, 0.005, 0.006
    # up the outside, over the rim, down the inside to the inner bottom
    cup = revolve([(0, 0), (r, 0), (r, h), (r - wall, h), (r - wall, bottom), (0, bottom)][::-1][::-1])
    # the handle: a C-shaped plate in x-z (its inner end 2 mm inside the wall), 0.012 m wide in y, one closed
    # surface (separate bars would share welded corner vertices)
    x0, x1, x2 = r - 0.002, r + 0.015, r + 0.025
    poly = [(x0, 0.02), (x2, 0.02), (x2, 0.08), (x0, 0.08), (x0, 0.07), (x1, 0.07), (x1, 0.03), (x0, 0.03)]
    handle = extrude(poly, ((0, 1, 6, 7), (1, 2, 5, 6), (2, 3, 4, 5)), -0.006, 0.006)
    return merge(cup, handle)


def bottle():
    return revolve([(0, 0), (0.032, 0), (0.032, 0.13), (0.026, 0.16), (0.014, 0.175), (0.012, 0.18), (0.012, 0.21),
                    (0, 0.21)])


def soap(segments=32, rings=16):
    import math
    a, b, c, e = 0.045, 0.03, 0.0175, 0.5  # semi-axes; |x/a|^4 + |y/b|^4 + |z/c|^4 = 1 via signed powers 2/4
    sp = lambda x, p: math.copysign(abs(x) ** p, x)
    verts = [(0.0, 0.0, -c)]
    for i in range(1, rings):
        th = -math.pi / 2 + math.pi * i / rings
        for k in range(segments):
            ph = 2 * math.pi * k / segments
            verts.append((a * sp(math.cos(th), e) * sp(math.cos(ph), e), b * sp(math.cos(th), e) * sp(math.sin(ph), e),
                          c * sp(math.sin(th), e)))
    verts.append((0.0, 0.0, c))
    verts = [(x, y, z + c) for x, y, z in verts]  # frame at the bottom centre
    top = len(verts) - 1
    ring = lambda i, k: 1 + i * segments + k % segments
    faces = [(0, ring(0, k + 1), ring(0, k)) for k in range(segments)]
    for i in range(rings - 2):
        for k in range(segments):
            p, q, r_, s_ = ring(i, k), ring(i, k + 1), ring(i + 1, k + 1), ring(i + 1, k)
            faces += [(p, q, r_), (p, r_, s_)]
    faces += [(top, ring(rings - 2, k), ring(rings - 2, k + 1)) for k in range(segments)]
    return verts, faces


def scanned_can():
    import random
    rng = random.Random(7)
    r, h, n = 0.033, 0.12, 12
    profile = [(0, 0)] + [(r * j / 4, 0) for j in range(1, 5)] + [(r, h * i / n) for i in range(1, n)] + \
              [(r * j / 4, h) for j in range(4, 0, -1)] + [(0, h)]
    v, f = revolve(profile, 40)
    v = [(x + rng.gauss(0, 5e-4), y + rng.gauss(0, 5e-4), z + rng.gauss(0, 5e-4)) for x, y, z in v]
    return v, f


def juice_box(n=2000):
    import random
    rng = random.Random(11)
    sx, sy, sz = 0.06, 0.04, 0.1
    faces = [("x", sy * sz), ("y", sx * sz), ("z", sx * sy)]
    total = 2 * (sy * sz + sx * sz) + sx * sy  # no bottom face
    pts = []
    while len(pts) < n:
        u = rng.random() * total
        c = [rng.uniform(-sx / 2, sx / 2), rng.uniform(-sy / 2, sy / 2), rng.uniform(0, sz)]
        if u < 2 * sy * sz:
            c[0] = sx / 2 if u < sy * sz else -sx / 2
        elif u < 2 * (sy * sz + sx * sz):
            c[1] = sy / 2 if u < 2 * sy * sz + sx * sz else -sy / 2
        else:
            c[2] = sz
        pts.append(tuple(x + rng.gauss(0, 1e-3) for x in c))
    return pts


def write_obj(path, verts, faces, comment):
    with open(path, "w") as f:
        f.write("# %s\n# generated by scripts/make_mesh_objects.py (ompl_grasp)\n" % comment)
        for v in verts:
            f.write("v %.6f %.6f %.6f\n" % v)
        for a, b, c in faces:
            f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "scenes", "objects")
    os.makedirs(out, exist_ok=True)
    for name, (v, f), comment in (
            ("mug.obj", mug(), "mug, outer radius 0.036 m, height 0.095 m, C handle on +x; frame at the bottom centre"),
            ("bottle.obj", bottle(), "bottle, radius 0.032 m, neck 0.012 m, 0.21 m tall; frame at the bottom centre"),
            ("soap.obj", soap(), "rounded soap bar 0.09 x 0.06 x 0.035 m; frame at the bottom centre"),
            ("scanned_can.obj", scanned_can(),
             "can r 0.033 m h 0.12 m with 0.5 mm vertex noise (seed 7); frame at the bottom centre")):
        write_obj(os.path.join(out, name), v, f, comment)
    with open(os.path.join(out, "juice_box.xyz"), "w") as f:
        for p in juice_box():
            f.write("%.6f %.6f %.6f\n" % p)
    v, f = l_bracket()
    write_obj(os.path.join(out, "l_bracket.obj"), v, f,
              "L-shaped bracket, 0.25 m cube bounds, 0.05 m plates, frame at the bounding box centre")


if __name__ == "__main__":
    main()
