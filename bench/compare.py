#!/usr/bin/env python3
"""Side-by-side comparison of cloudcurve with other ways to get a curve from a thick 2D cloud.

Run by bench/run.sh (which makes the venv). For every size it writes a seeded cloud and its
true centre with `cloudcurve generate SHAPE -n N --seed S -o CLOUD --truth TRUTH`, then runs
every tool on that same file, each in its own child process with a time cap, and judges every
result with the same yardstick (`measure`): the tool's curve, sampled at 1000 points, against
the true centre polyline.

Tools:
  cloudcurve   `cloudcurve reconstruct CLOUD -o OUT.json -q`; the curve is the JSON `samples`.
               Timed as a whole process: start-up, file read and JSON write included.
  skeleton     image thinning: rasterise, skimage.morphology.skeletonize, longest path in the
               skeleton's 8-neighbour graph, scipy make_splprep. Pixel size from the rule
               px = 2r / k (k pixels across the band, r = mean half-thickness, known from the
               generator: an advantage cloudcurve does not get) for k in --pixels-across; the
               best k by Hausdorff is reported (which favours this baseline).
  prinpy       prinpy.local_curves.ConstrainedFitter (CLPC, Chen et al. 2016) with GreedyFit
               and SVDFit, tolerance = r. Its docs say it fits *ordered* data; on a shuffled
               cloud it fails ("No points found in radius") for tolerances up to 5r, and
               with larger ones returns a 2-7-vertex curve, so it is reported as failed.
  pcurve       Hastie-Stuetzle principal curve from pcurvepy2 (a port of R's princurve), the
               principal-curve package that does take unordered points; started from the
               first principal component (its default) and, separately, from the naive
               baseline's MST path (kNN/MST time then included).
  naive        kNN graph (k = 10) -> MST -> longest path (double Dijkstra on the tree) ->
               make_splprep with smoothing s = m r^2 / 3 (the variance of a uniform offset
               across the band times the number of points).
The baselines are timed from the points in memory (np.loadtxt excluded), which favours them.

Metric (docs/METHOD.md §5.2, implemented here so every tool is judged alike): both polylines are
densified to a spacing of at most r/20; distances are nearest-neighbour distances to the other
densified polyline (cKDTree). Hausdorff = max of the two one-sided maxima; mean = mean of the
two one-sided means (dense even spacing = arc-length weighting); coverage = share of the dense
truth within r of the fit. All divided by r.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

SAMPLES = 1000


# --------------------------------------------------------------------------- metric


def densify(poly: np.ndarray, step: float, closed: bool = False) -> np.ndarray:
    """Vertices of `poly` with extra points so that no gap exceeds `step`."""
    if closed:
        poly = np.vstack([poly, poly[:1]])
    seg = np.diff(poly, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    counts = np.maximum(1, np.ceil(lengths / step).astype(int))
    parts = [poly[i] + np.outer(np.arange(c) / c, seg[i]) for i, c in enumerate(counts)]
    parts.append(poly[-1:])
    return np.vstack(parts)


def measure(fit: np.ndarray, truth: np.ndarray, r: float, truth_closed: bool = False) -> dict:
    """Hausdorff/r, mean/r and coverage of `fit` (polyline) against `truth` (polyline)."""
    from scipy.spatial import cKDTree

    if fit is None or len(fit) < 2 or not np.all(np.isfinite(fit)):
        return {"hausdorff_r": None, "mean_r": None, "coverage": 0.0}
    step = r / 20.0
    f = densify(np.asarray(fit, float), step)
    t = densify(np.asarray(truth, float), step, truth_closed)
    d_ft, _ = cKDTree(t).query(f)
    d_tf, _ = cKDTree(f).query(t)
    return {
        "hausdorff_r": float(max(d_ft.max(), d_tf.max()) / r),
        "mean_r": float(0.5 * (d_ft.mean() + d_tf.mean()) / r),
        "coverage": float(np.mean(d_tf <= r)),
    }


# --------------------------------------------------------------------------- helpers


def spline_through(path: np.ndarray, smoothing: float) -> np.ndarray:
    """`SAMPLES` points of a smoothing cubic spline through the ordered `path`."""
    from scipy import interpolate

    # Drop repeated points: the chord-length parameter must be strictly increasing.
    keep = np.concatenate([[True], np.linalg.norm(np.diff(path, axis=0), axis=1) > 0])
    path = path[keep]
    u = np.linspace(0.0, 1.0, SAMPLES)
    if hasattr(interpolate, "make_splprep"):  # scipy >= 1.15
        spl, _ = interpolate.make_splprep(path.T, s=smoothing)
        return np.asarray(spl(u)).T
    tck, _ = interpolate.splprep(path.T, s=smoothing)
    return np.asarray(interpolate.splev(u, tck)).T


def longest_tree_path(graph) -> np.ndarray:
    """Vertex indices of the longest weighted path of a forest's largest tree (double
    Dijkstra: the farthest vertex from any vertex is an end of a diameter)."""
    from scipy.sparse.csgraph import connected_components, dijkstra

    _, labels = connected_components(graph, directed=False)
    big = np.bincount(labels).argmax()
    start = int(np.flatnonzero(labels == big)[0])
    d = dijkstra(graph, directed=False, indices=start)
    d[~np.isfinite(d)] = -1
    a = int(d.argmax())
    d, pred = dijkstra(graph, directed=False, indices=a, return_predecessors=True)
    d[~np.isfinite(d)] = -1
    b = int(d.argmax())
    path = [b]
    while path[-1] != a:
        path.append(int(pred[path[-1]]))
    return np.array(path[::-1])


# --------------------------------------------------------------------------- tools


def tool_naive(pts: np.ndarray, r: float, **_) -> dict:
    path = naive_path(pts)
    curve = spline_through(path, smoothing=len(path) * r * r / 3.0)
    return {"curve": curve, "note": f"path of {len(path)} points"}


def tool_skeleton(pts: np.ndarray, r: float, pixels_across: float, **_) -> dict:
    from scipy.sparse import coo_matrix
    from skimage.morphology import remove_small_holes, skeletonize

    px = 2.0 * r / pixels_across
    lo = pts.min(axis=0) - 2 * px
    ij = np.floor((pts - lo) / px).astype(np.int64)
    shape = tuple(ij.max(axis=0) + 3)
    img = np.zeros(shape, dtype=bool)
    img[ij[:, 0], ij[:, 1]] = True
    # Empty pixels inside the band (sparse sampling) would become loops of the skeleton.
    img = remove_small_holes(img, max_size=int(max(4, pixels_across**2)))
    skel = skeletonize(img)
    coords = np.argwhere(skel)
    if len(coords) < 4:
        raise RuntimeError("empty skeleton")
    index = -np.ones(shape, dtype=np.int64)
    index[coords[:, 0], coords[:, 1]] = np.arange(len(coords))
    rows, cols, w = [], [], []
    for di, dj in [(0, 1), (1, 0), (1, 1), (1, -1)]:
        nb = index[coords[:, 0] + di, coords[:, 1] + dj]
        ok = nb >= 0
        rows.append(np.flatnonzero(ok))
        cols.append(nb[ok])
        w.append(np.full(ok.sum(), np.hypot(di, dj)))
    n = len(coords)
    graph = coo_matrix((np.concatenate(w), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)).tocsr()
    # The skeleton graph has small cycles (8-connectivity triangles); take its MST first.
    from scipy.sparse.csgraph import minimum_spanning_tree

    path_px = coords[longest_tree_path(minimum_spanning_tree(graph))]
    path = lo + (path_px + 0.5) * px
    curve = spline_through(path, smoothing=len(path) * (px / 2.0) ** 2)
    return {"curve": curve, "note": f"pixel {px:.4g} ({pixels_across:g} across the band), {len(coords)} skeleton px"}


def tool_prinpy(pts: np.ndarray, r: float, algorithm: str, **_) -> dict:
    from prinpy.local_curves import ConstrainedFitter, GreedyFit, SVDFit

    alg = GreedyFit() if algorithm == "greedy" else SVDFit()
    curve = ConstrainedFitter(algorithm=alg, tolerance=r).fit(pts)
    samples = curve.interpolate_from_unit(np.linspace(0.0, 1.0, SAMPLES)).points
    return {"curve": np.asarray(samples, float), "note": f"{algorithm}, tolerance r"}


def naive_path(pts: np.ndarray) -> np.ndarray:
    """The ordered points of the naive baseline before its spline."""
    from scipy.sparse.csgraph import minimum_spanning_tree
    from sklearn.neighbors import kneighbors_graph

    g = kneighbors_graph(pts, n_neighbors=10, mode="distance", n_jobs=1)
    return pts[longest_tree_path(minimum_spanning_tree(g.maximum(g.T)))]


def tool_pcurve(pts: np.ndarray, r: float, init: str, **_) -> dict:
    """Hastie-Stuetzle principal curve (pcurvepy2, a port of R's princurve). `init` = "pca"
    (the package default: the first principal component) or "mst" (the naive baseline's path,
    every 10th point: a far better start than any principal-curve package makes itself)."""
    from pcurvepy2 import PrincipalCurve

    pc = PrincipalCurve(k=3)
    start = None if init == "pca" else naive_path(pts)[::10]
    pc.fit(pts, initial_points=start, param_s=len(pts) * r * r / 3.0, max_iter=10)
    return {"curve": np.asarray(pc.points, float), "note": f"init {init}"}


TOOLS = {"naive": tool_naive, "skeleton": tool_skeleton, "prinpy": tool_prinpy, "pcurve": tool_pcurve}


def child(args) -> None:
    """Runs one tool on one cloud and prints its result as JSON."""
    pts = np.loadtxt(args.cloud, comments="#")[:, :2]
    truth = np.loadtxt(args.truth, comments="#")[:, :2]
    kwargs = json.loads(args.kwargs)
    # Import outside the timed region.
    import scipy.interpolate, scipy.sparse.csgraph, scipy.spatial  # noqa: F401
    if args.tool in ("naive", "pcurve"):
        import sklearn.neighbors  # noqa: F401
    if args.tool == "skeleton":
        import skimage.morphology  # noqa: F401
    if args.tool == "prinpy":
        import prinpy.local_curves  # noqa: F401
    if args.tool == "pcurve":
        import pcurvepy2  # noqa: F401
    t = time.perf_counter()
    out = TOOLS[args.tool](pts, args.r, **kwargs)
    wall = time.perf_counter() - t
    res = {"wall_s": wall, "note": out.get("note", "")}
    res.update(measure(out["curve"], truth, args.r))
    print(json.dumps(res))


# --------------------------------------------------------------------------- driver


def run_tool(tool: str, cloud: Path, truth: Path, r: float, cap: float, **kwargs) -> dict:
    cmd = [sys.executable, __file__, "--child", tool, "--cloud", str(cloud), "--truth", str(truth),
           "--r", repr(r), "--kwargs", json.dumps(kwargs)]
    t = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=cap)
    except subprocess.TimeoutExpired:
        return {"status": f"timeout > {cap:g} s", "process_s": time.perf_counter() - t}
    elapsed = time.perf_counter() - t
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["?"])[-1]
        return {"status": f"failed: {last[:110]}", "process_s": elapsed,
                "note": ", ".join(f"{k}={v}" for k, v in kwargs.items())}
    res = json.loads(p.stdout.strip().splitlines()[-1])
    res.update(status="ok", process_s=elapsed)
    return res


def run_cloudcurve(exe: str, cloud: Path, truth: np.ndarray, r: float, cap: float, out: Path) -> dict:
    t = time.perf_counter()
    try:
        p = subprocess.run([exe, "reconstruct", str(cloud), "-o", str(out), "-q"],
                           capture_output=True, text=True, timeout=cap)
    except subprocess.TimeoutExpired:
        return {"status": f"timeout > {cap:g} s"}
    wall = time.perf_counter() - t
    if p.returncode != 0:
        return {"status": f"failed: {p.stderr.strip()[-160:]}", "wall_s": wall}
    d = json.loads(out.read_text())
    res = {"status": "ok", "wall_s": wall, "process_s": wall,
           "note": f"{len(d['ordered_points'])} ordered points, {len(d['curve']['control_points'])} control points"}
    res.update(measure(np.asarray(d["samples"], float)[:, :2], truth, r, truth_closed=False))
    return res


def ratio(x, y):
    return None if x is None or y is None or y == 0 else x / y


def fmt(x, spec=".3f"):
    return "—" if x is None else format(x, spec)


def markdown(rows: list[dict]) -> str:
    out = ["| points | tool | variant | status | wall s | wall ÷ cloudcurve | Hausdorff/r | ÷ cloudcurve | mean/r | ÷ cloudcurve | coverage |",
           "|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for row in rows:
        base = next((x for x in rows if x["points"] == row["points"] and x["tool"] == "cloudcurve"), None)
        ok = row.get("status") == "ok"
        bok = base is not None and base.get("status") == "ok"
        out.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
            row["points"], row["tool"], row.get("note", ""), row.get("status"),
            fmt(row.get("wall_s"), ".2f"),
            fmt(ratio(row.get("wall_s"), base.get("wall_s")) if ok and bok else None, ".2f"),
            fmt(row.get("hausdorff_r")),
            fmt(ratio(row.get("hausdorff_r"), base.get("hausdorff_r")) if ok and bok else None, ".2f"),
            fmt(row.get("mean_r")),
            fmt(ratio(row.get("mean_r"), base.get("mean_r")) if ok and bok else None, ".2f"),
            fmt(100 * row["coverage"], ".1f") + "%" if row.get("coverage") is not None else "—"))
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cloudcurve", default="target/release/cloudcurve", help="the cloudcurve binary")
    ap.add_argument("--sizes", default="10000,100000")
    ap.add_argument("--shape", default="spiral")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cap", type=float, default=120.0, help="time cap per tool run, seconds")
    ap.add_argument("--cloudcurve-cap", type=float, default=1800.0)
    ap.add_argument("--pixels-across", default="3,6", help="skeleton: pixels across the band (2r)")
    ap.add_argument("--workdir", default="target/bench-compare")
    ap.add_argument("--out", default="bench/results/compare.json")
    ap.add_argument("--markdown", default="bench/results/compare.md")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--cloud", help=argparse.SUPPRESS)
    ap.add_argument("--truth", help=argparse.SUPPRESS)
    ap.add_argument("--r", type=float, help=argparse.SUPPRESS)
    ap.add_argument("--kwargs", default="{}", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        args.tool = args.child
        child(args)
        return

    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    rows = []
    dead = set()  # tools that timed out at a smaller size are not run on larger ones
    for n in [int(s) for s in args.sizes.split(",")]:
        cloud = work / f"{args.shape}-{n}.xyz"
        truth_path = work / f"{args.shape}-{n}-truth.xyz"
        g = subprocess.run([args.cloudcurve, "generate", args.shape, "-n", str(n), "--seed", str(args.seed),
                            "-o", str(cloud), "--truth", str(truth_path)], capture_output=True, text=True, check=True)
        r = float(g.stderr.split("mean half-thickness")[1].split(")")[0])
        truth = np.loadtxt(truth_path)[:, :2]
        print(f"compare: n={n} r={r}", file=sys.stderr, flush=True)

        def record(tool, res):
            res.update(points=n, tool=tool)
            rows.append(res)
            print(f"compare: n={n} {tool} {res.get('note', '')}: {res.get('status')} "
                  f"{fmt(res.get('wall_s'), '.2f')} s H/r={fmt(res.get('hausdorff_r'))}", file=sys.stderr, flush=True)

        record("cloudcurve", run_cloudcurve(args.cloudcurve, cloud, truth, r, args.cloudcurve_cap, work / f"{args.shape}-{n}.json"))
        variants = [("skeleton", {"pixels_across": float(k)}) for k in args.pixels_across.split(",")]
        variants += [("prinpy", {"algorithm": "greedy"}), ("prinpy", {"algorithm": "svd"}),
                     ("pcurve", {"init": "pca"}), ("pcurve", {"init": "mst"}), ("naive", {})]
        for tool, kw in variants:
            key = (tool, json.dumps(kw, sort_keys=True))
            if key in dead:
                rows.append({"points": n, "tool": tool, "status": "skipped (timed out at a smaller size)",
                             "note": ", ".join(f"{k}={v}" for k, v in kw.items())})
                continue
            res = run_tool(tool, cloud, truth_path, r, args.cap, **kw)
            if res.get("status", "").startswith("timeout"):
                dead.add(key)
                res["note"] = ", ".join(f"{k}={v}" for k, v in kw.items())
            record(tool, res)
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(rows, indent=1))
        Path(args.markdown).write_text(markdown(rows))
    print(markdown(rows))


if __name__ == "__main__":
    main()
