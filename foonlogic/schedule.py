"""Parallel schedules: steps that do not depend on one another run at the same time.

A task tree is a list of steps in an executable order; executed by one
performer it takes the sum of its durations.  With several performers
(the robot and the human of section 7.3, or a team,
:mod:`foonlogic.team`), steps without a dependency between them may run
at the same time on different performers (section 7.5.3: "plan for
manipulations that may be parallel and ensure that the order of
sequences are preserved").  A *schedule* gives every step a performer, a
start and an end; its *makespan* is when the last step ends.

Dependencies
------------
Step ``j`` depends on an earlier step ``i`` when an object passes between
them (an input of ``j`` is an output of ``i`` that the kitchen did not
hold at the start) or when the execution semantics says so: ``j`` uses
the very object ``i`` made (the knife a washing step made clean again),
or ``j`` changes an object ``i`` needs as it was (the knife that step 8
makes dirty while step 7 needs it clean).  The rules live in
:mod:`foonlogic.dependencies` (re-exported here); pass ``rules=`` to
:func:`schedule`, or append a rule to :data:`DEPENDENCY_RULES`, the rules
used by default.  Every rule gets the steps, the kitchen and the level
and returns pairs ``(i, j)`` of 0-based step indices meaning "``j``
starts after ``i`` ends"; the pairs of all rules are joined.

Re-planning
-----------
``fixed`` holds steps already done or running (performer, start, end)
and ``now`` the clock: the other steps are scheduled around the fixed
ones, none starting before ``now``.  The concurrent runner
(:func:`foonlogic.execution.execute_parallel`) re-plans so when a step
fails and is retried or handed over.

Durations
---------
Per step and performer (:func:`plan_durations`): the performer
profile's ``duration`` column (``kb/core/weights.pl``: its override for an
object of the unit, else its motion's), else the FOON's own times of the
unit (end minus start of the motion line), else the profile's default
duration, else :data:`DEFAULT_DURATION` — the same order as success rates.

The scheduler, and how good it is
---------------------------------
Each step has the performers it may go to (by default just its planned
one).  The problem — precedence constraints, one step at a time per
performer, performer-dependent durations, minimum makespan — is NP-hard
in general (it contains multiprocessor scheduling).  :func:`schedule`

- with at most ``exact_max`` steps (default 8) searches exhaustively: a
  branch and bound over every precedence-feasible order of the steps and
  every choice of performer, each step placed at the earliest time its
  predecessors and its performer allow (into an idle gap if one fits).
  Those placements generate every *active* schedule, and some active
  schedule is optimal (Kolisch 1996, for the serial schedule generation
  scheme), so the result is optimal; the tests check it against an
  independent enumeration of every performer's order of its steps;
- with more steps uses list scheduling: the step whose remaining
  critical path is longest goes first, to the performer that finishes
  it earliest, into an idle gap if one fits.  A heuristic: the makespan is
  at most the sum of all durations and at least ``lower_bound``; the
  result says whether it met the bound (then it is optimal too).
The two searches are in :mod:`foonlogic.schedule_search`.

``critical_path`` is the longest chain of dependent steps (each at its
fastest eligible performer), a lower bound on any makespan; it is reached
when performers are plenty.  ``lower_bound`` is the largest of it, the
busiest performer's work on the steps only it may do, and all the work
(each step at its fastest) shared evenly by all performers.

Examples
--------
>>> from foonlogic.model import Node, Step, TaskTree
>>> a, b, c, d = (Node(x) for x in "abcd")
>>> tree = TaskTree(d, (Step(1, "cut", (a,), (b,), 1.0, "robot"),
...                     Step(2, "pour", (a,), (c,), 1.0, "human"),
...                     Step(3, "mix", (b, c), (d,), 1.0, "robot")))
>>> s = schedule(tree, kitchen=[a], durations={"cut": 4, "pour": 3, "mix": 2})
>>> [(x.step, x.performer, x.start, x.end) for x in s.slots]
[(1, 'robot', 0.0, 4.0), (2, 'human', 0.0, 3.0), (3, 'robot', 4.0, 6.0)]
>>> s.makespan, s.critical_path, s.optimal
(6.0, 6.0, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .dependencies import (
    DEPENDENCY_RULES,
    DependencyRule,
    dependencies,
    passes_object,
    state_changes,
)
from .model import Node, Step, TaskTree
from .objects_io import Unlimited
from .schedule_search import exact_schedule, list_schedule

if TYPE_CHECKING:
    from .kb import KnowledgeBase

__all__ = [
    "Slot",
    "Schedule",
    "DependencyRule",
    "DEPENDENCY_RULES",
    "DEFAULT_DURATION",
    "passes_object",
    "state_changes",
    "dependencies",
    "schedule",
    "plan_durations",
    "duration_function",
    "critical_path",
    "plot_schedule",
    "seconds",
    "EXACT_MAX",
]

DEFAULT_DURATION = 10.0
"""Seconds a step takes when neither a profile nor the FOON says."""

EXACT_MAX = 8
"""Up to this many steps :func:`schedule` searches exhaustively (optimal)."""


@dataclass(frozen=True)
class Slot:
    """One step of a schedule: ``step`` is its place in the plan, from 1."""

    step: int
    unit: int
    motion: str
    performer: str
    start: float
    end: float

    def to_json(self) -> dict:
        return {
            "step": self.step,
            "unit": self.unit,
            "motion": self.motion,
            "performer": self.performer,
            "start": self.start,
            "end": self.end,
        }


@dataclass(frozen=True)
class Schedule:
    """A schedule of a task tree's steps on performers.

    Attributes
    ----------
    slots : tuple of Slot
        One per step, in plan order.
    makespan : float
        When the last step ends (0 for no steps).
    critical_path : float
        The longest chain of dependent steps: a lower bound on the makespan.
    lower_bound : float
        The largest of ``critical_path``, the work of the busiest performer
        on the steps only it may do, and all the work over all performers.
    dependencies : tuple of (int, int)
        ``(i, j)``: step ``j`` starts after step ``i`` ends (plan numbers, from 1).
    performers : tuple of str
        The performers, in the order their lanes are drawn.
    method : str
        ``"exact"`` (exhaustive search) or ``"list"`` (list scheduling; also for
        few steps when its schedule already meets the lower bound).
    optimal : bool
        Whether the makespan is proven optimal (exact search done, or the
        lower bound met).
    """

    slots: tuple[Slot, ...]
    makespan: float
    critical_path: float
    lower_bound: float
    dependencies: tuple[tuple[int, int], ...]
    performers: tuple[str, ...]
    method: str
    optimal: bool
    sequential: float = 0.0
    """The sum of the durations: the makespan of doing one step after another."""

    def lane(self, performer: str) -> tuple[Slot, ...]:
        """The slots of ``performer``, by start time."""
        return tuple(
            sorted(
                (s for s in self.slots if s.performer == performer), key=lambda s: (s.start, s.step)
            )
        )

    def to_json(self) -> dict:
        return {
            "makespan": self.makespan,
            "critical_path": self.critical_path,
            "lower_bound": self.lower_bound,
            "sequential": self.sequential,
            "method": self.method,
            "optimal": self.optimal,
            "performers": list(self.performers),
            "dependencies": [list(p) for p in self.dependencies],
            "steps": [s.to_json() for s in self.slots],
        }

    @classmethod
    def from_json(cls, d: dict) -> Schedule:
        """The schedule of :meth:`to_json` (as a recording keeps it)."""
        slots = tuple(
            Slot(
                int(x["step"]),
                int(x["unit"]),
                x["motion"],
                x["performer"],
                float(x["start"]),
                float(x["end"]),
            )
            for x in d["steps"]
        )
        return cls(
            slots,
            float(d["makespan"]),
            float(d["critical_path"]),
            float(d["lower_bound"]),
            tuple((int(i), int(j)) for i, j in d["dependencies"]),
            tuple(d["performers"]),
            d["method"],
            bool(d["optimal"]),
            float(d.get("sequential", 0.0)),
        )

    def text(self) -> str:
        """The schedule as a table, as ``foonlogic schedule`` prints it."""
        how = (
            "exhaustive search: optimal"
            if self.method == "exact" and self.optimal
            else "list scheduling: "
            + (
                "optimal (meets the lower bound)"
                if self.optimal
                else f"heuristic, at most {_pct_over(self)} above the lower bound"
            )
        )
        lines = [
            f"schedule: {len(self.slots)} step(s) on {len(self.performers)} performer(s), "
            f"makespan {seconds(self.makespan)} s (critical path {seconds(self.critical_path)} s, "
            f"one after another {seconds(self.sequential)} s; {how})",
            f"  {'step':>4}  {'performer':<12} {'start':>8} {'end':>8}  motion",
        ]
        for s in sorted(self.slots, key=lambda s: (s.start, s.step)):
            start, end = seconds(s.start), seconds(s.end)
            lines.append(f"  {s.step:>4}  {s.performer:<12} {start:>8} {end:>8}  {s.motion}")
        return "\n".join(lines)


def seconds(x: float) -> str:
    """Seconds as a schedule prints them: ``12`` or ``2.5``."""
    return f"{x:.4g}" if x != int(x) else str(int(x))


def _pct_over(s: Schedule) -> str:
    if s.lower_bound <= 0:
        return "0%"
    return f"{100 * (s.makespan / s.lower_bound - 1):.3g}%"


# -- durations ----------------------------------------------------------------


def duration_function(durations, steps: Sequence[Step]) -> Callable[[int, str], float]:
    """``durations`` as :func:`schedule` takes them, as a function ``(i, performer) -> seconds``
    (``i`` from 0): a mapping from motion to seconds, ``duration(i, step, performer)``, one
    number, or None for :data:`DEFAULT_DURATION`."""
    if durations is None:
        return lambda i, p: DEFAULT_DURATION
    if isinstance(durations, (int, float)):
        value = float(durations)
        return lambda i, p: value
    if isinstance(durations, Mapping):
        return lambda i, p: float(durations.get(steps[i].motion, DEFAULT_DURATION))
    return lambda i, p: float(durations(i, steps[i], p))


def plan_durations(
    kb: KnowledgeBase,
    tree: TaskTree,
    profiles: Mapping[str, str | None] | None = None,
    *,
    default: float = DEFAULT_DURATION,
) -> Callable[[int, Step, str], float]:
    """Durations of ``tree``'s steps per performer, from profiles and the FOON's times.

    ``profiles`` maps each performer to its profile's name (None: the
    FOON's times only); a performer it does not name uses the FOON's
    times.  Asks Prolog once per profile.

    Returns
    -------
    callable
        ``duration(i, step, performer)`` in seconds, for :func:`schedule`.
    """
    from .weights import unit_durations

    units = [s.unit for s in tree.steps]
    table: dict[str | None, list[float | None]] = {}

    def of(profile: str | None) -> list[float | None]:
        if profile not in table:
            table[profile] = unit_durations(kb, units, profile) if units else []
        return table[profile]

    profiles = dict(profiles or {})
    for p in set(profiles.values()):
        of(p)

    def duration(i: int, step: Step, performer: str) -> float:
        d = of(profiles.get(performer))[i]
        return default if d is None else d

    return duration


# -- the scheduler ----------------------------------------------------------------


def critical_path(n: int, deps: Iterable[tuple[int, int]], duration: Sequence[float]) -> float:
    """The longest path through the dependency graph, a step weighing its duration."""
    succ: list[list[int]] = [[] for _ in range(n)]
    for i, j in deps:
        succ[i].append(j)
    tail = [0.0] * n
    for i in range(n - 1, -1, -1):  # dependencies point forward
        tail[i] = duration[i] + max((tail[j] for j in succ[i]), default=0.0)
    return max(tail, default=0.0)


def _fixed_slots(fixed, steps: Sequence[Step], now: float) -> dict[int, tuple[str, float, float]]:
    out: dict[int, tuple[str, float, float]] = {}
    for number, (p, s, f) in (fixed or {}).items():
        if not 1 <= int(number) <= len(steps):
            raise ValueError(f"fixed step {number}: the plan has {len(steps)} step(s)")
        if not (math.isfinite(s) and math.isfinite(f) and s <= f):
            raise ValueError(f"fixed step {number}: start {s!r} and end {f!r} are not an interval")
        out[int(number) - 1] = (str(p), float(s), float(f))
    if not math.isfinite(now):
        raise ValueError(f"now is a finite time, not {now!r}")
    return out


def schedule(
    tree: TaskTree | Sequence[Step],
    *,
    kitchen: Iterable[Node | Unlimited] = (),
    durations=None,
    performers: Mapping[int, Sequence[str]] | Sequence[str] | None = None,
    rules: Sequence[DependencyRule] | None = None,
    level: int | None = None,
    exact_max: int = EXACT_MAX,
    node_limit: int = 200_000,
    fixed: Mapping[int, tuple[str, float, float]] | None = None,
    now: float = 0.0,
    deps: Iterable[tuple[int, int]] | None = None,
) -> Schedule:
    """Schedule the steps of ``tree`` on performers, steps without dependencies in parallel.

    Parameters
    ----------
    tree : TaskTree or sequence of Step
        The plan, in an executable order.
    kitchen : iterable of Node or Unlimited
        What the kitchen holds at the start (its objects pass to no step;
        :func:`~foonlogic.execution.plan_kitchen` gives it for a tree).
    durations : mapping, callable, number or None
        Seconds per step: a mapping from motion to seconds, a function
        ``duration(i, step, performer)`` (``i`` from 0; see
        :func:`plan_durations`), one number for every step, or None for
        :data:`DEFAULT_DURATION`.
    performers : mapping or sequence, optional
        Who may do each step: a mapping from the step's plan number (from
        1) to performer names, or one sequence of names for every step (a
        pool).  Default: each step's planned ``performer``.
    rules : sequence of DependencyRule, optional
        Dependency rules (default :data:`DEPENDENCY_RULES`).
    level : int, optional
        The level at which objects are compared (default: the tree's, else 3).
    exact_max : int
        Search exhaustively (optimal) up to this many steps to place
        (those not ``fixed``); list scheduling above.
    node_limit : int
        Most search nodes of the exhaustive search (it then keeps the best
        found and says it is not proven optimal).
    fixed : mapping, optional
        Steps already done or running: plan number (from 1) to
        ``(performer, start, end)``.  They keep their slots; the others
        are placed around them.
    now : float
        No step that is not ``fixed`` starts before this time (the clock of
        a re-plan).
    deps : iterable of (int, int), optional
        The dependencies as 0-based pairs, when known already (``rules``
        are then not asked).

    Returns
    -------
    Schedule
        Optimal (``method`` ``exact``) among the schedules that keep
        ``fixed`` and start nothing else before ``now``, when it had at most
        ``exact_max`` steps to place.

    Raises
    ------
    ValueError
        For a step with no performer, a negative or non-finite duration,
        a rule's bad pair, or a fixed step that is not one of the plan's.
    """
    steps = tuple(tree.steps if isinstance(tree, TaskTree) else tree)
    if level is None:
        level = tree.level if isinstance(tree, TaskTree) else 3
    n = len(steps)
    pinned = _fixed_slots(fixed, steps, now)
    if isinstance(performers, Mapping):
        eligible = [tuple(performers.get(i + 1) or (steps[i].performer,)) for i in range(n)]
    elif performers is not None:
        pool = tuple(performers)
        if not pool:
            raise ValueError("the pool of performers is empty")
        eligible = [pool] * n
    else:
        eligible = [(s.performer,) for s in steps]
    eligible = [tuple(dict.fromkeys(ps)) for ps in eligible]
    fn = duration_function(durations, steps)
    dur: list[dict[str, float]] = []
    for i in range(n):
        if i in pinned:
            p, s, f = pinned[i]
            eligible[i] = (p,)
            dur.append({p: f - s})
            continue
        row = {}
        for p in eligible[i]:
            d = fn(i, p)
            if not (d >= 0 and math.isfinite(d)):
                raise ValueError(
                    f"step {i + 1} ({steps[i].motion}) by {p}: a duration is a "
                    f"finite number of seconds, 0 or more, not {d!r}"
                )
            row[p] = float(d)
        dur.append(row)
    if deps is None:
        pairs = dependencies(steps, kitchen, level, rules=rules)
    else:
        pairs = {(int(i), int(j)) for i, j in deps}
        bad = next(((i, j) for i, j in pairs if not 0 <= i < j < n), None)
        if bad is not None:
            raise ValueError(
                f"dependency {bad}: a dependency is (i, j) with i < j, two steps of the plan's {n}"
            )
    preds: list[list[int]] = [[] for _ in range(n)]
    succ: list[list[int]] = [[] for _ in range(n)]
    for i, j in sorted(pairs):
        preds[j].append(i)
        succ[i].append(j)
    mindur = [min(dur[i].values()) for i in range(n)]
    tail = [0.0] * n
    for i in range(n - 1, -1, -1):
        tail[i] = mindur[i] + max((tail[j] for j in succ[i] if j not in pinned), default=0.0)
    head = [0.0] * n
    fixed_end = max((f for _, _, f in pinned.values()), default=0.0)
    cp = fixed_end
    for i in range(n):
        if i in pinned:
            continue
        head[i] = max(
            now,
            max(
                (pinned[p][2] if p in pinned else head[p] + mindur[p] for p in preds[i]),
                default=now,
            ),
        )
        cp = max(cp, head[i] + tail[i])
    names = tuple(dict.fromkeys(p for ps in eligible for p in ps))
    avail = {p: now for p in names}
    for p, _, f in pinned.values():
        avail[p] = max(avail[p], f)
    only: dict[str, float] = {}
    for i in range(n):
        if i not in pinned and len(eligible[i]) == 1:
            p = eligible[i][0]
            only[p] = only.get(p, avail[p]) + mindur[i]
    free = [i for i in range(n) if i not in pinned]
    work = ((sum(avail.values()) + sum(mindur[i] for i in free)) / len(names)) if free else 0.0
    lower = max(cp, max(only.values(), default=0.0), work)
    start, end, who = list_schedule(n, preds, succ, eligible, dur, tail, pinned, now)
    span = max(end, default=0.0)
    method, optimal = "list", span <= lower + 1e-9
    if len(free) <= exact_max and not optimal:
        (span, (start, end, who)), complete = exact_schedule(
            n,
            preds,
            succ,
            eligible,
            dur,
            mindur,
            tail,
            (span, (start, end, who)),
            node_limit,
            pinned,
            now,
        )
        method, optimal = "exact", complete or span <= lower + 1e-9
    slots = tuple(
        Slot(i + 1, steps[i].unit, steps[i].motion, who[i], start[i], end[i]) for i in range(n)
    )
    return Schedule(
        slots,
        span,
        cp,
        lower,
        tuple((i + 1, j + 1) for i, j in sorted(pairs)),
        names,
        method,
        optimal,
        sum(dur[i][who[i]] for i in range(n)),
    )


# The Gantt chart is drawn in foonlogic/viz/schedule_plot.py (matplotlib, imported when used).
from .viz.schedule_plot import plot_schedule  # noqa: E402
