"""Certified grasp labels for a folder of meshes, on Dask distributed.

  python3 -m certgrasp.dataset MESHES... --out OUT_DIR [--grasps-per-object G] [--fingers N]
      [--model hard|sfl|sfe] [--mu X] [--mu-torsion X] [--edges M] [--seed S] [--icr-best K]
      [--workers K] [--scheduler ADDRESS] [--quiet]

MESHES are mesh files or folders of them (.off, .obj, .ply, .stl). Each object is one Dask task:
it samples G grasps (N distinct usable contact points each, uniformly, from a generator seeded by
the seed and the file's stem, so the grasps do not depend on the workers) and labels every grasp
with certgrasp's certified answer (filtered arithmetic: status, `certifies`, exact Q^2, Q) and the
float answer. Optionally the K best force-closure grasps also get their ICRs (alpha = 1/2).

The client writes, for each object, `OUT_DIR/<stem>.jsonl` (one grasp per line) atomically when
the object's task returns, and `OUT_DIR/manifest.json` (settings, versions, per object `done` or
`failed` with the reason) atomically after each object. Rerunning with the same settings skips
the objects that are done; a task whose worker dies is run again by Dask on another worker (its
file is written once, by the client, from the one result that arrives); an object that cannot be
read or labelled is recorded as failed and the others go on.

Without --scheduler an embedded LocalCluster runs one single-threaded worker process per core
(--workers K to choose); with --scheduler ADDRESS the tasks go to an existing cluster (started
with Debian's `dask-scheduler` and `dask-worker`), whose workers must import certgrasp and read
the mesh paths as given. Needs Debian's python3-distributed. Exit codes: 0 every object done, 3
some objects failed, 2 bad arguments, 130 interrupted (the manifest keeps what was done).
"""

import argparse
import json
import os
import sys
import tempfile
import time
import zlib

SCHEMA_VERSION = 1
MESH_EXTENSIONS: "tuple[str, ...]" = (".off", ".obj", ".ply", ".stl")


class DatasetError(Exception):
    """Bad arguments or an output directory that belongs to another run."""


def mesh_files(inputs: "list[str]") -> "list[str]":
    """The mesh files named by `inputs` (files, or folders searched non-recursively), sorted by
    path; raises DatasetError for a missing input, a folder without meshes or two meshes with
    the same stem (their output files would collide)."""
    files = []
    for item in inputs:
        if os.path.isdir(item):
            found = sorted(os.path.join(item, f) for f in os.listdir(item)
                           if f.lower().endswith(MESH_EXTENSIONS) and os.path.isfile(os.path.join(item, f)))
            if not found:
                raise DatasetError(f"{item}: no mesh files ({', '.join(MESH_EXTENSIONS)}) in the folder")
            files += found
        elif os.path.isfile(item):
            files.append(item)
        else:
            raise DatasetError(f"{item}: no such file or folder")
    stems = {}
    for f in files:
        stem = os.path.splitext(os.path.basename(f))[0]
        if stem in stems:
            raise DatasetError(f"{stems[stem]} and {f} have the same stem '{stem}': their outputs would collide")
        stems[stem] = f
    return sorted(files)


def default_settings(**changes: object) -> "dict[str, object]":
    """The labelling settings (JSON-serialisable), with `changes` applied."""
    s = {"grasps_per_object": 100, "fingers": 4, "model": "hard", "mu": "1/2", "mu_torsion": None, "edges": 8,
         "seed": 1, "icr_best": 0, "icr_alpha": "1/2", "schema": SCHEMA_VERSION}
    for k, v in changes.items():
        if k not in s:
            raise DatasetError(f"unknown setting '{k}'")
        s[k] = v
    if s["grasps_per_object"] < 1 or s["fingers"] < 2 or s["icr_best"] < 0:
        raise DatasetError("grasps-per-object must be >= 1, fingers >= 2 and icr-best >= 0")
    if s["model"] not in ("hard", "sfl", "sfe"):
        raise DatasetError(f"model must be hard, sfl or sfe (got {s['model']!r})")
    if s["model"] != "hard" and s["mu_torsion"] is None:
        raise DatasetError(f"the {s['model']} model needs mu-torsion")
    if s["model"] == "hard" and s["mu_torsion"] is not None:
        raise DatasetError("mu-torsion does not apply to the hard model")
    return s


def _model(settings):
    import certgrasp
    if settings["model"] == "hard":
        return certgrasp.hard_finger(settings["mu"], edges=settings["edges"])
    if settings["model"] == "sfl":
        return certgrasp.soft_finger_linear(settings["mu"], settings["mu_torsion"], edges=settings["edges"])
    return certgrasp.soft_finger_elliptic(settings["mu"], settings["mu_torsion"])


