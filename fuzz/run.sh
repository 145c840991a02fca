#!/usr/bin/env bash
# Runs one cargo-fuzz target for a bounded time, one process on one core, with the limits
# of RELIABILITY.md (10 s a unit, 2 GiB), continuing past crashes so that one run collects
# them all (in fuzz/artifacts/TARGET/). Needs cargo-fuzz (`cargo install cargo-fuzz
# --locked`); RUSTC_BOOTSTRAP=1 lets stable rustc take the -Z flags libFuzzer needs.
#
#   fuzz/run.sh TARGET SECONDS
set -euo pipefail
cd "$(dirname "$0")"
target=$1
seconds=${2:-60}
corpus=corpus/$target
mkdir -p "$corpus" "artifacts/$target"
seeds=() dict=()
case $target in
    read_text) seeds=(seeds/text); dict=(-dict=dict/text.dict) ;;
    read_ply) seeds=(seeds/ply); dict=(-dict=dict/ply.dict) ;;
    read_las) seeds=(seeds/las) ;;
    read_sniffed) seeds=(seeds/text seeds/ply seeds/las); dict=(-dict=dict/ply.dict) ;;
esac
export RUSTC_BOOTSTRAP=1 RAYON_NUM_THREADS=1
exec cargo fuzz run -a "$target" "$corpus" "${seeds[@]}" -- \
    "${dict[@]}" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    -timeout=10 -rss_limit_mb=2048 -max_len=4096 -max_total_time="$seconds" \
    -print_final_stats=1
