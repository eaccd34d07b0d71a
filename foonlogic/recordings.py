"""Read a run recording (``.rrd``) back with the rerun SDK.

:func:`read_recording` opens a file written through
:class:`foonlogic.viz.rerun.RunRecorder` and rebuilds, from the logged
data alone (no side file), the plan, the recording properties, the task
tree graph, every attempt and decision, and the
:class:`~foonlogic.execution.ExecutionReport`, whose ``to_json()`` has
the shape ``foonlogic execute --json`` prints.  A recording cut short
(the process was killed by SIGKILL, the machine stopped) reads back with
status ``incomplete``, every step up to the last one recorded (the
recorder flushes after each step), and a note in
:attr:`Recording.notes`; rerun's own warnings about the missing end of
the file become that note.  New recordings are named and claimed by
:mod:`foonlogic.log_files` (:func:`new_log_path`,
:func:`claim_log_path`, re-exported here).

Examples
--------
>>> from foonlogic.model import Node, State, Step, TaskTree
>>> from foonlogic.execution import execute, SimulatedRobot
>>> from foonlogic.viz.rerun import file_recording
>>> import tempfile, pathlib
>>> tea, sweet = Node("tea", (State("plain"),)), Node("tea", (State("sweet"),))
>>> tree = TaskTree(sweet, (Step(1, "stir", (tea,), (sweet,), 1.0),))
>>> path = new_log_path(sweet, pathlib.Path(tempfile.mkdtemp()))
>>> with file_recording(path) as rec:
...     report = execute(tree, [tea], robot=SimulatedRobot(0), recording=rec)
>>> back = read_recording(path)
>>> back.report.status, [(s.motion, s.performer, s.attempts, s.outcome) for s in back.report.steps]
('done', [('stir', 'robot', 1, 'done')])
>>> back.report == report
True
"""

from __future__ import annotations

import json
import os
import warnings
from dataclasses import dataclass, field, fields
from pathlib import Path

from .errors import FoonPathError
from .execution.policy import Decision
from .execution.runner import AttemptRecord, ExecutionReport, LeftStep, StepRecord, made_by
from .execution.timing import Replan, Timing
from .log_files import (
    RecordingError,
    RecordingExistsError,
    claim_log_path,
    new_log_path,
)
from .model import Node, Step, TaskTree
from .recording_rows import many as _many
from .recording_rows import merged as _merged
from .recording_rows import one as _one
from .recording_rows import ordered as _ordered
from .recording_rows import read_rows as _rows
from .schedule import Schedule, Slot

__all__ = [
    "Recording",
    "RecordingError",
    "RecordingExistsError",
    "read_recording",
    "read_report",
    "new_log_path",
    "claim_log_path",
    "LIST_PROPERTIES",
    "NO_END",
    "AttemptLog",
    "read_attempts",
    "Lane",
    "LaneEntry",
]

LIST_PROPERTIES = frozenset({"sources"})
"""Recording properties that are lists even when they hold one value."""


@dataclass(frozen=True)
class Recording:
    """A run recording as read back.

    Attributes
    ----------
    path : str
        The file read.
    application_id, recording_id : str
        The rerun ids of the recording.
    properties : dict
        The run's recording properties (goal, sources, robot, M, seed, ...).
    tree : TaskTree
        The plan that was executed.
    kitchen : tuple of Node
        The kitchen at the start.
    graph_nodes : tuple of str
        The node ids of the task tree graph.
    graph_edges : tuple of (str, str)
        Its directed edges.
    attempts : tuple of AttemptRecord
        Every attempt, in order.
    report : ExecutionReport
        The outcome, rebuilt from the attempts, decisions and result logged.
    has_blueprint : bool
        Whether the file holds a blueprint (the default viewer layout).
    inventories : tuple of str
        The kitchen inventory documents (markdown), in step order.
    log : tuple of str
        The text log, in order.
    views : tuple of (str, str, str)
        The blueprint's views as ``(kind, name, origin)``, sorted.
    timeline : str or None
        The timeline the blueprint's time panel shows.
    notes : tuple of str
        What a reader should know about the file: that it has no end (the
        process writing it was killed), and rerun's own warnings.
    """

    path: str
    application_id: str
    recording_id: str
    properties: dict = field(compare=False)
    tree: TaskTree
    kitchen: tuple[Node, ...]
    graph_nodes: tuple[str, ...]
    graph_edges: tuple[tuple[str, str], ...]
    attempts: tuple[AttemptRecord, ...]
    report: ExecutionReport
    has_blueprint: bool = False
    inventories: tuple[str, ...] = ()
    log: tuple[str, ...] = ()
    views: tuple[tuple[str, str, str], ...] = ()
    timeline: str | None = None
    notes: tuple[str, ...] = field(default=(), compare=False)
    lanes: tuple[Lane, ...] = ()

    def to_json(self) -> dict:
        """The report as ``foonlogic execute --json`` prints it."""
        return self.report.to_json()


