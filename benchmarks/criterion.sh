#!/usr/bin/env bash
# Runs every crate's criterion benches (the `benches/` of pddl, validator, planner,
# generators) with short warm-up and measurement times; figures land in
# ${CARGO_TARGET_DIR:-target}/criterion (read by benchmarks/regenerate-results.sh).
# Usage: benchmarks/criterion.sh [CRITERION ARGS...]   e.g. benchmarks/criterion.sh '^parse/'
# WARMUP / MEASURE (seconds) override the defaults 1 / 3.
set -euo pipefail
cd "$(dirname "$0")/.."
exec cargo bench --workspace --benches -- \
  --warm-up-time "${WARMUP:-1}" --measurement-time "${MEASURE:-3}" "$@"
