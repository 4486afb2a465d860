#!/usr/bin/env python3
"""Writes the test meshes of this folder (run by hand; the outputs are committed).

  box.stl   ASCII STL, 12 triangles: the box of ../box.urdf, 50 x 50 x 100 mm (x, y, z), centred
            on the origin (the link frame of box.urdf is the box centre).
  box.obj   the same box as Wavefront OBJ: 8 shared vertices, 6 quads (the loader triangulates).
  mug.obj   a thick-walled open cup, standing on z = 0 with its axis along z: outer radius 40 mm,
            inner radius 34 mm, height 90 mm, floor 8 mm thick, 32 sides. One closed surface
            (outside, floor underneath, rim, inside wall, inside floor), 256 triangles, every
            edge shared by two triangles; concave (its convex hull also holds the cavity).

Units are metres, as URDF. Triangles are counter-clockwise seen from outside (outward normals),
which the loader's closed-surface check and the volume integrals rely on.
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))

BOX_HALF = (0.025, 0.025, 0.05)

# Box corners: bit 0 -> +x, bit 1 -> +y, bit 2 -> +z.
BOX_CORNERS = [tuple(BOX_HALF[a] * (1 if (i >> a) & 1 else -1) for a in range(3)) for i in range(8)]
# Faces as corner indices, counter-clockwise seen from outside.
BOX_QUADS = [
    (0, 2, 3, 1),  # -z
    (4, 5, 7, 6),  # +z
    (0, 1, 5, 4),  # -y
    (2, 6, 7, 3),  # +y
    (0, 4, 6, 2),  # -x
    (1, 3, 7, 5),  # +x
]


def fmt(v):
    # Micrometre resolution; no "-0.000000", so that equal points are written as equal text.
    text = "%.6f" % v
    return "0" if float(text) == 0 else text


def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(x * x for x in n))
    return [x / length for x in n]


def write_box_stl(path):
    lines = ["solid box"]
    for q in BOX_QUADS:
        for tri in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
            p = [BOX_CORNERS[i] for i in tri]
            lines.append("  facet normal " + " ".join(fmt(x) for x in normal(*p)))
            lines.append("    outer loop")
            for v in p:
                lines.append("      vertex " + " ".join(fmt(x) for x in v))
            lines.append("    endloop")
            lines.append("  endfacet")
    lines.append("endsolid box")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_box_obj(path):
    lines = ["# The box of ../box.urdf: 50 x 50 x 100 mm, centred on the origin, metres."]
    lines += ["v " + " ".join(fmt(x) for x in c) for c in BOX_CORNERS]
    lines += ["f " + " ".join(str(i + 1) for i in q) for q in BOX_QUADS]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_mug_obj(path, sides=32, outer=0.040, inner=0.034, height=0.090, floor=0.008):
    vertices = []

    def ring(radius, z):
        start = len(vertices)
        for k in range(sides):
            a = 2 * math.pi * k / sides
            vertices.append((radius * math.cos(a), radius * math.sin(a), z))
        return start

    outer_bottom = ring(outer, 0.0)
    outer_top = ring(outer, height)
    inner_top = ring(inner, height)
    inner_bottom = ring(inner, floor)
    centre_below = len(vertices)
    vertices.append((0.0, 0.0, 0.0))
    centre_floor = len(vertices)
    vertices.append((0.0, 0.0, floor))

    triangles = []

    def band(lower, upper, outward):
        # Quads between two rings, split in two; outward: normals away from the axis.
        for k in range(sides):
            a, b = lower + k, lower + (k + 1) % sides
            c, d = upper + (k + 1) % sides, upper + k
            if outward:
                triangles.extend([(a, b, c), (a, c, d)])
            else:
                triangles.extend([(a, c, b), (a, d, c)])

    band(outer_bottom, outer_top, outward=True)     # outside wall
    band(inner_bottom, inner_top, outward=False)    # inside wall, facing the cavity
    for k in range(sides):                          # rim, facing up
        a, b = outer_top + k, outer_top + (k + 1) % sides
        c, d = inner_top + (k + 1) % sides, inner_top + k
        triangles.extend([(a, b, c), (a, c, d)])
    for k in range(sides):                          # underneath, facing down
        triangles.append((centre_below, outer_bottom + (k + 1) % sides, outer_bottom + k))
    for k in range(sides):                          # inside floor, facing up into the cavity
        triangles.append((centre_floor, inner_bottom + k, inner_bottom + (k + 1) % sides))

    lines = [
        "# A thick-walled open cup (mug without handle), metres: outer radius %g, inner radius %g,"
        % (outer, inner),
        "# height %g, floor %g, %d sides; standing on z = 0, axis z. Written by generate_meshes.py."
        % (height, floor, sides),
    ]
    lines += ["v " + " ".join(fmt(x) for x in v) for v in vertices]
    lines += ["f %d %d %d" % (t[0] + 1, t[1] + 1, t[2] + 1) for t in triangles]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    write_box_stl(os.path.join(HERE, "box.stl"))
    write_box_obj(os.path.join(HERE, "box.obj"))
    write_mug_obj(os.path.join(HERE, "mug.obj"))