@dataclass(frozen=True)
class LaneEntry:
    """One attempt on a performer's lane of a concurrent run: when it ran, and when the plan
    in force as it started said it would."""

    step: int
    unit: int
    motion: str
    attempt: int
    outcome: str
    start: float
    end: float
    planned_start: float
    planned_end: float


@dataclass(frozen=True)
class Lane:
    """A performer's lane of a concurrent run as recorded (``/lanes/<performer>/...``).

    ``entries`` are its attempts by start; ``planned`` its slots in the
    first schedule.
    """

    performer: str
    entries: tuple[LaneEntry, ...]
    planned: tuple[Slot, ...]


def _attempt(r: dict) -> AttemptRecord:
    start, end = _one(r, "start"), _one(r, "end")
    return AttemptRecord(
        int(_one(r, "step")),
        _one(r, "performer"),
        int(_one(r, "attempt")),
        _one(r, "outcome"),
        None if start is None else float(start),
        None if end is None else float(end),
    )


def _timing(rows: dict, attempts: tuple[AttemptRecord, ...]) -> Timing | None:
    """A concurrent run's :class:`~foonlogic.execution.Timing` (None for a run step by step)."""
    plan = _merged(rows.get("/schedule/plan", []))
    if "schedule" not in plan:
        return None
    first = Schedule.from_json(json.loads(_one(plan, "schedule")))
    replans = tuple(
        Replan(
            float(_one(r, "time")),
            tuple(int(x) for x in _many(r, "moved")),
            _one(r, "reason", ""),
            Schedule.from_json(json.loads(_one(r, "schedule"))),
        )
        for r in sorted(
            _ordered(rows.get("/schedule/replans", [])), key=lambda r: _one(r, "seq", 0)
        )
    )
    result = _ordered(rows.get("/schedule/result", []))
    lanes = _many(result[-1], "lanes") if result else _many(plan, "lanes")
    lanes = list(dict.fromkeys([*lanes, *(a.performer for a in attempts)]))
    ends = [a.end for a in attempts if a.end is not None]
    return Timing(first, replans, max(ends, default=0.0), tuple(lanes))


def _lanes(rows: dict, timing: Timing | None) -> tuple[Lane, ...]:
    if timing is None:
        return ()
    entries: dict[str, list[LaneEntry]] = {p: [] for p in timing.performers}
    for entity, entity_rows in rows.items():
        if not (entity.startswith("/lanes/") and entity.endswith("/attempts")):
            continue
        for r in _ordered(entity_rows):
            entries.setdefault(_one(r, "performer"), []).append(
                LaneEntry(
                    int(_one(r, "step")),
                    int(_one(r, "unit")),
                    _one(r, "motion"),
                    int(_one(r, "attempt")),
                    _one(r, "outcome"),
                    float(_one(r, "start")),
                    float(_one(r, "end")),
                    float(_one(r, "planned_start")),
                    float(_one(r, "planned_end")),
                )
            )
    return tuple(
        Lane(p, tuple(sorted(v, key=lambda e: (e.start, e.step))), timing.planned.lane(p))
        for p, v in entries.items()
    )


def _properties(rows: dict) -> dict:
    """The run's properties (``/__properties/foonlogic``): a value, or a list where one is kept."""
    properties = {}
    for key, value in _merged(rows.get("/__properties/foonlogic", [])).items():
        if key.startswith("@"):
            continue
        values = value if isinstance(value, list) else [value]
        properties[key] = values if key in LIST_PROPERTIES or len(values) != 1 else values[0]
    return properties


