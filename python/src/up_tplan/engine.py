"""The Unified Planning engine: UP problem -> PDDL (UP's ``PDDLWriter``) ->
the ``tplan`` binary -> plans parsed back (UP's ``PDDLReader``).

tplan prints each strictly better plan as a block on stdout (``; plan N``,
``; time T s``, ``; metric = V`` or a makespan note, ``; makespan = M``, the
steps, then a blank line; see ``docs/formats.md``) and flushes after each
block, so the anytime planner yields each plan as soon as it is printed.
The exit codes (``docs/exit-codes.md``) give the final status.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sysconfig
import tempfile
import threading
import time
from dataclasses import dataclass, field
from warnings import warn
from fractions import Fraction
from pathlib import Path
from typing import IO, Callable, Dict, Iterator, List, Optional, Tuple

import unified_planning as up
from unified_planning.engines import (
    Engine,
    LogLevel,
    LogMessage,
    PlanGenerationResult,
    PlanGenerationResultStatus,
    ValidationResult,
    ValidationResultStatus,
)
from unified_planning.engines.mixins import (
    AnytimePlannerMixin,
    OneshotPlannerMixin,
    PlanValidatorMixin,
)
from unified_planning.engines.mixins.anytime_planner import AnytimeGuarantee
from unified_planning.exceptions import UPException, UPUsageError
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.model import ProblemKind
from unified_planning.plans import PlanKind, SequentialPlan, TimeTriggeredPlan

#: Exit codes of ``tplan`` (``docs/exit-codes.md``, ``src/exit.rs``).
EXIT_SUCCESS = 0
EXIT_PLAN_INVALID = 1
EXIT_USAGE = 2
EXIT_INPUT = 3
EXIT_UNSUPPORTED = 4
EXIT_UNSOLVABLE = 10
EXIT_LIMITS = 11
EXIT_INTERNAL = 70

#: Seconds between the caller's timeout and SIGTERM (tplan's own
#: ``--time-limit`` is the caller's timeout, so it normally stops first),
#: and between SIGTERM and SIGKILL.
TERM_GRACE = 1.0
KILL_GRACE = 2.0


def tplan_binary() -> str:
    """The ``tplan`` executable: ``$TPLAN`` if set, else the one this
    wheel installed next to the interpreter's scripts, else ``tplan`` on
    ``PATH``."""
    env = os.environ.get("TPLAN")
    if env:
        return env
    exe = "tplan.exe" if os.name == "nt" else "tplan"
    schemes = [None, f"{os.name}_user"]
    for scheme in schemes:
        try:
            scripts = sysconfig.get_path("scripts", scheme) if scheme else sysconfig.get_path("scripts")
        except KeyError:
            continue
        if scripts and (Path(scripts) / exe).is_file():
            return str(Path(scripts) / exe)
    found = shutil.which(exe)
    if found:
        return found
    raise UPException(
        "the tplan binary was not found: install the up-tplan wheel, put tplan on PATH or set $TPLAN"
    )


def supported_kind() -> ProblemKind:
    """Exactly what tplan *plans* from UP problems (written by
    ``PDDLWriter``). Bounded numeric types are compiled away with UP's
    ``BoundedTypesRemover`` before writing (with continuous change: see
    :func:`_bounds_as_invariants`). tplan plans linear numeric conditions
    and effects only; UP 1.3 has no feature for "linear", and its
    ``GENERAL_NUMERIC_PLANNING`` also covers non-linear conditions and
    effects (which tplan refuses), so this kind holds only
    ``SIMPLE_NUMERIC_PLANNING`` (linear conditions, constant increments).

    Linear continuous change of durative actions is planned
    (``INCREASE_CONTINUOUS_EFFECTS``, ``DECREASE_CONTINUOUS_EFFECTS``; never
    ``NON_LINEAR_CONTINUOUS_EFFECTS``, which the planner refuses by name).
    UP 1.3 marks every problem with a continuous effect of an action
    ``GENERAL_NUMERIC_PLANNING``, even with constant rates, and also linear
    problems with a changing fluent on the right of an effect; so
    :func:`planner_supports` (the engine's ``supports``) lets general
    numeric kinds in and :func:`planning_refusal` checks the problem itself
    (linear) before tplan runs. PDDL+ processes and events are not planned
    (the validator's kind, :func:`validation_kind`, claims them)."""
    # Continuous effects are features of ProblemKind version 3.
    kind = ProblemKind(version=3)
    kind.set_problem_class("ACTION_BASED")
    kind.set_problem_type("SIMPLE_NUMERIC_PLANNING")
    kind.set_typing("FLAT_TYPING")
    kind.set_typing("HIERARCHICAL_TYPING")
    kind.set_numbers("CONTINUOUS_NUMBERS")
    kind.set_numbers("DISCRETE_NUMBERS")
    kind.set_numbers("BOUNDED_TYPES")
    kind.set_fluents_type("INT_FLUENTS")
    kind.set_fluents_type("REAL_FLUENTS")
    for c in [
        "NEGATIVE_CONDITIONS",
        "DISJUNCTIVE_CONDITIONS",
        "EQUALITIES",
        "EXISTENTIAL_CONDITIONS",
        "UNIVERSAL_CONDITIONS",
    ]:
        kind.set_conditions_kind(c)
    for e in [
        "CONDITIONAL_EFFECTS",
        "INCREASE_EFFECTS",
        "DECREASE_EFFECTS",
        "STATIC_FLUENTS_IN_NUMERIC_ASSIGNMENTS",
        "FLUENTS_IN_NUMERIC_ASSIGNMENTS",
        "FORALL_EFFECTS",
    ]:
        kind.set_effects_kind(e)
    for t in ["CONTINUOUS_TIME", "TIMED_EFFECTS", "DURATION_INEQUALITIES"]:
        kind.set_time(t)
    for d in ["STATIC_FLUENTS_IN_DURATIONS", "INT_TYPE_DURATIONS", "REAL_TYPE_DURATIONS"]:
        kind.set_expression_duration(d)
    for m in ["ACTIONS_COST", "FINAL_VALUE", "MAKESPAN", "PLAN_LENGTH"]:
        kind.set_quality_metrics(m)
    for a in [
        "STATIC_FLUENTS_IN_ACTIONS_COST",
        "FLUENTS_IN_ACTIONS_COST",
        "INT_NUMBERS_IN_ACTIONS_COST",
        "REAL_NUMBERS_IN_ACTIONS_COST",
    ]:
        kind.set_actions_cost_kind(a)
    kind.set_constraints_kind("TRAJECTORY_CONSTRAINTS")
    kind.set_constraints_kind("STATE_INVARIANTS")
    # A numeric fluent without an initial value is undefined until assigned,
    # and reading it is an error (PDDL 2.1, VAL, tplan). Undefined booleans
    # are not claimed: PDDL reads them as false (closed world).
    kind.set_initial_state("UNDEFINED_INITIAL_NUMERIC")
    kind.set_effects_kind("INCREASE_CONTINUOUS_EFFECTS")
    kind.set_effects_kind("DECREASE_CONTINUOUS_EFFECTS")
    return kind


#: Features the planner does not plan together with continuous change: it
#: refuses disjunctive conditions and conditional effects on continuously
#: changing variables by name, and UP's kind does not say which variables
#: a condition reads (existential conditions become disjunctions).
_NOT_WITH_CONTINUOUS_CHANGE = frozenset({"CONDITIONAL_EFFECTS", "DISJUNCTIVE_CONDITIONS", "EXISTENTIAL_CONDITIONS"})


def _has_continuous_effects(kind: ProblemKind) -> bool:
    return kind.has_increase_continuous_effects() or kind.has_decrease_continuous_effects()


def planner_supports(kind: ProblemKind) -> bool:
    """Whether the planner claims problems of this kind: inside
    :func:`supported_kind` once ``GENERAL_NUMERIC_PLANNING`` is set aside,
    and with continuous effects, never with conditional effects,
    disjunctive or existential conditions. UP 1.3 has no feature for
    "linear": its ``GENERAL_NUMERIC_PLANNING`` holds linear problems that
    tplan plans (a changing fluent on the right of an effect, any
    continuous effect of an action) and non-linear ones that it refuses, so
    a general numeric problem is checked by :func:`planning_refusal` before
    tplan runs (UP's factory, choosing by kind, may pick tplan for a
    non-linear problem, which is then refused)."""
    if _has_continuous_effects(kind) and kind.features & _NOT_WITH_CONTINUOUS_CHANGE:
        return False
    return ProblemKind(kind.features - {"GENERAL_NUMERIC_PLANNING"}, version=kind.version) <= supported_kind()


def planning_refusal(problem) -> Optional[str]:
    """Why tplan's planner does not plan ``problem`` (None if it does):
    its kind is outside :func:`planner_supports`, or it is general numeric
    and not linear: a condition, goal, constraint, numeric effect, duration,
    action cost or metric that is not linear in the fluents that change
    (static fluents are constants), or a rate of continuous change that is
    neither a constant nor a static fluent (each continuous effect
    ``dx/dt = r`` is read as a discrete ``x += r`` at the action's end)."""
    kind = problem.kind
    if not planner_supports(kind):
        return "its kind is outside the planner's (up_tplan.planner_supports)"
    if not kind.has_general_numeric_planning():
        return None
    from unified_planning.model import DurativeAction, EndTiming

    discrete = problem.clone()
    rates = []
    for action in discrete.actions:
        if isinstance(action, DurativeAction):
            effects = [e for timed in action.continuous_effects.values() for e in timed]
            action.clear_continuous_effects()
            for effect in effects:
                rates.append((action.name, effect.value))
                if effect.is_continuous_increase():
                    action.add_increase_effect(EndTiming(), effect.fluent, effect.value)
                else:
                    action.add_decrease_effect(EndTiming(), effect.fluent, effect.value)
    static = discrete.get_static_fluents()
    degrees: Dict = {}
    for name, rate in rates:
        if _degree(rate, static, degrees) > 0:
            return f"the rate `{rate}` of `{name}` reads a changing fluent; tplan plans constant rates"
    for where, expression in _expressions(discrete):
        if _degree(expression, static, degrees) > 1:
            return f"a non-linear expression `{expression}` ({where}); tplan plans linear numeric conditions and effects"
    return None


def _degree(expression, static, memo: Dict) -> int:
    """The degree of ``expression`` in the fluents that change (a static
    fluent, parameters and constants have degree 0; grounding makes static
    fluents constants, as tplan does); 2 stands for anything non-linear."""
    if expression in memo:
        return memo[expression]
    if expression.is_fluent_exp():
        found = 0 if expression.fluent() in static else 1
    elif expression.is_times():
        found = sum(_degree(a, static, memo) for a in expression.args)
    elif expression.is_div():
        numerator, denominator = (_degree(a, static, memo) for a in expression.args)
        found = numerator if denominator == 0 else 2
    else:
        found = max((_degree(a, static, memo) for a in expression.args), default=0)
    memo[expression] = min(found, 2)
    return memo[expression]


def _expressions(problem) -> Iterator[Tuple[str, "up.model.FNode"]]:
    """Every expression of ``problem`` with where it is: conditions, goals,
    constraints, effect values and conditions, durations, costs, metrics."""
    from unified_planning.model import DurativeAction, InstantaneousAction

    def of_effect(where, effect):
        yield where, effect.value
        if effect.is_conditional():
            yield where, effect.condition

    for action in problem.actions:
        where = f"in `{action.name}`"
        if isinstance(action, InstantaneousAction):
            for condition in action.preconditions:
                yield where, condition
            for effect in action.effects:
                yield from of_effect(where, effect)
        elif isinstance(action, DurativeAction):
            for conditions in action.conditions.values():
                for condition in conditions:
                    yield where, condition
            for effects in action.effects.values():
                for effect in effects:
                    yield from of_effect(where, effect)
            yield where, action.duration.lower
            yield where, action.duration.upper
    for goal in problem.goals:
        yield "a goal", goal
    for constraint in problem.trajectory_constraints:
        yield "a constraint", constraint
    for effects in problem.timed_effects.values():
        for effect in effects:
            yield from of_effect("a timed effect", effect)
    for metric in problem.quality_metrics:
        if hasattr(metric, "expression"):
            yield "the metric", metric.expression
        for cost in getattr(metric, "costs", {}).values():
            yield "an action cost", cost
        if getattr(metric, "default", None) is not None:
            yield "the default action cost", metric.default


def validation_kind() -> ProblemKind:
    """What ``tplan validate`` checks: everything tplan plans, plus general
    (non-linear) numeric conditions and effects, continuous effects with
    polynomial change (rates that read continuously changing fluents, which
    UP calls ``NON_LINEAR_CONTINUOUS_EFFECTS``) and PDDL+ processes and
    events. Not validated although inside this kind: exponential change (a
    rate that reads the fluent it changes, e.g. ``dx/dt = x``), which tplan
    refuses by name (exit 4, status ``UNKNOWN``); see ``docs/semantics.md``."""
    kind = ProblemKind(supported_kind().features, version=3)
    kind.set_problem_type("GENERAL_NUMERIC_PLANNING")
    kind.set_effects_kind("NON_LINEAR_CONTINUOUS_EFFECTS")
    kind.set_time("PROCESSES")
    kind.set_time("EVENTS")
    return kind


@dataclass
class _Block:
    """One ``; plan N`` block of tplan's output."""

    number: int
    lines: List[str] = field(default_factory=list)
    metric: Optional[float] = None
    seconds: Optional[float] = None

    def steps_text(self) -> str:
        return "\n".join(self.lines)


class _BlockReader:
    """Splits tplan's stdout into plan blocks as lines arrive."""

    def __init__(self) -> None:
        self.current: Optional[_Block] = None

    def feed(self, line: str) -> Optional[_Block]:
        """Takes one line; returns a block when the line completes it."""
        text = line.rstrip("\n")
        if text.startswith("; plan ") and text[7:].strip().isdigit():
            done = self.finish()
            self.current = _Block(number=int(text[7:].strip()))
            return done
        if self.current is None:
            return None
        if not text.strip():
            # tplan ends every block with a blank line; a block may have no
            # steps (the goal holds initially).
            return self.finish()
        if text.startswith(";"):
            body = text.lstrip(";").strip()
            if body.startswith("metric ="):
                try:
                    self.current.metric = float(body.split("=", 1)[1])
                except ValueError:
                    pass
            elif body.startswith("time ") and body.endswith(" s"):
                try:
                    self.current.seconds = float(body[5:-2])
                except ValueError:
                    pass
            return None
        self.current.lines.append(text)
        return None

    def finish(self) -> Optional[_Block]:
        done, self.current = self.current, None
        return done


class TPlanEngine(Engine, OneshotPlannerMixin, AnytimePlannerMixin, PlanValidatorMixin):
    """tplan as a one-shot planner, an anytime planner and a plan validator.

    Options (``OneshotPlanner(name="tplan", params={...})``):

    - ``time_limit`` (seconds): tplan's ``--time-limit`` when the caller
      gives no ``timeout`` (default: tplan's, 300 s);
    - ``first`` (bool, one-shot only, default ``True``): stop at the first
      plan; ``False`` returns the best plan found until the time limit;
    - ``memory_limit`` (MB), ``weight`` (weighted A*), ``no_ehc`` (bool),
      ``til_deadlines`` (bool): passed to ``tplan plan``;
    - ``tolerance``: the validator's ε (``tplan validate -t``).

    The metric is the problem's own (UP quality metric, written to PDDL as
    ``:metric``): tplan improves it, or the makespan without one.
    """

    _OPTIONS = {"time_limit", "first", "memory_limit", "weight", "no_ehc", "til_deadlines", "tolerance"}

    def __init__(self, **options) -> None:
        Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        AnytimePlannerMixin.__init__(self)
        PlanValidatorMixin.__init__(self)
        unknown = set(options) - self._OPTIONS
        if unknown:
            raise UPException(f"unknown tplan option(s): {', '.join(sorted(unknown))}")
        self._options = dict(options)
        self._binary: Optional[str] = None

    @property
    def name(self) -> str:
        return "tplan"

    @staticmethod
    def supported_kind() -> ProblemKind:
        return supported_kind()

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return planner_supports(problem_kind)

    @staticmethod
    def supports_plan(plan_kind: PlanKind) -> bool:
        return plan_kind in (PlanKind.SEQUENTIAL_PLAN, PlanKind.TIME_TRIGGERED_PLAN)

    @staticmethod
    def ensures(anytime_guarantee: AnytimeGuarantee) -> bool:
        return anytime_guarantee == AnytimeGuarantee.INCREASING_QUALITY

    @staticmethod
    def satisfies(optimality_guarantee) -> bool:
        return False

    # ----- planning -----------------------------------------------------

    def _solve(
        self,
        problem: "up.model.AbstractProblem",
        heuristic: Optional[Callable] = None,
        timeout: Optional[float] = None,
        output_stream: Optional[IO[str]] = None,
    ) -> PlanGenerationResult:
        if heuristic is not None:
            import warnings

            warnings.warn("tplan does not use a custom heuristic; it is ignored")
        first = bool(self._options.get("first", True))
        final = None
        for result in self._plan(problem, timeout, output_stream, first=first):
            final = result
        assert final is not None
        return final

    def _get_solutions(
        self,
        problem: "up.model.AbstractProblem",
        timeout: Optional[float] = None,
        output_stream: Optional[IO[str]] = None,
    ) -> Iterator[PlanGenerationResult]:
        return self._plan(problem, timeout, output_stream, first=False, stream=True)

    def _plan(
        self,
        problem,
        timeout: Optional[float],
        output_stream: Optional[IO[str]],
        first: bool,
        stream: bool = False,
    ) -> Iterator[PlanGenerationResult]:
        """Runs tplan; yields an INTERMEDIATE result per plan block when
        ``stream`` is set, then the final result (the best plan and the
        status from the exit code)."""
        if not self.skip_checks and self.supports(problem.kind):
            # UP's mixin checked (and warned about) the kind; a general
            # numeric one needs the problem itself checked.
            reason = planning_refusal(problem)
            if reason is not None:
                msg = f"{self.name} does not plan this problem: {reason}"
                if self.error_on_failed_checks:
                    raise UPUsageError(msg)
                warn(msg)
        compiled, map_back = _compile_bounded_types(problem)
        writer = PDDLWriter(compiled, rewrite_bool_assignments=True)
        with tempfile.TemporaryDirectory(prefix="up-tplan-") as tmp:
            domain, prob = os.path.join(tmp, "domain.pddl"), os.path.join(tmp, "problem.pddl")
            writer.write_domain(domain)
            writer.write_problem(prob)
            limit = timeout if timeout is not None else self._options.get("time_limit")
            cmd = [self._tplan(), "plan", domain, prob] + self._plan_flags(limit, first)
            run = _Run(cmd, limit)
            best: Optional[up.plans.Plan] = None
            best_metric: Optional[float] = None
            try:
                for line in run.lines():
                    if output_stream is not None:
                        output_stream.write(line)
                    block = run.reader.feed(line)
                    if block is None:
                        continue
                    plan = self._to_plan(problem, compiled, block, writer, map_back)
                    best, best_metric = plan, block.metric
                    if stream:
                        yield PlanGenerationResult(
                            PlanGenerationResultStatus.INTERMEDIATE,
                            plan,
                            self.name,
                            metrics=_metrics(block),
                        )
                block = run.reader.finish()
                # A block without its closing blank line is complete only if
                # tplan ended by itself (it writes each block in one go).
                if block is not None and not run.stopped_by_us:
                    best = self._to_plan(problem, compiled, block, writer, map_back)
                    best_metric = block.metric
            finally:
                run.stop()
            status = _status(run.returncode, run.stderr, best is not None, run.stopped_by_us)
            logs = [LogMessage(LogLevel.INFO, run.stderr)] if run.stderr.strip() else []
            if run.returncode not in (EXIT_SUCCESS, EXIT_UNSOLVABLE, EXIT_LIMITS) and not run.stopped_by_us:
                logs.append(LogMessage(LogLevel.ERROR, f"tplan exited with {run.returncode}: {run.stderr.strip()}"))
            metrics = {"engine_internal_time": f"{run.elapsed:.3f}"}
            if best_metric is not None:
                metrics["metric"] = repr(best_metric)
            yield PlanGenerationResult(
                status,
                best if status in _WITH_PLAN else None,
                self.name,
                metrics=metrics,
                log_messages=logs,
            )

    def _plan_flags(self, limit: Optional[float], first: bool) -> List[str]:
        flags: List[str] = []
        if limit is not None:
            flags += ["--time-limit", f"{float(limit):g}"]
        if first:
            flags.append("--first")
        o = self._options
        if "memory_limit" in o:
            flags += ["--memory-limit", str(int(o["memory_limit"]))]
        if "weight" in o:
            flags += ["--weight", f"{float(o['weight']):g}"]
        if o.get("no_ehc"):
            flags.append("--no-ehc")
        if o.get("til_deadlines"):
            flags.append("--til-deadlines")
        return flags

    def _to_plan(self, problem, compiled, block: _Block, writer: PDDLWriter, map_back):
        plan = PDDLReader(environment=compiled.environment).parse_plan_string(
            compiled, block.steps_text(), writer.get_item_named
        )
        if not compiled.kind.has_continuous_time() and isinstance(plan, TimeTriggeredPlan):
            # tplan writes every plan with start times; a classical problem
            # gets a sequential plan in start-time order.
            ordered = sorted(plan.timed_actions, key=lambda t: t[0])
            plan = SequentialPlan([a for _, a, _ in ordered], environment=compiled.environment)
        if map_back is not None:
            plan = plan.replace_action_instances(map_back)
        return plan

    # ----- validation ---------------------------------------------------

    @staticmethod
    def supports_validation(problem_kind: ProblemKind) -> bool:
        """Whether ``tplan validate`` checks problems of this kind (wider than
        :meth:`supports`, which is what tplan plans)."""
        return problem_kind <= validation_kind()

    def validate(self, problem: "up.model.AbstractProblem", plan: "up.plans.Plan") -> ValidationResult:
        # UP's mixin checks the planner's kind (`supports`); the validator
        # checks a wider one, so the kind check is done here against it.
        if not self.skip_checks and not self.supports_validation(problem.kind):
            msg = f"We cannot establish whether {self.name} can validate this problem!"
            if self.error_on_failed_checks:
                raise UPUsageError(msg)
            warn(msg)
        if not self.skip_checks and not self.supports_plan(plan.kind):
            msg = f"{self.name} cannot validate this kind of plan!"
            if self.error_on_failed_checks:
                raise UPUsageError(msg)
            warn(msg)
        return self._validate(problem, plan)

    def _validate(self, problem: "up.model.AbstractProblem", plan: "up.plans.Plan") -> ValidationResult:
        # Bounded types become conditions (as for planning), so a plan that
        # leaves a bound is invalid; the compiled actions keep their names.
        kind = problem.kind
        if kind.has_bounded_types() and kind.has_processes() and kind.has_non_linear_continuous_effects():
            # Bounds become a state invariant, checked at happenings: exact
            # for linear change and, with `over all` conditions, for the
            # change of actions; not for a process's polynomial change.
            msg = (
                "unsupported: bounded numeric types with non-linear change by PDDL+ processes "
                "(bounds are checked at happenings, which is exact only for linear change)"
            )
            return ValidationResult(
                ValidationResultStatus.UNKNOWN, self.name, log_messages=[LogMessage(LogLevel.ERROR, msg)]
            )
        compiled, _ = _compile_bounded_types(problem)
        writer = PDDLWriter(compiled, rewrite_bool_assignments=True)
        with tempfile.TemporaryDirectory(prefix="up-tplan-") as tmp:
            domain, prob, plan_file = (os.path.join(tmp, n) for n in ("domain.pddl", "problem.pddl", "plan.txt"))
            writer.write_domain(domain)
            writer.write_problem(prob)
            with open(plan_file, "w") as f:
                f.write(_plan_text(plan, writer, compiled))
            cmd = [self._tplan(), "validate", domain, prob, plan_file]
            if "tolerance" in self._options:
                cmd += ["-t", f"{float(self._options['tolerance']):g}"]
            done = subprocess.run(cmd, capture_output=True, text=True)
        report = (done.stdout + done.stderr).strip()
        logs = [LogMessage(LogLevel.INFO, report)] if report else []
        if done.returncode == EXIT_SUCCESS:
            status = ValidationResultStatus.VALID
        elif done.returncode == EXIT_PLAN_INVALID:
            status = ValidationResultStatus.INVALID
        else:
            status = ValidationResultStatus.UNKNOWN
            logs.append(LogMessage(LogLevel.ERROR, f"tplan validate exited with {done.returncode}"))
        return ValidationResult(status, self.name, log_messages=logs)

    def _tplan(self) -> str:
        if self._binary is None:
            self._binary = tplan_binary()
        return self._binary


_WITH_PLAN = {
    PlanGenerationResultStatus.SOLVED_SATISFICING,
    PlanGenerationResultStatus.SOLVED_OPTIMALLY,
}


def _status(code: Optional[int], stderr: str, has_plan: bool, stopped_by_us: bool) -> PlanGenerationResultStatus:
    """UP's status from tplan's exit code (``docs/exit-codes.md``)."""
    S = PlanGenerationResultStatus
    if has_plan and (code == EXIT_SUCCESS or stopped_by_us):
        return S.SOLVED_SATISFICING
    if stopped_by_us:
        return S.TIMEOUT
    if code == EXIT_UNSOLVABLE:
        return S.UNSOLVABLE_PROVEN
    if code == EXIT_LIMITS:
        if "memory" in stderr:
            return S.MEMOUT
        if "exhausted" in stderr:
            return S.UNSOLVABLE_INCOMPLETELY
        return S.TIMEOUT
    if code == EXIT_UNSUPPORTED:
        return S.UNSUPPORTED_PROBLEM
    return S.INTERNAL_ERROR


def _metrics(block: _Block) -> Dict[str, str]:
    out = {"plan_number": str(block.number)}
    if block.metric is not None:
        out["metric"] = repr(block.metric)
    if block.seconds is not None:
        out["time"] = f"{block.seconds:.3f}"
    return out


def _plan_text(plan, writer: PDDLWriter, written) -> str:
    """A UP plan in the IPC format tplan reads, with the names ``writer``
    gave the actions (looked up by name in ``written``, the problem it
    wrote) and objects."""

    def head(ai) -> str:
        args = " ".join(writer.get_pddl_name(p.object()) for p in ai.actual_parameters)
        name = writer.get_pddl_name(written.action(ai.action.name))
        return f"({name}{' ' + args if args else ''})"

    if isinstance(plan, TimeTriggeredPlan):
        lines = []
        for start, ai, dur in plan.timed_actions:
            tail = f" [{float(dur):.6f}]" if dur is not None else ""
            lines.append(f"{float(start):.6f}: {head(ai)}{tail}")
        return "\n".join(lines) + "\n"
    if isinstance(plan, SequentialPlan):
        return "".join(f"{head(ai)}\n" for ai in plan.actions)
    raise UPException(f"tplan validates sequential and time-triggered plans, not {plan.kind}")


def _compile_bounded_types(problem):
    """Bounded numeric types have no PDDL form: compile them into
    conditions with UP's ``BoundedTypesRemover``, or, where it does not
    apply (it would drop continuous effects), into a state invariant and
    ``over all`` conditions (:func:`_bounds_as_invariants`); returns the
    problem to write and the function mapping its action instances back
    (or None)."""
    if not problem.kind.has_bounded_types():
        return problem, None
    from unified_planning.engines.compilers import BoundedTypesRemover
    from unified_planning.engines import CompilationKind

    if not BoundedTypesRemover.supports(problem.kind):
        return _bounds_as_invariants(problem)

    compiler = BoundedTypesRemover()
    result = compiler.compile(problem, CompilationKind.BOUNDED_TYPES_REMOVING)
    return result.problem, result.map_back_action_instance


def _bounds_as_invariants(problem):
    """The bounds of bounded numeric fluents as a state invariant (PDDL's
    ``(always ...)``, checked in every state, so at every happening) and,
    on each durative action that changes a bounded fluent continuously, the
    same bounds ``over all`` its interval (tplan checks those exactly over
    the interval, also for polynomial change; for linear change the state
    invariant alone is exact). ``PDDLWriter`` writes a bounded fluent as a
    plain one. Returns the problem to write and a map back (by action name)
    to ``problem``'s actions."""
    from unified_planning.model import ClosedTimeInterval, DurativeAction, EndTiming, StartTiming
    from unified_planning.model.fluent import get_all_fluent_exp
    from unified_planning.plans import ActionInstance

    compiled = problem.clone()
    em = compiled.environment.expression_manager

    def bounds(fluent_exp) -> List:
        kind = fluent_exp.fluent().type
        if not (kind.is_int_type() or kind.is_real_type()):
            return []
        found = []
        if kind.lower_bound is not None:
            found.append(em.LE(kind.lower_bound, fluent_exp))
        if kind.upper_bound is not None:
            found.append(em.LE(fluent_exp, kind.upper_bound))
        return found

    everywhere = [c for fluent in compiled.fluents for exp in get_all_fluent_exp(compiled, fluent) for c in bounds(exp)]
    if everywhere:
        compiled.add_state_invariant(em.And(everywhere))
    for action in compiled.actions:
        if isinstance(action, DurativeAction):
            during = [c for effects in action.continuous_effects.values() for e in effects for c in bounds(e.fluent)]
            for condition in during:
                action.add_condition(ClosedTimeInterval(StartTiming(), EndTiming()), condition)

    def map_back(instance):
        return ActionInstance(problem.action(instance.action.name), instance.actual_parameters)

    return compiled, map_back


class _Run:
    """One tplan process: its stdout lines as they come, its stderr, the
    caller's timeout enforced with SIGTERM (then SIGKILL)."""

    def __init__(self, cmd: List[str], timeout: Optional[float]) -> None:
        self.reader = _BlockReader()
        self.started = time.monotonic()
        self.proc = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            bufsize=1,
        )
        self._stderr: List[str] = []
        self._err_thread = threading.Thread(target=self._drain_stderr, daemon=True)
        self._err_thread.start()
        self.stopped_by_us = False
        self.eof = False
        self.elapsed = 0.0
        self.returncode: Optional[int] = None
        self._timer: Optional[threading.Timer] = None
        if timeout is not None:
            self._timer = threading.Timer(float(timeout) + TERM_GRACE, self._terminate)
            self._timer.daemon = True
            self._timer.start()

    def _drain_stderr(self) -> None:
        assert self.proc.stderr is not None
        for line in self.proc.stderr:
            self._stderr.append(line)

    def _terminate(self) -> None:
        if self.proc.poll() is None:
            self.stopped_by_us = True
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(KILL_GRACE)
            except subprocess.TimeoutExpired:
                self.proc.kill()

    def lines(self) -> Iterator[str]:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            yield line
        self.eof = True

    def stop(self) -> None:
        """Ends the run: waits for tplan if it finished its output, stops it
        (SIGTERM) if the caller stopped reading early."""
        if not self.eof and self.proc.poll() is None:
            # The caller left before the end (a closed generator): stop tplan.
            self._terminate()
        self.returncode = self.proc.wait()
        if self._timer is not None:
            self._timer.cancel()
        self._err_thread.join(timeout=KILL_GRACE)
        self.elapsed = time.monotonic() - self.started
        for stream in (self.proc.stdout, self.proc.stderr):
            if stream is not None:
                stream.close()

    @property
    def stderr(self) -> str:
        return "".join(self._stderr)
