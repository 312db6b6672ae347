"""The up-tplan engine against Unified Planning's own examples and validator.

Run against the installed wheel (``scripts/python-tests.sh``); ``$TPLAN``
points the engine at another binary.
"""

from __future__ import annotations

import os
import stat
import sys
import time
import warnings
from fractions import Fraction

import pytest

import up_tplan
import up_tplan.engine as engine_module
import unified_planning.test.examples as examples
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.engines import ValidationResultStatus
from unified_planning.engines.plan_validator import (
    SequentialPlanValidator,
    TimeTriggeredPlanValidator,
)
from unified_planning.exceptions import UPNoSuitableEngineAvailableException, UPUsageError
from unified_planning.plans import SequentialPlan
from unified_planning.shortcuts import (
    AnytimePlanner,
    BoolType,
    DurativeAction,
    Fluent,
    GE,
    InstantaneousAction,
    IntType,
    MinimizeMakespan,
    MinimizeSequentialPlanLength,
    Not,
    OneshotPlanner,
    PlanValidator,
    Problem,
    RealType,
    StartTiming,
    EndTiming,
    Times,
    get_environment,
)

warnings.simplefilter("ignore")
get_environment().credits_stream = None

EXAMPLES = examples.get_example_problems()
CLAIMED = sorted(
    n
    for n, c in EXAMPLES.items()
    if up_tplan.TPlanEngine.supports(c.problem.kind) and up_tplan.planning_refusal(c.problem) is None
)
REFUSED = sorted(n for n, c in EXAMPLES.items() if n not in CLAIMED)


def up_validator(problem, plan):
    env = problem.environment
    return (
        SequentialPlanValidator(environment=env)
        if isinstance(plan, SequentialPlan)
        else TimeTriggeredPlanValidator(environment=env)
    )


def up_validate(problem, plan):
    """UP's own validator (sequential or time-triggered)."""
    return up_validator(problem, plan).validate(problem, plan)


#: Claimed examples UP's validator cannot check (undefined initial numeric
#: fluents, continuous effects); their plans are checked by tplan's own
#: validator instead.
NOT_UP_VALIDATABLE = []


def has_continuous_effects(kind):
    return kind.has_increase_continuous_effects() or kind.has_decrease_continuous_effects()


def test_the_engine_is_registered_with_the_factory():
    assert "tplan" in get_environment().factory.engines
    with OneshotPlanner(name="tplan") as planner:
        assert planner.name == "tplan"


def test_claimed_examples_cover_uses_of_every_claimed_family():
    # The claim is exercised: dozens of UP examples fall inside it, temporal
    # and classical, with and without metrics (38 of UP 1.3's 66: not
    # GENERAL_NUMERIC_PLANNING, except with linear continuous effects).
    assert len(CLAIMED) >= 30, CLAIMED
    kinds = [EXAMPLES[n].problem.kind for n in CLAIMED]
    assert any(k.has_continuous_time() for k in kinds)
    assert any(k.has_timed_effects() for k in kinds)
    assert any(k.has_state_invariants() for k in kinds)
    assert any(k.has_bounded_types() for k in kinds)
    assert any(has_continuous_effects(k) and k.has_bounded_types() for k in kinds)
    assert not any(k.has_non_linear_continuous_effects() or k.has_processes() for k in kinds)


@pytest.mark.parametrize("name", CLAIMED)
def test_claimed_example_is_solved_and_up_validates_the_plan(name):
    case = EXAMPLES[name]
    with OneshotPlanner(name="tplan") as planner:
        result = planner.solve(case.problem, timeout=30)
    if not case.solvable:
        assert result.status in (Status.UNSOLVABLE_PROVEN, Status.UNSOLVABLE_INCOMPLETELY)
        return
    assert result.status == Status.SOLVED_SATISFICING, result
    if not up_validator(case.problem, result.plan).supports(case.problem.kind):
        NOT_UP_VALIDATABLE.append(name)
        kind = case.problem.kind
        assert kind.has_undefined_initial_numeric() or has_continuous_effects(kind), name
        with PlanValidator(name="tplan") as validator:
            check = validator.validate(case.problem, result.plan)
        assert check.status == ValidationResultStatus.VALID, check.log_messages
        return
    check = up_validate(case.problem, result.plan)
    assert check.status == ValidationResultStatus.VALID, (check.reason, result.plan)


