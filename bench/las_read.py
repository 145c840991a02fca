"""Writes the 10⁷-point LAS and LAZ files of BENCHMARKS.md ("Reading LAS and LAZ") with laspy
(if absent) and times laspy's own read of them (best of 3, scaled x y z into one array), the
reference for `cargo run --release -p cloudcurve --example read_timing -- FILES`.

    python bench/las_read.py DIR        # needs numpy, laspy, lazrs
"""

import pathlib
import sys
import time

import laspy
import numpy as np


def write(directory):
    rng = np.random.default_rng(2)
    n = 10_000_000
    t = rng.uniform(0.0, 1.0, n)
    x = 500000 + 200 * t + rng.normal(0, 0.05, n)
    y = 4000000 + 20 * np.sin(6 * t) + rng.normal(0, 0.05, n)
    z = 120 - 6 * (1 - (2 * t - 1) ** 2) + rng.normal(0, 0.05, n)
    for version, point_format, name in [("1.2", 1, "big.las"), ("1.4", 6, "big.laz")]:
        path = directory / name
        if path.exists():
            continue
        header = laspy.LasHeader(point_format=point_format, version=version)
        header.scales = [0.001] * 3
        header.offsets = [500000, 4000000, 100]
        las = laspy.LasData(header)
        las.x, las.y, las.z = x, y, z
        las.classification = np.full(n, 14, np.uint8)
        las.write(str(path))


def main():
    directory = pathlib.Path(sys.argv[1])
    directory.mkdir(parents=True, exist_ok=True)
    write(directory)
    print("| file | laspy best of 3 (s) |")
    print("|---|---:|")
    for name in ["big.las", "big.laz"]:
        best = float("inf")
        for _ in range(3):
            start = time.perf_counter()
            las = laspy.read(str(directory / name))
            xyz = np.column_stack([las.x, las.y, las.z])
            best = min(best, time.perf_counter() - start)
        assert len(xyz) == 10_000_000
        print(f"| {name} | {best:.2f} |")


if __name__ == "__main__":
    main()
