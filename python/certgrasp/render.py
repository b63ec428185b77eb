"""Pictures of certgrasp results: the object with each independent contact region in its own
colour and the starting contacts marked, drawn with matplotlib's mplot3d (Poly3DCollection).

Three ways in:

* ``python3 -m certgrasp.render RESULT.json --png out.png`` (``certgrasp render`` runs this with
  Debian's python3): reads RESULT.json with the library's reader (certgrasp.read_result_file),
  rebuilds its object as the computation did and draws it; options ``--elev E --azim A
  --size WxH --views auto|1|2 --regions certified|nominal|maximal --mesh FILE | --cloud FILE
  --outline RESULT2.json --outline-regions SET --outline-label TEXT --title TEXT --no-legend
  --quiet``.
* From Python::

      from certgrasp import render
      render.render_result("result.json", "out.png")                 # a RESULT.json
      render.render_regions(obj, contacts, icr.regions, "out.png")   # objects in memory
      fig = render.render_regions(obj, contacts, icr.regions)        # a Figure (notebooks)
      render.render_regions(obj, contacts, icr.regions, "out.svg")   # PNG, PDF or SVG by extension

* ``render_scene(scene, png)`` on a *scene*: a dict with ``kind`` ("faces", "vertices" or
  "cloud"), ``vertices`` (n x 3, file units), ``faces`` (m x 3 vertex indices, empty for clouds),
  ``oriented`` (true when the mesh is closed and its faces are counter-clockwise seen from
  outside), ``point_normals`` (clouds only: one outward normal per point), ``regions`` (one list
  of point indices per finger), ``contacts`` (one point index per finger), ``contact_points`` and
  ``contact_normals`` (inward, any length), and optionally ``title`` and ``labels`` (one legend
  text per finger), ``outline`` (lists of point indices drawn as black outlines, e.g. another
  result's regions: add_outline) with ``outline_label``.

Exit codes of the program: 0 written, 2 bad input (RESULT.json, object, option), 4 internal error
(a bug; please report), 5 matplotlib or numpy missing, 128 + signal when interrupted (the PNG is
then whole or absent). Errors are one line on stderr starting with ``certgrasp: error:`` (``certgrasp:
internal error`` for exit code 4).
"""

import functools
import io
import math
import os
import signal
import sys

EXIT_INPUT = 2
EXIT_INTERNAL = 4
EXIT_MISSING = 5

# The longest title in characters: longer ones do not fit a picture of at most 8000 pixels, and
# matplotlib fails to draw the title's bitmap from about 2,000 characters on (the limit of
# `certgrasp render --title`, src/cli/render_command.cpp).
MAX_TITLE_CHARACTERS = 500

# The colours of `certgrasp icr --ply` (ColorBrewer Set1 and a teal), one per finger.
PALETTE = [(228, 26, 28), (55, 126, 184), (77, 175, 74), (152, 78, 163),
           (255, 127, 0), (166, 86, 40), (247, 129, 191), (0, 170, 170)]
GREY = (200, 200, 200)

# Regions of at most this many points are drawn on top of the finger lines, outlined, and their
# contact marker becomes a ring, so that a region of one to a few faces is not hidden under it.
SMALL_REGION = 8


class SceneError(ValueError):
    """The scene or an argument is malformed (exit code 2 from main)."""


def region_color(i):
    """The RGB colour (0..255) of finger i's region."""
    return PALETTE[i % len(PALETTE)]


def _import_plotting():
    try:
        import numpy as np
        import matplotlib
    except ImportError as e:
        raise ImportError(
            f"{e.name} is not importable by {sys.executable}; "
            "install Debian's python3-matplotlib (scripts/install-deps.sh)") from e
    return np, matplotlib


def _direction(elev, azim, np):
    """Unit vector from the centre towards matplotlib's camera for view_init(elev, azim)."""
    e, a = math.radians(elev), math.radians(azim)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def _region_elements(scene, np):
    """Per region: unit outward normals and weights (area for faces, 1 for points)."""
    kind = scene["kind"]
    V = scene["_V"]
    out = []
    if kind == "cloud":
        N = scene["_PN"]
        for r in scene["regions"]:
            idx = np.asarray(r, dtype=np.int64)
            out.append((N[idx], np.ones(len(idx))))
        return out
    F = scene["_F"]
    cross = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    area = np.linalg.norm(cross, axis=1)
    unit = cross / np.maximum(area, 1e-300)[:, None]
    if kind == "faces":
        for r in scene["regions"]:
            idx = np.asarray(r, dtype=np.int64)
            out.append((unit[idx], area[idx]))
        return out
    # vertices: area-weighted vertex normals
    vn = np.zeros_like(V)
    for k in range(3):
        np.add.at(vn, F[:, k], cross)
    vn /= np.maximum(np.linalg.norm(vn, axis=1), 1e-300)[:, None]
    for r in scene["regions"]:
        idx = np.asarray(r, dtype=np.int64)
        out.append((vn[idx], np.ones(len(idx))))
    return out


