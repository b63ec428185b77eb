#!/usr/bin/env python3
"""Writes the seed corpus of the certgrasp fuzz targets into fuzz/corpus/<target>/.

Deterministic: running it again rewrites the same bytes. Seeds named ok-* must be accepted by
their target (tests/robustness/fuzz_smoke_test.cpp checks this); the others (bad-*) are inputs
that must be refused with a clear error, kept because they steer the mutations towards the
parsers' error paths. Regressions found by fuzzing live in fuzz/corpus/regressions/<target>/
and are not written by this script.

Usage: fuzz/make_corpus.py [OUTDIR]   (default: the corpus directory next to this script)
"""

import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "corpus")

# A tetrahedron and a cube, outward counter-clockwise.
TET_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TET_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
CUBE_V = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
CUBE_F = [(0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3), (0, 4, 5), (0, 5, 1),
          (2, 3, 7), (2, 7, 6), (0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5)]
# Non-trivial binary fractions (exact in float and double).
ODD_V = [(-1.25, -0.375, 0.5), (0.75, -0.375, 0.5), (-1.25, 1.625, 0.5), (-1.25, -0.375, 2.5)]


def put(target, name, data):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def fmt(x):
    return repr(float(x)) if isinstance(x, float) else str(x)


def off(v, f, header="OFF"):
    s = header + "\n%d %d 0\n" % (len(v), len(f))
    s += "".join(" ".join(fmt(c) for c in p) + "\n" for p in v)
    s += "".join("3 %d %d %d\n" % t for t in f)
    return s


def obj(v, f):
    s = "# certgrasp fuzz seed\no thing\n"
    s += "".join("v " + " ".join(fmt(c) for c in p) + "\n" for p in v)
    s += "".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in f)
    return s


def ply_ascii(v, f, ptype="double", extra=""):
    s = "ply\nformat ascii 1.0\ncomment certgrasp fuzz seed\n"
    s += "element vertex %d\nproperty %s x\nproperty %s y\nproperty %s z\n%s" % (len(v), ptype, ptype, ptype, extra)
    s += "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(f)
    s += "".join(" ".join(fmt(c) for c in p) + ("" if not extra else " 7") + "\n" for p in v)
    s += "".join("3 %d %d %d\n" % t for t in f)
    return s


def ply_binary(v, f, endian="<", ptype="float"):
    name = "binary_little_endian" if endian == "<" else "binary_big_endian"
    code = "f" if ptype == "float" else "d"
    s = ("ply\nformat %s 1.0\nelement vertex %d\nproperty %s x\nproperty %s y\nproperty %s z\n"
         "element face %d\nproperty list uchar int vertex_indices\nend_header\n") % (
        name, len(v), ptype, ptype, ptype, len(f))
    b = s.encode()
    for p in v:
        b += struct.pack(endian + code * 3, *p)
    for t in f:
        b += struct.pack(endian + "B3i", 3, *t)
    return b


def normal(v, t):
    a, b, c = (v[i] for i in t)
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])


def stl_ascii(v, f):
    s = "solid seed\n"
    for t in f:
        n = normal(v, t)
        s += "  facet normal %s %s %s\n    outer loop\n" % tuple(fmt(x) for x in n)
        for i in t:
            s += "      vertex %s %s %s\n" % tuple(fmt(x) for x in v[i])
        s += "    endloop\n  endfacet\n"
    return s + "endsolid seed\n"


def stl_binary(v, f):
    b = b"certgrasp fuzz seed".ljust(80, b" ") + struct.pack("<I", len(f))
    for t in f:
        b += struct.pack("<3f", *normal(v, t))
        for i in t:
            b += struct.pack("<3f", *v[i])
        b += b"\0\0"
    return b


