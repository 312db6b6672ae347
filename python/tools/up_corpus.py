"""Write every Unified Planning example problem and UP test-suite PDDL problem
with UP's ``PDDLWriter``, plan each with ``tplan``, and validate the plans with
UP's own validator.

Usage::

    python python/tools/up_corpus.py --tplan target/release/tplan --out /tmp/up-corpus \
        [--val ../shared/tools/val/Validate]

Prints one line per problem (``name  stage  detail``) and a summary of the
counts: written / read by tplan / planned / validated by UP; a plan UP's
validator cannot check (undefined initial values, continuous effects) is
checked with ``tplan validate`` instead (``tplan-valid``). With ``--val``,
every plan is also checked by VAL (``Validate -t 0.001``; ``val-valid``
counts them). The table is the figure quoted in ``python/README.md``; the
exact command is above.

The problems are written as a user would (``PDDLWriter(problem)``), so
bounds of bounded numeric types are not written (the engine compiles them
into conditions first).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import warnings
from fractions import Fraction
from pathlib import Path

import unified_planning.test.examples as examples
from unified_planning.engines import ValidationResultStatus
from unified_planning.engines.plan_validator import SequentialPlanValidator, TimeTriggeredPlanValidator
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.plans import SequentialPlan, TimeTriggeredPlan
from unified_planning.shortcuts import get_environment

TEST_PDDL = Path(examples.__file__).resolve().parent.parent / "pddl"


def problems():
    """(name, problem) for every example and every test-suite PDDL pair."""
    for name, case in sorted(examples.get_example_problems().items()):
        yield name, case.problem
    reader = PDDLReader()
    for folder in sorted(p for p in TEST_PDDL.iterdir() if p.is_dir()):
        domains = sorted(folder.glob("d*.pddl"))
        for prob in sorted(folder.glob("p*.pddl")):
            if not domains:
                continue
            name = f"pddl/{folder.name}/{prob.stem}"
            try:
                yield name, reader.parse_problem(str(domains[0]), str(prob))
            except Exception as err:  # UP cannot read its own test file
                print(f"{name}\tunreadable-by-up\t{type(err).__name__}: {err}".replace("\n", " "))


def last_plan_block(text: str) -> str:
    """The steps of the last `; plan N` block tplan printed."""
    lines = text.splitlines()
    starts = [i for i, line in enumerate(lines) if line.startswith("; plan ")]
    return "\n".join(lines[starts[-1]:] if starts else lines)


def to_up_plan(problem, plan_text: str, writer: PDDLWriter):
    plan = PDDLReader().parse_plan_string(problem, plan_text, writer.get_item_named)
    if not problem.kind.has_continuous_time() and isinstance(plan, TimeTriggeredPlan):
        ordered = sorted(plan.timed_actions, key=lambda t: t[0])
        plan = SequentialPlan([a for _, a, _ in ordered])
    return plan


def validate(problem, plan):
    env = get_environment()
    if isinstance(plan, SequentialPlan):
        validator = SequentialPlanValidator(environment=env)
    else:
        validator = TimeTriggeredPlanValidator(environment=env)
    if not validator.supports(problem.kind):
        return None, "UP validator does not support this kind"
    res = validator.validate(problem, plan)
    return res.status == ValidationResultStatus.VALID, res.reason or ""


def val_validates(val: str, dom: Path, prob: Path, plan: Path) -> bool:
    """VAL's verdict (``Validate -t 0.001``; libVAL.so is looked for next to
    the binary)."""
    env = dict(os.environ)
    folder = str(Path(val).resolve().parent)
    env["LD_LIBRARY_PATH"] = folder + os.pathsep + env.get("LD_LIBRARY_PATH", "")
    done = subprocess.run([val, "-t", "0.001", str(dom), str(prob), str(plan)], capture_output=True, text=True, env=env)
    return done.returncode == 0 and "Plan valid" in done.stdout


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--tplan", default="target/release/tplan")
    ap.add_argument("--out", default="/tmp/up-corpus")
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--only", default=None, help="substring of the problem names to run")
    ap.add_argument("--val", default=None, help="VAL's Validate binary: also check every plan with VAL")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    counts = {"total": 0, "written": 0, "read": 0, "planned": 0, "validated": 0, "tplan-valid": 0}
    if args.val:
        counts["val-valid"] = 0
    warnings.simplefilter("ignore")
    for name, problem in problems():
        if args.only and args.only not in name:
            continue
        counts["total"] += 1
        safe = name.replace("/", "_")
        dom, prob = out / f"{safe}.domain.pddl", out / f"{safe}.problem.pddl"
        try:
            writer = PDDLWriter(problem)
            writer.write_domain(str(dom))
            writer.write_problem(str(prob))
        except Exception as err:
            print(f"{name}\tnot-writable\t{type(err).__name__}: {str(err)[:100]}".replace("\n", " "))
            continue
        counts["written"] += 1
        check = subprocess.run([args.tplan, "check", str(dom), str(prob)], capture_output=True, text=True)
        if check.returncode != 0:
            first = next((l for l in check.stderr.splitlines() if l.startswith("error")), check.stderr[:200])
            print(f"{name}\tcheck-exit-{check.returncode}\t{first}")
            continue
        counts["read"] += 1
        run = subprocess.run(
            [args.tplan, str(dom), str(prob), "--first", "--time-limit", str(args.time_limit)],
            capture_output=True, text=True, timeout=args.time_limit + 30,
        )
        if run.returncode != 0:
            why = " | ".join(l for l in run.stderr.splitlines() if l.strip())[:200]
            print(f"{name}\tplan-exit-{run.returncode}\t{why}")
            continue
        counts["planned"] += 1
        plan_file = out / f"{safe}.plan"
        plan_file.write_text(last_plan_block(run.stdout) + "\n")
        val_note = ""
        if args.val:
            val_ok = val_validates(args.val, dom, prob, plan_file)
            counts["val-valid"] += val_ok
            val_note = "\tVAL valid" if val_ok else "\tVAL rejects"
        try:
            plan = to_up_plan(problem, last_plan_block(run.stdout), writer)
            ok, reason = validate(problem, plan)
        except Exception as err:
            print(f"{name}\tup-validate-error\t{type(err).__name__}: {str(err)[:150]}".replace("\n", " "))
            continue
        if ok:
            counts["validated"] += 1
            print(f"{name}\tvalid{val_note}")
        elif ok is None:
            own = subprocess.run([args.tplan, "validate", str(dom), str(prob), str(plan_file)], capture_output=True)
            if own.returncode == 0:
                counts["tplan-valid"] += 1
            verdict = "tplan-valid" if own.returncode == 0 else f"tplan-validate-exit-{own.returncode}"
            print(f"{name}\tplanned-not-validatable-by-up\t{reason}; {verdict}{val_note}")
        else:
            print(f"{name}\tup-invalid\t{reason}{val_note}".replace("\n", " "))
    print("summary\t" + "  ".join(f"{k}={v}" for k, v in counts.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
