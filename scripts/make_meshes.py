#!/usr/bin/python3
"""Generates the small test meshes in data/ (deterministic, standard library only).

Every mesh is a closed, outward oriented (counter-clockwise seen from outside) triangle mesh
whose coordinates are exactly representable doubles (dyadic rationals), written as OFF in their
exact (terminating) decimal expansion: read as the nearest double or as an exact decimal
rational, the value is the same.

  box.off        2 x 1 x 0.5 box centred at the origin, faces split into a regular grid
  ellipsoid.off  semi-axes 1, 0.7, 0.5, latitude-longitude mesh, coordinates in 2^-20 Z
  cylinder.off   radius 0.5, height 2 (z in [-1, 1]), capped, coordinates in 2^-20 Z
  tetra.off      (0,0,0), (1,0,0), (0,1,0), (0,0,1)
  cube.off       side 2 centred at the origin, 12 triangles

and one point cloud (text, six columns x y z nx ny nz per line):

  sphere_cloud.xyz  2000 points of the unit sphere (Fibonacci spiral), outward normals

The ellipsoid and the cylinder are built symmetric under x -> -x (point reflection p -> -p with
a matching triangulation), so their solid centroid is exactly the origin.

Each mesh is checked exactly before it is written (integer arithmetic on coordinates scaled by
2^20): every undirected edge is used once in each direction, no face has zero area, and the
signed volume is positive.

The cloud is point symmetric too (point 1999 - i is exactly -point i), so its mean is exactly
the origin; each coordinate is written with 9 decimals, and each normal is written as the same
text as its point, so the normal is exactly radial (unit up to the rounding, |n| - 1 < 1e-9).

Usage: scripts/make_meshes.py [output directory, default: data/ next to scripts/]
"""

import math
import os
import sys
from fractions import Fraction

SCALE = 1 << 20  # the grid of the curved meshes


def q(x):
    """Rounds x to the nearest multiple of 2^-20 (ties to even), symmetric: q(-x) == -q(x)."""
    return round(x * SCALE) / SCALE


# --------------------------------------------------------------------------------------------
# Meshes


def box(sx, sy, sz, nx, ny, nz):
    """Axis-aligned box [-sx/2, sx/2] x ... with each face split into a grid of 2-triangle cells."""
    verts = {}
    vlist = []
    faces = []

    def vid(p):
        if p not in verts:
            verts[p] = len(vlist)
            vlist.append(p)
        return verts[p]

    hx, hy, hz = Fraction(sx) / 2, Fraction(sy) / 2, Fraction(sz) / 2
    xs = [-hx + Fraction(sx) * i / nx for i in range(nx + 1)]
    ys = [-hy + Fraction(sy) * j / ny for j in range(ny + 1)]
    zs = [-hz + Fraction(sz) * k / nz for k in range(nz + 1)]

    def grid(u_vals, v_vals, point, outward_flip):
        # point(u, v) -> 3D; (u, v) increasing is counter-clockwise from outside unless flipped.
        for i in range(len(u_vals) - 1):
            for j in range(len(v_vals) - 1):
                a = vid(point(u_vals[i], v_vals[j]))
                b = vid(point(u_vals[i + 1], v_vals[j]))
                c = vid(point(u_vals[i + 1], v_vals[j + 1]))
                d = vid(point(u_vals[i], v_vals[j + 1]))
                if outward_flip:
                    faces.extend([(a, c, b), (a, d, c)])
                else:
                    faces.extend([(a, b, c), (a, c, d)])

    # For the face with outward normal +z, (x, y) is counter-clockwise: u=x, v=y.
    grid(xs, ys, lambda u, v: (u, v, hz), False)
    grid(xs, ys, lambda u, v: (u, v, -hz), True)
    # +x: (y, z) counter-clockwise.
    grid(ys, zs, lambda u, v: (hx, u, v), False)
    grid(ys, zs, lambda u, v: (-hx, u, v), True)
    # +y: (z, x) counter-clockwise.
    grid(zs, xs, lambda u, v: (v, hy, u), False)
    grid(zs, xs, lambda u, v: (v, -hy, u), True)
    return [tuple(float(c) for c in p) for p in vlist], faces