def read_recording(path: os.PathLike | str) -> Recording:
    """Read the run recording at ``path`` back.

    Raises
    ------
    FoonPathError
        If there is no such file.
    RecordingError
        If the file is not a rerun recording, or not one of a foonlogic run.
    """
    from rerun.chunk import RrdReader

    path = Path(path)
    if not path.is_file():
        raise FoonPathError(str(path), f"no such recording: {path}")
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            reader = RrdReader(path)
        notes = _notes(caught)
        stores = reader.recordings()
        if not stores:
            raise RecordingError(f"{path}: the file holds no recording")
        rows = _rows(reader)
        blueprints = reader.blueprints()
        blueprint = _rows(reader, blueprints[0]) if blueprints else {}
    except RecordingError:
        raise
    except (OSError, ValueError, RuntimeError) as exc:
        raise RecordingError(f"{path}: not a readable rerun recording ({exc})") from exc
    plan = _merged(rows.get("/plan", []))
    if "steps" not in plan and "goal" not in plan:
        raise RecordingError(f"{path}: not a foonlogic run recording (it has no plan)")

    def nodes(values) -> tuple[Node, ...]:
        return tuple(Node.from_json(json.loads(v)) for v in values)

    steps = tuple(_step(json.loads(s)) for s in _many(plan, "steps"))
    goal = Node.from_json(json.loads(_one(plan, "goal")))
    level = int(_one(plan, "level", 3))
    tree = TaskTree(
        goal,
        steps,
        float(_one(plan, "success_probability", 0.0)),
        int(_one(plan, "human_steps", 0)),
        True,
        (),
        level,
        _one(plan, "method", "optimal"),
    )
    kitchen = nodes(_many(plan, "kitchen"))

    properties = _properties(rows)

    graph = _merged(rows.get("/tree", []))
    graph_nodes = tuple(_many(graph, "GraphNodes:node_ids"))
    graph_edges = tuple((e["first"], e["second"]) for e in _many(graph, "GraphEdges:edges"))

    attempt_rows = sorted(
        _ordered(rows.get("/execution/attempts", [])), key=lambda r: _one(r, "seq", 0)
    )
    attempts = tuple(_attempt(r) for r in attempt_rows)
    decision_rows = sorted(
        _ordered(rows.get("/execution/decisions", [])), key=lambda r: _one(r, "seq", 0)
    )
    decisions = tuple(
        Decision(
            _one(r, "action"),
            _one(r, "reason", ""),
            _one(r, "to"),
            int(_one(r, "step")),
            _one(r, "performer", ""),
            int(_one(r, "attempt", 0)),
        )
        for r in decision_rows
    )

    records = _step_records(steps, attempts)
    result_rows = _ordered(rows.get("/execution/result", []))
    if result_rows:
        result = result_rows[-1]
        status = _one(result, "status")
        reason = _one(result, "reason", "")
        goal_made = bool(_one(result, "goal_made", False))
        left = tuple(LeftStep(**json.loads(s)) for s in _many(result, "left"))
    else:
        status, goal_made = "incomplete", False
        reason = "the recording ends before the run did"
        if notes and notes[0] == NO_END:
            reason += " (the process was killed)"
        done = {r.step for r in records if r.outcome == "done"}
        left = tuple(
            LeftStep(i, s.unit, s.motion, s.performer, "not reached")
            for i, s in enumerate(steps, start=1)
            if i not in done
        )
    timing = _timing(rows, attempts)
    report = ExecutionReport(
        goal=goal,
        status=status,
        reason=reason,
        steps=records,
        decisions=decisions,
        made=made_by(steps, records, kitchen, level),
        left=left,
        human_steps=tree.human_steps,
        goal_made=goal_made,
        recording=str(path),
        timing=timing,
    )
    inventories = tuple(
        _one(r, "TextDocument:text", "") for r in _ordered(rows.get("/kitchen/inventory", []))
    )
    log = tuple(_one(r, "TextLog:text", "") for r in _ordered(rows.get("/log", [])))
    views = tuple(
        sorted(
            (
                _one(r, "ViewBlueprint:class_identifier"),
                _one(r, "ViewBlueprint:display_name", ""),
                _one(r, "ViewBlueprint:space_origin", ""),
            )
            for entity, entity_rows in blueprint.items()
            if entity.startswith("/view/")
            for r in entity_rows
            if "ViewBlueprint:class_identifier" in r
        )
    )
    timeline = next(
        (
            _one(r, "TimePanelBlueprint:timeline")
            for r in blueprint.get("/time_panel", [])
            if "TimePanelBlueprint:timeline" in r
        ),
        None,
    )
    store = stores[0]
    return Recording(
        str(path),
        store.application_id,
        store.recording_id,
        properties,
        tree,
        kitchen,
        graph_nodes,
        graph_edges,
        attempts,
        report,
        bool(blueprint),
        inventories,
        log,
        views,
        timeline,
        notes,
        _lanes(rows, timing),
    )


NO_END = (
    "the file has no end: the process writing it was killed (SIGKILL, a crash, a power "
    "cut); it holds every step recorded up to then"
)
"""The note of a recording without rerun's footer."""


