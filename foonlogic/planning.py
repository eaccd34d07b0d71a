"""PDDL planners as a retrieval method: Fast Downward and pyperplan.

:func:`plan` writes the FOON's PDDL form for a goal and a kitchen
(:func:`foonlogic.pddl.pddl_task`), reads it with unified-planning's
PDDL reader, solves it with one of its engines (``up-fast-downward``,
``up-pyperplan``; both run offline, in this process or as a bundled
binary), checks the plan with unified-planning's sequential plan
validator and returns it as a :class:`~foonlogic.model.TaskTree` like
every retrieval method, with ``method == "planner"`` and ``planner``
naming the engine.  The M-human-steps rule applies as for any tree.

``"fast-downward"`` runs Fast Downward's optimal configuration on the
action costs (``-ln`` of the success rates): its plan is the most
probable one under the execution semantics.  ``"pyperplan"`` supports
no action costs, so it is given the problem without them and finds a
short plan, not necessarily the most probable one; as it has no time
limit of its own and no memory bound, it runs in a child process
limited to ``timeout`` seconds and :data:`PYPERPLAN_MEMORY` bytes
(status ``TIMEOUT`` or ``MEMORY`` when it exceeds them).

Examples
--------
>>> from foonlogic.kb import EXAMPLES, KnowledgeBase
>>> from foonlogic.objects_io import read_objects
>>> from foonlogic.model import Node, State
>>> kb = KnowledgeBase([EXAMPLES / "weighted" / "mashed_potato_fig7_3.txt"])
>>> kitchen = read_objects(EXAMPLES / "weighted" / "mashed_potato_kitchen.json")
>>> tree = plan(kb, Node("potato", (State("mashed"),)), kitchen, planner="pyperplan")
>>> tree.found, tree.method, tree.planner, len(tree.steps) > 0
(True, 'planner', 'pyperplan', True)
>>> kb.close()
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

from .errors import FoonError
from .model import TaskTree
from .pddl import PddlTask, pddl_task

if TYPE_CHECKING:
    from .kb import KnowledgeBase

__all__ = ["PLANNERS", "PlannerError", "plan", "solve_task"]

log = logging.getLogger(__name__)

PLANNERS = {"fast-downward": "fast-downward-opt", "pyperplan": "pyperplan"}
"""The planners of :func:`plan` and the unified-planning engine each runs."""


class PlannerError(FoonError):
    """A planner is not installed, failed, or gave a plan the validator rejects."""


def solve_task(
    task: PddlTask, planner: str = "fast-downward", timeout: float | None = None
) -> tuple[list[int] | None, str]:
    """Solve a :class:`~foonlogic.pddl.PddlTask`; return its units in order and the status.

    The units are None when the planner found no plan (the status says
    why: ``UNSOLVABLE_PROVEN``, ``TIMEOUT``, ...).

    Raises
    ------
    PlannerError
        For an unknown or missing planner, or a plan the validator rejects.
    """
    if planner not in PLANNERS:
        raise PlannerError(f"unknown planner {planner!r}: one of {', '.join(PLANNERS)}")
    if task.problem is None:
        raise PlannerError("the PDDL task has no problem (a goal and a kitchen are needed)")
    try:
        import unified_planning.shortcuts as up
        from unified_planning.engines import PlanGenerationResultStatus as Status
        from unified_planning.engines import ValidationResultStatus
        from unified_planning.io import PDDLReader
    except ImportError as exc:  # pragma: no cover - an install problem
        raise PlannerError(f"unified-planning is not installed: {exc}") from exc
    up.get_environment().credits_stream = None
    problem = PDDLReader().parse_problem_string(task.domain, task.problem)
    solve_problem = problem
    if planner == "pyperplan":
        # pyperplan has no time limit and no memory bound (it once took 23 GB on a goal of
        # the sample corpus): it runs in a child process with both
        status, steps = _bounded_pyperplan(task, timeout)
        if steps is None:
            return None, status
        from unified_planning.plans import ActionInstance, SequentialPlan

        found = SequentialPlan(
            [
                ActionInstance(problem.action(name), [problem.object(o) for o in objs])
                for name, objs in steps
            ]
        )
    else:
        try:
            with up.OneshotPlanner(name=PLANNERS[planner]) as engine:
                result = engine.solve(solve_problem, timeout=timeout)
        except Exception as exc:  # the engines raise many kinds
            raise PlannerError(f"{planner} failed: {exc}") from exc
        status = result.status.name
        if (
            result.status not in (Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY)
            or result.plan is None
        ):
            return None, status
        found = result.plan
    with up.PlanValidator(problem_kind=problem.kind) as validator:
        check = validator.validate(problem, found)
    if check.status != ValidationResultStatus.VALID:
        raise PlannerError(f"the plan of {planner} is not valid: {check.reason or check.status}")
    units = []
    for ai in found.actions:
        unit = task.unit_of(ai.action.name)
        if unit is not None:
            units.append(unit)
    return units, status


PYPERPLAN_MEMORY = 2 * 1024**3
"""The address space pyperplan's child process may use (bytes)."""