def _visible_fractions(elements, d, two_sided, np):
    """Per region: the area-weighted mean of max(0, n . d) (|n . d| for a two-sided mesh)."""
    out = []
    for n, w in elements:
        c = n @ d
        c = np.abs(c) if two_sided else np.maximum(c, 0)
        out.append(float((w * c).sum() / w.sum()))
    return np.array(out)


_CANDIDATE_ELEVS = (20, 30, 45, 60, -20, -30, -45, -60)


def default_views(scene, count=None):
    """The views [(elev, azim), ...] in degrees from which the regions are best seen.

    Each candidate direction d is scored by the sum over regions of the fraction of the region's
    (projected) area that faces d, so that every finger's region counts equally. The candidates
    are oblique views that show the object's shape: elevations +-20..60 degrees, azimuths every
    15 degrees but not along an axis; a small term prefers elevation 30 among nearly equal
    candidates. A second view (count=2, or count=None when the first view shows some region by
    less than a fifth) is the best one for what the first view shows poorly: each region weighted
    by 1 minus its fraction in the first view. For an object without regions, [(30, -60)].
    """
    np, _ = _import_plotting()
    _prepare(scene, np)
    elements = [(n, w) for n, w in _region_elements(scene, np) if len(w) and w.sum() > 0]
    if not elements:
        return [(30.0, -60.0)] if count != 2 else [(30.0, -60.0), (-30.0, 120.0)]
    two_sided = scene["kind"] != "cloud" and not scene["oriented"]
    candidates = [(float(e), float(a)) for e in _CANDIDATE_ELEVS for a in range(-180, 180, 15) if a % 90 != 0]
    fractions = [_visible_fractions(elements, _direction(e, a, np), two_sided, np) for e, a in candidates]

    def best(weights):
        top = None
        for (e, a), f in zip(candidates, fractions):
            score = float(weights @ f) - 0.02 * abs(e - 30) / 30
            if top is None or score > top[0] + 1e-12:
                top = (score, e, a, f)
        return top

    first = best(np.ones(len(elements)))
    views = [(first[1], first[2])]
    if count == 2 or (count is None and first[3].min() < 0.2):
        second = best(1 - first[3])
        views.append((second[1], second[2]))
    return views


def default_view(scene):
    """The best single view (elev, azim) in degrees (see default_views)."""
    return default_views(scene, 1)[0]


def _prepare(scene, np):
    if "_V" in scene:
        return
    kind = scene.get("kind")
    if kind not in ("faces", "vertices", "cloud"):
        raise SceneError(f"scene: kind must be faces, vertices or cloud (got {kind!r})")
    V = np.asarray(scene.get("vertices", []), dtype=float).reshape(-1, 3)
    F = np.asarray(scene.get("faces", []), dtype=np.int64).reshape(-1, 3)
    if len(V) == 0:
        raise SceneError("scene: no vertices")
    if not np.all(np.isfinite(V)):
        raise SceneError("scene: non-finite vertex coordinate")
    if len(F) and (F.min() < 0 or F.max() >= len(V)):
        raise SceneError("scene: face index out of range")
    if kind != "cloud" and len(F) == 0:
        raise SceneError("scene: a mesh scene needs faces")
    n_points = len(V) if kind in ("vertices", "cloud") else len(F)
    for i, r in enumerate(scene.get("regions", [])):
        if any(not (0 <= int(p) < n_points) for p in r):
            raise SceneError(f"scene: region {i + 1} has a point index outside [0, {n_points})")
    for c in scene.get("contacts", []):
        if not (0 <= int(c) < n_points):
            raise SceneError(f"scene: contact {c} outside [0, {n_points})")
    scene.setdefault("regions", [])
    scene.setdefault("contacts", [])
    scene.setdefault("oriented", False)
    scene["_V"], scene["_F"], scene["_n"] = V, F, n_points
    if kind == "cloud":
        PN = np.asarray(scene.get("point_normals", []), dtype=float).reshape(-1, 3)
        if len(PN) != len(V):
            raise SceneError("scene: a cloud needs one normal per point")
        scene["_PN"] = PN / np.maximum(np.linalg.norm(PN, axis=1), 1e-300)[:, None]


def _membership(scene, np):
    """Region index per point (-1: none) and the number of points in several regions."""
    member = np.full(scene["_n"], -1, dtype=np.int64)
    shared = 0
    for i, r in enumerate(scene["regions"]):
        idx = np.asarray(r, dtype=np.int64)
        shared += int(np.count_nonzero(member[idx] >= 0))
        free = idx[member[idx] < 0]
        member[free] = i
    return member, shared