@pytest.mark.parametrize("name", REFUSED)
def test_problem_outside_the_kind_is_refused_before_tplan_runs(name, tmp_path, monkeypatch):
    marker = tmp_path / "ran"
    fake = tmp_path / "tplan"
    fake.write_text(f"#!/bin/sh\ntouch {marker}\nexit 70\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("TPLAN", str(fake))
    problem = EXAMPLES[name].problem
    assert up_tplan.planning_refusal(problem) is not None
    if not up_tplan.TPlanEngine.supports(problem.kind):
        # Chosen by kind, UP finds no engine (tplan does not claim the kind) ...
        get_environment().factory.preference_list = ["tplan"]
        try:
            with pytest.raises(UPNoSuitableEngineAvailableException):
                OneshotPlanner(problem_kind=problem.kind)
        finally:
            get_environment().factory.preference_list = list(get_environment().factory.engines)
    # ... and chosen by name, UP's kind check or the engine's check of the
    # problem (general numeric: linear?) stops the call.
    with OneshotPlanner(name="tplan") as planner:
        planner.error_on_failed_checks = True
        with pytest.raises(UPUsageError):
            planner.solve(problem)
    assert not marker.exists()


def _battery_problem(initial: float, with_charger: bool):
    """A robot whose move drains a bounded battery (0..100) at 1 per second
    for 10 s; optionally a charger (any duration from 1 to 20 s, +2 per
    second, a static fluent). Linear continuous change: UP calls it general
    numeric."""
    from unified_planning.shortcuts import ClosedTimeInterval

    problem = Problem("battery")
    battery = Fluent("battery", RealType(0, 100))
    there, charged = Fluent("there", BoolType()), Fluent("charged", BoolType())
    problem.add_fluent(battery, default_initial_value=initial)
    problem.add_fluent(there, default_initial_value=False)
    problem.add_fluent(charged, default_initial_value=False)
    move = DurativeAction("move")
    move.set_fixed_duration(10)
    move.add_condition(StartTiming(), Not(there))
    move.add_effect(EndTiming(), there, True)
    move.add_decrease_continuous_effect(ClosedTimeInterval(StartTiming(), EndTiming()), battery, 1)
    problem.add_action(move)
    if with_charger:
        charge = DurativeAction("charge")
        charge.set_closed_duration_interval(1, 20)
        charge.add_condition(StartTiming(), Not(charged))
        charge.add_effect(StartTiming(), charged, True)
        rate = Fluent("charge_rate", RealType())
        problem.add_fluent(rate, default_initial_value=2)
        charge.add_increase_continuous_effect(ClosedTimeInterval(StartTiming(), EndTiming()), battery, rate)
        problem.add_action(charge)
    problem.add_goal(there)
    return problem, move


def test_linear_continuous_change_is_planned_within_the_bounds():
    # The move alone would take the battery from 3 to -7: the planner must
    # charge first (or alongside); UP's validator has no continuous
    # effects, so tplan's validator judges the plan (bounds included).
    problem, _ = _battery_problem(3, with_charger=True)
    kind = problem.kind
    assert kind.has_general_numeric_planning() and kind.has_decrease_continuous_effects()
    assert up_tplan.TPlanEngine.supports(kind) and up_tplan.planning_refusal(problem) is None
    with OneshotPlanner(name="tplan") as planner:
        result = planner.solve(problem, timeout=20)
    assert result.status == Status.SOLVED_SATISFICING, result
    names = [ai.action.name for _, ai, _ in result.plan.timed_actions]
    assert sorted(names) == ["charge", "move"], result.plan
    with PlanValidator(name="tplan") as validator:
        check = validator.validate(problem, result.plan)
    assert check.status == ValidationResultStatus.VALID, check.log_messages


def test_bounds_hold_during_continuous_change():
    # Without a charger the battery (3) cannot last the move: no plan, and
    # the validator finds the bound broken during the move.
    from unified_planning.plans import TimeTriggeredPlan

    problem, move = _battery_problem(3, with_charger=False)
    with OneshotPlanner(name="tplan") as planner:
        result = planner.solve(problem, timeout=10)
    assert result.status in (Status.UNSOLVABLE_PROVEN, Status.UNSOLVABLE_INCOMPLETELY), result
    plan = TimeTriggeredPlan([(Fraction(0), move(), Fraction(10))])
    with PlanValidator(name="tplan") as validator:
        assert validator.validate(problem, plan).status == ValidationResultStatus.INVALID
    problem, move = _battery_problem(30, with_charger=False)
    with PlanValidator(name="tplan") as validator:
        assert validator.validate(problem, plan).status == ValidationResultStatus.VALID


def test_continuous_change_with_general_numeric_conditions_is_refused_before_tplan_runs(tmp_path, monkeypatch):
    # The kind (continuous effects, so GENERAL_NUMERIC_PLANNING in UP) is
    # claimed, the problem is not: a square in a condition.
    marker = tmp_path / "ran"
    fake = tmp_path / "tplan"
    fake.write_text(f"#!/bin/sh\ntouch {marker}\nexit 70\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("TPLAN", str(fake))
    problem, move = _battery_problem(50, with_charger=False)
    battery = problem.fluent("battery")
    move.add_condition(StartTiming(), GE(Times(battery, battery), 10))
    assert up_tplan.TPlanEngine.supports(problem.kind)
    assert "non-linear expression" in up_tplan.planning_refusal(problem)
    with OneshotPlanner(name="tplan") as planner:
        planner.error_on_failed_checks = True
        with pytest.raises(UPUsageError, match="non-linear expression"):
            planner.solve(problem)
    assert not marker.exists()


def test_a_rate_that_reads_a_changing_fluent_is_refused():
    # A rate from a static fluent is a constant once grounded (the charger
    # above); a rate from a fluent an action changes is not planned.
    problem, _ = _battery_problem(50, with_charger=True)
    boost = InstantaneousAction("boost")
    boost.add_increase_effect(problem.fluent("charge_rate"), 1)
    problem.add_action(boost)
    assert up_tplan.TPlanEngine.supports(problem.kind)
    assert "the rate `charge_rate` of `charge` reads a changing fluent" in up_tplan.planning_refusal(problem)


def _metric_value(problem, plan):
    evaluation = up_validate(problem, plan)
    assert evaluation.status == ValidationResultStatus.VALID
    ((_, value),) = evaluation.metric_evaluations.items()
    return value


@pytest.mark.parametrize("name", ["travel_with_consumptions", "locations_connected_cost_minimize"])
def test_anytime_plans_strictly_improve(name):
    problem = EXAMPLES[name].problem
    with AnytimePlanner(name="tplan") as planner:
        results = list(planner.get_solutions(problem, timeout=20))
    intermediate = [r for r in results if r.status == Status.INTERMEDIATE]
    assert len(intermediate) >= 2, results
    assert results[-1].status == Status.SOLVED_SATISFICING
    values = [_metric_value(problem, r.plan) for r in intermediate]
    # Every plan UP evaluates is strictly better than the one before (a cost: smaller).
    assert all(b < a for a, b in zip(values, values[1:])), values
    assert results[-1].plan == intermediate[-1].plan


def _long_problem(n: int = 9):
    """A makespan problem tplan keeps improving until its time limit."""
    problem = Problem("chain")
    done = [Fluent(f"done{i}", BoolType()) for i in range(n)]
    for f in done:
        problem.add_fluent(f, default_initial_value=False)
    for i, f in enumerate(done):
        for d in (1, 3):
            a = DurativeAction(f"work{i}_{d}")
            a.set_fixed_duration(d * (i + 1))
            a.add_condition(StartTiming(), Not(f))
            a.add_effect(EndTiming(), f, True)
            problem.add_action(a)
        problem.add_goal(f)
    problem.add_quality_metric(MinimizeMakespan())
    return problem


def test_anytime_stops_on_the_callers_timeout_with_its_best_plan():
    problem = _long_problem()
    start = time.monotonic()
    with AnytimePlanner(name="tplan") as planner:
        results = list(planner.get_solutions(problem, timeout=2))
    elapsed = time.monotonic() - start
    assert results[-1].status == Status.SOLVED_SATISFICING
    assert up_validate(problem, results[-1].plan).status == ValidationResultStatus.VALID
    # tplan's --time-limit is the timeout; SIGTERM follows 1 s later, SIGKILL 2 s after.
    assert elapsed < 2 + 1 + 2 + 5, elapsed


def test_leaving_the_anytime_loop_early_stops_tplan():
    problem = EXAMPLES["travel_with_consumptions"].problem
    with AnytimePlanner(name="tplan") as planner:
        solutions = planner.get_solutions(problem, timeout=60)
        first = next(solutions)
        solutions.close()
    assert first.status == Status.INTERMEDIATE
    assert up_validate(problem, first.plan).status == ValidationResultStatus.VALID


def test_oneshot_best_plan_within_the_time_limit_option():
    problem = EXAMPLES["travel_with_consumptions"].problem
    with OneshotPlanner(name="tplan", params={"first": False, "time_limit": 20}) as planner:
        best = planner.solve(problem)
    with OneshotPlanner(name="tplan") as planner:
        first = planner.solve(problem)
    assert _metric_value(problem, best.plan) < _metric_value(problem, first.plan)


def test_plan_length_metric_is_planned():
    problem = EXAMPLES["robot"].problem.clone()
    problem.clear_quality_metrics()
    problem.add_quality_metric(MinimizeSequentialPlanLength())
    with OneshotPlanner(name="tplan") as planner:
        result = planner.solve(problem, timeout=20)
    assert result.status == Status.SOLVED_SATISFICING
    assert up_validate(problem, result.plan).status == ValidationResultStatus.VALID


def test_exit_codes_map_to_statuses():
    # Unsolvable (exit 10): the goal needs a fact no action adds.
    problem = Problem("unsolvable")
    p, q = Fluent("p", BoolType()), Fluent("q", BoolType())
    problem.add_fluent(p, default_initial_value=False)
    problem.add_fluent(q, default_initial_value=False)
    a = InstantaneousAction("a")
    a.add_effect(p, True)
    problem.add_action(a)
    problem.add_goal(q)
    with OneshotPlanner(name="tplan") as planner:
        assert planner.solve(problem, timeout=10).status == Status.UNSOLVABLE_PROVEN
    # A non-linear condition makes the problem GENERAL_NUMERIC_PLANNING; the
    # engine finds it not linear and refuses it before tplan runs. The
    # validator's wider kind covers it.
    problem = Problem("nonlinear")
    x, y = Fluent("x", RealType()), Fluent("y", RealType())
    problem.add_fluent(x, default_initial_value=2)
    problem.add_fluent(y, default_initial_value=3)
    done = Fluent("done", BoolType())
    problem.add_fluent(done, default_initial_value=False)
    b = InstantaneousAction("b")
    b.add_precondition(GE(Times(x, y), 5))
    b.add_effect(done, True)
    b.add_increase_effect(x, 1)
    b.add_decrease_effect(y, 1)
    problem.add_action(b)
    problem.add_goal(done)
    assert "non-linear expression `(5 <= (x * y))`" in up_tplan.planning_refusal(problem)
    with OneshotPlanner(name="tplan") as planner:
        planner.error_on_failed_checks = True
        with pytest.raises(UPUsageError, match="non-linear"):
            planner.solve(problem)
    assert up_tplan.TPlanEngine.supports_validation(problem.kind)
    # Unsupported (exit 4) maps to UNSUPPORTED_PROBLEM.
    assert engine_module._status(4, "", False, False) == Status.UNSUPPORTED_PROBLEM


def up_validates(kind):
    return TimeTriggeredPlanValidator.supports(kind) or SequentialPlanValidator.supports(kind)


#: UP examples whose plans only tplan's validator judges: those it validates
#: but does not plan (non-linear change, PDDL+ processes and events,
#: conditional effects on continuously changing variables) and claimed ones
#: UP's validator cannot check (continuous change). Not `basic_undef_numeric`,
#: whose labels UP never checks and PDDL contradicts: its "valid" plan
#: `increase_one(o1)` leaves `value(o1)` at 2 under the goal `value(o1) == 1`,
#: and its "invalid" `increase_one(o2)` increases an undefined value, which
#: starts from 0 in PDDL 2.1 and VAL (docs/semantics.md).
VALIDATION_ONLY = sorted(
    n
    for n, c in EXAMPLES.items()
    if up_tplan.TPlanEngine.supports_validation(c.problem.kind)
    and (n not in CLAIMED or not up_validates(c.problem.kind))
    and n != "basic_undef_numeric"
)


def test_the_validator_claims_continuous_change_and_pddl_plus():
    kinds = [EXAMPLES[n].problem.kind for n in VALIDATION_ONLY]
    assert any(has_continuous_effects(k) and k.has_bounded_types() for k in kinds), VALIDATION_ONLY
    assert any(k.has_processes() for k in kinds), VALIDATION_ONLY
    assert any(k.has_non_linear_continuous_effects() for k in kinds), VALIDATION_ONLY


@pytest.mark.parametrize(
    "name,which,index",
    [
        (name, kind, i)
        for name in VALIDATION_ONLY
        for kind, plans in (("valid", EXAMPLES[name].valid_plans), ("invalid", EXAMPLES[name].invalid_plans))
        for i in range(len(plans))
    ],
)
def test_validator_judges_examples_up_cannot_validate_or_tplan_does_not_plan(name, which, index):
    case = EXAMPLES[name]
    plan = (case.valid_plans if which == "valid" else case.invalid_plans)[index]
    with PlanValidator(name="tplan") as validator:
        got = validator.validate(case.problem, plan)
    if got.status == ValidationResultStatus.UNKNOWN:
        # Refused by name (e.g. exponential change): say which feature.
        assert any("exponential" in m.message or "unsupported" in m.message.lower() for m in got.log_messages), got
        return
    want = ValidationResultStatus.VALID if which == "valid" else ValidationResultStatus.INVALID
    assert got.status == want, got.log_messages


VALIDATION_CASES = [
    (name, kind, i)
    for name in CLAIMED
    if up_validates(EXAMPLES[name].problem.kind)
    for kind, plans in (("valid", EXAMPLES[name].valid_plans), ("invalid", EXAMPLES[name].invalid_plans))
    for i in range(len(plans))
]


@pytest.mark.parametrize("name,which,index", VALIDATION_CASES)
def test_validator_agrees_with_up(name, which, index):
    case = EXAMPLES[name]
    plan = (case.valid_plans if which == "valid" else case.invalid_plans)[index]
    expected = up_validate(case.problem, plan).status
    with PlanValidator(name="tplan") as validator:
        got = validator.validate(case.problem, plan)
    report = "\n".join(m.message for m in got.log_messages)
    if got.status != expected:
        # The one known difference of semantics: UP applies happenings at the
        # same instant one after the other, PDDL 2.1 and VAL (so tplan)
        # refuse interfering ones closer than the tolerance. tplan must then
        # say exactly that.
        assert expected == ValidationResultStatus.VALID and got.status == ValidationResultStatus.INVALID, report
        assert "mutex violation" in report, report


def test_validator_catches_a_broken_plan():
    case = EXAMPLES["matchcellar"]
    plan = case.valid_plans[0]
    # Drop the last step: the goal is no longer reached.
    broken = type(plan)(plan.timed_actions[:-1])
    assert up_validate(case.problem, broken).status == ValidationResultStatus.INVALID
    with PlanValidator(name="tplan") as validator:
        assert validator.validate(case.problem, broken).status == ValidationResultStatus.INVALID
    with PlanValidator(name="tplan") as validator:
        assert validator.validate(case.problem, plan).status == ValidationResultStatus.VALID


def test_trajectory_constraints_are_planned():
    # UP's validator has no trajectory constraints; tplan's validator and the
    # plan's order show them kept: `visit b` must come before `visit c`.
    from unified_planning.shortcuts import SometimeBefore, Sometime

    problem = Problem("tour")
    seen = {n: Fluent(f"seen_{n}", BoolType()) for n in "abc"}
    for f in seen.values():
        problem.add_fluent(f, default_initial_value=False)
    for n, f in seen.items():
        a = InstantaneousAction(f"visit_{n}")
        a.add_effect(f, True)
        problem.add_action(a)
    problem.add_goal(seen["c"])
    problem.add_trajectory_constraint(Sometime(seen["a"]))
    problem.add_trajectory_constraint(SometimeBefore(seen["c"], seen["b"]))
    assert up_tplan.TPlanEngine.supports(problem.kind)
    with OneshotPlanner(name="tplan") as planner:
        result = planner.solve(problem, timeout=10)
    assert result.status == Status.SOLVED_SATISFICING
    names = [ai.action.name for ai in result.plan.actions]
    assert "visit_a" in names and names.index("visit_b") < names.index("visit_c"), names
    with PlanValidator(name="tplan") as validator:
        assert validator.validate(problem, result.plan).status == ValidationResultStatus.VALID


def test_validator_checks_bounds_of_bounded_types():
    # A bounded integer (0..2) that a plan pushes past its bound: UP says
    # invalid, and so must tplan (bounds become conditions before writing).
    problem = Problem("bounded")
    level = Fluent("level", IntType(0, 2))
    problem.add_fluent(level, default_initial_value=0)
    up_action = InstantaneousAction("up")
    up_action.add_increase_effect(level, 1)
    problem.add_action(up_action)
    problem.add_goal(GE(level, 1))
    good = SequentialPlan([up_action()])
    bad = SequentialPlan([up_action(), up_action(), up_action()])
    for plan, expected in ((good, ValidationResultStatus.VALID), (bad, ValidationResultStatus.INVALID)):
        assert up_validate(problem, plan).status == expected
        with PlanValidator(name="tplan") as validator:
            assert validator.validate(problem, plan).status == expected


def test_a_tplan_that_overruns_the_timeout_is_stopped_with_sigterm(tmp_path, monkeypatch):
    # A stand-in for tplan that prints one plan block, then ignores its
    # --time-limit: the engine must stop it (SIGTERM one second after the
    # caller's timeout) and return the plan it printed.
    fake = tmp_path / "tplan"
    fake.write_text(
        "#!/bin/sh\n"
        "printf '; plan 1\\n; time 0.001 s\\n; metric = 1\\n; makespan = 0\\n0.000: (a)\\n\\n'\n"
        "exec sleep 60\n"
    )
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("TPLAN", str(fake))
    problem = Problem("one-step")
    p = Fluent("p", BoolType())
    problem.add_fluent(p, default_initial_value=False)
    a = InstantaneousAction("a")
    a.add_effect(p, True)
    problem.add_action(a)
    problem.add_goal(p)
    start = time.monotonic()
    with AnytimePlanner(name="tplan") as planner:
        results = list(planner.get_solutions(problem, timeout=1))
    elapsed = time.monotonic() - start
    assert [r.status for r in results] == [Status.INTERMEDIATE, Status.SOLVED_SATISFICING]
    assert [ai.action.name for ai in results[-1].plan.actions] == ["a"]
    assert elapsed < 1 + 1 + 2 + 5, elapsed
    with OneshotPlanner(name="tplan") as planner:
        assert planner.solve(problem, timeout=1).status == Status.SOLVED_SATISFICING


@pytest.mark.parametrize(
    "code,stderr,expected",
    [
        (11, "no plan within the time limit (1 s)", Status.TIMEOUT),
        (11, "no plan within the memory limit (64 MB)", Status.MEMOUT),
        (11, "no plan: the search space was exhausted, but duplicate pruning ...", Status.UNSOLVABLE_INCOMPLETELY),
        (10, "unsolvable: goal (q) is unreachable", Status.UNSOLVABLE_PROVEN),
        (4, "error: unsupported feature: PDDL+ processes (`p`)", Status.UNSUPPORTED_PROBLEM),
        (3, "error[E0103]: ...", Status.INTERNAL_ERROR),
        (70, "internal error", Status.INTERNAL_ERROR),
    ],
)
def test_every_exit_code_has_its_status(code, stderr, expected, tmp_path, monkeypatch):
    fake = tmp_path / "tplan"
    fake.write_text(f"#!/bin/sh\necho '{stderr}' >&2\nexit {code}\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("TPLAN", str(fake))
    problem = Problem("one-step")
    p = Fluent("p", BoolType())
    problem.add_fluent(p, default_initial_value=False)
    a = InstantaneousAction("a")
    a.add_effect(p, True)
    problem.add_action(a)
    problem.add_goal(p)
    with OneshotPlanner(name="tplan") as planner:
        result = planner.solve(problem, timeout=5)
    assert result.status == expected
    assert result.plan is None


def test_a_tplan_gen_mission_is_claimed_planned_and_validated(tmp_path):
    # What python/examples/plan_mission.py does, shortened: `tplan gen`
    # writes a mission (4 candidate patterns: UP's PDDL reader needs 13 s
    # for the default 20), UP reads it (its reader takes timed fluents only as
    # `(at t (assign ...))`), and the engine claims it although UP calls it
    # general numeric (a changing fluent on the right of an increase).
    import re
    import subprocess

    from unified_planning.io import PDDLReader

    gen = [up_tplan.tplan_binary(), "gen", "uav", "--seed", "1", "--max-patterns", "4", "--out", str(tmp_path)]
    subprocess.run(gen, check=True, capture_output=True)
    problem_text = re.sub(r"\(at ([0-9.]+) \(= ", r"(at \1 (assign ", (tmp_path / "problem.pddl").read_text())
    problem = PDDLReader().parse_problem_string((tmp_path / "domain.pddl").read_text(), problem_text)
    assert problem.kind.has_general_numeric_planning()
    assert up_tplan.TPlanEngine.supports(problem.kind) and up_tplan.planning_refusal(problem) is None
    with OneshotPlanner(name="tplan") as planner:
        result = planner.solve(problem, timeout=20)
    assert result.status == Status.SOLVED_SATISFICING, result
    with PlanValidator(name="tplan") as validator:
        check = validator.validate(problem, result.plan)
    assert check.status == ValidationResultStatus.VALID, check.log_messages