def _pyperplan_child(domain: str, problem_text: str, memory: int, conn) -> None:
    import resource
    import warnings

    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    try:
        import unified_planning.shortcuts as up
        from unified_planning.io import PDDLReader

        up.get_environment().credits_stream = None
        problem = PDDLReader().parse_problem_string(domain, problem_text)
        problem.clear_quality_metrics()  # pyperplan supports no action costs
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            with up.OneshotPlanner(name="pyperplan") as engine:
                result = engine.solve(problem)
        steps = (
            None
            if result.plan is None
            else [
                (ai.action.name, [str(p) for p in ai.actual_parameters])
                for ai in result.plan.actions
            ]
        )
        conn.send((result.status.name, steps))
    except MemoryError:
        conn.send(("MEMORY", None))
    except Exception as exc:  # noqa: BLE001 - reported to the parent
        conn.send(("ERROR: " + str(exc), None))


def _bounded_pyperplan(task: PddlTask, timeout: float | None):
    """Run pyperplan in a child process, bounded in time and memory: (status, steps)."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    ours, theirs = ctx.Pipe(duplex=False)
    child = ctx.Process(
        target=_pyperplan_child,
        args=(task.domain, task.problem, PYPERPLAN_MEMORY, theirs),
        daemon=True,
    )
    child.start()
    try:
        if not ours.poll(timeout if timeout is not None else None):
            return "TIMEOUT", None
        status, steps = ours.recv()
    except EOFError:
        return "MEMORY", None  # killed before it could answer
    finally:
        if child.is_alive():
            child.kill()
        child.join(5)
    if status.startswith("ERROR: "):
        raise PlannerError(f"pyperplan failed: {status[7:]}")
    if steps is None:
        return status, None
    return status, steps


def plan(
    kb: KnowledgeBase,
    goal: Any,
    kitchen: Iterable[Any],
    *,
    planner: str = "fast-downward",
    level: int = 3,
    robot: str | None = None,
    human: str | None = None,
    human_steps: int = 0,
    unlimited: Iterable[str] = (),
    timeout: float | None = 10.0,
) -> TaskTree:
    """The plan of a PDDL planner for ``goal`` from ``kitchen``, as a task tree.

    Parameters are those of :func:`foonlogic.retrieval.retrieve`;
    ``planner`` is ``"fast-downward"`` (optimal, on the action costs) or
    ``"pyperplan"``.  A goal without a plan comes back with ``found``
    False and ``reason == "no_plan"``.

    Raises
    ------
    UnknownLabelError
        If no FOON object matches ``goal``.
    PlannerError
        See :func:`solve_task`.
    """
    from dataclasses import replace

    from .tree_query import query, query_args, tree_from_json

    kitchen = list(kitchen)
    task = pddl_task(kb, goal, kitchen, level=level, robot=robot, unlimited=unlimited)
    units, status = solve_task(task, planner, timeout)
    args = query_args(goal, kitchen, level, robot, human, human_steps, timeout, "planner")
    if units is None:
        base = tree_from_json(query(kb, "units_tree", {**args, "units": [], "human_steps": 0}))
        return TaskTree(
            base.goal,
            found=False,
            level=level,
            method="planner",
            reason="no_plan",
            planner=planner,
            conflict=f"{planner}: {status}",
            human_steps=human_steps,
        )
    args["units"] = units
    tree = tree_from_json(query(kb, "units_tree", args))
    return replace(tree, planner=planner, method="planner")
