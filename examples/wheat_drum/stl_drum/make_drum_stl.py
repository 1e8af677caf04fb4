#!/usr/bin/env python3
"""Writes a closed drum (shell + base + cover) as an ASCII STL, in metres: the mesh twin of wall/drum.

    make_drum_stl.py DIAMETER LENGTH SEGMENTS OUT.stl       e.g. 0.060 0.016 120 demo_drum_60x16.stl

Axis +y from the base centre at the origin (wall/drum with plate_angle_deg = 90 and center = [0, 0, 0]). The shell
vertices lie ON the circle, so the polygon's flats sit up to R (1 - cos(pi/n)) inside it: 2 um for D = 60 mm,
n = 120, against a seed tip radius of 575 um.
"""
import math
import sys


def main():
    d, length, n, out = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    r = 0.5 * d
    ring = lambda y: [(r * math.cos(2 * math.pi * k / n), y, r * math.sin(2 * math.pi * k / n)) for k in range(n)]
    lo, hi = ring(0.0), ring(length)
    tris = []
    for k in range(n):
        j = (k + 1) % n
        tris += [(lo[k], lo[j], hi[j]), (lo[k], hi[j], hi[k])]  # shell
        tris.append(((0.0, 0.0, 0.0), lo[j], lo[k]))  # base
        tris.append(((0.0, length, 0.0), hi[k], hi[j]))  # cover
    with open(out, "w") as f:
        f.write("solid drum\n")
        for a, b, c in tris:
            u = [b[i] - a[i] for i in range(3)]
            v = [c[i] - a[i] for i in range(3)]
            nrm = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
            s = math.sqrt(sum(x * x for x in nrm)) or 1.0
            f.write("  facet normal {:.9e} {:.9e} {:.9e}\n    outer loop\n".format(*[x / s for x in nrm]))
            for p in (a, b, c):
                f.write("      vertex {:.12e} {:.12e} {:.12e}\n".format(*p))
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid drum\n")


if __name__ == "__main__":
    main()
