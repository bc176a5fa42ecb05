#!/usr/bin/env python3
"""Writes the test shapes of README's "parts" pictures: a 12^3 cube with a 5 x 4 x 4 box on its
+x face (`cube-box.obj`) and a thick-walled cup with a loop handle (`cup-handle.obj`), as voxel
surfaces smoothed by Taubin's lambda|mu filter (10 steps, lambda 0.5, mu -0.53). The same
shapes as `common::voxel_surface` + `common::taubin` in tests/tests/it/pipeline.rs.

Usage: scripts/cube_box.py OUT_DIR
"""
import sys


def voxel_surface(n, filled):
    def inside(x, y, z):
        return 0 <= x < n and 0 <= y < n and 0 <= z < n and filled(x, y, z)

    index, positions, triangles = {}, [], []

    def vertex(p):
        if p not in index:
            index[p] = len(positions)
            positions.append([float(c) for c in p])
        return index[p]

    for x in range(n):
        for y in range(n):
            for z in range(n):
                if not inside(x, y, z):
                    continue
                for axis in range(3):
                    for d in (-1, 1):
                        q = [x, y, z]
                        q[axis] += d
                        if inside(*q):
                            continue
                        u, v = (axis + 1) % 3, (axis + 2) % 3
                        base = [x, y, z]
                        if d > 0:
                            base[axis] += 1

                        def corner(du, dv):
                            c = list(base)
                            c[u] += du
                            c[v] += dv
                            return tuple(c)

                        quad = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)]
                        if d < 0:
                            quad.reverse()
                        a, b, c, e = (vertex(p) for p in quad)
                        triangles += [(a, b, c), (a, c, e)]
    return positions, triangles


def taubin(positions, triangles, steps):
    nbrs = [set() for _ in positions]
    for t in triangles:
        for i in range(3):
            a, b = t[i], t[(i + 1) % 3]
            nbrs[a].add(b)
            nbrs[b].add(a)
    nbrs = [sorted(s) for s in nbrs]
    p = [list(q) for q in positions]
    for _ in range(steps):
        for f in (0.5, -0.53):
            prev = [list(q) for q in p]
            for v, ns in enumerate(nbrs):
                for c in range(3):
                    avg = sum(prev[w][c] for w in ns) / len(ns)
                    p[v][c] = prev[v][c] + f * (avg - prev[v][c])
    return p


def write_obj(path, positions, triangles):
    with open(path, "w") as out:
        for q in positions:
            out.write("v %.6f %.6f %.6f\n" % tuple(q))
        for t in triangles:
            out.write("f %d %d %d\n" % tuple(i + 1 for i in t))


def cube_box(x, y, z):
    cube = 2 <= x < 14 and 2 <= y < 14 and 2 <= z < 14
    box = 14 <= x < 19 and 6 <= y < 10 and 6 <= z < 10
    return cube or box


def cup_handle(x, y, z):
    c = 11.0
    dx, dy = x + 0.5 - c, y + 0.5 - c
    r2 = dx * dx + dy * dy
    cup = r2 <= 64.0 and 2 <= z < 18 and (r2 >= 36.0 or z < 4)
    handle = 18 <= x < 24 and 10 <= y < 12 and 5 <= z < 15
    hole = 18 <= x < 22 and 7 <= z < 13
    return cup or (handle and not hole and r2 > 49.0)


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    for name, n, shape in (("cube-box", 22, cube_box), ("cup-handle", 30, cup_handle)):
        p, t = voxel_surface(n, shape)
        write_obj("%s/%s.obj" % (out, name), taubin(p, t, 10), t)