def main():
    # --- wrench files -------------------------------------------------------------------------
    cross = "".join(" ".join(("1" if k == i else "0") if s > 0 else ("-1" if k == i else "0")
                             for k in range(6)) + "\n" for i in range(6) for s in (1, -1))
    put("wrench_file", "ok-cross-polytope.txt", "# 6D cross-polytope, Q^2 = 1/6\n" + cross)
    put("wrench_file", "ok-seven-columns.txt",
        "".join("%d %s\n" % (i // 2, line) for i, line in enumerate(cross.splitlines())))
    put("wrench_file", "ok-rationals.txt",
        "1/3 1/5 -8/15 0 0 0\n0 1/3 1/5 -8/15 0 0  # comment\n\n0 0 1/3 1/5 -8/15 0\n"
        "0 0 0 1/3 1/5 -8/15\n-8/15 0 0 0 1/3 1/5\n1/5 -8/15 0 0 0 1/3\n1/7 2/7 0 -3/7 0 0\n"
        "-1 0 0 0 0 0\n0 -1 0 0 0 0\n0 0 -1 0 0 0\n0 0 0 -1 0 0\n0 0 0 0 -1 0\n0 0 0 0 0 -1\n")
    put("wrench_file", "ok-decimals.txt",
        "1.5e-3 -2.25 +0.5 .5 5. 1E2\n-1e-30 1e30 0.1 0.2 0.3 -0.4\n")
    put("wrench_file", "ok-flat.txt", "1 0 0 0 0 0\n0 1 0 0 0 0\n-1 -1 0 0 0 0\n")
    put("wrench_file", "ok-simplex.txt",
        "".join(" ".join("1" if k == i else "0" for k in range(6)) + "\n" for i in range(6)) +
        "-1 -1 -1 -1 -1 -1\n")
    put("wrench_file", "bad-columns.txt", "1 2 3 4 5\n")
    put("wrench_file", "bad-nan.txt", "1 2 3 nan 5 6\n")
    put("wrench_file", "bad-contact.txt", "-1 1 2 3 4 5 6\n")
    put("wrench_file", "bad-zero-denominator.txt", "1/0 2 3 4 5 6\n")
    put("wrench_file", "ok-byte-order-mark.txt", "\ufeff1 0 0 0 0 0\n0 1 0 0 0 0\n")
    put("wrench_file", "bad-mixed-columns.txt", "1 0 0 0 0 0\n0 0 1 0 0 0 0\n")
    put("wrench_file", "bad-nul.txt", "1 0 0\x00 0 0 0\n")
    put("wrench_file", "bad-long-number.txt", "1" * 5000 + " 0 0 0 0 0\n")

    # --- OFF ----------------------------------------------------------------------------------
    put("mesh_off", "ok-tetra.off", off(TET_V, TET_F))
    put("mesh_off", "ok-cube.off", "# cube\n" + off(CUBE_V, CUBE_F))
    put("mesh_off", "ok-odd-coordinates.off", off(ODD_V, TET_F))
    put("mesh_off", "ok-inward-tetra.off", off(TET_V, [(a, c, b) for a, b, c in TET_F]))
    put("mesh_off", "ok-counts-split.off", "OFF\n4\n4 0\n" + off(TET_V, TET_F).split("\n", 2)[2])
    put("mesh_off", "ok-coff.off",
        "COFF\n4 4 0\n" + "".join("%d %d %d 255 0 0 255\n" % p for p in TET_V) +
        "".join("3 %d %d %d\n" % t for t in TET_F))
    put("mesh_off", "ok-homogeneous.off",
        "4OFF\n4 4 0\n" + "".join("%d %d %d 2\n" % p for p in TET_V) +
        "".join("3 %d %d %d\n" % t for t in TET_F))
    put("mesh_off", "ok-open.off", off(TET_V, TET_F[:3]))
    b = b"OFF BINARY\n" + struct.pack(">3i", 4, 4, 0)
    for p in TET_V:
        b += struct.pack(">3f", *p)
    # As the OFF specification (and CGAL's writer) has it: each face ends with a colour count.
    # CGAL 5.5's polygon-soup reader does not read that count, so this file is refused (face 1
    # is misread); the variant without the counts is what it accepts.
    spec = b
    for t in TET_F:
        spec += struct.pack(">4i", 3, *t) + struct.pack(">i", 0)
    put("mesh_off", "binary-tetra-spec.off", spec)
    for t in TET_F:
        b += struct.pack(">4i", 3, *t)
    put("mesh_off", "ok-binary-tetra.off", b)
    put("mesh_off", "bad-quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
    put("mesh_off", "bad-index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    put("mesh_off", "bad-nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n")

    # --- OBJ ----------------------------------------------------------------------------------
    put("mesh_obj", "ok-tetra.obj", obj(TET_V, TET_F))
    put("mesh_obj", "ok-cube.obj", obj(CUBE_V, CUBE_F))
    put("mesh_obj", "ok-slashes.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\ng g0\ns off\n"
        "f 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\nf -4 -2 -3\nf 2/1 3/1 4/1\n")
    put("mesh_obj", "bad-quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    put("mesh_obj", "bad-zero-index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")

    # --- PLY (meshes) ------------------------------------------------------------------------
    put("mesh_ply", "ok-tetra-ascii.ply", ply_ascii(TET_V, TET_F))
    put("mesh_ply", "ok-cube-ascii-float.ply", ply_ascii(CUBE_V, CUBE_F, "float"))
    put("mesh_ply", "ok-extra-property.ply", ply_ascii(ODD_V, TET_F, "double", "property uchar quality\n"))
    put("mesh_ply", "ok-tetra-binary-le.ply", ply_binary(ODD_V, TET_F, "<", "float"))
    put("mesh_ply", "ok-tetra-binary-be.ply", ply_binary(ODD_V, TET_F, ">", "double"))
    put("mesh_ply", "ok-cube-binary-le.ply", ply_binary(CUBE_V, CUBE_F, "<", "double"))
    put("mesh_ply", "bad-truncated.ply", ply_ascii(TET_V, TET_F)[:-12])

    # --- STL ----------------------------------------------------------------------------------
    put("mesh_stl", "ok-tetra-ascii.stl", stl_ascii(TET_V, TET_F))
    put("mesh_stl", "ok-tetra-binary.stl", stl_binary(ODD_V, TET_F))
    put("mesh_stl", "ok-cube-binary.stl", stl_binary(CUBE_V, CUBE_F))
    put("mesh_stl", "bad-open-facet.stl", stl_ascii(TET_V, TET_F).rsplit("endfacet", 1)[0])

    # --- point clouds -------------------------------------------------------------------------
    octa = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1),
            (0.5, 0.5, 0.5), (-0.5, -0.5, -0.5), (0.5, -0.5, 0.5), (-0.5, 0.5, -0.5)]
    xyz = "".join("%s %s %s %s %s %s\n" % tuple(fmt(c) for c in p + p) for p in octa)
    put("cloud_xyz", "ok-octahedron.xyz", "# x y z nx ny nz, outward\n" + xyz)
    put("cloud_xyz", "ok-count-line.xyz", "%d\n" % len(octa) + xyz)
    put("cloud_xyz", "ok-exponents.xyz", "1e-3 2E+2 -.5 1 0 0\n-1e-3 -2E+2 .5 -1 0 0\n0 1 0 0 1 0\n")
    put("cloud_xyz", "bad-three-columns.xyz", "0 0 1\n1 0 0\n")
    put("cloud_xyz", "bad-zero-normal.xyz", "0 0 1 0 0 0\n1 0 0 1 0 0\n")
    s = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
         "property float nx\nproperty float ny\nproperty float nz\nend_header\n") % len(octa)
    put("cloud_ply", "ok-octahedron-ascii.ply", s + xyz)
    for endian, name in (("<", "le"), (">", "be")):
        fmt_name = "binary_little_endian" if endian == "<" else "binary_big_endian"
        h = ("ply\nformat %s 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
             "property double z\nproperty double nx\nproperty double ny\nproperty double nz\n"
             "property uchar red\nend_header\n") % (fmt_name, len(octa))
        b = h.encode()
        for p in octa:
            b += struct.pack(endian + "6dB", *(p + p), 9)
        put("cloud_ply", "ok-octahedron-binary-%s.ply" % name, b)
    put("cloud_ply", "bad-no-normals.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
        "end_header\n0 0 0\n")

    # --- numbers and keyword options ---------------------------------------------------------
    for i, t in enumerate(["0.3", "1/3", "-1.5e-3", "7", "+2/4", " 1e300 ", "1e-300", "-0", ".5", "5.",
                           "123456789012345678901234567890/7", "1E+2", "2.5e-324", "1.7976931348623157e308"]):
        put("rational", "ok-%02d" % i, t)
    for i, t in enumerate(["exact", "float", "hard", "sfl", "sfe", "inner", "outer", "faces", "vertices",
                           "cloud", "inward", "outward", "nan", "inf", "1/0", "0x10", "1e", "--1", "1e9999999",
                           "1/-2", "", "1.2.3", "e5"]):
        put("rational", "word-%02d" % i, t)


if __name__ == "__main__":
    main()
