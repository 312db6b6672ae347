#!/usr/bin/env bash
# Drives a real Slurm job-array campaign on the local one-node cluster and checks
# that the merged shards give the same runs and totals as one local run.
#  1. scripts/slurm/local-cluster.sh start (installs and starts Slurm if needed);
#  2. a local campaign: tplan-first on a small list of corpus instances;
#  3. the same campaign as `tplan bench --slurm N`, submitted with sbatch, waited for;
#  4. tplan bench merge of the N shard folders;
#  5. diff of the runs (status, plans, valid plans, invalid plans, best value) and of the
#     coverage and quality totals (times, and so agile scores, differ run to run).
# Usage: scripts/slurm/bench-array.sh [SHARDS]   (default 3; LIMIT=s per run, default 20)
set -euo pipefail
cd "$(dirname "$0")/../.."
SHARDS=${1:-3}
LIMIT=${LIMIT:-20}
WORK=${WORK:-target/bench-array}
TPLAN=${TPLAN:-target/release/tplan}
[ -x "$TPLAN" ] || cargo build --release -p tplan
scripts/slurm/local-cluster.sh start
rm -rf "$WORK"
mkdir -p "$WORK"
LIST=$WORK/list.csv
{
  echo "folder,problem"
  for f in ipc2004-temporal/satellite-time-strips ipc2004-temporal/umts-temporal-strips \
           ipc2002-time/zenotravel-automatic ipc2002-simpletime/rovers-automatic; do
    for p in p01.pddl p02.pddl p03.pddl; do echo "$f,$p"; done
  done
} > "$LIST"
common=("$LIST" --planner tplan-first --time-limit "$LIMIT" --reference ../shared/oracle/best-known.csv)
echo "== local run"
"$TPLAN" bench "${common[@]}" --quiet --out "$WORK/local" > "$WORK/local.txt"
echo "== array of $SHARDS"
"$TPLAN" bench "${common[@]}" --slurm "$SHARDS" --out "$WORK/array"
job=$(sbatch --parsable "$WORK/array/bench.sbatch")
echo "submitted job $job"
deadline=$(( $(date +%s) + 1800 ))
while squeue -h -j "$job" 2>/dev/null | grep -q .; do
  [ "$(date +%s)" -lt "$deadline" ] || { echo "job $job still running after 30 min" >&2; exit 1; }
  sleep 2
done
for i in $(seq "$SHARDS"); do
  [ -s "$WORK/array/shard-$i/runs.jsonl" ] || { echo "shard $i wrote no runs; logs:" >&2; cat "$WORK"/array/slurm-logs/* >&2; exit 1; }
done
"$TPLAN" bench merge "$WORK"/array/shard-* --out "$WORK/array/merged" \
  --reference ../shared/oracle/best-known.csv > "$WORK/merged.txt"
# planner,folder,problem,status + plans,valid_plans,invalid_plans + best_value
runs() { cut -d, -f1-4,11-13,15 "$1" | sort; }
totals() { grep '^| tplan-first' "$1" | cut -d'|' -f2-5; }
if diff <(runs "$WORK/local/runs.csv") <(runs "$WORK/array/merged/runs.csv") \
   && diff <(totals "$WORK/local.txt") <(totals "$WORK/merged.txt"); then
  echo "OK: $(($(wc -l < "$WORK/local/runs.csv") - 1)) runs; merged $SHARDS shards = local run"
  totals "$WORK/merged.txt"
else
  echo "MISMATCH between the local run and the merged shards" >&2
  exit 1
fi
