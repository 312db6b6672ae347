"""tplan as a Unified Planning engine.

``import up_tplan`` registers the engine ``"tplan"`` with the factory of
UP's global environment; :func:`register` does it for another environment.
One class, :class:`TPlanEngine`, is a one-shot planner, an anytime planner
(every strictly better plan, streamed as tplan prints it) and a plan
validator (``tplan validate``).
"""

from up_tplan.engine import (
    TPlanEngine,
    planner_supports,
    planning_refusal,
    supported_kind,
    tplan_binary,
    validation_kind,
)

__all__ = [
    "TPlanEngine",
    "planner_supports",
    "planning_refusal",
    "register",
    "supported_kind",
    "tplan_binary",
    "validation_kind",
]

ENGINE_NAME = "tplan"


def register(environment=None) -> None:
    """Adds the engine ``"tplan"`` to ``environment``'s factory (UP's global
    environment by default); a second call does nothing."""
    from unified_planning.environment import get_environment

    env = environment or get_environment()
    if ENGINE_NAME not in env.factory.engines:
        env.factory.add_engine(ENGINE_NAME, "up_tplan.engine", "TPlanEngine")


register()
