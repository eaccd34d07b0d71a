"""Executing task trees with a robot and a human, every run optionally recorded.

:func:`execute` runs a :class:`~foonlogic.model.TaskTree` step by step
(:mod:`.runner`); :mod:`.executors` holds who performs a step,
:mod:`.policy` what happens when one fails, :mod:`.kitchen` the objects
present while the plan runs.  :func:`execute_parallel` (:mod:`.concurrent`)
runs the plan's schedule instead, steps at the same time on a simulated
clock, one lane per performer (:mod:`.timing`).  Recordings are written by
:mod:`foonlogic.viz.rerun` and read back by :mod:`foonlogic.recordings`.
"""

from .concurrent import execute_parallel
from .executors import (
    OUTCOMES,
    Executor,
    Instruction,
    InteractionClosed,
    InteractiveHuman,
    ScriptedHuman,
    SimulatedRobot,
    human_rate,
    robot_rate,
)
from .kitchen import Kitchen, as_node, leaf_inputs, plan_kitchen
from .policy import (
    POLICIES,
    AbortPolicy,
    Decision,
    FailurePolicy,
    HandOverPolicy,
    RetryPolicy,
    make_policy,
)
from .runner import (
    STATUSES,
    AttemptRecord,
    ExecutionError,
    ExecutionReport,
    LeftStep,
    StepRecord,
    execute,
    made_by,
)
from .timing import Replan, Timing

__all__ = [
    "OUTCOMES",
    "Executor",
    "Instruction",
    "SimulatedRobot",
    "ScriptedHuman",
    "InteractiveHuman",
    "InteractionClosed",
    "robot_rate",
    "human_rate",
    "Kitchen",
    "plan_kitchen",
    "leaf_inputs",
    "as_node",
    "POLICIES",
    "Decision",
    "FailurePolicy",
    "RetryPolicy",
    "HandOverPolicy",
    "AbortPolicy",
    "make_policy",
    "STATUSES",
    "AttemptRecord",
    "StepRecord",
    "LeftStep",
    "ExecutionReport",
    "ExecutionError",
    "execute",
    "made_by",
    "execute_parallel",
    "Replan",
    "Timing",
]