def _draw_view(ax, scene, elev, azim, np, zoom=1.5, far_labels=True):
    """Draws the object, its regions and the contacts on the 3D axes `ax`; returns whether some
    contact is on the far side."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    kind, V, F = scene["kind"], scene["_V"], scene["_F"]
    member = scene["_member"]
    ax.computed_zorder = False
    ax.view_init(elev=elev, azim=azim)
    ax.set_axis_off()
    eye = _direction(elev, azim, np)
    up = np.array([0.0, 0.0, 1.0]) - eye[2] * eye
    up = up / np.linalg.norm(up) if np.linalg.norm(up) > 1e-9 else np.array([1.0, 0.0, 0.0])
    right = np.cross(eye, up)
    light = eye + 0.35 * up - 0.25 * right  # a headlight, a little from the upper left
    light /= np.linalg.norm(light)
    lo, hi = V.min(axis=0), V.max(axis=0)
    half = max(float((hi - lo).max()) / 2, 1e-12)
    pad = 0.3 * half  # room for the finger lines
    lo, hi = lo - pad, hi + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(hi - lo), zoom=zoom)  # equal scale on the three axes

    palette = scene["_palette"]
    grey = np.array(GREY, dtype=float) / 255
    if kind == "cloud":
        base = np.where(member[:, None] >= 0, palette[np.maximum(member, 0) % len(palette)], grey)
        facing = scene["_PN"] @ eye
        shade = 0.5 + 0.5 * np.clip(scene["_PN"] @ light, 0, 1)
        keep = facing > 0.0  # a cloud hides nothing: draw only the points facing the camera
        P = V[keep]
        width = ax.figure.get_size_inches()[0] * ax.figure.dpi * ax.get_position().width
        ax.scatter(P[:, 0], P[:, 1], P[:, 2], c=np.clip(base[keep] * shade[keep, None], 0, 1),
                   s=max(6.0, 20.0 * width / 800), depthshade=False, linewidths=0, zorder=1)
    else:
        cross = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
        unit = cross / np.maximum(np.linalg.norm(cross, axis=1), 1e-300)[:, None]
        if kind == "faces":
            face_region = member
        else:
            # a face takes the region that holds at least two of its vertices
            vm = member[F]
            face_region = np.full(len(F), -1, dtype=np.int64)
            for a, b in ((0, 1), (0, 2), (1, 2)):
                same = (vm[:, a] == vm[:, b]) & (vm[:, a] >= 0) & (face_region < 0)
                face_region[same] = vm[same, a]
        base = np.where(face_region[:, None] >= 0, palette[np.maximum(face_region, 0) % len(palette)], grey)
        lit = unit @ light
        if scene["oriented"]:
            keep = unit @ eye > 0  # back faces of a closed, outward mesh are hidden anyway
            lit = np.clip(lit, 0, 1)
        else:
            keep = np.ones(len(F), dtype=bool)
            lit = np.abs(lit)
        color = np.clip(base * (0.5 + 0.5 * lit)[:, None], 0, 1)
        ax.add_collection3d(Poly3DCollection(V[F[keep]], facecolors=color[keep], edgecolors=color[keep],
                                             linewidths=0.6, zorder=1))
        for edges in scene.get("_outline_edges", []):
            # an outline edge is drawn where one of its faces is seen
            seen = edges[keep[edges[:, 2]]]
            if len(seen):
                ax.add_collection3d(Line3DCollection(V[seen[:, :2]], colors="black", linewidths=1.3, zorder=2))
        for i in scene["_small"]:
            sel = (face_region == i) & keep
            if sel.any():
                ax.add_collection3d(Poly3DCollection(V[F[sel]], facecolors=color[sel], edgecolors="black",
                                                     linewidths=0.9, zorder=3.5))

    if kind != "faces":
        for i in scene["_small"]:
            idx = np.asarray(scene["regions"][i], dtype=np.int64)
            if len(idx):
                P = V[idx]
                ax.scatter(P[:, 0], P[:, 1], P[:, 2], s=28, c=[palette[i % len(palette)]], edgecolors="black",
                           linewidths=0.7, depthshade=False, zorder=3.5)
    contacts = list(scene["contacts"])
    if not contacts:
        return False
    cp, cn = scene["_cp"], scene["_cn"]
    length = 0.28 * half
    visible = (-cn) @ eye > -1e-9
    for i, (p, n) in enumerate(zip(cp, cn)):
        tail = p - length * n  # the finger pushes along the inward normal
        # a contact on the far side is drawn before (under) the object: only what sticks out of
        # the silhouette shows, dotted
        front = bool(visible[i])
        ax.plot([tail[0], p[0]], [tail[1], p[1]], [tail[2], p[2]], color="black",
                linestyle="-" if front else ":", linewidth=1.6, zorder=3 if front else 0)
        # The dot is filled with the finger's region colour: a region of one face (the contact's
        # own) stays visible under its marker.
        fill = scene["_palette"][i % len(scene["_palette"])] if i < len(scene["regions"]) else "black"
        ring = i in scene["_small"]
        ax.scatter([p[0]], [p[1]], [p[2]], s=48 if ring else 70, marker="o",
                   facecolors="none" if ring else ([fill] if front else "white"),
                   edgecolors="black", linewidths=1.4, depthshade=False, zorder=4 if front else 0)
        # beyond the tail; a finger pointing (nearly) at the camera would hide its dot behind
        # the label: moved up on the screen then
        lab = tail - 0.12 * length * n + (0.18 * half * up if abs(float(n @ eye)) > 0.8 else 0)
        if not front and not far_labels:
            continue
        ax.text(lab[0], lab[1], lab[2], str(i + 1) if front else f"{i + 1} (far side)",
                fontsize=11 if front else 9, fontweight="bold" if front else "normal", ha="center",
                va="center", zorder=5, color="black" if front else "0.3",
                bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="black" if front else "0.5",
                          linewidth=0.6, linestyle="-" if front else ":"))
    return not visible.all()


def _outline_edges(scene, np):
    """Per outline region (scene key ``outline``: lists of point indices of the same object, e.g.
    the regions of another result): its boundary edges as rows (vertex a, vertex b, face), the
    edges of exactly one of its faces. A vertex region takes the faces with at least two of its
    vertices, as in the drawing. Clouds have no faces: no outline."""
    outline = scene.get("outline") or []
    if scene["kind"] == "cloud" or not outline:
        return []
    F = scene["_F"]
    out = []
    for k, r in enumerate(outline):
        idx = np.asarray(r, dtype=np.int64)
        if len(idx) and (idx.min() < 0 or idx.max() >= scene["_n"]):
            raise SceneError(f"scene: outline region {k + 1} has a point index outside [0, {scene['_n']})")
        if scene["kind"] == "faces":
            faces = np.unique(idx)
        else:
            inside = np.zeros(len(scene["_V"]), dtype=bool)
            inside[idx] = True
            faces = np.flatnonzero(inside[F].sum(axis=1) >= 2)
        if not len(faces):
            continue
        e = np.concatenate([F[faces][:, [0, 1]], F[faces][:, [1, 2]], F[faces][:, [2, 0]]])
        owner = np.concatenate([faces, faces, faces])
        key = np.sort(e, axis=1)
        _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
        once = counts[inverse.reshape(-1)] == 1
        out.append(np.column_stack([key[once], owner[once]]))
    return out


def _seen_in_views(scene, angles, np):
    """Per region: whether some of it faces the camera in one of the views."""
    elements = _region_elements(scene, np)
    two_sided = scene["kind"] != "cloud" and not scene["oriented"]
    seen = np.zeros(len(elements), dtype=bool)
    for e, a in angles:
        d = _direction(e, a, np)
        for i, (n, w) in enumerate(elements):
            if len(w) and w.sum() > 0:
                c = n @ d
                seen[i] |= bool(((np.abs(c) if two_sided else c) > 1e-9).any())
    return seen


FORMATS = ("png", "pdf", "svg")


def _output_format(path, format):
    """The picture format: `format` if given, else the extension of `path` (PNG without one)."""
    if format is None:
        ext = os.path.splitext(os.fspath(path))[1].lower().lstrip(".")
        format = ext if ext else "png"
    if format not in FORMATS:
        raise SceneError(f"format: png, pdf or svg (got {format!r}; from the option, else from the file "
                         f"name's extension)")
    return format


def render_scene(scene, png_path=None, elev=None, azim=None, size=(800, 600), title=None, legend=True, views=None,
                 format=None):
    """Draws `scene` (see the module docstring). With a path, writes the picture there and returns
    the list of (elev, azim) used; the file is written as the library writes its outputs
    (certgrasp.write_output_file): a regular file atomically (a temporary file in the same
    directory, renamed over the target; a symbolic link is written through to its target), a
    device or FIFO directly; a directory is refused (FileError). `format` is "png", "pdf" or
    "svg"; by default the path's extension says which (PNG when it has none); another raises
    SceneError before anything is drawn. Without a path (None), returns the matplotlib Figure
    (a notebook shows it; nothing is written).

    `elev` and `azim` are degrees (matplotlib's view_init) of the first view; a missing one is
    chosen by default_views. `views` is 1 or 2 pictures side by side, None to add the second one
    only when the first shows some region poorly (see default_views); a second view given
    angles is the opposite side, (-elev, azim + 180). `size` is (width, height) in pixels; a
    title longer than MAX_TITLE_CHARACTERS raises SceneError. Returns the list of (elev, azim)
    used."""
    fmt = _output_format(png_path, format) if png_path is not None else None
    np, matplotlib = _import_plotting()
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    _prepare(scene, np)
    width, height = size
    if not (64 <= width <= 8000 and 64 <= height <= 8000):
        raise SceneError(f"size: width and height must be between 64 and 8000 pixels (got {width}x{height})")
    if views not in (None, 1, 2):
        raise SceneError(f"views: 1 or 2 (got {views!r})")
    if elev is None or azim is None:
        chosen = default_views(scene, views)
        e0, a0 = chosen[0]
        first = (e0 if elev is None else elev, a0 if azim is None else azim)
        if elev is None and azim is None:
            angles = chosen
        else:
            angles = [first] + ([(-first[0], first[1] + 180)] if len(chosen) == 2 else [])
    else:
        angles = [(elev, azim)] + ([(-elev, azim + 180)] if views == 2 else [])
    angles = [(float(e), float(((a + 180) % 360) - 180)) for e, a in angles]
    kind = scene["kind"]
    scene["_member"], shared = _membership(scene, np)
    scene["_small"] = {i for i, r in enumerate(scene["regions"]) if 0 < len(r) <= SMALL_REGION}
    scene["_outline_edges"] = _outline_edges(scene, np)
    scene["_palette"] = np.array([region_color(i) for i in range(max(1, len(scene["regions"])))],
                                 dtype=float) / 255
    contacts = list(scene["contacts"])
    if contacts:
        cp = np.asarray(scene.get("contact_points", []), dtype=float).reshape(-1, 3)
        cn = np.asarray(scene.get("contact_normals", []), dtype=float).reshape(-1, 3)
        if len(cp) != len(contacts) or len(cn) != len(contacts):
            raise SceneError("scene: contact_points and contact_normals need one row per contact")
        scene["_cp"] = cp
        scene["_cn"] = cn / np.maximum(np.linalg.norm(cn, axis=1), 1e-300)[:, None]

    text = title if title is not None else scene.get("title")
    if text is not None and len(str(text)) > MAX_TITLE_CHARACTERS:
        raise SceneError(f"title: at most {MAX_TITLE_CHARACTERS} characters fit a picture (got {len(str(text))})")
    dpi = 100
    # A Figure without pyplot: no global state, no backend switched in the caller's session.
    fig = _displayed_figure_class(Figure)(figsize=(width / dpi, height / dpi), dpi=dpi)
    if text is None and "result" in scene:
        text = default_title(scene["result"], scene["result"].get("region_set", "certified"))
    hidden = False
    for k, (e, a) in enumerate(angles):
        w = 1.0 / len(angles)
        bottom = 0.16 if (legend and len(angles) == 2) else 0.0
        ax = fig.add_axes([k * w, bottom, w, 0.94 - bottom], projection="3d", proj_type="ortho")
        two = len(angles) == 2
        hidden |= _draw_view(ax, scene, e, a, np, zoom=1.2 if two else 1.5, far_labels=not two)

    handles = []
    palette = scene["_palette"]
    labels = scene.get("labels") or default_labels(contacts, scene["regions"], kind)
    seen = _seen_in_views(scene, angles, np)
    for i, r in enumerate(scene["regions"]):
        label = labels[i] if i < len(labels) else f"finger {i + 1}: {len(r)} points"
        if len(r) and not seen[i]:
            label += " (not visible in this view)"
        handles.append(Patch(facecolor=palette[i % len(palette)], edgecolor="black", linewidth=0.5, label=label))
    if scene["regions"]:
        handles.append(Patch(facecolor=np.array(GREY) / 255, edgecolor="black", linewidth=0.5,
                             label="not in a region"))
    if contacts:
        handles.append(Line2D([], [], color="black", marker="o", markersize=7, linewidth=1.6,
                              markerfacecolor=palette[0] if scene["regions"] else "black",
                              label="starting contact and finger direction"))
        if hidden:
            handles.append(Line2D([], [], color="black", marker="o", markerfacecolor="white", markersize=7,
                                  linestyle=":", linewidth=1.6, label="contact on the far side (hidden)"))
    if scene.get("_outline_edges"):
        handles.append(Line2D([], [], color="black", linewidth=1.3,
                              label=scene.get("outline_label") or "outline: the compared regions"))
    if shared:
        handles.append(Patch(facecolor="none", edgecolor="none",
                             label=f"{shared} point(s) in several regions: first finger's colour"))
    if legend and handles:
        fontsize = max(7, min(11, int(9 * width / 800)))
        if len(angles) == 2:
            # as many columns as the longest label lets fit across the picture (about 0.6 em per
            # character plus the marker), at most 3
            longest = max(len(h.get_label()) for h in handles)
            fit = int(width // (longest * 0.6 * fontsize * dpi / 72 + 40))
            ncol = max(1, min(3, fit, len(handles)))
            fig.legend(handles=handles, loc="lower center", ncol=ncol, fontsize=fontsize, frameon=True,
                       framealpha=0.9)
            # the views above the legend's rows
            rows = -(-len(handles) // ncol)
            bottom = min(0.45, 0.03 + rows * 1.5 * fontsize / 72 * dpi / height)
            for k, ax in enumerate(fig.axes):
                ax.set_position([k / len(angles), bottom, 1 / len(angles), 0.94 - bottom])
        else:
            fig.legend(handles=handles, loc="lower left", fontsize=fontsize, frameon=True, framealpha=0.9)
    if text:
        fig.suptitle(text, fontsize=max(8, min(13, int(11 * width / 800))), y=0.985)

    if png_path is None:
        return fig

    import certgrasp

    picture = io.BytesIO()
    fig.savefig(picture, format=fmt, dpi=dpi)
    certgrasp.write_output_file(os.fspath(png_path), picture.getvalue())
    return angles


def scene_from_result(result, region_set=None, mesh_path=None, cloud_path=None):
    """The scene of a RESULT.json of `certgrasp icr` (or the JSON of `certgrasp grasp --json`),
    given as a path or as a certgrasp.ResultFile, read and its object rebuilt by the library so
    that point indices mean what they meant to the computation.

    `region_set` is "certified" (the key ``regions``, the default for None), "nominal" or
    "maximal"; a result of grasp has no regions, so a region_set for it raises SceneError; a mesh
    file `mesh_path` or a point-cloud file `cloud_path` replaces the object path stored in the result. Raises certgrasp.FileError or
    certgrasp.InputError for a malformed result or object."""
    import certgrasp

    r = certgrasp.read_result_file(os.fspath(result)) if isinstance(result, (str, os.PathLike)) else result
    if r.command != "icr" and region_set is not None:
        raise SceneError(f"regions: a result of {r.command} has no regions (got {region_set!r})")
    region_set = region_set or "certified"
    regions = r.regions_named(region_set) if r.command == "icr" else []
    if cloud_path:
        obj = r.object(cloud_path, cloud=True)
    elif mesh_path:
        obj = r.object(mesh_path, cloud=False)
    else:
        obj = r.object()
    summary = {"command": r.command, "settings": r.settings, "region_set": region_set}
    summary.update({k: v for k, v in r.to_json().items()
                    if k in ("mesh", "cloud", "q_s", "q_r", "regions_kind", "certified", "grasps")})
    return scene_from_object(obj, r.contacts, regions, default_title(summary, region_set))


@functools.lru_cache(maxsize=None)
def _displayed_figure_class(figure_class):
    """matplotlib's Figure with a PNG representation, so that IPython and Jupyter show it when a
    cell returns it: a Figure made without pyplot is otherwise shown only after `%matplotlib
    inline` (which registers a display for every Figure and then takes precedence)."""

    class DisplayedFigure(figure_class):
        def _repr_png_(self):
            buffer = io.BytesIO()
            self.savefig(buffer, format="png")
            return buffer.getvalue()

    return DisplayedFigure


def decimal_text(text):
    """A rational like "1/5" as a decimal ("0.2"): exact when it terminates within 6 digits,
    else 4 significant digits; anything else unchanged."""
    from fractions import Fraction

    try:
        q = Fraction(str(text))
    except (ValueError, ZeroDivisionError):
        return str(text)
    for digits in range(7):
        if (q * 10 ** digits).denominator == 1:
            return f"{float(q):.{digits}f}" if digits else str(q.numerator)
    return f"{float(q):.4g}"


def default_title(result, region_set="certified"):
    """One line: object, model, mu and the qualities."""
    s = result.get("settings", {})
    obj = os.path.basename(result.get("mesh") or result.get("cloud") or "object")
    parts = [obj, f"{s.get('model', '?')} mu = {decimal_text(s.get('mu', '?'))}"]
    if result.get("command") == "grasp":
        g = (result.get("grasps") or [{}])[0]
        if "quality" in g:
            parts.append(f"Q = {g['quality']:.4g}")
        return "certgrasp grasp: " + ", ".join(parts)
    if "q_s" in result:
        parts.append(f"Q_s = {result['q_s']:.4g}, Q_r = {result['q_r']:.4g}")
    kind = result.get("regions_kind", "") if region_set == "certified" else region_set
    proven = region_set == "certified" and result.get("certified", True)
    label = f"{kind} regions" + ("" if proven else ", NOT certified")
    return f"certgrasp icr ({label}): " + ", ".join(parts)


def default_labels(contacts, regions, kind):
    unit = {"faces": "face", "vertices": "vertex", "cloud": "point"}.get(kind, "point")
    plural = {"face": "faces", "vertex": "vertices", "point": "points"}
    out = []
    for i, r in enumerate(regions):
        c = f" (start {contacts[i]})" if i < len(contacts) else ""
        out.append(f"finger {i + 1}{c}: {len(r)} {unit if len(r) == 1 else plural[unit]}")
    return out


def render_result(result, png_path=None, elev=None, azim=None, size=(800, 600), region_set=None,
                  mesh_path=None, title=None, legend=True, views=None, format=None, outline=None,
                  outline_set=None, outline_label=None):
    """Renders a RESULT.json of `certgrasp icr` (or the JSON of `certgrasp grasp`) to `png_path`
    (see render_scene: PNG, PDF or SVG; without a path, returns the Figure); needs the
    `certgrasp` module. `outline`: a second RESULT.json of the same object whose regions
    (`outline_set`, default certified) are drawn as black outlines over the colours, labelled
    `outline_label` in the legend (see add_outline). Returns the list of (elev, azim) used."""
    scene = scene_from_result(result, region_set, mesh_path)
    if outline is not None:
        add_outline(scene, outline, outline_set, outline_label)
    return render_scene(scene, png_path, elev, azim, size, title, legend, views, format)


def add_outline(scene, result, region_set=None, label=None):
    """Adds the regions of another RESULT.json (path or certgrasp.ResultFile) of the same object
    to `scene` as outlines (their boundary edges, drawn in black over the colours): e.g. the hard
    finger's regions over the soft finger's. Raises SceneError when the two objects differ (point
    kind or count) or the result has no regions."""
    import certgrasp

    r = certgrasp.read_result_file(os.fspath(result)) if isinstance(result, (str, os.PathLike)) else result
    if r.command != "icr":
        raise SceneError(f"outline: a result of {r.command} has no regions")
    regions = r.regions_named(region_set or "certified")
    n = r.to_json().get("num_points")
    here = len(scene["faces"]) if scene["kind"] == "faces" else len(scene["vertices"])
    if n is not None and int(n) != here:
        raise SceneError(f"outline: its object has {n} points, the picture's has {here}")
    scene["outline"] = [[int(p) for p in reg] for reg in regions]
    if label is not None:
        scene["outline_label"] = label
    return scene


def scene_from_object(obj, contacts, regions=(), title=None):
    """The scene of a `certgrasp.GraspObject` with regions (lists or arrays of point indices, one
    per finger, e.g. IcrResult.regions) and starting contacts (point indices)."""
    import numpy as np

    kind = obj.point_kind
    contacts = [int(c) for c in contacts]
    regions = [[int(p) for p in r] for r in regions]
    points, normals = np.asarray(obj.points), np.asarray(obj.normals)
    scene = {
        "kind": kind,
        "vertices": points if kind == "cloud" else np.asarray(obj.mesh.vertices),
        "faces": np.zeros((0, 3), dtype=np.int64) if kind == "cloud" else np.asarray(obj.mesh.faces),
        "oriented": bool(obj.closed and obj.consistently_oriented),
        "regions": regions,
        "contacts": contacts,
        "contact_points": points[contacts] if contacts else np.zeros((0, 3)),
        "contact_normals": normals[contacts] if contacts else np.zeros((0, 3)),
        "labels": default_labels(contacts, regions, kind),
    }
    if title is not None:
        scene["title"] = title
    if kind == "cloud":
        scene["point_normals"] = -normals
    return scene


def render_regions(obj, contacts, regions, path=None, title=None, **options):
    """Draws a `certgrasp.GraspObject` with `regions` and the starting `contacts` (options as for
    render_scene: elev, azim, size, legend, views, format). With `path`, writes a PNG, PDF or SVG
    (by `format` or the extension) and returns the views used; without, returns the matplotlib
    Figure, which a notebook displays."""
    return render_scene(scene_from_object(obj, contacts, regions, title), path, title=title, **options)


def _parse_size(text):
    try:
        w, h = text.lower().split("x")
        return int(w), int(h)
    except ValueError:
        raise SceneError(f"size: expected WIDTHxHEIGHT in pixels, e.g. 800x600 (got {text!r})") from None


class _Terminated(BaseException):
    """SIGTERM or SIGHUP: unwinds like Ctrl-C so that the temporary PNG is removed."""

    def __init__(self, sig):
        super().__init__(sig)
        self.sig = sig


def _on_signal(sig, _frame):
    signal.signal(sig, signal.SIG_DFL)  # a second signal ends the process at once
    raise _Terminated(sig)


def _error(message, code):
    print(f"certgrasp: error: {message}", file=sys.stderr)
    return code


def _interrupted(e):
    """Whether a KeyboardInterrupt is in the chain of causes of exception `e`."""
    while e is not None:
        if isinstance(e, KeyboardInterrupt):
            return True
        e = e.__cause__ or e.__context__
    return False


def _internal_error(e):
    text = f"{type(e).__name__}: {e}".replace("\n", " ")
    print(f"certgrasp: internal error (please report): {text}", file=sys.stderr)
    return EXIT_INTERNAL


def main(argv=None):
    """`certgrasp render`: draws RESULT.json into a PNG; returns the exit code."""
    import argparse

    for sig in (signal.SIGTERM, signal.SIGHUP):
        if signal.getsignal(sig) != signal.SIG_IGN:
            signal.signal(sig, _on_signal)
    p = argparse.ArgumentParser(prog="certgrasp render",
                                description="draw a RESULT.json (regions in colour, starting contacts marked) "
                                            "into a PNG with matplotlib")
    p.add_argument("result", help="RESULT.json of `certgrasp icr` (or the JSON of `certgrasp grasp --json`)")
    output = p.add_mutually_exclusive_group(required=True)
    output.add_argument("--png", help="output PNG (whatever the file name)")
    output.add_argument("--pdf", help="output PDF, vector (whatever the file name)")
    output.add_argument("--svg", help="output SVG, vector (whatever the file name)")
    output.add_argument("--out", help="output picture: PNG, PDF or SVG by the file name's extension")
    p.add_argument("--elev", type=float, help="camera elevation of the first view, degrees")
    p.add_argument("--azim", type=float, help="camera azimuth of the first view, degrees")
    p.add_argument("--size", default="800x600", help="WIDTHxHEIGHT in pixels")
    p.add_argument("--views", choices=("auto", "1", "2"), default="auto", help="pictures side by side")
    p.add_argument("--regions", choices=("certified", "nominal", "maximal"),
                   help="which regions (default: certified)")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--mesh", help="the object mesh (default: the path in RESULT.json)")
    group.add_argument("--cloud", help="the object point cloud (default: the path in RESULT.json)")
    p.add_argument("--outline", help="a second RESULT.json of the same object: its regions drawn as outlines")
    p.add_argument("--outline-regions", choices=("certified", "nominal", "maximal"),
                   help="which regions of --outline (default: certified)")
    p.add_argument("--outline-label", help="legend text of the outlines")
    p.add_argument("--title", help="title line (default: object, model, mu, Q_s and Q_r)")
    p.add_argument("--no-legend", action="store_true", help="no legend")
    p.add_argument("--quiet", "-q", action="store_true", help="no summary on stderr")
    args = p.parse_args(argv)
    chosen = [(f, getattr(args, f)) for f in ("png", "pdf", "svg") if getattr(args, f) is not None]
    out_format, target = chosen[0] if chosen else (None, args.out)
    try:
        # `certgrasp render` execs this program with these signals blocked: delivered from here on.
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM, signal.SIGHUP})
        try:
            _import_plotting()
            import certgrasp
        except ImportError as e:
            if _interrupted(e):  # numpy turns a Ctrl-C during its import into an ImportError
                raise KeyboardInterrupt from None
            return _error(f"render: {e}", EXIT_MISSING)
        try:
            # Before any work: the PNG is neither an input nor where no file can be written.
            result = certgrasp.read_result_file(args.result)
            certgrasp.check_output_paths(
                [p for p in (args.result, args.mesh or args.cloud or result.resolved_object_path(), args.outline) if p],
                [target])
            scene = scene_from_result(result, args.regions, args.mesh, args.cloud)
            if args.outline is not None:
                add_outline(scene, args.outline, args.outline_regions, args.outline_label)
            elif args.outline_regions is not None or args.outline_label is not None:
                raise SceneError("outline: --outline-regions and --outline-label need --outline FILE")
            views = None if args.views == "auto" else int(args.views)
            angles = render_scene(scene, target, args.elev, args.azim, _parse_size(args.size), args.title,
                                  not args.no_legend, views, format=out_format)
        except certgrasp.InternalError as e:
            return _internal_error(e)
        except (certgrasp.Error, SceneError, OSError) as e:
            return _error(e, EXIT_INPUT)
        except Exception as e:  # a bug of the renderer (or of matplotlib): one line, not a traceback
            return _internal_error(e)
    except KeyboardInterrupt:
        return _error("interrupted by a signal; unfinished output files removed", 128 + signal.SIGINT)
    except _Terminated as t:
        return _error("interrupted by a signal; unfinished output files removed", 128 + t.sig)
    if not args.quiet:
        width, height = _parse_size(args.size)
        seen = "".join(f", view --elev {e:g} --azim {a:g}" for e, a in angles)
        print(f"certgrasp render: wrote {target} ({width}x{height} pixels, {len(scene['regions'])} regions, "
              f"{len(scene['contacts'])} contacts{seen})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
