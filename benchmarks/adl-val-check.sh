#!/usr/bin/env bash
# Runs tplan on the oracle sample (positions 1, 4, 7, 10 of pairs.tsv) of the
# corpus folders whose domains use ADL conditions (quantifiers, implications,
# disjunctions, conditional effects) and checks every plan printed with VAL
# and with `tplan validate`. One problem at a time, niced.
# Usage: benchmarks/adl-val-check.sh [TIME_LIMIT] [OUT.tsv] [FOLDER...]
# Output columns: folder, problem, tplan exit code, steps, VAL verdict
# (valid / invalid: first failure line / no-plan; a `*` marks a verdict on the
# domain rewritten by val-timed-effects.py, for domains VAL cannot read as
# written, where it answers "Bad plan description!"), tplan validate verdict.
# Plans are kept in OUT.plans/.
set -uo pipefail
cd "$(dirname "$0")/.."
LIMIT=${1:-10}
OUT=${2:-/tmp/adl-val-check.tsv}
shift 2 2>/dev/null || shift $#
BENCH=../shared/benchmarks
VAL=../shared/tools/val/Validate
export LD_LIBRARY_PATH=../shared/tools/val${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
BIN=${CARGO_TARGET_DIR:-target}/release/tplan
FOLDERS=("$@")
if [ ${#FOLDERS[@]} -eq 0 ]; then
  FOLDERS=(ipc2004-temporal/airport-temporal-adl ipc2004-temporal/airport-temporal-time-windows-adl
    ipc2006-metrictime/openstacks-time ipc2006-metrictime/openstacks-metric-time
    ipc2006-metrictime/trucks-time
    ipc2006-complexpreferences/tpp-preferences-complex ipc2006-complexpreferences/trucks-preferences-complex
    ipc2006-metrictime-constraints/storage-time-constraints ipc2006-metrictime-constraints/tpp-metric-time-constraints
    ipc2006-metrictime-constraints/trucks-time-constraints
    ipc2006-metrictime-constraints/trucks-time-constraints-timed-initial-literals
    ipc2008-temporal-satisficing/openstacks-adl ipc2008-temporal-satisficing/openstacks-adl-numeric-fluents)
fi
WORK=$(mktemp -d)
PLANS="$OUT.plans"
mkdir -p "$PLANS"
verdict() {
  if grep -q '^Plan valid' <<<"$1"; then echo valid
  elif grep -q 'Bad plan description' <<<"$1"; then echo bad-plan-description
  else echo "invalid: $(grep -m1 -iE 'violation|unsatisfied|failed|goal not' <<<"$1")"; fi
}
printf 'folder\tproblem\texit\tsteps\tval\ttplan_validate\n' > "$OUT"
for f in "${FOLDERS[@]}"; do
  grep -v '^#' "$BENCH/$f/pairs.tsv" | awk 'NR==1||NR==4||NR==7||NR==10' | while IFS=$'\t' read -r prob dom _; do
    plan="$PLANS/${f//\//_}_${prob%.pddl}.plan"
    rm -f "$plan"
    nice -n 10 timeout $((LIMIT + 20)) "$BIN" "$BENCH/$f/$dom" "$BENCH/$f/$prob" --time-limit "$LIMIT" -o "$plan" \
      > "$WORK/out" 2>&1
    code=$?
    if [ -s "$plan" ]; then
      steps=$(grep -c '^[0-9]' "$plan")
      val=$(verdict "$("$VAL" -t 0.001 -v "$BENCH/$f/$dom" "$BENCH/$f/$prob" "$plan" 2>&1)")
      if [ "$val" = bad-plan-description ]; then
        python3 benchmarks/val-timed-effects.py "$BENCH/$f/$dom" "$WORK/domain.pddl"
        val="$(verdict "$("$VAL" -t 0.001 -v "$WORK/domain.pddl" "$BENCH/$f/$prob" "$plan" 2>&1)")*"
      fi
      t=$("$BIN" validate "$BENCH/$f/$dom" "$BENCH/$f/$prob" "$plan" 2>&1 | grep -m1 -E '^Plan (valid|invalid)')
    else
      steps=0; val=no-plan; t=-
    fi
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$f" "$prob" "$code" "$steps" "$val" "$t" >> "$OUT"
  done
done
rm -rf "$WORK"
cut -f5 "$OUT" | tail -n +2 | sed 's/:.*//' | sort | uniq -c
