#!/usr/bin/python3
"""Objects for papers/reproduction.md, written as OFF into the given directory.

  /usr/bin/python3 papers/make_objects.py OUTDIR

parallelepiped.off  box 20 x 15 x 10 (mesh units), grid-triangulated, exactly 3422 triangles
                    (paper Fig. 3 and 4; the paper gives only the triangle count).
parallelepiped_x0.5.off, parallelepiped_x0.2.off   the same mesh scaled (10 x 7.5 x 5, 4 x 3 x 2).
workpiece.off       a machined block in the spirit of the Zhu & Wang (2003) workpiece: a base
                    plate with a raised block at one end and a through slot, exactly 3946
                    triangles (paper Fig. 8).

Both are closed, consistently oriented (faces counter-clockwise seen from outside) and made of
axis-aligned quads split into two triangles; the exact triangle counts are reached by collapsing
a few interior vertices of flat faces (each collapse removes one vertex and two triangles).
Coordinates are written with 17 significant digits (read back as the same doubles).
"""
import sys
import numpy as np


def voxel_surface(occ, h):
    """Boundary quads of a voxel set occ[i,j,k] (True = solid) with voxel size h, as triangles
    counter-clockwise seen from outside. Returns (vertices, faces)."""
    nx, ny, nz = occ.shape
    pad = np.zeros((nx + 2, ny + 2, nz + 2), bool)
    pad[1:-1, 1:-1, 1:-1] = occ
    index = {}
    verts = []

    def vid(p):
        if p not in index:
            index[p] = len(verts)
            verts.append(p)
        return index[p]

    faces = []
    for axis in range(3):
        e = np.zeros(3, int)
        e[axis] = 1
        for i, j, k in zip(*np.nonzero(occ)):
            for sgn in (1, -1):
                q = (i + 1 + sgn * e[0], j + 1 + sgn * e[1], k + 1 + sgn * e[2])
                if pad[q]:
                    continue
                # quad on the face of voxel (i,j,k) towards +/- axis
                u, v = (axis + 1) % 3, (axis + 2) % 3
                base = np.array([i, j, k])
                if sgn > 0:
                    base[axis] += 1
                eu = np.zeros(3, int); eu[u] = 1
                ev = np.zeros(3, int); ev[v] = 1
                c = [tuple(base), tuple(base + eu), tuple(base + eu + ev), tuple(base + ev)]
                ids = [vid(p) for p in c]
                # (u, v, axis) is right-handed, so c is counter-clockwise seen from +axis
                if sgn < 0:
                    ids = ids[::-1]
                faces.append((ids[0], ids[1], ids[2]))
                faces.append((ids[0], ids[2], ids[3]))
    V = np.array(verts, float) * h
    return V, faces


def normal(V, f):
    a, b, c = V[f[0]], V[f[1]], V[f[2]]
    return np.cross(b - a, c - a)


