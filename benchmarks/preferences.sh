#!/bin/bash
# benchmarks/preferences.sh: the 20 preference problems (p01, p04, p07, p10 of the five
# ipc2006-complexpreferences sets) at 10 s with the release binary, each best plan checked by VAL.
# Run from the repository root after `cargo build --release --bin tplan`.
# Prints set,problem,exit code,tplan metric,VAL value (empty: no VAL-valid plan).
B=../shared/benchmarks/ipc2006-complexpreferences; V=../shared/tools/val
out=${OUT:-target/prefs-measure}; mkdir -p $out
for s in pathways pipesworld storage tpp trucks; do for p in p01 p04 p07 p10; do
  d=$B/$s-preferences-complex
  rm -f $out/$s-$p.plan
  timeout 30 ./target/release/tplan plan --time-limit 10 -o $out/$s-$p.plan $d/domain.pddl $d/$p.pddl > $out/$s-$p.out 2> $out/$s-$p.err
  rc=$?
  ours=$(grep -m1 '; metric' $out/$s-$p.plan 2>/dev/null | awk '{print $4}')
  val=$(LD_LIBRARY_PATH=$V $V/Validate -t 0.001 $d/domain.pddl $d/$p.pddl $out/$s-$p.plan 2>&1 | grep -q 'Plan valid' && LD_LIBRARY_PATH=$V $V/Validate -t 0.001 $d/domain.pddl $d/$p.pddl $out/$s-$p.plan | awk '/Final value/{print $3}')
  echo "$s,$p,$rc,${ours:-},${val:-}"
done; done
