"""Run a task tree step by step with a robot and a human, as in section 7.4.2.

:func:`execute` walks the plan in order.  A step starts only when all of
its inputs are in the kitchen; its performer (the plan's, or the one a
failure policy handed it to) gets an :class:`~.executors.Instruction`; a
done step updates the kitchen, a failed one goes to the policy.  The
answer is an :class:`ExecutionReport`: per step who did it, how many
attempts and the outcome, every policy decision, what was made and what
is left.  With a ``recording`` every event also goes to a rerun
recording (see :mod:`foonlogic.viz.rerun`), which is flushed whatever
happens, also when the run raises or is interrupted.

Examples
--------
>>> from foonlogic.model import Node, State, Step, TaskTree
>>> from foonlogic.execution import SimulatedRobot, ScriptedHuman, make_policy
>>> tea = Node("tea", (State("unsweetened"),))
>>> sweet = Node("tea", (State("sweetened"),))
>>> tree = TaskTree(sweet, (Step(1, "stir", (tea, Node("spoon")), (sweet,), 0.9),))
>>> report = execute(tree, [tea, Node("spoon")], robot=SimulatedRobot(1))
>>> report.status, [(s.motion, s.performer, s.attempts, s.outcome) for s in report.steps]
('done', [('stir', 'robot', 1, 'done')])
>>> report.goal_made
True
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..errors import FoonError
from ..model import Node, Step, TaskTree
from ..objects_io import Unlimited
from .executors import OUTCOMES, Executor, Instruction, ScriptedHuman, SimulatedRobot
from .kitchen import Kitchen
from .policy import Decision, FailurePolicy, HandOverPolicy

if TYPE_CHECKING:
    import rerun as rr

    from .timing import Timing

__all__ = [
    "STATUSES",
    "AttemptRecord",
    "StepRecord",
    "LeftStep",
    "ExecutionReport",
    "ExecutionError",
    "execute",
    "made_by",
]

log = logging.getLogger(__name__)

STATUSES = ("done", "aborted", "interrupted")
"""How a run ends: every step done; stopped by a policy or a blocked step;
stopped by an exception or Ctrl-C."""


class ExecutionError(FoonError):
    """A plan cannot be executed at all (no tree, no executor for a performer)."""


@dataclass(frozen=True)
class AttemptRecord:
    """One attempt at one step; ``start`` and ``end`` on the simulated clock of a concurrent
    run (:func:`~.concurrent.execute_parallel`), None in a run one step at a time."""

    step: int
    performer: str
    attempt: int
    outcome: str
    start: float | None = None
    end: float | None = None

    def to_json(self) -> dict:
        out: dict = {
            "step": self.step,
            "performer": self.performer,
            "attempt": self.attempt,
            "outcome": self.outcome,
        }
        if self.start is not None:
            out.update(start=self.start, end=self.end)
        return out


@dataclass(frozen=True)
class StepRecord:
    """What happened to one step of the plan.

    ``performer`` is who made the last attempt (the human after a hand-over),
    ``planned_performer`` who the plan gave it to, ``attempts`` counts the
    attempts of all performers, ``outcome`` is the last attempt's outcome
    (``done``, ``failed``, ``skipped`` or ``interrupted``).
    """

    step: int
    unit: int
    motion: str
    planned_performer: str
    performer: str
    attempts: int
    outcome: str
    tries: tuple[AttemptRecord, ...] = ()

    @property
    def handed_over(self) -> bool:
        """Whether someone else than the planned performer finished it."""
        return self.performer != self.planned_performer

    def to_json(self) -> dict:
        return {
            "step": self.step,
            "unit": self.unit,
            "motion": self.motion,
            "performer": self.performer,
            "planned_performer": self.planned_performer,
            "attempts": self.attempts,
            "outcome": self.outcome,
        }


@dataclass(frozen=True)
class LeftStep:
    """A step of the plan that was not done, and why.

    ``why`` is ``failed`` (the run aborted on it), ``skipped``, ``blocked``
    (its inputs never became present), ``interrupted`` or ``not reached``.
    """

    step: int
    unit: int
    motion: str
    performer: str
    why: str

    def to_json(self) -> dict:
        return {
            "step": self.step,
            "unit": self.unit,
            "motion": self.motion,
            "performer": self.performer,
            "why": self.why,
        }


@dataclass(frozen=True)
class ExecutionReport:
    """The outcome of :func:`execute`.

    ``to_json()`` gives the form printed by ``foonlogic execute --json``
    and read back from a recording by ``foonlogic log summary --json``.
    """

    goal: Node
    status: str
    reason: str
    steps: tuple[StepRecord, ...]
    decisions: tuple[Decision, ...] = ()
    made: tuple[Node, ...] = ()
    left: tuple[LeftStep, ...] = ()
    human_steps: int = 0
    goal_made: bool = False
    recording: str | None = field(default=None, compare=False)
    timing: Timing | None = None
    """A concurrent run's clock: the schedule planned, the re-plans, the makespan
    (:class:`~.timing.Timing`); None for a run one step at a time."""

    @property
    def performed_by(self) -> dict[str, int]:
        """How many steps each performer finished (outcome ``done``)."""
        counts: dict[str, int] = {}
        for s in self.steps:
            if s.outcome == "done":
                counts[s.performer] = counts.get(s.performer, 0) + 1
        return counts

    def to_json(self) -> dict:
        return {
            "status": self.status,
            "reason": self.reason,
            "goal": self.goal.to_json(),
            "goal_made": self.goal_made,
            "human_steps": self.human_steps,
            "steps": [s.to_json() for s in self.steps],
            "decisions": [d.to_json() for d in self.decisions],
            "made": [n.to_json() for n in self.made],
            "left": [s.to_json() for s in self.left],
            "recording": self.recording,
            **({"timing": self.timing.to_json(self.steps)} if self.timing is not None else {}),
        }


def run_properties(tree: TaskTree, policy: FailurePolicy, planned: float) -> dict:
    """The properties every run's recording starts with (its goal, plan and policy)."""
    return {
        "goal": str(tree.goal),
        "human_steps": tree.human_steps,
        "level": tree.level,
        "method": tree.method,
        "policy": policy.name,
        "retries": policy.retries,
        "planned_success": planned,
    }


