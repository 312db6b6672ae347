#!/usr/bin/env bash
# Runs every criterion bench of the workspace with short warm-up and measurement
# times; figures land in ${CARGO_TARGET_DIR:-target}/criterion (read by
# benchmarks/regenerate-results.sh through results-md).
#
# Benches are discovered, not listed: `cargo bench --workspace --bench '*'` runs every
# `[[bench]]` target of every crate (today parse and check in pddl; search, ground and
# stn in planner; validate in validator; mcs in generators). A new bench (e.g. the LP
# solve, as `[[bench]] name = "lp"`, `harness = false`, criterion group `lp`) is run
# by this script as soon as it exists, and results-md files it under the part of issue
# 16's item 6 its id names (see benchmarks/src/criterion_figures.rs, `PARTS`).
# (`--bench '*'`, not `--benches`: the latter also runs every library as a libtest
# bench, which rejects criterion's flags.)
#
# Usage: benchmarks/criterion.sh [CRITERION ARGS...]   e.g. benchmarks/criterion.sh '^parse/'
# WARMUP / MEASURE (seconds) override the defaults 1 / 2. Benches that set their own
# times or sample sizes in code (ground, validate-chain, scotland) keep them.
# The run is recorded in criterion/tplan-criterion-run.txt (start time, command, load
# average at the start and the end); results-md reports only figures written after
# that start, so a filtered run reports only what it measured.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${CARGO_TARGET_DIR:-target}/criterion
mkdir -p "$dir"
stamp=$dir/tplan-criterion-run.txt
args=(--warm-up-time "${WARMUP:-1}" --measurement-time "${MEASURE:-2}" --noplot "$@")
{
  echo "started=$(date -u +%s)"
  echo "date=$(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "command=benchmarks/criterion.sh $*"
  echo "criterion_args=${args[*]}"
  echo "load_start=$(cut -d' ' -f1-3 /proc/loadavg)"
  echo "rustc=$(rustc --version | cut -d' ' -f1-2)"
  echo "commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
} > "$stamp.tmp"
mv "$stamp.tmp" "$stamp"
cargo bench --workspace --bench '*' -- "${args[@]}"
echo "load_end=$(cut -d' ' -f1-3 /proc/loadavg)" >> "$stamp"
echo "finished=$(date -u +%s)" >> "$stamp"
