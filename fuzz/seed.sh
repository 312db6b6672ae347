#!/bin/sh
# Seeds fuzz/corpus/<target>/ from the benchmark corpus (small files only;
# the copies are gitignored). Usage: fuzz/seed.sh [corpus-dir]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bench=${1:-${TPLAN_CORPUS:-$here/../../shared/benchmarks}}
oracle=${TPLAN_ORACLE:-$here/../../shared/oracle}
mkdir -p "$here/corpus/parse_domain" "$here/corpus/parse_problem" "$here/corpus/parse_plans"
i=0
for d in "$bench"/*/*/; do
  i=$((i+1))
  for f in $(ls -S "$d"*domain*.pddl 2>/dev/null | tail -1); do cp "$f" "$here/corpus/parse_domain/d$i.pddl"; done
  for f in $(ls -Sr "$d"p*.pddl 2>/dev/null | grep -v domain | head -1); do cp "$f" "$here/corpus/parse_problem/p$i.pddl"; done
done
j=0
for f in $(find "$oracle/plans" -name 'optic.1.plan' 2>/dev/null | head -60); do
  j=$((j+1)); cp "$f" "$here/corpus/parse_plans/o$j.plan"
done
echo "seeded: $(ls "$here/corpus/parse_domain" | wc -l) domains, $(ls "$here/corpus/parse_problem" | wc -l) problems, $(ls "$here/corpus/parse_plans" | wc -l) plans"
