#!/usr/bin/env bash
# Rebuilds the generated blocks of benchmarks/RESULTS.md (and results/campaign.csv):
#  1. a `tplan bench` campaign on the oracle sample (../shared/oracle/optic-baseline.csv,
#     369 problems), tplan and, when it installs, LPG-td, 10 s each, every plan validated
#     by the built-in validator and by VAL when ../shared/tools/val is there, beside the
#     recorded OPTIC, POPF2 and LPG-td baselines of the oracle;
#  2. every crate's criterion benches (benchmarks/criterion.sh);
#  3. results-md, which replaces only the blocks between the generated markers.
# Usage: benchmarks/regenerate-results.sh
# Environment:
#   LIMIT     seconds per run (default 10)
#   JOBS      runs at once (default 1)
#   OUT       campaign output folder (default target/bench-oracle; resumed if it exists)
#   CAMPAIGN  an existing campaign output folder: report it, run nothing
#             (e.g. CAMPAIGN=target/bench-oracle SKIP_CRITERION=1 benchmarks/regenerate-results.sh)
#   SKIP_CAMPAIGN=1  same as CAMPAIGN=$OUT
#   SKIP_CRITERION=1 report the figures already in ${CARGO_TARGET_DIR:-target}/criterion
#   NO_LPG=1  tplan only (no LPG-td install, no LPG-td runs)
# The campaign folder keeps `regenerate-note.txt` (commit, rustc, runs at a time, load
# average at the start and the end), shown in RESULTS.md whenever that folder is reported.
set -euo pipefail
cd "$(dirname "$0")/.."
LIMIT=${LIMIT:-10}
JOBS=${JOBS:-1}
OUT=${OUT:-target/bench-oracle}
ORACLE=../shared/oracle
if [ -n "${SKIP_CAMPAIGN:-}" ]; then CAMPAIGN=${CAMPAIGN:-$OUT}; fi
cargo build --release -p tplan -p benchmarks
report=(--reference "$ORACLE/best-known.csv"
        --baseline "optic=$ORACLE/optic-baseline.csv"
        --baseline "popf2=$ORACLE/popf2-baseline.csv"
        --baseline "lpg-recorded=$ORACLE/lpg-baseline.csv")
load() { cut -d' ' -f1-3 /proc/loadavg; }
if [ -z "${CAMPAIGN:-}" ]; then
  planners=(--planner tplan)
  if [ -z "${NO_LPG:-}" ] && lpg=$(benchmarks/install-lpg.sh); then
    planners+=(--planner "lpg=$lpg -o {domain} -f {problem} -n 1000 -out {plan}")
  fi
  validator=()
  if [ -x ../shared/tools/val/Validate ]; then
    val=$(cd ../shared/tools/val && pwd)
    validator=(--validator "LD_LIBRARY_PATH=$val $val/Validate -t 0.001 -v")
  fi
  mkdir -p "$OUT"
  start_load=$(load)
  target/release/tplan bench "$ORACLE/optic-baseline.csv" "${planners[@]}" "${validator[@]}" \
    --time-limit "$LIMIT" --jobs "$JOBS" --out "$OUT" --resume "${report[@]}"
  {
    echo "note=commit $(git rev-parse --short HEAD), $(rustc --version | cut -d' ' -f1-2), $JOBS runs at a time, load average $start_load at the start and $(load) at the end of the campaign"
    echo "command=LIMIT=$LIMIT JOBS=$JOBS${NO_LPG:+ NO_LPG=1} benchmarks/regenerate-results.sh"
  } > "$OUT/regenerate-note.txt"
  CAMPAIGN=$OUT
fi
[ -d "$CAMPAIGN" ] || { echo "no campaign output folder \`$CAMPAIGN'" >&2; exit 3; }
field() { sed -n "s/^$1=//p" "$CAMPAIGN/regenerate-note.txt" 2>/dev/null; }
note=$(field note)
note=${note:-"reported at commit $(git rev-parse --short HEAD); the commit and load of the campaign were not recorded"}
command=$(field command)
command=${command:-benchmarks/regenerate-results.sh}
[ -n "${SKIP_CRITERION:-}" ] || benchmarks/criterion.sh
target/release/results-md --campaign "$CAMPAIGN" --criterion "${CARGO_TARGET_DIR:-target}/criterion" \
  --results benchmarks/RESULTS.md --runs-csv benchmarks/results/campaign.csv \
  --command "$command" --note "$note" "${report[@]}"
