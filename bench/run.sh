#!/usr/bin/env bash
# Reproduces the harness figures of BENCHMARKS.md: the per-stage harness (cloudcurve-bench),
# the side-by-side comparisons (bench/compare.py, bench/speed_ratio.py) and the profile, in one
# run on one machine (the other sections give their own commands).
#
#   bench/run.sh                      # everything (long: 10^6 points in 2D and 3D)
#   SIZES=10000,100000 bench/run.sh   # per-stage sizes
#   COMPARE_SIZES=10000 bench/run.sh  # comparison sizes
#   SKIP_STAGES=1 / SKIP_COMPARE=1    # one half only
#   PROFILE=1 bench/run.sh            # also perf-record `cloudcurve reconstruct` on the 2D
#                                     # spiral of PROFILE_N (default 10^6) points
#
# Installs nothing but registry packages: numpy, scipy, scikit-image, scikit-learn, prinpy and
# pcurvepy2 from PyPI into target/bench-venv. Results go to bench/results/.
set -euo pipefail
cd "$(dirname "$0")/.."

SIZES=${SIZES:-10000,100000,1000000}
DIMS=${DIMS:-2,3}
COMPARE_SIZES=${COMPARE_SIZES:-10000,100000,1000000}
TIMEOUT_S=${TIMEOUT_S:-900}
# The thinning passes are timed one by one (reruns with 1..P passes) up to this size.
PASS_DETAIL_MAX=${PASS_DETAIL_MAX:-1000000}
CAP_S=${CAP_S:-120}
OUT=bench/results
mkdir -p "$OUT"

{
  echo "# machine, $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "nproc: $(nproc)"
  grep -m1 'model name' /proc/cpuinfo || true
  free -h
  echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
  rustc --version
} > "$OUT/machine.txt"

cargo build --release -p cloudcurve-cli -p cloudcurve-bench

if [[ -z "${SKIP_STAGES:-}" ]]; then
  target/release/cloudcurve-bench --sizes "$SIZES" --dims "$DIMS" --timeout-s "$TIMEOUT_S" \
    --pass-detail-max "$PASS_DETAIL_MAX" --out "$OUT/stages.json" --markdown "$OUT/stages.md"
fi

if [[ -z "${SKIP_COMPARE:-}" ]]; then
  VENV=target/bench-venv
  if [[ ! -x "$VENV/bin/python" ]]; then
    python3 -m venv "$VENV"
  fi
  "$VENV/bin/pip" install --quiet --upgrade pip
  "$VENV/bin/pip" install --quiet numpy 'scipy>=1.15' scikit-image scikit-learn pcurvepy2
  # prinpy is optional: the comparison reports it as failed when it is missing.
  "$VENV/bin/pip" install --quiet prinpy || echo "run.sh: prinpy did not install" >&2
  "$VENV/bin/pip" freeze > "$OUT/python-packages.txt"
  "$VENV/bin/python" bench/compare.py --cloudcurve target/release/cloudcurve \
    --sizes "$COMPARE_SIZES" --cap "$CAP_S" --cloudcurve-cap "$TIMEOUT_S" \
    --out "$OUT/compare.json" --markdown "$OUT/compare.md"
  # The image-thinning baseline that is not told the thickness, file in -> curve out.
  "$VENV/bin/python" bench/speed_ratio.py --cloudcurve target/release/cloudcurve \
    --points "${SPEED_N:-1000000}" --repeats 3 --markdown "$OUT/speed-ratio.md"
fi

if [[ -n "${PROFILE:-}" ]]; then
  N=${PROFILE_N:-1000000}
  W=target/bench-profile
  mkdir -p "$W"
  target/release/cloudcurve generate spiral -n "$N" --seed 7 -o "$W/spiral.xyz"
  # DWARF unwinding (frame-pointer stacks stop at the first optimised frame); each sample is
  # counted for the first part of the pipeline on its stack (bench/perf_fold.py).
  perf record -F 499 --call-graph dwarf,16384 -o "$W/perf-dwarf.data" -- \
    target/release/cloudcurve reconstruct "$W/spiral.xyz" -o "$W/out.json" -q
  perf script -i "$W/perf-dwarf.data" 2>/dev/null | python3 bench/perf_fold.py \
    > "$OUT/perf-spiral-$N-summary.txt"
fi
