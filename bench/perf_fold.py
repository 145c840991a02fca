#!/usr/bin/env python3
"""Folds `perf script` output into shares by the first of a list of frames found on each
sample's stack (stdlib only; BENCHMARKS.md "Where the time goes at 10^6 points").

    perf record -F 499 --call-graph dwarf,16384 -o perf.data -- cloudcurve reconstruct ...
    perf script -i perf.data | python3 bench/perf_fold.py [MARKER,MARKER,...]

A sample counts for the first marker (a substring of a frame) that appears anywhere on its
stack, in the order given, so list the more specific parts first; a sample with none counts
for its innermost frame. It does not need the pipeline's outer frames, which the unwinder
often cuts off on rayon worker stacks.
"""

import collections
import re
import sys

DEFAULT = (
    "ball_searches,outliers::,median_nearest,PolylineIndex,refine::,nearest_one,"
    "collect_adaptive,Collector::grow,mls_step,NeighbourIndex<_>::new,kd_tree::construction,"
    "Emst,emst::,ordering::,io::xyz,result_json,write,corners,half_thickness,support,"
    "thin_with,bspline,fit"
)


def main() -> None:
    markers = (sys.argv[1] if len(sys.argv) > 1 else DEFAULT).split(",")
    counts = collections.Counter()
    total = 0
    for sample in sys.stdin.read().split("\n\n"):
        frames = [line.strip() for line in sample.strip().split("\n")[1:]]
        if not frames:
            continue
        total += 1
        stack = " ".join(frames)
        for m in markers:
            if m in stack:
                counts[m] += 1
                break
        else:
            counts["other: " + re.sub(r"^[0-9a-f]+ ", "", frames[0])[:70]] += 1
    print(f"{total} samples")
    for key, n in counts.most_common(30):
        print(f"{100 * n / max(total, 1):5.1f}% {n:5d}  {key}")


if __name__ == "__main__":
    main()
