"""The clock of a concurrent run: the schedule planned, its re-plans, and what happened.

:func:`~.concurrent.execute_parallel` fills a :class:`Timing` into its
:class:`~.runner.ExecutionReport`; :func:`foonlogic.recordings.read_recording`
rebuilds it from a recording.  The attempts themselves (with their start
and end on the simulated clock) are the report's
:class:`~.runner.AttemptRecord` rows.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..schedule import Schedule, Slot

if TYPE_CHECKING:
    from .runner import AttemptRecord, StepRecord

__all__ = ["Replan", "Timing"]


@dataclass(frozen=True)
class Replan:
    """The rest of the schedule planned again, at ``time``, because ``steps`` moved.

    ``reason`` says how they moved (a retry, a hand-over); ``schedule`` is
    the new plan of every step: those done or running at ``time`` as they
    are, the others placed from ``time`` on.
    """

    time: float
    steps: tuple[int, ...]
    reason: str
    schedule: Schedule

    def to_json(self) -> dict:
        return {
            "time": self.time,
            "steps": list(self.steps),
            "reason": self.reason,
            "makespan": self.schedule.makespan,
            "schedule": self.schedule.to_json(),
        }

    @classmethod
    def from_json(cls, d: dict) -> Replan:
        return cls(
            float(d["time"]),
            tuple(int(s) for s in d["steps"]),
            d.get("reason", ""),
            Schedule.from_json(d["schedule"]),
        )


@dataclass(frozen=True)
class Timing:
    """A concurrent run on its simulated clock.

    Attributes
    ----------
    planned : Schedule
        The schedule made before the first step.
    replans : tuple of Replan
        Every re-plan, in order.
    makespan : float
        When the last attempt ended (seconds on the simulated clock).
    performers : tuple of str
        The lanes, one per performer, in order.
    """

    planned: Schedule
    replans: tuple[Replan, ...] = ()
    makespan: float = 0.0
    performers: tuple[str, ...] = ()

    @property
    def final(self) -> Schedule:
        """The plan in force at the end (the last re-plan's, else the first)."""
        return self.replans[-1].schedule if self.replans else self.planned

    def planned_slot(self, step: int, at: float) -> Slot:
        """Step ``step``'s slot in the plan in force at time ``at`` (the last re-plan made
        at or before it)."""
        plan = self.planned
        for r in self.replans:
            if r.time <= at + 1e-9:
                plan = r.schedule
        return plan.slots[step - 1]

    @staticmethod
    def lanes(attempts: Iterable[AttemptRecord]) -> dict[str, tuple[AttemptRecord, ...]]:
        """The attempts per performer, by start."""
        out: dict[str, list[AttemptRecord]] = {}
        for a in attempts:
            out.setdefault(a.performer, []).append(a)
        return {p: tuple(sorted(v, key=lambda a: (a.start or 0.0, a.step))) for p, v in out.items()}

    def compare(self, records: Iterable[StepRecord]) -> list[dict]:
        """Per step, the first plan beside what happened: planned performer, start and end,
        then the performer, start and end of its last attempt, its attempts and outcome."""
        rows = []
        last = {r.step: r for r in records}
        for slot in self.planned.slots:
            rec = last.get(slot.step)
            tail = rec.tries[-1] if rec is not None and rec.tries else None
            rows.append(
                {
                    "step": slot.step,
                    "motion": slot.motion,
                    "planned_performer": slot.performer,
                    "planned_start": slot.start,
                    "planned_end": slot.end,
                    "performer": tail.performer if tail else None,
                    "start": tail.start if tail else None,
                    "end": tail.end if tail else None,
                    "attempts": rec.attempts if rec else 0,
                    "outcome": rec.outcome if rec else "not started",
                }
            )
        return rows

    def to_json(self, records: Iterable[StepRecord] = ()) -> dict:
        records = list(records)
        attempts = [a for r in records for a in r.tries]
        return {
            "makespan": self.makespan,
            "planned_makespan": self.planned.makespan,
            "critical_path": self.planned.critical_path,
            "one_after_another": self.planned.sequential,
            "performers": list(self.performers),
            "planned": self.planned.to_json(),
            "replans": [r.to_json() for r in self.replans],
            "lanes": {p: [a.to_json() for a in v] for p, v in self.lanes(attempts).items()},
            "steps": self.compare(records),
        }