def sample_grasps(usable: "object", stem: str, settings: "dict[str, object]") -> "list[list[int]]":
    """The object's grasps: `grasps_per_object` sets of `fingers` distinct usable points, from a
    numpy generator seeded by (seed, CRC-32 of the stem): the same on every worker and machine."""
    import numpy as np
    rng = np.random.default_rng([int(settings["seed"]), zlib.crc32(stem.encode())])
    pool = np.flatnonzero(usable)
    if len(pool) < settings["fingers"]:
        raise ValueError(f"{len(pool)} usable contact points, fewer than {settings['fingers']} fingers")
    return [sorted(int(p) for p in rng.choice(pool, settings["fingers"], replace=False))
            for _ in range(settings["grasps_per_object"])]


def label_object(path: str, settings: "dict[str, object]") -> "dict[str, object]":
    """Labels one object (the body of a task; runs on a worker). Returns a dict with `stem`,
    `state` ('done' or 'failed'), `rows` (done) or `reason` (failed), and timings."""
    import numpy as np
    import certgrasp
    stem = os.path.splitext(os.path.basename(path))[0]
    t0 = time.perf_counter()
    try:
        obj = certgrasp.load_object(path)
        t_load = time.perf_counter() - t0
        model = _model(settings)
        usable = np.any(np.asarray(obj.normals) != 0, axis=1)
        grasps = sample_grasps(usable, stem, settings)
        contacts = np.array(grasps, dtype=np.int64)
        t1 = time.perf_counter()
        exact = certgrasp.grasp_quality_batch(obj, contacts, model, "filtered", threads=1, exact_values=True)
        t_certified = time.perf_counter() - t1
        t2 = time.perf_counter()
        flt = certgrasp.grasp_quality_batch(obj, contacts, model, "float", threads=1)
        t_float = time.perf_counter() - t2
        rows = []
        for k, g in enumerate(grasps):
            err = exact.errors.get(k, "")
            rows.append({
                "contacts": g,
                "status": exact.status_names[exact.status[k]],
                "certifies": exact.certifies_names[exact.certifies[k]],
                "quality_squared": str(exact.quality_squared[k]),
                "quality": float(exact.quality[k]),
                "status_float": flt.status_names[flt.status[k]],
                "quality_float": float(flt.quality[k]),
                **({"error": err} if err else {}),
                **({"error_float": flt.errors[k]} if k in flt.errors else {}),
            })
        t3 = time.perf_counter()
        if settings["icr_best"]:
            best = sorted((k for k, r in enumerate(rows) if r["status"] == "interior"),
                          key=lambda k: (-exact.quality[k], grasps[k]))[:settings["icr_best"]]
            for k in best:
                icr = certgrasp.independent_contact_regions(obj, grasps[k], model, alpha=settings["icr_alpha"],
                                                            threads=1)
                rows[k]["icr"] = {"alpha": settings["icr_alpha"], "certified": icr.certified,
                                  "region_sizes": [int(n) for n in icr.region_sizes]}
        return {"stem": stem, "path": path, "state": "done", "rows": rows, "num_points": obj.num_points,
                "seconds": {"load": t_load, "certified": t_certified, "float": t_float,
                            "icr": time.perf_counter() - t3, "total": time.perf_counter() - t0}}
    except (certgrasp.Error, ValueError, OSError) as e:
        return {"stem": stem, "path": path, "state": "failed", "reason": f"{type(e).__name__}: {e}",
                "seconds": {"total": time.perf_counter() - t0}}


def _versions():
    import certgrasp
    out = {"certgrasp": certgrasp.__version__, "python": sys.version.split()[0]}
    for name in ("dask", "distributed", "numpy"):
        try:
            out[name] = __import__(name).__version__
        except ImportError:
            out[name] = None
    return out


def _write_json(path, data):
    import certgrasp
    certgrasp.write_output_file(path, (json.dumps(data, indent=1, sort_keys=True) + "\n").encode())


def _write_rows(out_dir, result):
    import certgrasp
    text = "".join(json.dumps(r, sort_keys=True) + "\n" for r in result["rows"])
    certgrasp.write_output_file(os.path.join(out_dir, result["stem"] + ".jsonl"), text.encode())


def _load_manifest(out_dir, settings):
    path = os.path.join(out_dir, "manifest.json")
    if not os.path.exists(path):
        return {"settings": settings, "objects": {}}
    with open(path) as f:
        manifest = json.load(f)
    if manifest.get("settings") != settings:
        raise DatasetError(f"{out_dir} holds a run with other settings ({manifest.get('settings')}); "
                           "use another output folder")
    return manifest


