"""``execute --parallel`` and ``run --parallel``: the options, the durations, the printout.

The run itself is :func:`foonlogic.execution.execute_parallel` (the
schedule on a simulated clock, one lane per performer, re-planned when a
step moves; docs/teams.md, "Concurrent execution").
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from ..execution import ExecutionReport
from ..model import Step, TaskTree
from ..schedule import DEFAULT_DURATION, EXACT_MAX, plan_durations, seconds
from .argtypes import positive_number, whole_number

__all__ = ["add_parallel_options", "parallel_durations", "print_timing"]


def add_parallel_options(p: argparse.ArgumentParser) -> None:
    """Add ``--parallel``, ``--default-duration`` and ``--exact-max``."""
    g = p.add_argument_group("concurrent execution")
    g.add_argument(
        "--parallel",
        action="store_true",
        help="run the plan's schedule instead of one step after another: steps "
        "without a dependency at the same time on different performers, on a "
        "simulated clock (a step starts when its performer is free, the steps "
        "it depends on have ended and its inputs are in the kitchen); a retried "
        "or handed-over step re-plans the rest; the recording has a lane per "
        "performer on the 'clock' timeline (docs/teams.md)",
    )
    g.add_argument(
        "--default-duration",
        type=positive_number,
        default=DEFAULT_DURATION,
        metavar="SECONDS",
        help="--parallel: seconds of a step that neither a profile's duration column "
        f"nor the FOON's times give (default: {DEFAULT_DURATION:g})",
    )
    g.add_argument(
        "--exact-max",
        type=whole_number,
        default=EXACT_MAX,
        metavar="N",
        help="--parallel: schedule (and re-plan) optimally by exhaustive search "
        f"when at most N steps are left to place; list scheduling above "
        f"(default: {EXACT_MAX})",
    )


def parallel_durations(
    kb, tree: TaskTree, args, team=None, *, robot=None, human=None
) -> Callable[[int, Step, str], float] | None:
    """Durations of ``tree``'s steps per performer, as ``foonlogic schedule`` takes them
    (profiles' duration column, the FOON's times, ``--default-duration``); None without
    ``--parallel``."""
    if not getattr(args, "parallel", False):
        return None
    if team is not None:
        profiles = {p.name: (f"team:{p.name}" if p.profile else None) for p in team.performers}
    else:
        profiles = {"robot": robot, "human": human}
    return plan_durations(kb, tree, profiles, default=args.default_duration)


def _num(x: float | None) -> str:
    return "-" if x is None else seconds(x)


def print_timing(report: ExecutionReport, out=None) -> None:
    """The clock of a concurrent run: makespan, re-plans, each step planned vs done."""
    timing = report.timing
    if timing is None:
        return
    out = out or sys.stdout
    first = timing.planned
    print(
        f"clock: makespan {_num(timing.makespan)} s on {len(timing.performers)} lane(s) "
        f"(planned {_num(first.makespan)} s, critical path {_num(first.critical_path)} s, "
        f"one after another {_num(first.sequential)} s); {len(timing.replans)} re-plan(s)",
        file=out,
    )
    for replan in timing.replans:
        print(
            f"  re-planned at {_num(replan.time)} s ({replan.reason}): makespan "
            f"{_num(replan.schedule.makespan)} s",
            file=out,
        )
    rows = [
        (
            str(row["step"]),
            row["motion"],
            f"{row['planned_performer']} {_num(row['planned_start'])}-{_num(row['planned_end'])}",
            "-"
            if row["start"] is None
            else f"{row['performer']} {_num(row['start'])}-{_num(row['end'])}",
            row["outcome"],
        )
        for row in timing.compare(report.steps)
    ]
    head = ("step", "motion", "planned (s)", "actual (s)", "outcome")
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(5)]
    fmt = "  ".join(f"{{:{a}{w}}}" for a, w in zip("><<<<", widths, strict=True))
    print("  " + fmt.format(*head).rstrip(), file=out)
    for r in rows:
        print("  " + fmt.format(*r).rstrip(), file=out)