def drive_run(run, state: Kitchen, recorder, recording, props: dict, progress) -> ExecutionReport:
    """Run ``run`` (a step-by-step or concurrent run) to its report, recording its life.

    The recorder (if any) begins with ``props`` and finishes with the report, also
    when the run is interrupted (the exception is raised again, never hidden behind
    one of logging it); the recording is flushed however it ends.
    """
    try:
        if recorder is not None:
            recorder.begin(state, props, run.prob)
        try:
            status, reason = run.run(progress)
        except BaseException as exc:
            text = interruption_text(exc)
            if isinstance(exc, FoonError):
                # A user-facing error (input closed, ...): its message says it all, and
                # the caller reports it; the log has it for library users.
                log.info("run interrupted: %s", text)
            else:
                log.error("run interrupted: %s", text)
            try:
                run.interrupted()
            except Exception:
                log.exception("could not log the interrupted step")
            if recorder is not None:
                try:
                    recorder.finish(run.report("interrupted", text))
                except Exception:
                    log.exception("could not log the end of the interrupted run")
            raise
        report = run.report(status, reason)
        if recorder is not None:
            recorder.finish(report)
        return report
    finally:
        if recording is not None:
            try:
                recording.flush()
            except RuntimeError as exc:  # a live sink failed; the caller's close reports it
                log.warning("could not flush the recording: %s", exc)


def made_by(
    plan: Iterable[Step],
    records: Iterable[StepRecord],
    kitchen: Iterable[Node | Unlimited],
    level: int = 3,
) -> tuple[Node, ...]:
    """What the done steps of ``plan`` brought into ``kitchen``, first made first.

    The done steps of ``records`` are replayed, in the order of
    ``records``, on a :class:`~.kitchen.Kitchen` holding ``kitchen``; an
    output that was already present (a tool put back) is not made.
    """
    steps = list(plan)
    state = Kitchen(kitchen, level)
    made: list[Node] = []
    for rec in records:
        if rec.outcome == "done":
            added, _ = state.apply(steps[rec.step - 1])
            made.extend(added)
    return tuple(made)


