#!/usr/bin/env bash
# Full coverage campaign, one group at a time (so a partial run still leaves
# per-group results), niced, one problem at a time.
# Usage: benchmarks/run-campaign.sh [TIME_LIMIT] [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
LIMIT=${1:-10}
OUT=${2:-benchmarks/results}
BIN=${CARGO_TARGET_DIR:-target}/release
PARTS=${PARTS:-/tmp/tplan-campaign-parts}
mkdir -p "$PARTS" "$OUT"
for g in ipc2002-complex ipc2002-simpletime ipc2002-time ipc2004-temporal ipc2006-complexpreferences \
         ipc2006-metrictime ipc2006-metrictime-constraints ipc2008-temporal-satisficing \
         ipc2011-temporal-satisficing other-concurrency-upf other-continuous; do
  nice -n 10 "$BIN/campaign" --list /work/shared/oracle/optic-baseline.csv --time-limit "$LIMIT" --jobs 1 \
    --filter "$g/" --tplan "$BIN/tplan" --out "$PARTS/$g.csv" > "$PARTS/$g.md"
done
{ head -1 "$PARTS/ipc2002-complex.csv"; for f in "$PARTS"/*.csv; do tail -n +2 "$f"; done; } > "$OUT/campaign.csv"
