"""Log a concurrent run: what :class:`~.rerun.RunRecorder` logs, plus a lane per performer.

:func:`foonlogic.execution.execute_parallel` uses :class:`LaneRecorder`
when given a recording.  On top of the layout of ``docs/recordings.md``:

- the timeline ``clock`` (a duration: seconds on the simulated clock) on every event;
- ``/schedule/plan`` (static): the schedule made before the first step, as JSON text,
  and the lanes;
- ``/schedule/replans``: one row per re-plan (time, the steps that moved, why, the new
  schedule as JSON text);
- per performer ``p``: ``/lanes/p/attempts`` one row per attempt (step, unit, motion,
  attempt, outcome, start, end, and the start and end the plan in force gave it),
  ``/lanes/p/actual`` and ``/lanes/p/planned`` scalars (the step number it works on, 0
  when idle: what it did and what the first plan said), ``/lanes/p/log`` its events;
- ``/schedule/summary``: at the end, the first plan beside what happened (markdown);
- ``/schedule/result``: at the end, the makespan and the lanes.

:func:`foonlogic.recordings.read_recording` reads it back
(``Recording.lanes``, ``report.timing``).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import rerun as rr

from ..model import TaskTree
from ..schedule import seconds
from .rerun import RunRecorder, lane_path

if TYPE_CHECKING:
    from ..execution.executors import Instruction
    from ..execution.kitchen import Kitchen
    from ..execution.runner import ExecutionReport
    from ..execution.timing import Replan
    from ..schedule import Schedule

__all__ = ["LaneRecorder", "CLOCK"]

CLOCK = "clock"
"""The timeline of the simulated clock (a duration, in seconds)."""


class LaneRecorder(RunRecorder):
    """Logs one concurrent execution of ``tree`` to ``recording``, a lane per performer.

    Parameters
    ----------
    recording, tree, clock
        As for :class:`~.rerun.RunRecorder`.
    performers : sequence of str
        The lanes, in order.
    """

    def __init__(
        self,
        recording: rr.RecordingStream,
        tree: TaskTree,
        clock: Callable[[], float],
        performers: Sequence[str],
    ):
        super().__init__(recording, tree, clock)
        self.lanes = list(performers)
        self.sim = 0.0
        self.replans = 0

    def _at(self, index: int) -> None:
        super()._at(index)
        self.rec.set_time(CLOCK, duration=self.sim)

    def _lane(self, performer: str) -> None:
        if performer not in self.lanes:
            self.lanes.append(performer)

    def _lane_log(self, performer: str, text: str, level: str = "INFO") -> None:
        self.rec.log(
            lane_path(performer, "log"), rr.TextLog(f"{seconds(self.sim)} s: {text}", level=level)
        )

    def plan_made(self, plan: Schedule, lanes: Sequence[str]) -> None:
        """Log the first schedule (static) and, per lane, its planned steps on the clock."""
        for p in lanes:
            self._lane(p)
        self.rec.log(
            "schedule/plan",
            rr.AnyValues(
                schedule=json.dumps(plan.to_json(), sort_keys=True), lanes=list(self.lanes)
            ),
            static=True,
        )
        for p in self.lanes:
            path = lane_path(p, "planned")
            self.rec.log(path, rr.SeriesLines(names=f"{p}: planned", widths=1.0), static=True)
            self.rec.log(
                lane_path(p, "actual"),
                rr.SeriesLines(names=f"{p}: actual", widths=2.5),
                static=True,
            )
            self.rec.set_time(CLOCK, duration=0.0)
            self.rec.log(path, rr.Scalars(0.0))
            for slot in plan.lane(p):
                self.rec.set_time(CLOCK, duration=slot.start)
                self.rec.log(path, rr.Scalars(float(slot.step)))
                self.rec.set_time(CLOCK, duration=slot.end)
                self.rec.log(path, rr.Scalars(0.0))
        self.sim = 0.0
        self._at(0)
        for p in self.lanes:
            self.rec.log(lane_path(p, "actual"), rr.Scalars(0.0))
        self._log_text(
            f"schedule: makespan {seconds(plan.makespan)} s on {len(self.lanes)} "
            f"lane(s) (critical path {seconds(plan.critical_path)} s, one after another "
            f"{seconds(plan.sequential)} s, {plan.method}"
            + (", optimal" if plan.optimal else "")
            + ")"
        )
        self._flush()

    def step_started(
        self,
        instruction: Instruction,
        kitchen: Kitchen,
        remaining: float,
        *,
        start: float = 0.0,
        planned: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        """Log that an attempt starts at ``start`` on its performer's lane."""
        self.sim = start
        self.running.add(instruction.index)
        self._lane(instruction.performer)
        super().step_started(instruction, kitchen, remaining)
        p = instruction.performer
        self.rec.log(lane_path(p, "actual"), rr.Scalars(float(instruction.index)))
        self._lane_log(
            p,
            f"starts step {instruction.index} ({instruction.step.motion}), attempt "
            f"{instruction.attempt} (planned {seconds(planned[0])}-"
            f"{seconds(planned[1])} s)",
        )

    def attempt(
        self,
        instruction: Instruction,
        outcome: str,
        remaining: float,
        attempts: int,
        **columns: Any,
    ) -> None:
        """Log an attempt's end (``columns``: ``start``, ``end``, ``planned``) on its lane."""
        start, end = float(columns.get("start", self.sim)), float(columns.get("end", self.sim))
        planned = columns.get("planned", (start, end))
        self.sim = end
        self.running.discard(instruction.index)
        super().attempt(instruction, outcome, remaining, attempts, start=start, end=end)
        p, step = instruction.performer, instruction.step
        self.rec.log(
            lane_path(p, "attempts"),
            rr.AnyValues(
                seq=self.seq,
                performer=p,
                step=instruction.index,
                unit=step.unit,
                motion=step.motion,
                attempt=instruction.attempt,
                outcome=outcome,
                start=start,
                end=end,
                planned_start=float(planned[0]),
                planned_end=float(planned[1]),
            ),
        )
        self.rec.log(lane_path(p, "actual"), rr.Scalars(0.0))
        self._lane_log(
            p,
            f"step {instruction.index} ({step.motion}) attempt {instruction.attempt}: {outcome}",
            {"done": "INFO", "skipped": "WARN"}.get(outcome, "ERROR"),
        )

    def replanned(self, replan: Replan) -> None:
        """Log a re-plan (one row of ``schedule/replans``)."""
        self.sim = replan.time
        self.replans += 1
        self._at(self.index)
        self.rec.log(
            "schedule/replans",
            rr.AnyValues(
                seq=self.replans,
                time=replan.time,
                moved=list(replan.steps),
                reason=replan.reason,
                makespan=replan.schedule.makespan,
                schedule=json.dumps(replan.schedule.to_json(), sort_keys=True),
            ),
        )
        self._log_text(
            f"re-planned at {seconds(replan.time)} s ({replan.reason}): makespan now "
            f"{seconds(replan.schedule.makespan)} s",
            "WARN",
        )
        self._flush()

    def finish(self, report: ExecutionReport) -> None:
        """Log the end: what :class:`~.rerun.RunRecorder` logs, the makespan, the plan vs
        what happened."""
        timing = report.timing
        if timing is not None:
            self.sim = max(self.sim, timing.makespan)
        super().finish(report)
        if timing is None:
            return
        self.rec.log(
            "schedule/result",
            rr.AnyValues(
                makespan=timing.makespan,
                planned_makespan=timing.planned.makespan,
                lanes=list(timing.performers),
                replans=len(timing.replans),
            ),
        )
        lines = [
            f"## Plan vs what happened: makespan {seconds(timing.makespan)} s "
            f"(planned {seconds(timing.planned.makespan)} s, {len(timing.replans)} re-plan(s))",
            "",
            "| step | motion | planned | actual | attempts | outcome |",
            "|---|---|---|---|---|---|",
        ]
        for row in timing.compare(report.steps):
            plan = (
                f"{row['planned_performer']} {seconds(row['planned_start'])}-"
                f"{seconds(row['planned_end'])} s"
            )
            did = (
                "-"
                if row["start"] is None
                else f"{row['performer']} {seconds(row['start'])}-{seconds(row['end'])} s"
            )
            lines.append(
                f"| {row['step']} | {row['motion']} | {plan} | {did} | "
                f"{row['attempts']} | {row['outcome']} |"
            )
        self.rec.log(
            "schedule/summary", rr.TextDocument("\n".join(lines) + "\n", media_type="text/markdown")
        )