def cos_sin_table(n):
    """cos, sin of 2 pi j / n for j < n, exactly antipodal: entry j + n/2 = -entry j."""
    assert n % 2 == 0
    half = [(math.cos(2 * math.pi * j / n), math.sin(2 * math.pi * j / n)) for j in range(n // 2)]
    return half + [(-c, -s) for (c, s) in half]


def latlong_ellipsoid(a, b, c, nlon, nlat):
    """Latitude-longitude ellipsoid: poles, nlat-1 rings; nlat even so the equator is a ring.

    Point reflection maps ring i to ring nlat-i and longitude j to j + nlon/2; the quads of the
    southern half use the other diagonal, so the triangulation is point symmetric too.
    """
    assert nlat % 2 == 0 and nlon % 2 == 0
    cs = cos_sin_table(nlon)
    # polar angle t_i = pi i / nlat, i = 1..nlat-1; sin/cos symmetric about the equator.
    rings = []
    for i in range(1, nlat):
        if i <= nlat // 2:
            t = math.pi * i / nlat
            st, ct = math.sin(t), math.cos(t)
        else:
            st, ct = rings[nlat - i - 1][0], -rings[nlat - i - 1][1]
        if i == nlat // 2:
            st, ct = 1.0, 0.0
        rings.append((st, ct))
    verts = [(0.0, 0.0, q(c))]  # north pole
    for (st, ct) in rings:
        for (cl, sl) in cs:
            verts.append((q(a * st * cl), q(b * st * sl), q(c * ct)))
    verts.append((0.0, 0.0, -q(c)))  # south pole
    north, south = 0, len(verts) - 1

    def v(i, j):  # ring i = 0..nlat-2, longitude j
        return 1 + i * nlon + (j % nlon)

    faces = []
    for j in range(nlon):
        faces.append((north, v(0, j), v(0, j + 1)))
    for i in range(nlat - 2):
        for j in range(nlon):
            p, r, s, t = v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)
            # outward CCW order around the quad is p, r, s, t (down, then east).
            if i < (nlat - 2) // 2:
                faces.extend([(p, r, s), (p, s, t)])
            else:
                faces.extend([(p, r, t), (r, s, t)])
    for j in range(nlon):
        faces.append((south, v(nlat - 2, j + 1), v(nlat - 2, j)))
    return verts, faces


def capped_cylinder(radius, height, nseg, nz, ncap):
    """Cylinder about z, z in [-height/2, height/2]; nz (even) side bands; ncap cap rings."""
    assert nz % 2 == 0 and nseg % 2 == 0
    cs = cos_sin_table(nseg)
    h = height / 2
    verts = []

    def add(p):
        verts.append(p)
        return len(verts) - 1

    # side rings k = 0..nz from bottom (z = -h) to top
    zk = [q(-h + height * k / nz) for k in range(nz + 1)]
    for k in range(nz // 2 + 1, nz + 1):  # make z exactly antisymmetric
        zk[k] = -zk[nz - k]
    side = [[add((q(radius * cl), q(radius * sl), zk[k])) for (cl, sl) in cs] for k in range(nz + 1)]
    faces = []
    for k in range(nz):
        for j in range(nseg):
            j1 = (j + 1) % nseg
            p, r, s, t = side[k][j], side[k][j1], side[k + 1][j1], side[k + 1][j]
            # outward CCW: p (bottom, j), r (bottom, j+1), s (top, j+1), t (top, j)
            if k < nz // 2:
                faces.extend([(p, r, s), (p, s, t)])
            else:
                faces.extend([(p, r, t), (r, s, t)])

    def cap(top):
        z = zk[nz] if top else zk[0]
        outer = side[nz] if top else side[0]
        # inner rings m = 1..ncap-1 at radius radius * m / ncap, same angles
        rings = [[add((q(radius * m / ncap * cl), q(radius * m / ncap * sl), z)) for (cl, sl) in cs]
                 for m in range(1, ncap)]
        rings.append(outer)
        centre = add((0.0, 0.0, z))
        for j in range(nseg):
            j1 = (j + 1) % nseg
            a, b = rings[0][j], rings[0][j1]
            faces.append((centre, a, b) if top else (centre, b, a))
        for m in range(ncap - 1):
            inner, out = rings[m], rings[m + 1]
            for j in range(nseg):
                j1 = (j + 1) % nseg
                p, r, s, t = inner[j], out[j], out[j1], inner[j1]
                # seen from +z, p r s t is counter-clockwise
                tris = [(p, r, s), (p, s, t)] if top else [(p, t, r), (r, t, s)]
                faces.extend(tris)

    cap(True)
    cap(False)
    return verts, faces


def tetra():
    verts = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    return verts, faces


def cube():
    verts = [(x, y, z) for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)]
    idx = {v: i for i, v in enumerate(verts)}

    def i(x, y, z):
        return idx[(float(x), float(y), float(z))]

    quads = [  # counter-clockwise from outside
        (i(-1, -1, -1), i(-1, 1, -1), i(1, 1, -1), i(1, -1, -1)),  # z = -1
        (i(-1, -1, 1), i(1, -1, 1), i(1, 1, 1), i(-1, 1, 1)),      # z = +1
        (i(-1, -1, -1), i(1, -1, -1), i(1, -1, 1), i(-1, -1, 1)),  # y = -1
        (i(-1, 1, -1), i(-1, 1, 1), i(1, 1, 1), i(1, 1, -1)),      # y = +1
        (i(-1, -1, -1), i(-1, -1, 1), i(-1, 1, 1), i(-1, 1, -1)),  # x = -1
        (i(1, -1, -1), i(1, 1, -1), i(1, 1, 1), i(1, -1, 1)),      # x = +1
    ]
    faces = []
    for a, b, c, d in quads:
        faces.extend([(a, b, c), (a, c, d)])
    return verts, faces


def fibonacci_sphere_cloud(n):
    """n points (n even) on the unit sphere along the Fibonacci spiral, as 9-decimal integers.

    Point i < n/2 has z = 1 - (2i + 1)/n and longitude i * golden angle; point n-1-i is its
    antipode (the spiral's own z is antisymmetric already), so the cloud is point symmetric.
    Returns integer triples: the coordinate is the integer / 10^9 (rounded half to even, which
    is symmetric, so -x is exactly the antipode's text).
    """
    assert n % 2 == 0
    golden = math.pi * (3.0 - math.sqrt(5.0))
    half = []
    for i in range(n // 2):
        z = 1.0 - (2 * i + 1) / n
        r = math.sqrt(1.0 - z * z)
        phi = golden * i
        half.append(tuple(round(c * 10**9) for c in (r * math.cos(phi), r * math.sin(phi), z)))
    pts = half + [tuple(-c for c in p) for p in reversed(half)]
    for p in pts:  # on the sphere up to the rounding, no two points equal
        assert abs(sum(c * c for c in p) - 10**18) < 4 * 10**9, p
    assert len(set(pts)) == n
    return pts


def nine_decimals(k):
    """The integer k / 10^9 as a decimal with exactly 9 decimals ("-0.012345678")."""
    sign = "-" if k < 0 else ""
    whole, frac = divmod(abs(k), 10**9)
    return f"{sign}{whole}.{frac:09d}"


def write_xyz(path, comment, pts):
    lines = [f"# {comment}", "# x y z nx ny nz (the normal is the outward unit normal, = the point)"]
    for p in pts:
        text = " ".join(nine_decimals(c) for c in p)
        lines.append(text + " " + text)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="ascii", newline="\n") as out:
        out.write("\n".join(lines) + "\n")
    os.replace(tmp, path)
    size = os.path.getsize(path)
    if size >= 200 * 1024:
        raise SystemExit(f"{path}: {size} bytes, over 200 KB")


# --------------------------------------------------------------------------------------------
# Exact checks


def check(name, verts, faces):
    for p in verts:
        for x in p:
            assert math.isfinite(x) and Fraction(x) * SCALE == int(Fraction(x) * SCALE), (name, p)
    if len(set(verts)) != len(verts):
        raise SystemExit(f"{name}: duplicate vertices")
    iv = [tuple(int(Fraction(x) * SCALE) for x in p) for p in verts]
    directed = set()
    for f in faces:
        if len(set(f)) != 3:
            raise SystemExit(f"{name}: face {f} repeats a vertex")
        for k in range(3):
            e = (f[k], f[(k + 1) % 3])
            if e in directed:
                raise SystemExit(f"{name}: directed edge {e} used twice")
            directed.add(e)
    for (u, v) in directed:
        if (v, u) not in directed:
            raise SystemExit(f"{name}: edge {(u, v)} is a boundary edge")
    vol6 = 0
    for (i, j, k) in faces:
        a, b, c = iv[i], iv[j], iv[k]
        u = [c[t] - a[t] for t in range(3)]
        w = [b[t] - a[t] for t in range(3)]
        n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
        if n == (0, 0, 0):
            raise SystemExit(f"{name}: degenerate face {(i, j, k)}")
        vol6 += (a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0]))
    if vol6 <= 0:
        raise SystemExit(f"{name}: volume {vol6} is not positive")
    used = {v for f in faces for v in f}
    if len(used) != len(verts):
        raise SystemExit(f"{name}: unused vertices")
    return Fraction(vol6, 6 * SCALE ** 3)


