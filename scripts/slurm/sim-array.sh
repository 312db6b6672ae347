#!/usr/bin/env bash
# Runs a small `tplan sim` experiment as a Slurm job array on a one-node
# cluster, merges the shards and checks that the merged result equals a
# single-process run of the same seeds (docs/sim.md, "Sharding and Slurm").
#
#   scripts/slurm/sim-array.sh [OUT_DIR]      (default: target/sim-slurm)
#
# Needs a running Slurm: if `sinfo` does not answer, it starts one with
# scripts/slurm/local-cluster.sh (Debian's slurm-wlm and munge, as root).
# TASKS, ROUTES, RUNS set the array size and the experiment (defaults 4, 3, 4).
# Plans are taken at the first solution (--plan-first), so the result does not
# depend on the machine's load and the comparison is exact.
set -euo pipefail

repo="$(cd "$(dirname "$0")/../.." && pwd)"
out="$(realpath -m "${1:-$repo/target/sim-slurm}")"
tasks="${TASKS:-4}"
routes="${ROUTES:-3}"
runs="${RUNS:-4}"
flags=(--routes "$routes" --runs "$runs" --plan-first --seed 11)

if ! timeout 10 sinfo >/dev/null 2>&1; then
  if [ -x "$repo/scripts/slurm/local-cluster.sh" ]; then
    "$repo/scripts/slurm/local-cluster.sh" start
  else
    echo "error: no Slurm answers and scripts/slurm/local-cluster.sh is missing" >&2
    exit 1
  fi
fi

cargo build --release -q -p tplan --manifest-path "$repo/Cargo.toml"
tplan="$repo/target/release/tplan"
rm -rf "$out"
mkdir -p "$out"

# The array script: one shard per task, into $out/array/shard-I.
"$tplan" sim "${flags[@]}" --slurm "$tasks" --out "$out/array"
job=$(sbatch --parsable --wait "$out/array/sim-array.sbatch")
echo "array job $job finished"

"$tplan" sim merge "$out"/array/shard-* --out "$out/merged"
"$tplan" sim "${flags[@]}" -q --out "$out/single"

# summary.md's first line is its title (which names the command); the rest must agree.
if cmp -s "$out/merged/results.csv" "$out/single/results.csv" \
  && cmp -s <(tail -n +2 "$out/merged/summary.md") <(tail -n +2 "$out/single/summary.md"); then
  echo "merged $tasks shards = single run ($(($(wc -l < "$out/single/results.csv") - 1)) runs)"
else
  echo "error: the merged shards differ from the single run" >&2
  diff "$out/merged/results.csv" "$out/single/results.csv" | head -20 >&2
  exit 1
fi
