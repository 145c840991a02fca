#!/usr/bin/env python3
"""cloudcurve against the image-thinning baseline, file in -> curve out, in one run on the
same files (BENCHMARKS.md "Side by side at 10^6 points").

    python bench/speed_ratio.py --cloudcurve target/release/cloudcurve --points 1000000 \
        --repeats 3 --markdown bench/results/speed-ratio.md

For each cloud (`cloudcurve generate SHAPE -n N --seed 7`: 2D sine and spiral, 3D helix) every
tool runs `--repeats` times, alternating, each run a fresh process; the table reports the
median wall time and its ratio to cloudcurve's, and the accuracy against the true centre.

The baseline is the one a user without our tool would write, and is not told the thickness:

  1. read the file (`np.loadtxt`);
  2. the median nearest-neighbour spacing of the cloud (scipy cKDTree, 20,000 query points);
  3. a raster (2D) or voxel grid (3D) whose cell is 3x that spacing, a cell set where a point
     falls; holes of up to 16 cells (64 in 3D) filled (`remove_small_holes`), since empty
     cells inside the band would become loops of the skeleton;
  4. `skimage.morphology.skeletonize` (Zhang's method in 2D, Lee's in 3D);
  5. the skeleton's 8- (26-) neighbour graph, its minimum spanning tree, the longest path;
  6. a smoothing spline through that path (`scipy.interpolate.make_splprep`,
     s = path length in cells x (cell/2)^2), sampled at 1000 points.

"algorithm only" is the same from the points in memory (steps 2-6), which favours the
baseline. cloudcurve's time is the whole `cloudcurve reconstruct FILE -o OUT.json -q`
process. Accuracy: the metric of bench/compare.py (densified polylines, cKDTree), in mean
half-thicknesses r of the generator.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compare import longest_tree_path, measure, spline_through  # noqa: E402

SHAPES = [("sine", 2), ("spiral", 2), ("helix", 3)]


def baseline(pts: np.ndarray) -> tuple[np.ndarray, str]:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import minimum_spanning_tree
    from scipy.spatial import cKDTree
    from skimage.morphology import remove_small_holes, skeletonize

    dim = pts.shape[1]
    tree = cKDTree(pts)
    step = max(1, len(pts) // 20000)
    d, _ = tree.query(pts[::step], k=2)
    spacing = float(np.median(d[:, 1]))
    px = 3.0 * spacing
    lo = pts.min(axis=0) - 2 * px
    ij = np.floor((pts - lo) / px).astype(np.int64)
    shape = tuple(ij.max(axis=0) + 3)
    img = np.zeros(shape, dtype=bool)
    img[tuple(ij.T)] = True
    img = remove_small_holes(img, max_size=16 if dim == 2 else 64)
    skel = skeletonize(img)
    coords = np.argwhere(skel)
    if len(coords) < 4:
        raise RuntimeError("empty skeleton")
    index = -np.ones(shape, dtype=np.int64)
    index[tuple(coords.T)] = np.arange(len(coords))
    if dim == 2:
        offsets = [(0, 1), (1, 0), (1, 1), (1, -1)]
    else:
        offsets = [o for o in np.ndindex(3, 3, 3)]
        offsets = [tuple(np.array(o) - 1) for o in offsets]
        offsets = [o for o in offsets if o > (0, 0, 0)]
    rows, cols, w = [], [], []
    for o in offsets:
        nb = index[tuple((coords + np.array(o)).T)]
        ok = nb >= 0
        rows.append(np.flatnonzero(ok))
        cols.append(nb[ok])
        w.append(np.full(ok.sum(), float(np.linalg.norm(o))))
    n = len(coords)
    graph = coo_matrix((np.concatenate(w), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)).tocsr()
    path_px = coords[longest_tree_path(minimum_spanning_tree(graph))]
    path = lo + (path_px + 0.5) * px
    curve = spline_through(path, smoothing=len(path) * (px / 2.0) ** 2)
    return curve, f"cell {px:.3g} (3 x spacing {spacing:.3g}), {n} skeleton cells"


def child(args) -> None:
    import scipy.interpolate, scipy.sparse.csgraph, scipy.spatial, skimage.morphology  # noqa: F401

    t0 = time.perf_counter()
    pts = np.loadtxt(args.cloud, comments="#")
    t1 = time.perf_counter()
    curve, note = baseline(pts)
    t2 = time.perf_counter()
    truth = np.loadtxt(args.truth, comments="#")
    res = {"wall_s": t2 - t0, "algorithm_s": t2 - t1, "note": note}
    res.update(measure(curve, truth[:, : pts.shape[1]], args.r))
    print(json.dumps(res))


def run_baseline(cloud: Path, truth: Path, r: float, cap: float) -> dict:
    cmd = [sys.executable, __file__, "--child", "--cloud", str(cloud), "--truth", str(truth), "--r", repr(r)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=cap)
    except subprocess.TimeoutExpired:
        return {"status": f"timeout > {cap:g} s"}
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["?"])[-1]
        return {"status": f"failed: {last[:120]}"}
    res = json.loads(p.stdout.strip().splitlines()[-1])
    res["status"] = "ok"
    return res


def run_cloudcurve(exe: str, cloud: Path, truth: np.ndarray, r: float, out: Path) -> dict:
    t = time.perf_counter()
    p = subprocess.run([exe, "reconstruct", str(cloud), "-o", str(out), "-q"], capture_output=True, text=True)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        return {"status": f"failed: {p.stderr.strip()[-160:]}"}
    d = json.loads(out.read_text())
    samples = np.asarray(d["samples"], float)
    res = {"status": "ok", "wall_s": wall, "note": f"{len(d['curve']['control_points'])} control points"}
    res.update(measure(samples, truth[:, : samples.shape[1]], r))
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cloudcurve", default="target/release/cloudcurve")
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cap", type=float, default=600.0)
    ap.add_argument("--shapes", default="sine,spiral,helix")
    ap.add_argument("--workdir", default="target/bench-speed")
    ap.add_argument("--markdown", default="bench/results/speed-ratio.md")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--cloud", help=argparse.SUPPRESS)
    ap.add_argument("--truth", help=argparse.SUPPRESS)
    ap.add_argument("--r", type=float, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args)
        return
    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    lines = [
        "| cloud | tool | wall s (median) | runs | ÷ cloudcurve | algorithm only s | mean/r | Hausdorff/r | coverage | note |",
        "|---|---|---:|---|---:|---:|---:|---:|---:|---|",
    ]
    wanted = args.shapes.split(",")
    for shape, dim in SHAPES:
        if shape not in wanted:
            continue
        n = args.points
        cloud = work / f"{shape}-{n}.xyz"
        truth_path = work / f"{shape}-{n}-truth.xyz"
        g = subprocess.run([args.cloudcurve, "generate", shape, "-n", str(n), "--seed", "7", "-o", str(cloud),
                            "--truth", str(truth_path)], capture_output=True, text=True, check=True)
        r = float(g.stderr.split("mean half-thickness")[1].split(")")[0])
        truth = np.loadtxt(truth_path)
        cc, bl = [], []
        for _ in range(args.repeats):
            cc.append(run_cloudcurve(args.cloudcurve, cloud, truth, r, work / f"{shape}-{n}.json"))
            bl.append(run_baseline(cloud, truth_path, r, args.cap))
            print(f"speed: {shape} cloudcurve {cc[-1].get('wall_s')} baseline {bl[-1].get('wall_s')} "
                  f"{bl[-1].get('status')}", file=sys.stderr, flush=True)
        ok_cc = [x for x in cc if x["status"] == "ok"]
        ok_bl = [x for x in bl if x["status"] == "ok"]
        t_cc = statistics.median(x["wall_s"] for x in ok_cc) if ok_cc else None
        for tool, runs in [("cloudcurve", cc), ("image thinning", bl)]:
            ok = [x for x in runs if x["status"] == "ok"]
            if not ok:
                lines.append(f"| {shape} {dim}D 10^{len(str(n)) - 1} | {tool} | — | {runs[0]['status']} | — | — | — | — | — | |")
                continue
            t = statistics.median(x["wall_s"] for x in ok)
            alg = statistics.median(x["algorithm_s"] for x in ok) if "algorithm_s" in ok[0] else None
            last = ok[-1]
            lines.append(
                "| {} {}D, {} points | {} | {:.2f} | {} | {} | {} | {:.3f} | {:.3f} | {:.1f}% | {} |".format(
                    shape, dim, n, tool, t, ", ".join(f"{x['wall_s']:.2f}" for x in ok),
                    f"{t / t_cc:.2f}" if t_cc else "—",
                    f"{alg:.2f} ({alg / t_cc:.2f}×)" if alg is not None and t_cc else "—",
                    last["mean_r"], last["hausdorff_r"], 100 * last["coverage"], last.get("note", "")))
    text = "\n".join(lines) + "\n"
    Path(args.markdown).parent.mkdir(parents=True, exist_ok=True)
    Path(args.markdown).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
