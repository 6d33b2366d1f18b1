#!/usr/bin/env python3
"""Writes the convex-polyhedron scenes scenes/shape_<name>.yaml (ours): the table of scenes/shape_box.yaml with
its target replaced by a convex polyhedron (scene type convex_polyhedron) standing on the table top (z = 0.72 m):
- hex_prism: a hexagonal prism, circumradius 0.035 m (0.061 m across the flats), 0.12 m tall, upright.
- wedge: a right triangular prism, 0.06 m wide (x), 0.10 m deep (y), 0.10 m tall, its slope facing +y.
- pyramid_frustum: a square frustum, 0.07 m base, 0.04 m top, 0.10 m tall.
- random_hull: the hull of 14 random points (seed 5) in a 0.07 x 0.06 x 0.11 m region over a random
  quadrilateral base on the table.
Vertices are in the object frame (the centre of the vertices' bounding box).

With --random N, writes instead N scenes random_hull_<k>.yaml of unseen test objects (seeded by --seed): each the hull
of 8-30 random points over a random quadrilateral base, 0.04-0.10 m wide, 0.06-0.15 m tall, turned by a random yaw.
Usage: make_polyhedron_scenes.py [DIR] | make_polyhedron_scenes.py --random N [--seed S] DIR
"""
import math
import os
import random
import sys

TABLE_Z = 0.72


def hex_prism():
    r, h = 0.035, 0.12
    ring = [(r * math.cos(math.pi / 3 * k), r * math.sin(math.pi / 3 * k)) for k in range(6)]
    return [(x, y, z) for z in (-h / 2, h / 2) for (x, y) in ring]


def wedge():
    w, d, h = 0.06, 0.10, 0.10
    base = [(sx * w / 2, sy * d / 2, -h / 2) for sx in (-1, 1) for sy in (-1, 1)]
    return base + [(sx * w / 2, -d / 2, h / 2) for sx in (-1, 1)]


def pyramid_frustum():
    b, t, h = 0.07, 0.04, 0.10
    return ([(sx * b / 2, sy * b / 2, -h / 2) for sx in (-1, 1) for sy in (-1, 1)] +
            [(sx * t / 2, sy * t / 2, h / 2) for sx in (-1, 1) for sy in (-1, 1)])


def random_hull():
    rng = random.Random(5)
    hx, hy, h = 0.035, 0.03, 0.11
    base = []
    for k in range(4):  # a quadrilateral base, corners jittered around a rectangle
        a = math.pi / 4 + math.pi / 2 * k + rng.uniform(-0.25, 0.25)
        base.append((hx * 0.9 * math.cos(a) * math.sqrt(2), hy * 0.9 * math.sin(a) * math.sqrt(2), -h / 2))
    pts = [(rng.uniform(-hx, hx), rng.uniform(-hy, hy), rng.uniform(-h / 2 + 0.01, h / 2)) for _ in range(14)]
    return base + pts


def random_object(rng):
    wx, wy, h = rng.uniform(0.04, 0.10), rng.uniform(0.04, 0.10), rng.uniform(0.06, 0.15)
    yaw = rng.uniform(0, math.pi)
    base = []
    for k in range(4):
        a = math.pi / 4 + math.pi / 2 * k + rng.uniform(-0.3, 0.3)
        base.append((wx / 2 * math.cos(a) * math.sqrt(2) * 0.9, wy / 2 * math.sin(a) * math.sqrt(2) * 0.9, -h / 2))
    pts = [(rng.uniform(-wx / 2, wx / 2), rng.uniform(-wy / 2, wy / 2), rng.uniform(-h / 2 + 0.01, h / 2))
           for _ in range(rng.randint(8, 30))]
    c, s_ = math.cos(yaw), math.sin(yaw)
    return [(c * x - s_ * y, s_ * x + c * y, z) for (x, y, z) in base + pts]


def centred(vertices):
    lo = [min(v[i] for v in vertices) for i in range(3)]
    hi = [max(v[i] for v in vertices) for i in range(3)]
    c = [(lo[i] + hi[i]) / 2 for i in range(3)]
    return [tuple(v[i] - c[i] for i in range(3)) for v in vertices], (hi[2] - lo[2]) / 2


SHAPES = {
    "hex_prism": ("a hexagonal prism, circumradius 0.035 m, 0.12 m tall, upright", hex_prism),
    "wedge": ("a wedge 0.06 x 0.10 m, 0.10 m tall, its slope facing +y", wedge),
    "pyramid_frustum": ("a square frustum, 0.07 m base, 0.04 m top, 0.10 m tall", pyramid_frustum),
    "random_hull": ("the convex hull of 18 random points (seed 5), about 0.07 x 0.06 x 0.11 m", random_hull),
}


def box_object(name, dims, pos):
    return (f"    - header:\n        frame_id: base_link\n      id: {name}\n      primitives:\n        - type: box\n"
            f"          dimensions: [{dims[0]}, {dims[1]}, {dims[2]}]\n      primitive_poses:\n"
            f"        - position: [{pos[0]}, {pos[1]}, {pos[2]}]\n          orientation: [0, 0, 0, 1]\n")


def scene(name, what=None, vertices=None):
    if vertices is None:
        what, make = SHAPES[name]
        vertices = make()
    vertices, half_height = centred(vertices)
    out = [f"# ompl_grasp test scene (written by scripts/make_polyhedron_scenes.py): {what}, standing on a table,\n"
           "# plus a small distractor box. Table and robot placement as scenes/shape_box.yaml.\n",
           "world:\n  collision_objects:\n",
           "    - header:\n        frame_id: base_link\n      id: Target\n      primitives:\n"
           "        - type: convex_polyhedron\n          vertices:\n"]
    for v in vertices:
        out.append(f"            - [{v[0]:.6f}, {v[1]:.6f}, {v[2]:.6f}]\n")
    out.append(f"      primitive_poses:\n        - position: [0.65, 0, {TABLE_Z + half_height:.6f}]\n"
               "          orientation: [0, 0, 0, 1]\n")
    out.append(box_object("Distractor", (0.06, 0.06, 0.08), (0.8, 0.3, 0.76)))
    out.append(box_object("table_top", (0.8, 1.0, 0.04), (0.8, 0, 0.7)))
    for leg, (x, y) in {"left_front": (0.425, 0.475), "right_front": (0.425, -0.475),
                        "left_back": (1.175, 0.475), "right_back": (1.175, -0.475)}.items():
        out.append(box_object(f"table_leg_{leg}", (0.05, 0.05, 0.68), (x, y, 0.34)))
    out.append("\nompl_grasp:\n  base_pose: [0.0, 0.0, 0.5, 0.0]  # x, y, z (m), yaw (rad)\n  hand_yaw: 0.0\n"
               "  target: Target\n  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits\n")
    return "".join(out)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--random":
        args = sys.argv[2:]
        count = int(args.pop(0))
        seed = 1
        if args and args[0] == "--seed":
            seed = int(args[1])
            args = args[2:]
        if count < 1 or len(args) != 1:
            sys.exit("usage: make_polyhedron_scenes.py --random N [--seed S] DIR")
        rng = random.Random(seed)
        for k in range(count):
            with open(os.path.join(args[0], f"random_hull_{k}.yaml"), "w") as f:
                f.write(scene(None, f"random convex hull {k} (seed {seed})", random_object(rng)))
        return
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "scenes")
    for name in SHAPES:
        with open(os.path.join(out_dir, f"shape_{name}.yaml"), "w") as f:
            f.write(scene(name))


if __name__ == "__main__":
    main()
