#!/usr/bin/env python3
"""Re-checks with VAL, on a rewritten domain, the plans of a `tplan bench` campaign
that VAL answered "Bad plan description!" for.

VAL cannot read timed conditional effects such as `(at end (when C E))` (airport ADL
domains of IPC 2004) and answers "Bad plan description!" for every plan of such a
domain. benchmarks/val-timed-effects.py writes the same domain in the PDDL 2.1 form VAL
reads; this script runs VAL on it for every such plan and prints one line per plan
and the counts per domain folder.

Usage: benchmarks/val-recheck-rewritten.py CAMPAIGN_DIR
  (e.g. target/bench-oracle; corpus: $TPLAN_CORPUS, else ../shared/benchmarks;
   VAL: ../shared/tools/val/Validate -t 0.001 -v)
"""
import collections
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)
corpus = os.environ.get("TPLAN_CORPUS", os.path.join(repo, "..", "shared", "benchmarks"))
val_dir = os.path.join(repo, "..", "shared", "tools", "val")
validate = os.path.join(val_dir, "Validate")


def domain_of(folder, problem):
    with open(os.path.join(corpus, folder, "pairs.tsv")) as f:
        for line in f:
            parts = line.rstrip("\n").split("\t")
            if len(parts) >= 2 and parts[0] == problem:
                return parts[1]
    raise SystemExit(f"{folder}/{problem}: not in pairs.tsv")


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    campaign = sys.argv[1]
    env = dict(os.environ, LD_LIBRARY_PATH=val_dir)
    counts = collections.Counter()
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(campaign, "runs.jsonl")) as runs:
            for line in runs:
                run = json.loads(line)
                bad = [p for p in run["plans"]
                       if "Bad plan description" in ((p.get("external") or {}).get("reason") or "")]
                if not bad:
                    continue
                folder, problem = run["folder"], run["problem"]
                rewritten = os.path.join(tmp, folder.replace("/", "_") + "_" + problem)
                subprocess.run([sys.executable, os.path.join(here, "val-timed-effects.py"),
                                os.path.join(corpus, folder, domain_of(folder, problem)), rewritten],
                               check=True)
                for plan in bad:
                    out = subprocess.run([validate, "-t", "0.001", "-v", rewritten,
                                          os.path.join(corpus, folder, problem),
                                          os.path.join(campaign, plan["file"])],
                                         capture_output=True, text=True, env=env).stdout
                    verdict = ("valid" if "Plan valid" in out
                               else "bad-description" if "Bad plan" in out else "invalid")
                    counts[(run["planner"], folder, verdict)] += 1
                    print(f"{run['planner']}\t{folder}/{problem}\tplan {plan['index']}\t{verdict}")
    for (planner, folder, verdict), n in sorted(counts.items()):
        print(f"# {planner} {folder}: {n} {verdict}")


if __name__ == "__main__":
    main()