def collapse(V, faces, count):
    """Collapses `count` interior vertices of flat regions (all incident faces coplanar, far from
    each other) into a neighbour, removing two triangles each; checks orientation and area."""
    faces = [tuple(f) for f in faces]
    used = set()
    done = 0
    inc = {}
    for fi, f in enumerate(faces):
        for x in f:
            inc.setdefault(x, []).append(fi)
    alive = [True] * len(faces)
    order = sorted(inc.keys(), key=lambda x: (V[x][2], V[x][1], V[x][0]))
    for v in order[len(order) // 3:]:
        if done == count:
            break
        fs = [fi for fi in inc[v] if alive[fi]]
        if len(fs) != 6 or v in used:
            continue
        ns = [normal(V, faces[fi]) for fi in fs]
        n0 = ns[0] / np.linalg.norm(ns[0])
        if any(np.linalg.norm(np.cross(n / np.linalg.norm(n), n0)) > 0 for n in ns):
            continue
        nbrs = sorted({x for fi in fs for x in faces[fi]} - {v})
        if any(x in used for x in nbrs):
            continue
        for u in nbrs:
            new = []
            ok = True
            for fi in fs:
                f = faces[fi]
                if u in f:
                    continue
                g = tuple(u if x == v else x for x in f)
                n = normal(V, g)
                if np.linalg.norm(n) == 0 or np.dot(n, n0) <= 0:
                    ok = False
                    break
                new.append((fi, g))
            if not ok or len(new) != 4:
                continue
            for fi in fs:
                alive[fi] = False
            for fi, g in new:
                faces[fi] = g
                alive[fi] = True
                inc.setdefault(u, []).append(fi)
            used.update([v, u] + nbrs)
            done += 1
            break
    if done != count:
        raise SystemExit(f"could only collapse {done} of {count} vertices")
    faces = [f for fi, f in enumerate(faces) if alive[fi]]
    keep = sorted({x for f in faces for x in f})
    remap = {old: new for new, old in enumerate(keep)}
    return V[keep], [tuple(remap[x] for x in f) for f in faces]


def write_off(path, V, faces, comment):
    with open(path, "w") as out:
        out.write(f"OFF\n# {comment}\n{len(V)} {len(faces)} 0\n")
        for p in V:
            out.write(f"{p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
        for f in faces:
            out.write(f"3 {f[0]} {f[1]} {f[2]}\n")


def parallelepiped():
    # A grid a x b x c of cells gives 4 (ab + bc + ca) triangles; pick the grid with the most
    # nearly square cells that gives 3424, then one collapse gives 3422.
    dims = np.array([20.0, 15.0, 10.0])
    best = None
    for a in range(4, 60):
        for b in range(3, 60):
            rest = 856 - a * b
            if rest <= 0 or rest % (a + b):
                continue
            c = rest // (a + b)
            cells = dims / np.array([a, b, c])
            score = cells.max() / cells.min()
            if best is None or score < best[0]:
                best = (score, a, b, c)
    _, a, b, c = best
    occ = np.ones((a, b, c), bool)
    # anisotropic cells: build on the unit grid, then scale each axis
    V, F = voxel_surface(occ, 1.0)
    V = V * (dims / np.array([a, b, c]))
    V = V - dims / 2
    assert len(F) == 3424, len(F)
    V, F = collapse(V, F, 1)
    return V, F, f"parallelepiped {dims[0]:g} x {dims[1]:g} x {dims[2]:g} centred at the origin, grid {a} x {b} x {c}, one vertex collapsed, {len(F)} triangles"


def workpiece():
    # Voxel grid 28 x 19 x 12 of size 5/8: base plate 17.5 x 11.875 x 3.125 (5 voxels), a raised
    # block 6.25 long over the full width and 7.5 high at one end, a through slot 8.125 x 2.5 in
    # the plate, and a step 1.875 deep x 1.875 high at the far end.
    h = 0.625
    nx, ny, nz = 28, 19, 12
    occ = np.zeros((nx, ny, nz), bool)
    occ[:, :, 0:5] = True                            # base plate
    occ[0:10, :, :] = True                           # raised block
    occ[15:nx - 4, ny // 2 - 2:ny // 2 + 2, 0:5] = False  # through slot
    occ[nx - 3:, :, 2:5] = False                     # end step
    V, F = voxel_surface(occ, h)
    target = 3946
    extra = len(F) - target
    assert extra >= 0 and extra % 2 == 0, len(F)
    V, F = collapse(V, F, extra // 2)
    V = V - np.array([nx, ny, 0]) * h / 2
    return V, F, (f"workpiece: voxel grid {nx} x {ny} x {nz} of size {h}: plate 17.5 x 11.875 x 3.125, "
                  f"raised block 6.25 x 11.875 x 7.5 at one end, through slot 8.125 x 2.5, end step, "
                  f"{extra // 2} vertices collapsed, {len(F)} triangles")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    for name, fn in (("parallelepiped", parallelepiped), ("workpiece", workpiece)):
        V, F, comment = fn()
        write_off(f"{out}/{name}.off", V, F, comment)
        print(f"{name}.off: {len(V)} vertices, {len(F)} triangles ({comment})")
        if name == "parallelepiped":
            # The same mesh scaled (same face indices), for the size dependence of Fig. 4.
            for s in (0.5, 0.2):
                write_off(f"{out}/{name}_x{s:g}.off", V * s, F, f"{comment}, scaled by {s:g}")
                d = (V.max(0) - V.min(0)) * s
                print(f"{name}_x{s:g}.off: the same mesh scaled by {s:g} ({d[0]:g} x {d[1]:g} x {d[2]:g})")


if __name__ == "__main__":
    main()
