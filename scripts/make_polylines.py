#!/usr/bin/env python3
"""The 2D polyline meshes in meshes/ (OBJ 'v x y 0' and 'l' lines, counter-clockwise): made here,
not drawn by hand.  meshes/flower_2d.obj: a five-petal flower of 96 vertices about (0.5, 0.5)."""
import math
import os

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "meshes")
n = 96
with open(os.path.join(here, "flower_2d.obj"), "w") as f:
    f.write("# a five-petal flower, 96 vertices, counter-clockwise (scripts/make_polylines.py)\n")
    for k in range(n):
        t = 2 * math.pi * k / n
        r = 0.22 * (1 + 0.25 * math.cos(5 * t))
        f.write("v %.9f %.9f 0\n" % (0.5 + r * math.cos(t), 0.5 + r * math.sin(t)))
    f.write("l " + " ".join(str(k + 1) for k in range(n)) + " 1\n")