class _Run:
    """The mutable state of one execution (private to :func:`execute`)."""

    def __init__(
        self,
        tree: TaskTree,
        kitchen: Kitchen,
        executors: Mapping[str, Executor],
        policy: FailurePolicy,
        recorder,
    ):
        self.tree = tree
        self.steps = tree.steps
        self.kitchen = kitchen
        self.initial = kitchen.items()
        self.executors = executors
        self.policy = policy
        self.recorder = recorder
        self.performer = [s.performer for s in self.steps]
        self.prob = [executors[s.performer].probability(s) for s in self.steps]
        self.records: dict[int, StepRecord] = {}
        self.order: list[int] = []
        self.decisions: list[Decision] = []
        self.why: dict[int, str] = {}
        self.current: tuple[int, str, int, list[AttemptRecord]] | None = None

    def remaining(self) -> float:
        done = {i for i, r in self.records.items() if r.outcome == "done"}
        return math.prod(p for i, p in enumerate(self.prob, start=1) if i not in done)

    def record(self, index: int, performer: str, tries: list[AttemptRecord], outcome: str) -> None:
        step = self.steps[index - 1]
        self.records[index] = StepRecord(
            index,
            step.unit,
            step.motion,
            step.performer,
            performer,
            len(tries),
            outcome,
            tuple(tries),
        )
        self.order.append(index)

    def run(self, progress: Callable[[StepRecord], None] | None) -> tuple[str, str]:
        pending = list(range(1, len(self.steps) + 1))
        while pending:
            ready = next(
                (i for i in pending if not self.kitchen.missing(self.steps[i - 1].inputs)), None
            )
            if ready is None:
                first = pending[0]
                need = ", ".join(str(n) for n in self.kitchen.missing(self.steps[first - 1].inputs))
                for i in pending:
                    self.why[i] = "blocked"
                return (
                    "aborted",
                    f"step {first} ({self.steps[first - 1].motion}) cannot start: "
                    f"not in the kitchen: {need}",
                )
            pending.remove(ready)
            outcome, reason = self.run_step(ready)
            if progress is not None:
                progress(self.records[ready])
            if outcome == "aborted":
                for i in pending:
                    self.why[i] = "not reached"
                return "aborted", reason
        return "done", ""

    def run_step(self, index: int) -> tuple[str, str]:
        step = self.steps[index - 1]
        performer = self.performer[index - 1]
        tries: list[AttemptRecord] = []
        per_performer = 0
        while True:
            per_performer += 1
            self.current = (index, performer, per_performer, tries)
            instruction = Instruction(step, index, len(self.steps), performer, per_performer)
            if self.recorder is not None:
                self.recorder.step_started(instruction, self.kitchen, self.remaining())
            log.info(
                "step %d/%d: %s does %s (attempt %d)",
                index,
                len(self.steps),
                performer,
                step.motion,
                per_performer,
            )
            outcome = self.executors[performer].perform(instruction)
            if outcome not in OUTCOMES:
                raise ExecutionError(
                    f"the {performer} executor answered {outcome!r}, "
                    f"not one of {', '.join(OUTCOMES)}"
                )
            tries.append(AttemptRecord(index, performer, per_performer, outcome))
            self.current = None
            if outcome == "done":
                added, removed = self.kitchen.apply(step)
                self.record(index, performer, tries, outcome)
                if self.recorder is not None:
                    self.recorder.attempt(instruction, outcome, self.remaining(), len(tries))
                    self.recorder.kitchen_changed(index, step, self.kitchen, added, removed)
                return "done", ""
            if outcome == "skipped":
                self.record(index, performer, tries, outcome)
                self.why[index] = "skipped"
                if self.recorder is not None:
                    self.recorder.attempt(instruction, outcome, self.remaining(), len(tries))
                return "skipped", ""
            if self.recorder is not None:
                self.recorder.attempt(instruction, outcome, self.remaining(), len(tries))
            decision = self.policy.decide(step, performer, per_performer)
            decision = Decision(
                decision.action, decision.reason, decision.to, index, performer, per_performer
            )
            self.decisions.append(decision)
            log.info(
                "step %d (%s): %s failed attempt %d: %s (%s)",
                index,
                step.motion,
                performer,
                per_performer,
                decision.action,
                decision.reason,
            )
            if self.recorder is not None:
                self.recorder.decision(decision, step)
            if decision.action == "retry":
                continue
            if decision.action == "handover":
                if decision.to is None or decision.to not in self.executors:
                    raise ExecutionError(
                        f"the policy hands step {index} to {decision.to!r}, who has no executor"
                    )
                performer = decision.to
                self.performer[index - 1] = performer
                self.prob[index - 1] = self.executors[performer].probability(step)
                per_performer = 0
                continue
            self.record(index, performer, tries, "failed")
            self.why[index] = "failed"
            return "aborted", decision.reason

    def interrupted(self) -> None:
        """Close the step in progress as interrupted (after an exception)."""
        if self.current is None:
            return
        index, performer, attempt, tries = self.current
        tries = [*tries, AttemptRecord(index, performer, attempt, "interrupted")]
        self.record(index, performer, tries, "interrupted")
        self.why[index] = "interrupted"
        if self.recorder is not None:
            step = self.steps[index - 1]
            instruction = Instruction(step, index, len(self.steps), performer, attempt)
            self.recorder.attempt(instruction, "interrupted", self.remaining(), len(tries))
        self.current = None

    def report(self, status: str, reason: str) -> ExecutionReport:
        records = tuple(self.records[i] for i in self.order)
        left = []
        for i, step in enumerate(self.steps, start=1):
            rec = self.records.get(i)
            if rec is not None and rec.outcome == "done":
                continue
            left.append(
                LeftStep(
                    i, step.unit, step.motion, self.performer[i - 1], self.why.get(i, "not reached")
                )
            )
        return ExecutionReport(
            goal=self.tree.goal,
            status=status,
            reason=reason,
            steps=records,
            decisions=tuple(self.decisions),
            made=made_by(self.steps, records, self.initial, self.tree.level),
            left=tuple(left),
            human_steps=self.tree.human_steps,
            goal_made=self.kitchen.has(self.tree.goal),
        )