def exact_decimal(x):
    """The exact, terminating decimal expansion of a dyadic double, shortest form."""
    f = Fraction(x)
    if f.denominator == 1:
        return str(f.numerator)
    k = f.denominator.bit_length() - 1  # denominator is 2^k
    assert f.denominator == 1 << k
    digits = abs(f.numerator) * 5 ** k  # f = digits / 10^k
    sign = "-" if f < 0 else ""
    whole, frac = divmod(digits, 10 ** k)
    frac_text = str(frac).rjust(k, "0").rstrip("0")
    return f"{sign}{whole}.{frac_text}"


def write_off(path, comment, verts, faces):
    lines = ["OFF", f"# {comment}", f"{len(verts)} {len(faces)} 0"]
    for p in verts:
        lines.append(" ".join(exact_decimal(x) for x in p))
    for f in faces:
        lines.append("3 " + " ".join(str(i) for i in f))
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="ascii", newline="\n") as out:
        out.write("\n".join(lines) + "\n")
    os.replace(tmp, path)
    for p in verts:  # the written text must be exactly the double, and read back as it
        for x in p:
            assert Fraction(exact_decimal(x)) == Fraction(x) and float(exact_decimal(x)) == x
    size = os.path.getsize(path)
    if size >= 400 * 1024:
        raise SystemExit(f"{path}: {size} bytes, over 400 KB")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "data")
    os.makedirs(out, exist_ok=True)
    meshes = [
        ("box", "2 x 1 x 0.5 box centred at the origin, grid 32 x 16 x 4 (cells 1/16 x 1/16 x 1/8)",
         box(2, 1, Fraction(1, 2), 32, 16, 4)),
        ("ellipsoid", "ellipsoid semi-axes 1 0.7 0.5, 64 longitudes x 32 latitude bands, "
         "coordinates in 2^-20 Z, point symmetric", latlong_ellipsoid(1.0, 0.7, 0.5, 64, 32)),
        ("cylinder", "cylinder radius 0.5 height 2 about z, 64 segments, 16 bands, 4 cap rings, "
         "coordinates in 2^-20 Z, point symmetric", capped_cylinder(0.5, 2.0, 64, 16, 4)),
        ("tetra", "unit corner tetrahedron, volume 1/6", tetra()),
        ("cube", "cube of side 2 centred at the origin", cube()),
    ]
    for name, comment, (verts, faces) in meshes:
        vol = check(name, verts, faces)
        write_off(os.path.join(out, name + ".off"), comment, verts, faces)
        print(f"{name}.off: {len(verts)} vertices, {len(faces)} faces, volume {float(vol):.9g}")
    cloud = fibonacci_sphere_cloud(2000)
    write_xyz(os.path.join(out, "sphere_cloud.xyz"),
              "unit sphere, 2000 points on the Fibonacci spiral, point symmetric (point 1999 - i = "
              "-point i), outward normals", cloud)
    print(f"sphere_cloud.xyz: {len(cloud)} points")


if __name__ == "__main__":
    main()
