#!/usr/bin/env python3
"""Folds `perf script` output of a `cloudcurve reconstruct` profile into shares by pipeline
stage and by kind of work (used by `PROFILE=1 bench/run.sh`; stdlib only).

    perf record -F 499 --call-graph dwarf,16384 -o perf.data -- cloudcurve reconstruct ...
    perf script -i perf.data | python3 bench/perf_summary.py

Stage = outermost pipeline function on a sample's stack; rayon worker stacks are cut short by
the unwinder, so they are attributed by any pipeline function they still show, else counted
as "unattributed". Work = innermost recognised frame.
"""

import collections
import sys

WORK = [
    ("kd-tree build (kiddo construction)", "kd_tree::construction"),
    ("kd-tree k-nearest queries (kiddo nearest_n_within)", "nearest_n_within"),
    ("kd-tree ball queries (kiddo within_unsorted)", "within_unsorted"),
    ("EMST (Delaunay + Kruskal / Boruvka)", "emst::"),
    ("MLS regression (mls_step)", "mls_step"),
    ("EMST neighbourhood walk (Collector::grow, collect_adaptive)", "Collector::grow"),
    ("EMST neighbourhood walk (Collector::grow, collect_adaptive)", "collect_adaptive"),
    ("ordering walk (Walker)", "ordering::Walker"),
    ("JSON: build Value + pretty print", "result_json::to_json"),
    ("JSON: build Value + pretty print", "serde_json"),
    ("JSON: build Value + pretty print", "zmij"),
    ("file write (write_atomic, kernel)", "write_atomic"),
    ("file read + parse", "io::xyz"),
    ("file read + parse", "read_points"),
    ("B-spline fit", "bspline::"),
]
STAGES = [
    ("thinning", "mls::thinning::thin"),
    ("ordering", "ordering::order"),
    ("JSON render", "result_json::to_json"),
    ("JSON render", "to_string_pretty"),
    ("write", "write_file"),
    ("write", "write_atomic"),
    ("read", "read_points"),
    ("fit", "bspline::fit"),
]


def main() -> None:
    work, stage, total = collections.Counter(), collections.Counter(), 0
    for block in sys.stdin.read().split("\n\n"):
        lines = [l.strip() for l in block.strip().split("\n")[1:] if l.strip()]
        if not lines:
            continue
        total += 1
        funcs = [" ".join(l.split()[1:]) for l in lines]
        w = next((name for f in funcs for name, key in WORK if key in f), "other (alloc, page faults, sort, rayon, drop, ...)")
        work[w] += 1
        s = next((name for f in reversed(funcs) for name, key in STAGES if key in f), None)
        if s is None:
            s = "unattributed (rayon worker stack cut short)"
        stage[s] += 1
    print(f"{total} samples")
    print("\nby stage (outermost pipeline function on the stack):")
    for k, v in stage.most_common():
        print(f"{100 * v / total:5.1f}%  {k}")
    print("\nby work (innermost recognised frame):")
    for k, v in work.most_common():
        print(f"{100 * v / total:5.1f}%  {k}")


if __name__ == "__main__":
    main()