def _notes(caught) -> tuple[str, ...]:
    """Rerun's warnings on opening a file as notes for a user (no source paths)."""
    notes: list[str] = []
    for w in caught:
        text = str(w.message)
        if "no footer" in text or "legacy format" in text:
            if NO_END not in notes:
                notes.insert(0, NO_END)
        else:
            notes.append(text.split(". ")[0])
    return tuple(notes)


@dataclass(frozen=True)
class AttemptLog:
    """What a run recording says about attempts: the plan's steps and every attempt.

    The light read-back of :func:`read_attempts`, made for learning
    success rates from many recordings (:mod:`foonlogic.learn`).

    Attributes
    ----------
    path : str
        The file read.
    properties : dict
        The run's recording properties (goal, robot, seed, ...).
    steps : tuple of Step
        The plan's steps, in plan order (attempt ``step`` ``i`` is ``steps[i - 1]``).
    attempts : tuple of AttemptRecord
        Every attempt, in order.
    """

    path: str
    properties: dict = field(compare=False)
    steps: tuple[Step, ...]
    attempts: tuple[AttemptRecord, ...]


def read_attempts(path: os.PathLike | str) -> AttemptLog:
    """Read only the plan, the properties and the attempts of the recording at ``path``.

    Several times faster than :func:`read_recording` (about 5 ms a file):
    the other entities (graph, kitchen, blueprint) are filtered out by
    the rerun SDK before they are decoded.

    Raises
    ------
    FoonPathError
        If there is no such file.
    RecordingError
        If the file is not a rerun recording of a foonlogic run, or an
        attempt names a step the plan does not have.
    """
    from rerun.chunk import RrdReader

    path = Path(path)
    if not path.is_file():
        raise FoonPathError(str(path), f"no such recording: {path}")
    try:
        reader = RrdReader(path)
        if not reader.recordings():
            raise RecordingError(f"{path}: the file holds no recording")
        rows = _rows(reader, content=["/plan", "/execution/attempts", "/__properties/**"])
    except RecordingError:
        raise
    except (OSError, ValueError, RuntimeError) as exc:
        raise RecordingError(f"{path}: not a readable rerun recording ({exc})") from exc
    plan = _merged(rows.get("/plan", []))
    if "steps" not in plan:
        raise RecordingError(f"{path}: not a foonlogic run recording (it has no plan)")
    try:
        steps = tuple(_step(json.loads(s)) for s in _many(plan, "steps"))
        attempt_rows = sorted(
            _ordered(rows.get("/execution/attempts", [])), key=lambda r: _one(r, "seq", 0)
        )
        attempts = tuple(_attempt(r) for r in attempt_rows)
    except (KeyError, TypeError, ValueError) as exc:
        raise RecordingError(f"{path}: a damaged plan or attempt row ({exc})") from exc
    for a in attempts:
        if not 1 <= a.step <= len(steps):
            raise RecordingError(
                f"{path}: an attempt at step {a.step}, but the plan has {len(steps)} step(s)"
            )
    properties = _properties(rows)
    return AttemptLog(str(path), properties, steps, attempts)


def read_report(path: os.PathLike | str) -> ExecutionReport:
    """The :class:`~foonlogic.execution.ExecutionReport` of the recording at ``path``."""
    return read_recording(path).report


def _step(d: dict) -> Step:
    known = {f.name for f in fields(Step)}
    extra = {
        k: v
        for k, v in d.items()
        if k in known
        and k not in ("unit", "motion", "inputs", "outputs", "success_rate", "performer")
    }
    if "active" in extra:
        extra["active"] = tuple(Node.from_json(n) for n in extra["active"])
    return Step(
        int(d["unit"]),
        d["motion"],
        tuple(Node.from_json(n) for n in d["inputs"]),
        tuple(Node.from_json(n) for n in d["outputs"]),
        float(d["success_rate"]),
        d.get("performer", "robot"),
        **extra,
    )


def _step_records(
    steps: tuple[Step, ...], attempts: tuple[AttemptRecord, ...]
) -> tuple[StepRecord, ...]:
    order: list[int] = []
    tries: dict[int, list[AttemptRecord]] = {}
    for a in attempts:
        if a.step not in tries:
            order.append(a.step)
            tries[a.step] = []
        tries[a.step].append(a)
    if attempts and all(a.start is not None for a in attempts):  # a concurrent run
        order.sort(key=lambda i: (tries[i][-1].start, i))
    out = []
    for i in order:
        step = steps[i - 1]
        last = tries[i][-1]
        out.append(
            StepRecord(
                i,
                step.unit,
                step.motion,
                step.performer,
                last.performer,
                len(tries[i]),
                last.outcome,
                tuple(tries[i]),
            )
        )
    return tuple(out)
