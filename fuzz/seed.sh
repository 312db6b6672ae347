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

# validate: domain NUL problem NUL plan; ground: domain NUL problem. From the
# repository's small test domains, and from the oracle's plans on small
# corpus problems (problem file under 20 KB).
repo=$here/..
mkdir -p "$here/corpus/validate" "$here/corpus/ground"
k=0
for d in "$repo"/domains/tests/*/ "$repo"/domains/ground-tests/*/; do
  [ -f "$d/domain.pddl" ] && [ -f "$d/problem.pddl" ] || continue
  k=$((k+1))
  { cat "$d/domain.pddl"; printf '\0'; cat "$d/problem.pddl"; } > "$here/corpus/ground/t$k"
  { cat "$d/domain.pddl"; printf '\0'; cat "$d/problem.pddl"; printf '\0'; } > "$here/corpus/validate/t$k"
done
for plan in $(find "$oracle/plans" -name 'optic.1.plan' 2>/dev/null | sort | head -200); do
  rel=${plan#"$oracle/plans/"}
  stem=$(dirname "$rel")
  folder=$(dirname "$stem")
  problem="$bench/$stem.pddl"
  [ -f "$problem" ] && [ "$(wc -c < "$problem")" -lt 20000 ] || continue
  domain=$(awk -v p="$(basename "$stem").pddl" '$1 == p { print $2 }' "$bench/$folder/pairs.tsv" 2>/dev/null)
  [ -n "$domain" ] && [ -f "$bench/$folder/$domain" ] || continue
  k=$((k+1))
  { cat "$bench/$folder/$domain"; printf '\0'; cat "$problem"; printf '\0'; cat "$plan"; } > "$here/corpus/validate/o$k"
  { cat "$bench/$folder/$domain"; printf '\0'; cat "$problem"; } > "$here/corpus/ground/o$k"
done
echo "seeded: $(ls "$here/corpus/validate" | wc -l) validate inputs, $(ls "$here/corpus/ground" | wc -l) ground inputs"
