#!/usr/bin/env bash
# Rebuilds the generated blocks of benchmarks/RESULTS.md (and results/campaign.csv):
#  1. a `tplan bench` campaign on the oracle sample (../shared/oracle/optic-baseline.csv,
#     369 problems), tplan and, when it installs, LPG-td, 10 s each, every plan validated
#     by the built-in validator and by VAL when ../shared/tools/val is there, beside the
#     recorded OPTIC, POPF2 and LPG-td baselines of the oracle;
#  2. every crate's criterion benches (benchmarks/criterion.sh);
#  3. results-md, which replaces only the blocks between the generated markers.
# Usage: benchmarks/regenerate-results.sh
# LIMIT (s, default 10), JOBS (default 1), OUT (default target/bench-oracle; resumed if
# it exists), SKIP_CAMPAIGN=1, SKIP_CRITERION=1, NO_LPG=1.
set -euo pipefail
cd "$(dirname "$0")/.."
LIMIT=${LIMIT:-10}
JOBS=${JOBS:-1}
OUT=${OUT:-target/bench-oracle}
ORACLE=../shared/oracle
cargo build --release -p tplan -p benchmarks
report=(--reference "$ORACLE/best-known.csv"
        --baseline "optic=$ORACLE/optic-baseline.csv"
        --baseline "popf2=$ORACLE/popf2-baseline.csv"
        --baseline "lpg-recorded=$ORACLE/lpg-baseline.csv")
if [ -z "${SKIP_CAMPAIGN:-}" ]; then
  planners=(--planner tplan)
  if [ -z "${NO_LPG:-}" ] && lpg=$(benchmarks/install-lpg.sh); then
    planners+=(--planner "lpg=$lpg -o {domain} -f {problem} -n 1000 -out {plan}")
  fi
  validator=()
  if [ -x ../shared/tools/val/Validate ]; then
    val=$(cd ../shared/tools/val && pwd)
    validator=(--validator "LD_LIBRARY_PATH=$val $val/Validate -t 0.001 -v")
  fi
  target/release/tplan bench "$ORACLE/optic-baseline.csv" "${planners[@]}" "${validator[@]}" \
    --time-limit "$LIMIT" --jobs "$JOBS" --out "$OUT" --resume "${report[@]}"
fi
[ -n "${SKIP_CRITERION:-}" ] || benchmarks/criterion.sh
note="commit $(git rev-parse --short HEAD), $(rustc --version | cut -d' ' -f1-2), load average $(cut -d' ' -f1-3 /proc/loadavg)"
target/release/results-md --campaign "$OUT" --criterion "${CARGO_TARGET_DIR:-target}/criterion" \
  --results benchmarks/RESULTS.md --runs-csv benchmarks/results/campaign.csv \
  --note "$note" "${report[@]}"
