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
limited to ``timeout`` seconds a task and :data:`PYPERPLAN_MEMORY` bytes
(status ``TIMEOUT`` or ``MEMORY`` when it exceeds them); the child is
kept for the next tasks (up to :data:`PYPERPLAN_TASKS`) and replaced
when it is stopped.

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
import threading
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
    problem = _reader(PDDLReader).parse_problem_string(task.domain, task.problem)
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
            result = _engine(PLANNERS[planner]).solve(solve_problem, timeout=timeout)
        except Exception as exc:  # the engines raise many kinds
            raise PlannerError(f"{planner} failed: {exc}") from exc
        status = result.status.name
        if (
            result.status not in (Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY)
            or result.plan is None
        ):
            return None, status
        found = result.plan
    check = _engine("sequential_plan_validator").validate(problem, found)
    if check.status != ValidationResultStatus.VALID:
        raise PlannerError(f"the plan of {planner} is not valid: {check.reason or check.status}")
    units = []
    for ai in found.actions:
        unit = task.unit_of(ai.action.name)
        if unit is not None:
            units.append(unit)
    return units, status


_ENGINES: dict[str, Any] = {}
_READERS: list = []


def _reader(make):
    """unified-planning's PDDL reader, made once per process (making one builds its whole
    grammar, most of a small task's parsing time)."""
    if not _READERS:
        _READERS.append(make())
    return _READERS[0]


def _engine(name: str):
    """The unified-planning engine ``name``, made once per process (making one costs a
    factory look-up and, for Fast Downward, locating its files; solving reuses it)."""
    engine = _ENGINES.get(name)
    if engine is None:
        import unified_planning.shortcuts as up

        engine = (
            up.PlanValidator(name=name)
            if name == "sequential_plan_validator"
            else up.OneshotPlanner(name=name)
        )
        _ENGINES[name] = engine
    return engine


PYPERPLAN_MEMORY = 2 * 1024**3
"""The address space pyperplan's child process may use (bytes)."""


PYPERPLAN_TASKS = 100
"""The tasks one pyperplan child process solves before a new one takes over (its memory
is bounded by :data:`PYPERPLAN_MEMORY`; a fresh process also frees what pyperplan kept)."""


def _pyperplan_serve(memory: int, conn, max_tasks: int) -> None:
    """The pyperplan child: solve up to ``max_tasks`` (domain, problem) texts read from
    ``conn``, answering each with (status, steps); stop when the parent closes the pipe.

    Importing unified-planning and making its PDDL reader costs about a second, most of
    a small task's time: one child serves many tasks instead of one process per task.
    """
    import resource
    import warnings

    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    try:
        import unified_planning.shortcuts as up
        from unified_planning.io import PDDLReader

        up.get_environment().credits_stream = None
        reader = PDDLReader()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            engine = up.OneshotPlanner(name="pyperplan")  # made once, as _engine() does
    except Exception as exc:  # noqa: BLE001 - MemoryError too: told to the parent
        setup_error: str | None = f"{type(exc).__name__}: {exc}"
    else:
        setup_error = None
    for _ in range(max_tasks):
        try:
            domain, problem_text = conn.recv()
        except EOFError:
            return
        if setup_error is not None:
            conn.send(("ERROR: " + setup_error, None))
            continue
        try:
            problem = reader.parse_problem_string(domain, problem_text)
            problem.clear_quality_metrics()  # pyperplan supports no action costs
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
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
            return  # its state is not to be trusted after that
        except Exception as exc:  # noqa: BLE001 - reported to the parent
            conn.send(("ERROR: " + str(exc), None))


class _PyperplanWorker:
    """A pyperplan child process and the parent's end of its pipe."""

    def __init__(self) -> None:
        import multiprocessing as mp

        # spawned, not forked: the parent runs SWI-Prolog's threads
        ctx = mp.get_context("spawn")
        self.conn, theirs = ctx.Pipe(duplex=True)
        self.process = ctx.Process(
            target=_pyperplan_serve,
            args=(PYPERPLAN_MEMORY, theirs, PYPERPLAN_TASKS),
            daemon=True,
        )
        self.process.start()
        theirs.close()
        self.tasks = 0

    def stop(self) -> None:
        self.conn.close()
        if self.process.is_alive():
            self.process.kill()
        self.process.join(5)


_PYPERPLAN: list[_PyperplanWorker] = []
_PYPERPLAN_LOCK = threading.Lock()


def _bounded_pyperplan(task: PddlTask, timeout: float | None):
    """Run pyperplan in its child process, bounded in time and memory: (status, steps).

    The child is started on first use and kept for the next tasks; one that runs out of
    time or memory is stopped, and the next task starts another.
    """
    with _PYPERPLAN_LOCK:
        if _PYPERPLAN and _PYPERPLAN[0].tasks >= PYPERPLAN_TASKS:
            _PYPERPLAN.pop().stop()
        if not _PYPERPLAN:
            _PYPERPLAN.append(_PyperplanWorker())
        worker = _PYPERPLAN[0]
        worker.tasks += 1
        try:
            worker.conn.send((task.domain, task.problem))
            if not worker.conn.poll(timeout):  # None: wait for the answer
                _PYPERPLAN.pop().stop()
                return "TIMEOUT", None
            status, steps = worker.conn.recv()
        except (EOFError, OSError):
            _PYPERPLAN.pop().stop()
            return "MEMORY", None  # killed before it could answer
        if status == "MEMORY":
            _PYPERPLAN.pop().stop()
    if status.startswith("ERROR: "):
        raise PlannerError(f"pyperplan failed: {status[7:]}")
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