def label_dataset(inputs: "list[str]", out_dir: str, settings: "dict[str, object] | None" = None, workers: int = 0,
                  scheduler: "str | None" = None, progress: "object" = None) -> "dict[str, object]":
    """Labels every mesh of `inputs` (see mesh_files) into `out_dir` and returns the manifest
    (dict). `workers` worker processes of an embedded LocalCluster (0: one per core), or the
    cluster at `scheduler` (an address such as tcp://host:8786). Objects the manifest of
    `out_dir` lists as done, with their file present, are skipped. progress(done, total, stem,
    state) is called in the client after each object."""
    from distributed import Client, LocalCluster, as_completed
    settings = settings or default_settings()
    files = mesh_files(inputs)
    os.makedirs(out_dir, exist_ok=True)
    manifest = _load_manifest(out_dir, settings)
    manifest["versions"] = _versions()
    objects = manifest["objects"]
    todo = []
    for f in files:
        stem = os.path.splitext(os.path.basename(f))[0]
        entry = objects.get(stem)
        if entry and entry.get("state") == "done" and os.path.exists(os.path.join(out_dir, stem + ".jsonl")):
            continue
        todo.append(f)
    manifest["skipped"] = len(files) - len(todo)
    _write_json(os.path.join(out_dir, "manifest.json"), manifest)
    if not todo:
        return manifest
    cluster = scratch = None
    if scheduler:
        client = Client(scheduler)
    else:
        n = workers or os.cpu_count() or 1
        # The embedded workers' scratch space (Dask's lock files): removed with the cluster.
        scratch = tempfile.TemporaryDirectory(prefix="certgrasp-dask-")
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               local_directory=scratch.name)
        client = Client(cluster)
    try:
        # Large objects first: the run's end is not held up by one big task started last.
        todo.sort(key=lambda f: -os.path.getsize(f))
        futures = {client.submit(label_object, f, settings, key=f"certgrasp-label-{os.path.basename(f)}-{i}",
                                 pure=False): f for i, f in enumerate(todo)}
        done = 0
        for future in as_completed(futures):
            try:
                result = future.result()
            except Exception as e:  # the task itself failed: e.g. it killed its workers (KilledWorker)
                f = futures[future]
                result = {"stem": os.path.splitext(os.path.basename(f))[0], "path": f, "state": "failed",
                          "reason": f"{type(e).__name__}: {e}", "seconds": {}}
            entry = {"state": result["state"], "path": result["path"], "seconds": result["seconds"]}
            if result["state"] == "done":
                _write_rows(out_dir, result)
                entry["grasps"] = len(result["rows"])
                entry["num_points"] = result["num_points"]
            else:
                entry["reason"] = result["reason"]
            objects[result["stem"]] = entry
            _write_json(os.path.join(out_dir, "manifest.json"), manifest)
            done += 1
            if progress:
                progress(done, len(todo), result["stem"], result["state"])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
            scratch.cleanup()
    return manifest


def main(argv: "list[str] | None" = None) -> int:
    p = argparse.ArgumentParser(prog="python3 -m certgrasp.dataset",
                                description="certified grasp labels for meshes, on Dask distributed")
    p.add_argument("meshes", nargs="+", help="mesh files or folders of them")
    p.add_argument("--out", required=True, help="output folder (JSON Lines per object, manifest.json)")
    p.add_argument("--grasps-per-object", type=int, default=100)
    p.add_argument("--fingers", type=int, default=4)
    p.add_argument("--model", default="hard", choices=("hard", "sfl", "sfe"))
    p.add_argument("--mu", default="1/2", help="friction coefficient (decimal or p/q, exact)")
    p.add_argument("--mu-torsion", default=None, help="torsional coefficient (sfl, sfe)")
    p.add_argument("--edges", type=int, default=8, help="cone edges m (hard, sfl)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--icr-best", type=int, default=0, help="ICRs (alpha 1/2) of the K best grasps per object")
    p.add_argument("--workers", type=int, default=0, help="LocalCluster worker processes (0: one per core)")
    p.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress on stderr")
    args = p.parse_args(argv)
    try:
        settings = default_settings(grasps_per_object=args.grasps_per_object, fingers=args.fingers,
                                    model=args.model, mu=args.mu, mu_torsion=args.mu_torsion, edges=args.edges,
                                    seed=args.seed, icr_best=args.icr_best)
        t0 = time.time()

        tty = sys.stderr.isatty()

        def report(done, total, stem, state):
            # A bar redrawn in place on a terminal, one line per object otherwise (logs).
            if args.quiet:
                return
            text = f"{done}/{total} objects, {stem}: {state}, {time.time() - t0:.1f} s"
            if tty:
                filled = 30 * done // total
                end = "\n" if done == total else ""
                print(f"\rcertgrasp dataset: [{'#' * filled}{'.' * (30 - filled)}] {text}\033[K", end=end,
                      file=sys.stderr, flush=True)
            else:
                print(f"certgrasp dataset: {text}", file=sys.stderr, flush=True)

        manifest = label_dataset(args.meshes, args.out, settings, args.workers, args.scheduler, report)
    except DatasetError as e:
        print(f"certgrasp dataset: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("certgrasp dataset: interrupted; manifest.json lists the objects done", file=sys.stderr)
        return 130
    failed = [s for s, e in manifest["objects"].items() if e["state"] == "failed"]
    if not args.quiet:
        print(f"certgrasp dataset: {len(manifest['objects']) - len(failed)} objects done, {len(failed)} failed, "
              f"{manifest['skipped']} skipped (done before)", file=sys.stderr)
    return 3 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
