"""Run a task tree's schedule concurrently on a simulated clock, one lane per performer.

:func:`execute_parallel` first schedules the plan
(:func:`foonlogic.schedule.schedule`: each step on its performer, steps
without a dependency at the same time), then runs it on a simulated
clock.  Each performer follows its lane of the schedule in order; a step
starts as soon as

- its performer is free,
- every step it depends on (:mod:`foonlogic.dependencies`: an object
  passes between them, or one changes an object the other needs) has
  ended, and
- its inputs are in the kitchen (:class:`~.kitchen.Kitchen`, the
  execution semantics of ``kb/execution/semantics.pl``: the objects it changes
  leave the kitchen when it starts, its outputs come in when it ends, a
  failed attempt gives the objects back).

An attempt lasts the step's duration for its performer; the performer's
executor is asked for the outcome when it ends.  A failed attempt goes to
the failure policy, as in :func:`~.runner.execute`: a retry by the same
performer or a hand-over to another (who then needs its own duration)
moves the step, and the rest of the schedule is planned again from the
clock's time, around the steps running then (:class:`~.timing.Replan`);
an abort starts nothing more, lets the attempts under way end (asking no
policy) and ends the run.  Steps whose inputs never come (a skipped step
made them) are reported ``blocked`` once nothing runs any more.

With no failures the run follows the schedule exactly: every step starts
and ends when planned.

Examples
--------
>>> from foonlogic.model import Node, State, Step, TaskTree
>>> from foonlogic.execution import ScriptedHuman, SimulatedRobot
>>> a, b, c, d = (Node(x, (State("s"),)) for x in "abcd")
>>> tree = TaskTree(d, (Step(1, "cut", (a,), (b,), 1.0, "robot"),
...                     Step(2, "pour", (a,), (c,), 1.0, "human"),
...                     Step(3, "mix", (b, c), (d,), 1.0, "robot")))
>>> report = execute_parallel(tree, [a], robot=SimulatedRobot(0),
...                           durations={"cut": 4, "pour": 3, "mix": 2})
>>> [(a.step, a.performer, a.start, a.end) for s in report.steps for a in s.tries]
[(1, 'robot', 0.0, 4.0), (2, 'human', 0.0, 3.0), (3, 'robot', 4.0, 6.0)]
>>> report.timing.makespan, report.timing.planned.sequential
(6.0, 9.0)
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

from ..dependencies import DependencyRule, dependencies
from ..model import Node, TaskTree
from ..schedule import EXACT_MAX, Schedule, duration_function, schedule
from .executors import OUTCOMES, Executor, Instruction
from .kitchen import Kitchen, Taken
from .policy import Decision, FailurePolicy, HandOverPolicy
from .runner import (
    AttemptRecord,
    ExecutionError,
    ExecutionReport,
    StepRecord,
    _Run,
    drive_run,
    executors_for,
    run_properties,
)
from .timing import Replan, Timing

if TYPE_CHECKING:
    import rerun as rr

__all__ = ["execute_parallel"]

log = logging.getLogger(__name__)


@dataclass
class _Attempt:
    index: int  # 0-based
    performer: str
    attempt: int
    start: float
    end: float
    taken: Taken
    planned: tuple[float, float]


class _ParallelRun(_Run):
    """The state of one concurrent execution (private to :func:`execute_parallel`)."""

    def __init__(
        self,
        tree: TaskTree,
        kitchen: Kitchen,
        executors: Mapping[str, Executor],
        policy: FailurePolicy,
        recorder,
        *,
        duration: Callable[[int, str], float],
        deps: set[tuple[int, int]],
        exact_max: int,
        lanes: Sequence[str],
    ):
        super().__init__(tree, kitchen, executors, policy, recorder)
        n = len(self.steps)
        self.duration = duration
        self.deps = deps
        self.preds: list[list[int]] = [[] for _ in range(n)]
        for i, j in deps:
            self.preds[j].append(i)
        self.exact_max = exact_max
        self.lanes = list(dict.fromkeys(lanes))
        self.now = 0.0
        self.count = [0] * n  # the current performer's attempts
        self.tries: list[list[AttemptRecord]] = [[] for _ in range(n)]
        self.running: dict[int, _Attempt] = {}
        self.ended: set[int] = set()
        self.replans: list[Replan] = []
        self.aborting: str | None = None
        self.queue: dict[str, list[int]] = {}
        self.slot: dict[int, tuple[float, float]] = {}
        self.first: Schedule | None = None

    # -- planning ----------------------------------------------------------------

    def plan(self) -> Schedule:
        """Schedule the steps not yet started from ``now``, the others kept as they are."""
        fixed: dict[int, tuple[str, float, float]] = {}
        for i in self.ended:
            last = self.tries[i][-1]
            fixed[i + 1] = (last.performer, float(last.start or 0.0), float(last.end or 0.0))
        for i, a in self.running.items():
            fixed[i + 1] = (a.performer, a.start, a.end)
        plan = schedule(
            self.steps,
            durations=lambda i, step, p: self.duration(i, p),
            performers={i + 1: (p,) for i, p in enumerate(self.performer)},
            deps=self.deps,
            fixed=fixed,
            now=self.now,
            exact_max=self.exact_max,
            level=self.tree.level,
        )
        queue: dict[str, list[int]] = {p: [] for p in self.lanes}
        for s in sorted(plan.slots, key=lambda s: (s.start, s.step)):
            i = s.step - 1
            self.slot[i] = (s.start, s.end)
            if i not in self.ended and i not in self.running:
                queue.setdefault(s.performer, []).append(i)
        for p in queue:
            if p not in self.lanes:
                self.lanes.append(p)
        self.queue = queue
        return plan

    def replan(self, moved: list[tuple[int, str]]) -> None:
        plan = self.plan()
        r = Replan(self.now, tuple(i + 1 for i, _ in moved), "; ".join(w for _, w in moved), plan)
        self.replans.append(r)
        log.info("re-planned at %.4g s (%s): makespan %.4g s", self.now, r.reason, plan.makespan)
        if self.recorder is not None:
            self.recorder.replanned(r)

    # -- the clock ----------------------------------------------------------------

    def busy(self, performer: str) -> bool:
        return any(a.performer == performer for a in self.running.values())

    def ready(self, i: int) -> bool:
        return all(p in self.ended for p in self.preds[i]) and not self.kitchen.missing(
            self.steps[i].inputs
        )

    def start_ready(self) -> None:
        heads = sorted(
            (self.slot[q[0]][0], q[0], p) for p, q in self.queue.items() if q and not self.busy(p)
        )
        for _, i, p in heads:
            if self.ready(i):
                self.begin(i, p)

    def begin(self, i: int, performer: str) -> None:
        step = self.steps[i]
        self.count[i] += 1
        taken = self.kitchen.take(step)
        a = _Attempt(
            i,
            performer,
            self.count[i],
            self.now,
            self.now + self.duration(i, performer),
            taken,
            self.slot[i],
        )
        self.running[i] = a
        self.queue[performer].remove(i)
        log.info(
            "%.4g s: %s starts step %d (%s), attempt %d, until %.4g s",
            self.now,
            performer,
            i + 1,
            step.motion,
            a.attempt,
            a.end,
        )
        if self.recorder is not None:
            self.recorder.step_started(
                self.instruction(a),
                self.kitchen,
                self.remaining(),
                start=a.start,
                planned=a.planned,
            )

    def instruction(self, a: _Attempt) -> Instruction:
        return Instruction(
            self.steps[a.index], a.index + 1, len(self.steps), a.performer, a.attempt
        )

    def end_due(self, progress) -> list[tuple[int, str]]:
        """End the attempts due now, in step order; the steps that moved, and how."""
        moved: list[tuple[int, str]] = []
        for i in sorted(i for i, a in self.running.items() if a.end <= self.now + 1e-9):
            a = self.running[i]
            step, ins = self.steps[i], self.instruction(a)
            outcome = self.executors[a.performer].perform(ins)
            if outcome not in OUTCOMES:
                raise ExecutionError(
                    f"the {a.performer} executor answered {outcome!r}, "
                    f"not one of {', '.join(OUTCOMES)}"
                )
            del self.running[i]
            self.tries[i].append(
                AttemptRecord(i + 1, a.performer, a.attempt, outcome, a.start, a.end)
            )
            added: tuple[Node, ...] = ()
            removed: tuple[Node, ...] = ()
            if outcome == "done":
                added, removed = self.kitchen.put(a.taken)
            else:
                self.kitchen.give_back(a.taken)
            if outcome in ("done", "skipped"):
                self.ended.add(i)
                self.record(i + 1, a.performer, self.tries[i], outcome)
            if self.recorder is not None:
                self.recorder.attempt(
                    ins,
                    outcome,
                    self.remaining(),
                    len(self.tries[i]),
                    start=a.start,
                    end=a.end,
                    planned=a.planned,
                )
            if outcome in ("done", "skipped"):
                if outcome == "skipped":
                    self.why[i + 1] = "skipped"
                elif self.recorder is not None:
                    self.recorder.kitchen_changed(i + 1, step, self.kitchen, added, removed)
                if progress is not None:
                    progress(self.records[i + 1])
                continue
            if self.aborting is not None:  # the run ends: no policy is asked
                self.fail(i, a.performer)
                continue
            d = self.policy.decide(step, a.performer, a.attempt)
            d = Decision(d.action, d.reason, d.to, i + 1, a.performer, a.attempt)
            self.decisions.append(d)
            log.info(
                "step %d (%s): %s failed attempt %d: %s (%s)",
                i + 1,
                step.motion,
                a.performer,
                a.attempt,
                d.action,
                d.reason,
            )
            if self.recorder is not None:
                self.recorder.decision(d, step)
            if d.action == "retry":
                moved.append((i, f"step {i + 1} retried by {a.performer}"))
            elif d.action == "handover":
                if d.to is None or d.to not in self.executors:
                    raise ExecutionError(
                        f"the policy hands step {i + 1} to {d.to!r}, who has no executor"
                    )
                self.performer[i] = d.to
                self.prob[i] = self.executors[d.to].probability(step)
                self.count[i] = 0
                moved.append((i, f"step {i + 1} handed from {a.performer} to {d.to}"))
            else:
                self.aborting = d.reason
                self.fail(i, a.performer)
        return moved

    def fail(self, i: int, performer: str) -> None:
        self.ended.add(i)
        self.record(i + 1, performer, self.tries[i], "failed")
        self.why[i + 1] = "failed"

    def run(self, progress) -> tuple[str, str]:
        self.first = self.plan()
        if self.recorder is not None:
            self.recorder.plan_made(self.first, self.lanes)
        n = len(self.steps)
        while True:
            moved = self.end_due(progress)
            if moved and self.aborting is None:
                self.replan(moved)
            if self.aborting is None:
                self.start_ready()
            if not self.running:
                pending = [i for i in range(n) if i not in self.ended]
                if self.aborting is not None:
                    for i in pending:
                        self.why[i + 1] = "not reached"
                    return "aborted", self.aborting
                if not pending:
                    return "done", ""
                for i in pending:
                    self.why[i + 1] = "blocked"
                first = next(
                    (i for i in pending if self.kitchen.missing(self.steps[i].inputs)), pending[0]
                )
                need = ", ".join(str(x) for x in self.kitchen.missing(self.steps[first].inputs))
                return "aborted", (
                    f"step {first + 1} ({self.steps[first].motion}) cannot start: "
                    f"not in the kitchen: {need or 'nothing'}"
                )
            self.now = min(a.end for a in self.running.values())

    def interrupted(self) -> None:
        """Close the attempts under way as interrupted (after an exception)."""
        for i in sorted(self.running):
            a = self.running.pop(i)
            self.kitchen.give_back(a.taken)
            self.tries[i].append(
                AttemptRecord(i + 1, a.performer, a.attempt, "interrupted", a.start, self.now)
            )
            self.record(i + 1, a.performer, self.tries[i], "interrupted")
            self.why[i + 1] = "interrupted"
            if self.recorder is not None:
                self.recorder.attempt(
                    self.instruction(a),
                    "interrupted",
                    self.remaining(),
                    len(self.tries[i]),
                    start=a.start,
                    end=self.now,
                    planned=a.planned,
                )

    def report(self, status: str, reason: str) -> ExecutionReport:
        # Steps in the order their last attempts started: replaying them so executes.
        self.order.sort(key=lambda k: (self.records[k].tries[-1].start or 0.0, k))
        out = super().report(status, reason)
        ends = [a.end for r in out.steps for a in r.tries if a.end is not None]
        lanes = [*self.lanes, *(r.performer for r in out.steps if r.performer not in self.lanes)]
        timing = Timing(
            self.first or self.plan(),
            tuple(self.replans),
            max(ends, default=0.0),
            tuple(dict.fromkeys(lanes)),
        )
        return replace(out, timing=timing)


def execute_parallel(
    tree: TaskTree,
    kitchen: Iterable[Node],
    *,
    robot: Executor | None = None,
    human: Executor | None = None,
    policy: FailurePolicy | None = None,
    durations=None,
    performers: Sequence[str] | None = None,
    rules: Sequence[DependencyRule] | None = None,
    exact_max: int = EXACT_MAX,
    recording: rr.RecordingStream | None = None,
    properties: Mapping[str, Any] | None = None,
    progress: Callable[[StepRecord], None] | None = None,
    clock: Callable[[], float] = time.time,
    executors: Mapping[str, Executor] | None = None,
) -> ExecutionReport:
    """Execute ``tree``'s schedule concurrently on a simulated clock (see the module).

    Parameters
    ----------
    tree, kitchen, robot, human, policy, recording, properties, progress, clock, executors
        As for :func:`~.runner.execute`.
    durations : mapping, callable, number or None
        Seconds per step and performer, as :func:`foonlogic.schedule.schedule` takes them
        (:func:`foonlogic.schedule.plan_durations` gives them from the profiles and the
        FOON's times); a performer who takes a step over needs its own.
    performers : sequence of str, optional
        The lanes, in order (a team's performers); by default the plan's
        performers, then the one a hand-over policy hands to.
    rules : sequence of DependencyRule, optional
        The dependency rules (default :data:`foonlogic.dependencies.DEPENDENCY_RULES`).
    exact_max : int
        Plans and re-plans with at most this many steps to place are scheduled optimally.

    Returns
    -------
    ExecutionReport
        With ``timing`` (:class:`~.timing.Timing`) and every attempt's
        ``start`` and ``end``.

    Raises
    ------
    ExecutionError
        As :func:`~.runner.execute`.
    BaseException
        Whatever an executor raises passes through after the attempts
        under way are logged as ``interrupted`` and the recording flushed.
    """
    everyone = executors_for(tree, robot, human, executors)
    policy = policy if policy is not None else HandOverPolicy(1)
    items = list(kitchen)
    steps = tree.steps
    fn = duration_function(durations, steps)
    deps = dependencies(steps, items, tree.level, rules=rules)
    lanes = list(performers or ())
    lanes += [s.performer for s in steps]
    to = getattr(policy, "to", None)
    if isinstance(to, str) and to in everyone and policy.name != "retry":
        lanes.append(to)
    lanes = list(dict.fromkeys(lanes))
    recorder = None
    if recording is not None:
        from ..viz.lanes import LaneRecorder

        recorder = LaneRecorder(recording, tree, clock=clock, performers=lanes)
    state = Kitchen(items, tree.level)
    run = _ParallelRun(
        tree,
        state,
        everyone,
        policy,
        recorder,
        duration=fn,
        deps=deps,
        exact_max=exact_max,
        lanes=lanes,
    )
    props = {
        **run_properties(tree, policy, run.remaining()),
        "parallel": True,
        **(properties or {}),
    }
    return drive_run(run, state, recorder, recording, props, progress)