def interruption_text(exc: BaseException) -> str:
    """Why a run stopped early, in words for its report and recording (no Python class names
    for the ways a user stops a run)."""
    if getattr(exc, "signum", None) is not None:  # SIGTERM/SIGHUP (serving.Stopped)
        return str(exc)
    if isinstance(exc, KeyboardInterrupt):
        return "interrupted by the user (Ctrl-C)"
    if isinstance(exc, (SystemExit, GeneratorExit)):
        return "stopped"
    if isinstance(exc, FoonError) and str(exc):
        return str(exc)
    return f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__


def executors_for(
    tree: TaskTree,
    robot: Executor | None,
    human: Executor | None,
    executors: Mapping[str, Executor] | None,
) -> dict[str, Executor]:
    """Every performer's executor for running ``tree`` (defaults as :func:`execute` says).

    Raises
    ------
    ExecutionError
        If the tree was not found or a step's performer has no executor.
    """
    if not tree.found:
        missing = ", ".join(str(n) for n in tree.missing) or "nothing known"
        raise ExecutionError(
            f"there is no task tree for {tree.goal} to execute (missing: {missing})"
        )
    everyone: dict[str, Executor] = {
        "robot": robot if robot is not None else SimulatedRobot(),
        "human": human if human is not None else ScriptedHuman(),
    }
    everyone.update(executors or {})
    for s in tree.steps:
        if s.performer not in everyone:
            raise ExecutionError(
                f"step {s.motion} (unit {s.unit}) is for {s.performer!r}, who has no executor"
            )
    return everyone


def execute(
    tree: TaskTree,
    kitchen: Iterable[Node | Unlimited],
    *,
    robot: Executor | None = None,
    human: Executor | None = None,
    policy: FailurePolicy | None = None,
    recording: rr.RecordingStream | None = None,
    properties: Mapping[str, Any] | None = None,
    progress: Callable[[StepRecord], None] | None = None,
    clock: Callable[[], float] = time.time,
    executors: Mapping[str, Executor] | None = None,
) -> ExecutionReport:
    """Execute ``tree`` from what ``kitchen`` holds, step by step.

    Parameters
    ----------
    tree : TaskTree
        The plan; each step's ``performer`` says who is to do it, its
        ``active`` which objects move (told to the performer, highlighted
        in the recording).
    kitchen : iterable of Node or Unlimited
        The objects present at the start (:func:`~.kitchen.plan_kitchen`
        gives them for a tree; an :class:`~foonlogic.objects_io.Unlimited`
        one never runs out).
    robot, human : Executor, optional
        Who performs the robot's and the human's steps; by default a
        :class:`~.executors.SimulatedRobot` with an unseeded generator and a
        :class:`~.executors.ScriptedHuman` that always succeeds.
    policy : FailurePolicy, optional
        What to do after a failed attempt; by default one retry, then the
        human takes over (:class:`~.policy.HandOverPolicy`).
    recording : rerun.RecordingStream, optional
        Where to log the run (nothing is logged without one).  It is
        flushed, not closed: the caller owns it.
    properties : mapping, optional
        More recording properties, e.g. ``sources``, ``robot``, ``seed``.
    progress : callable, optional
        Called with each :class:`StepRecord` as the step ends.
    clock : callable
        Wall-clock time in seconds, for the recording's ``time`` timeline.
    executors : mapping of str to Executor, optional
        More performers by name, for plans whose steps name others than
        ``"robot"`` and ``"human"`` (a team's, :mod:`foonlogic.team`).

    Returns
    -------
    ExecutionReport
        With ``status`` ``done`` or ``aborted``.

    Raises
    ------
    ExecutionError
        If the tree was not found or a step's performer has no executor.
    BaseException
        Whatever an executor raises (also ``KeyboardInterrupt``) passes
        through after the run is logged as ``interrupted`` and the
        recording flushed.
    """
    everyone = executors_for(tree, robot, human, executors)
    policy = policy if policy is not None else HandOverPolicy(1)
    recorder = None
    if recording is not None:
        from ..viz.rerun import RunRecorder

        recorder = RunRecorder(recording, tree, clock=clock)
    state = Kitchen(kitchen, tree.level)
    run = _Run(tree, state, everyone, policy, recorder)
    props = {**run_properties(tree, policy, run.remaining()), **(properties or {})}
    return drive_run(run, state, recorder, recording, props, progress)
