#!/usr/bin/env bash
# Where a `tplan` run's overrun past `--time-limit` goes: inside the planner
# (its own `-v` total) or after it (the exit: the kernel tearing the heap
# down), with the huge-page heap off and on (TPLAN_HUGE_HEAP=0 / unset, see
# src/main.rs), the two interleaved per run so both see the same load:
#
#     benchmarks/results/overrun-exit.sh TPLAN LIST LIMITS... > table.tsv
#
# LIST holds `folder<TAB>problem` rows (folders of ../shared/benchmarks or
# $TPLAN_CORPUS; duplicate rows are run once). One row per run: folder,
# problem, limit, heap (4k = off, huge = on), wall s, the planner's own total
# s, exit s (wall - total), overrun s (wall - limit), exit code, load1.
set -u
tplan=${1:?usage: overrun-exit.sh TPLAN LIST LIMITS...}
list=${2:?usage: overrun-exit.sh TPLAN LIST LIMITS...}
shift 2
corpus=${TPLAN_CORPUS:-$(dirname "$0")/../../../shared/benchmarks}
err=$(mktemp)
trap 'rm -f "$err"' EXIT
printf 'folder\tproblem\tlimit_s\theap\twall_s\ttotal_s\texit_s\toverrun_s\texit\tload1\n'
sort -u "$list" | while IFS=$'\t' read -r folder problem; do
    dir=$corpus/$folder
    domain=$(awk -v p="$problem" '$1 == p {print $2}' "$dir/pairs.tsv")
    [ -n "$domain" ] || continue
    for limit in "$@"; do
        for heap in 4k huge; do
            load=$(cut -d' ' -f1 /proc/loadavg)
            switch=1
            [ "$heap" = 4k ] && switch=0
            start=$(date +%s.%N)
            TPLAN_HUGE_HEAP=$switch timeout -s KILL $(awk "BEGIN{print $limit + 120}") \
                "$tplan" "$dir/$domain" "$dir/$problem" --time-limit "$limit" -v \
                >/dev/null 2>"$err" </dev/null
            code=$?
            end=$(date +%s.%N)
            total=$(grep -o 'total [0-9.]* s' "$err" | tail -1 | cut -d' ' -f2)
            [ -n "$total" ] || total=nan
            awk -v f="$folder" -v p="$problem" -v l="$limit" -v h="$heap" -v s="$start" \
                -v e="$end" -v t="$total" -v c="$code" -v ld="$load" 'BEGIN {
                    w = e - s
                    printf "%s\t%s\t%s\t%s\t%.3f\t%s\t%s\t%.3f\t%s\t%s\n", f, p, l, h, w, t,
                        (t == "nan" ? "nan" : sprintf("%.3f", w - t)), w - l, c, ld }'
        done
    done
done
