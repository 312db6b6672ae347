# %% [markdown]
# # Planning a UAV search mission from Python with up-tplan
#
# A notebook in the percent format (open it in Jupyter with jupytext, or in
# VS Code / PyCharm as cells; `python plan_mission.py` runs it top to bottom).
#
# 1. `tplan gen` writes a search-and-tracking mission: a UAV must fly search
#    patterns over a road map, each inside its time window, collecting a
#    reward that changes over time (timed initial fluents).
# 2. Unified Planning reads it, and the `tplan` engine plans it as an anytime
#    planner: every strictly better plan is printed as tplan finds it.
# 3. UP's validator checks the best plan, and we draw it: a Gantt chart
#    (matplotlib, `pip install up-tplan[examples]`) and the route on the map
#    (drawn by `tplan gen --plan`).
#
# Needs: `pip install up-tplan` (the wheel carries the `tplan` binary).

# %%
import re
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import up_tplan  # registers the engine "tplan" with UP's factory
from unified_planning.engines import PlanGenerationResultStatus
from unified_planning.engines.plan_validator import TimeTriggeredPlanValidator
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.shortcuts import AnytimePlanner, get_environment

get_environment().credits_stream = None
warnings.simplefilter("ignore", UserWarning)
TPLAN = up_tplan.tplan_binary()
OUT = Path(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="mission-"))

# %% [markdown]
# ## 1. Generate a mission
# The built-in Scotland map, seed 1: a Monte Carlo simulation of the lost
# target gives the candidate search patterns, their windows and rewards.

# %%
subprocess.run([TPLAN, "gen", "uav", "--seed", "1", "--out", str(OUT)], check=True, capture_output=True)
domain_text = (OUT / "domain.pddl").read_text()
problem_text = (OUT / "problem.pddl").read_text()
print(problem_text[:600], "...")

# %% [markdown]
# ## 2. Read it with Unified Planning
# UP 1.3's reader takes timed initial fluents only in its own dialect
# `(at t (assign (f) v))` (tplan reads both), so rewrite the standard
# `(at t (= (f) v))` first.

# %%
up_text = re.sub(r"\(at ([0-9.]+) \(= ", r"(at \1 (assign ", problem_text)
problem = PDDLReader().parse_problem_string(domain_text, up_text)
print(problem.kind.features)
assert up_tplan.TPlanEngine.supports(problem.kind)

# %% [markdown]
# ## 3. Plan, anytime
# Ten seconds, as OPTIC has in the paper; each strictly better plan arrives
# as tplan prints it.

# %%
best = None
with AnytimePlanner(name="tplan") as planner:
    for result in planner.get_solutions(problem, timeout=10):
        if result.status == PlanGenerationResultStatus.INTERMEDIATE:
            print(f"plan {result.metrics['plan_number']} at {result.metrics['time']} s: reward {result.metrics['metric']}")
        else:
            best = result
print(best.status)
plan = best.plan
print(plan)

# %% [markdown]
# ## 4. Validate with UP, and with tplan
# The mission leaves some numeric fluents undefined until a timed fluent sets
# them, which UP's own validator does not handle; tplan's validator (the
# VAL-style one, through the engine) does.

# %%
up_validator = TimeTriggeredPlanValidator()
if up_validator.supports(problem.kind):
    print("UP:", up_validator.validate(problem, plan).status)
with up_tplan.TPlanEngine() as validator:
    print("tplan:", validator.validate(problem, plan).status)

# %% [markdown]
# ## 5. Draw the plan
# A Gantt chart of the steps (flights and search patterns), then the route
# on the map: `tplan gen` with the same seed writes the same mission and
# draws the plan's route into `map.png`.

# %%
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 0.4 * len(plan.timed_actions) + 1))
    for row, (start, action, duration) in enumerate(plan.timed_actions):
        width = float(duration or 0)
        color = "tab:blue" if action.action.name == "fly" else "tab:orange"
        ax.barh(row, width, left=float(start), color=color)
        ax.text(float(start) + width + 20, row, str(action), va="center", fontsize=7)
    ax.invert_yaxis()
    ax.set_yticks([])
    ax.set_xlabel("time (s)")
    ax.set_title(f"UAV mission, reward {best.metrics.get('metric')}")
    fig.tight_layout()
    fig.savefig(OUT / "gantt.png", dpi=120)
    print("wrote", OUT / "gantt.png")
except ImportError:
    print("matplotlib is not installed: no Gantt chart (pip install up-tplan[examples])")

writer = PDDLWriter(problem)
writer.get_domain()
writer.get_problem()
(OUT / "best.plan").write_text(writer.get_plan(plan))
subprocess.run(
    [TPLAN, "gen", "uav", "--seed", "1", "--out", str(OUT), "--plan", str(OUT / "best.plan")],
    check=True,
    capture_output=True,
)
print("wrote", OUT / "map.png", "with the route flown")
