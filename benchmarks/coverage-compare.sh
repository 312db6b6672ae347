#!/usr/bin/env bash
# Before/after coverage check of tplan builds on a list of corpus problems
# (the figures of benchmarks/results/coverage.md). For every problem, each
# binary runs in turn (default portfolio, 10 s, best plan written with -o),
# and the plan is checked by VAL (-t 0.001). One CSV row per run:
#   label,problem,status,first_plan_s,val_value,load1
# status: solved (VAL-valid), INVALID (VAL rejects it), or empty (no plan).
# Usage: benchmarks/coverage-compare.sh LIST OUT.csv LABEL=BINARY...
#   LIST: one problem a line, relative to the corpus, without `.pddl`
#   (e.g. ipc2004-temporal/satellite-time-time-windows-strips/p10).
set -uo pipefail
cd "$(dirname "$0")/.."
list=$1; out=$2; shift 2
corpus=${TPLAN_CORPUS:-../shared/benchmarks}
val=../shared/tools/val
limit=${LIMIT:-10}
work=$(mktemp -d)
export LD_LIBRARY_PATH=$val
while read -r pp; do
  [ -z "$pp" ] && continue
  d=$corpus/$(dirname "$pp"); p=$(basename "$pp").pddl
  for lb in "$@"; do
    label=${lb%%=*}; bin=${lb#*=}
    plan=$work/$label.plan; rm -f "$plan"
    load=$(cut -d' ' -f1 /proc/loadavg)
    nice -n 10 timeout $((limit + 5)) "$bin" plan --time-limit "$limit" -o "$plan" \
      "$d/domain.pddl" "$d/$p" > "$work/out" 2> "$work/err"
    first=$(grep -m1 "^; time" "$work/out" | awk '{print $3}')
    status=; value=
    if [ -s "$plan" ]; then
      v=$("$val/Validate" -t 0.001 "$d/domain.pddl" "$d/$p" "$plan" 2>&1)
      if echo "$v" | grep -q "Plan valid"; then
        status=solved; value=$(echo "$v" | grep -m1 "Final value" | awk '{print $3}')
      else
        status=INVALID
      fi
    fi
    echo "$label,$pp,$status,$first,$value,$load" >> "$out"
  done
done < "$list"
rm -rf "$work"
