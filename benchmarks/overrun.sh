#!/usr/bin/env bash
# How far past `--time-limit` a `tplan` run ends (the documented command
# behind the overrun table of benchmarks/results/planner.md):
#
#     benchmarks/overrun.sh TPLAN LIMITS... > overrun.tsv
#
# TPLAN is the binary (e.g. target/release/tplan); LIMITS are time limits in
# seconds (e.g. 0.5 2). For every corpus folder of ../shared/benchmarks (or
# $TPLAN_CORPUS) it runs the first, the middle and the last problem of the
# folder's pairs.tsv under each limit (anytime: the run lasts until the
# limit unless the search ends first) and prints one row per run: folder,
# problem, limit, wall seconds, overrun (wall - limit, negative when the
# run ended before the limit), exit code. The last line (a comment) gives
# the largest overrun and its run. Each run is killed at limit + 120 s.
#
# OVERRUN_ONLY=FILE restricts the runs to the `folder<TAB>problem` rows of
# FILE (e.g. the worst rows of an earlier table, cut -f1,2), and
# OVERRUN_LOAD=1 adds a column with the 1-minute load average at the start of
# each run (the wall times are only as good as the machine is quiet).
set -u
only=${OVERRUN_ONLY:-}
tplan=${1:?usage: overrun.sh TPLAN LIMITS...}
shift
corpus=${TPLAN_CORPUS:-$(dirname "$0")/../../shared/benchmarks}
if [ -n "${OVERRUN_LOAD:-}" ]; then
    printf 'folder\tproblem\tlimit_s\twall_s\toverrun_s\texit\tload1\n'
else
    printf 'folder\tproblem\tlimit_s\twall_s\toverrun_s\texit\n'
fi
worst="none"
worst_over=-1e9
for pairs in "$corpus"/*/*/pairs.tsv; do
    dir=$(dirname "$pairs")
    folder=${dir#"$corpus"/}
    mapfile -t rows < <(grep -v '^#' "$pairs")
    n=${#rows[@]}
    [ "$n" -eq 0 ] && continue
    for idx in $(printf '%s\n' 0 $((n / 2)) $((n - 1)) | sort -un); do
        read -r problem domain <<<"${rows[$idx]}"
        if [ -n "$only" ] && ! grep -qxF "$folder"$'\t'"$problem" "$only"; then
            continue
        fi
        for limit in "$@"; do
            load=$(cut -d' ' -f1 /proc/loadavg)
            start=$(date +%s.%N)
            timeout -s KILL $(awk "BEGIN{print $limit + 120}") \
                "$tplan" "$dir/$domain" "$dir/$problem" --time-limit "$limit" \
                >/dev/null 2>&1
            code=$?
            end=$(date +%s.%N)
            wall=$(awk "BEGIN{printf \"%.3f\", $end - $start}")
            over=$(awk "BEGIN{printf \"%.3f\", $wall - $limit}")
            if [ -n "${OVERRUN_LOAD:-}" ]; then
                printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$folder" "$problem" "$limit" "$wall" "$over" "$code" "$load"
            else
                printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$folder" "$problem" "$limit" "$wall" "$over" "$code"
            fi
            if awk "BEGIN{exit !($over > $worst_over)}"; then
                worst_over=$over
                worst="$folder/$problem at $limit s"
            fi
        done
    done
done
printf '# largest overrun: %s s (%s)\n' "$worst_over" "$worst"
