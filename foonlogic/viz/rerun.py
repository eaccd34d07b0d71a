"""Log an execution to a rerun recording, and open recordings to write.

:class:`RunRecorder` is what :func:`foonlogic.execution.execute` uses when
given a ``recording``; it never creates or owns a global recording.  The
layout of a recording (entity paths, timelines, properties, blueprint)
is described in ``docs/recordings.md``; :mod:`foonlogic.recordings` reads
it back.

Timelines: ``step`` (a sequence: 0 is the plan before any step, ``i`` the
``i``-th step of the plan) and ``time`` (wall clock).  Everything about
the plan itself is static.

Examples
--------
>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "x.rrd"
>>> with file_recording(path) as rec:
...     rec.log("log", rr.TextLog("hello"))
>>> path.stat().st_size > 0
True
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import uuid
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import rerun as rr
import rerun.blueprint as rrb

from ..errors import FoonError
from ..model import Node, Step, TaskTree

if TYPE_CHECKING:
    from ..execution.executors import Instruction
    from ..execution.kitchen import Kitchen
    from ..execution.policy import Decision
    from ..execution.runner import ExecutionReport

__all__ = [
    "APPLICATION_ID",
    "PROPERTY",
    "COLORS",
    "RunRecorder",
    "default_blueprint",
    "lane_path",
    "file_recording",
    "motion_node_id",
    "object_node_id",
    "kitchen_layout",
    "step_json",
    "close_recording",
    "optimize_recording",
    "RecordingFlushError",
]

APPLICATION_ID = "foonlogic_run"
"""The rerun application id of every foonlogic run recording."""

PROPERTY = "foonlogic"
"""The name of the recording property that holds the run's settings."""

COLORS: dict[str, tuple[int, int, int]] = {
    "robot": (76, 114, 176),  # planned, for the robot
    "human": (221, 132, 82),  # planned, for the human
    "running": (236, 196, 40),
    "done": (85, 168, 104),
    "failed": (196, 78, 82),
    "skipped": (150, 150, 150),
    "interrupted": (129, 114, 179),
    "absent": (205, 205, 205),  # an object not (yet) in the kitchen
    "present": (140, 190, 230),  # an object in the kitchen
    "active": (214, 39, 40),  # moves in the current step
    "passive": (31, 119, 180),  # is acted on in the current step
    "made": (44, 160, 44),  # just made by the current step
}
"""Colours of graph nodes and kitchen objects by performer and status."""


def motion_node_id(index: int, step: Step) -> str:
    """The graph node id of the ``index``-th step's motion node."""
    return f"step {index}: unit {step.unit} {step.motion}"


def object_node_id(node: Node, level: int = 3) -> str:
    """The graph node id of an object node (its text at ``level``)."""
    return f"object: {node.at_level(level)}"


def default_blueprint(lanes: Sequence[str] | None = None) -> rrb.Blueprint:
    """The viewer layout of a run: tree and kitchen left, log, figures and tables right.

    With ``lanes`` (the performers of a concurrent run) a third column
    shows one time series per performer (``lanes/<performer>``: the step
    it works on, planned and actual) and the plan beside what happened,
    and the time panel shows the simulated ``clock``.
    """
    columns: list[Any] = [
        rrb.Vertical(
            rrb.GraphView(origin="tree", name="Task tree"),
            rrb.Spatial2DView(origin="kitchen/space", name="Kitchen"),
            row_shares=[3, 2],
        ),
        rrb.Vertical(
            rrb.TextLogView(origin="log", name="Steps and decisions"),
            rrb.TimeSeriesView(origin="metrics/probability", name="Success probability"),
            rrb.TimeSeriesView(origin="metrics/attempts", name="Attempts"),
            rrb.Tabs(
                rrb.TextDocumentView(origin="kitchen/inventory", name="Inventory"),
                rrb.TextDocumentView(origin="summary", name="Result"),
                rrb.DataframeView(origin="execution", name="Attempts table"),
            ),
            row_shares=[3, 2, 1, 3],
        ),
    ]
    if lanes:
        columns.append(
            rrb.Vertical(
                *(rrb.TimeSeriesView(origin=lane_path(p), name=f"lane: {p}") for p in lanes),
                rrb.Tabs(
                    rrb.TextDocumentView(origin="schedule/summary", name="Plan vs what happened"),
                    rrb.DataframeView(origin="lanes", name="Lanes table"),
                ),
            )
        )
    return rrb.Blueprint(
        rrb.Horizontal(*columns, column_shares=[3, 2, 2] if lanes else [3, 2]),
        rrb.TimePanel(timeline="clock" if lanes else "step"),
    )


def lane_path(performer: str, *parts: str) -> str:
    """The entity path of ``performer``'s lane (names may hold spaces)."""
    return rr.new_entity_path(["lanes", performer, *parts])


@contextmanager
def file_recording(
    path: os.PathLike | str, *, name: str | None = None, blueprint: rrb.Blueprint | None = None
) -> Iterator[rr.RecordingStream]:
    """A new recording stream (not global) written to ``path``, closed on exit.

    The file is flushed and finished (footer included) however the block
    ends, also by an exception or ``KeyboardInterrupt``.

    Parameters
    ----------
    path : path-like
        The ``.rrd`` file to write (its folder must exist).
    name : str, optional
        The recording's name shown by the viewer.
    blueprint : rerun.blueprint.Blueprint, optional
        The default layout (:func:`default_blueprint` by default).
    """
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
    rec.save(os.fspath(path), default_blueprint=blueprint or default_blueprint())
    try:
        if name:
            rec.send_recording_name(name)
        yield rec
    finally:
        close_recording(rec)
    optimize_recording(path)  # only after a block that ended normally


class RecordingFlushError(FoonError):
    """A recording's data could not all be delivered (e.g. a live viewer was unreachable)."""


def close_recording(rec: rr.RecordingStream) -> None:
    """Flush ``rec`` and close its sinks, so that its file is complete.

    The sinks are closed even when flushing fails.

    Raises
    ------
    RecordingFlushError
        If the flush failed (a file sink still got what was logged before:
        rerun writes to each sink on its own).
    """
    try:
        rec.flush()
    except RuntimeError as exc:
        rr.disconnect(rec)
        raise RecordingFlushError(f"the recording could not be flushed: {exc}") from exc
    rr.disconnect(rec)


def optimize_recording(path: os.PathLike | str, *, timeout: float = 60.0) -> bool:
    """Rewrite the finished recording at ``path`` with its chunks merged; True if it was.

    A run's recorder flushes after every attempt, so that a killed run keeps
    every step before it; each flush writes the pending rows of every entity
    as chunks of their own (a tea run: 633 chunks, 1.37 MB), and reading the
    file back costs per chunk (36 ms a file for :func:`foonlogic.recordings.read_attempts`).
    When a run has ended, ``rerun rrd optimize`` (the CLI that ships with
    rerun-sdk) merges them (28 chunks, 110 KiB, read in 5.4 ms). The result
    replaces the file only if it is a regular file (not a link, a FIFO or a
    device) and the tool succeeded; otherwise the file is left as it was
    and False is returned: the recording is complete either way.
    """
    import shutil
    import subprocess

    p = Path(path)
    if p.is_symlink() or not p.is_file():
        return False
    exe = shutil.which("rerun", path=str(Path(sys.executable).parent)) or shutil.which("rerun")
    if exe is None:
        return False
    tmp = p.with_name(f".{p.name}.{os.getpid()}.tmp")
    env = dict(os.environ, RERUN_ANALYTICS="0")  # nothing leaves the machine
    try:
        done = subprocess.run(
            [exe, "rrd", "optimize", str(p), "-o", str(tmp)],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            timeout=timeout,
            env=env,
            check=False,
        )
        if done.returncode != 0 or not tmp.is_file() or tmp.stat().st_size == 0:
            return False
        os.chmod(tmp, p.stat().st_mode & 0o7777)
        os.replace(tmp, p)
        return True
    except (OSError, subprocess.SubprocessError):
        return False
    finally:
        try:
            tmp.unlink()
        except FileNotFoundError:
            pass


def kitchen_layout(labels) -> dict[str, tuple[float, float]]:
    """Deterministic 2D positions for object labels: a grid in sorted order."""
    names = sorted(set(labels))
    cols = max(1, math.ceil(math.sqrt(len(names))))
    return {
        label: (float(i % cols) * 2.0 + 1.0, float(i // cols) * 2.0 + 1.0)
        for i, label in enumerate(names)
    }


def step_json(step: Step) -> dict:
    """Every field of ``step`` as JSON (nodes in their canonical form)."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(step):
        value = getattr(step, f.name)
        if isinstance(value, tuple) and all(isinstance(v, Node) for v in value):
            value = [v.to_json() for v in value]
        out[f.name] = value
    return out


def _json(value: Any) -> str:
    return json.dumps(value, ensure_ascii=False, sort_keys=True)


def _inventory_markdown(title: str, kitchen: Kitchen, added=(), removed=()) -> str:
    lines = [f"## {title}", "", "| object | states | ingredients |", "|---|---|---|"]
    fresh = set(added)
    for node in kitchen.nodes:
        mark = " **(new)**" if node in fresh else ""
        states = ", ".join(str(s) for s in node.states)
        lines.append(f"| {node.label}{mark} | {states} | {', '.join(node.ingredients)} |")
    if removed:
        lines += ["", "Changed and gone: " + "; ".join(str(n) for n in removed)]
    return "\n".join(lines) + "\n"


class RunRecorder:
    """Logs one execution of ``tree`` to ``recording``.

    The runner calls :meth:`begin`, then per attempt :meth:`step_started`
    and :meth:`attempt`, :meth:`decision` after a failure,
    :meth:`kitchen_changed` after a done step and :meth:`finish` at the end.

    Parameters
    ----------
    recording : rerun.RecordingStream
        Where to log (owned by the caller).
    tree : TaskTree
        The plan being executed.
    clock : callable
        Wall-clock seconds for the ``time`` timeline.
    """

    def __init__(self, recording: rr.RecordingStream, tree: TaskTree, clock: Callable[[], float]):
        self.rec = recording
        self.tree = tree
        self.clock = clock
        self.level = tree.level
        self.seq = 0
        self.planned = 1.0
        self.index = 0
        self.status: dict[int, str] = {}
        self.running: set[int] = set()  # steps under way besides ``running`` (parallel)
        self.performer = {i: s.performer for i, s in enumerate(tree.steps, start=1)}
        labels = {n.label for s in tree.steps for n in (*s.inputs, *s.outputs)}
        self._labels = labels
        self.layout: dict[str, tuple[float, float]] = {}
        self._object_ids: list[str] = []
        self._object_nodes: dict[str, Node] = {}
        self._motion_ids = [motion_node_id(i, s) for i, s in enumerate(tree.steps, start=1)]

    # -- helpers -------------------------------------------------------------

    def _at(self, index: int) -> None:
        self.index = index
        self.rec.set_time("step", sequence=index)
        self.rec.set_time("time", timestamp=self.clock())

    def _next_seq(self) -> int:
        self.seq += 1
        return self.seq

    def _flush(self) -> None:
        """Hand what was logged to the file now: a killed run keeps every step before it."""
        try:
            self.rec.flush()
        except RuntimeError:  # a live viewer that went away; close_recording reports it
            pass

    def _log_text(self, text: str, level: str = "INFO") -> None:
        self.rec.log("log", rr.TextLog(text, level=level))

    def _graph(self, kitchen: Kitchen, running: int | None = None) -> None:
        labels, colors = [], []
        under_way = self.running | ({running} if running is not None else set())
        for i, step in enumerate(self.tree.steps, start=1):
            status = "running" if i in under_way else self.status.get(i, "planned")
            who = self.performer[i]
            colors.append(
                COLORS[who]
                if status == "planned" and who in COLORS
                else COLORS.get(status, COLORS["robot"])
            )
            labels.append(f"{i}. {step.motion}\n{who}: {status}")
        involved = {
            object_node_id(n, self.level) for k in under_way for n in self.tree.steps[k - 1].inputs
        }
        for oid in self._object_ids:
            node = self._object_nodes[oid]
            if oid in involved:
                colors.append(COLORS["running"])
            else:
                colors.append(COLORS["present"] if kitchen.has(node) else COLORS["absent"])
            labels.append(str(node))
        self.rec.log("tree", rr.GraphNodes.from_fields(labels=labels, colors=colors))

    def _space(self, kitchen: Kitchen, step: Step | None = None, made=()) -> None:
        present = kitchen.labels()
        active = {n.label for n in step.moving_inputs} if step is not None else set()
        inputs = {n.label for n in step.inputs} if step is not None else set()
        made_labels = {n.label for n in made}
        texts: dict[str, str] = {}
        for node in kitchen.nodes:
            texts[node.label] = "; ".join(filter(None, [texts.get(node.label), str(node)]))
        for label, (x, y) in self.layout.items():
            path = rr.new_entity_path(["kitchen", "space", "objects", label])
            if label not in present and label not in inputs:
                self.rec.log(path, rr.Clear(recursive=False))
                continue
            if label in made_labels:
                color, radius = COLORS["made"], 0.45
            elif label in inputs and label in active:
                color, radius = COLORS["active"], 0.45
            elif label in inputs:
                color, radius = COLORS["passive"], 0.45
            else:
                color, radius = COLORS["present"], 0.3
            self.rec.log(
                path,
                rr.Points2D(
                    [[x, y]],
                    labels=[texts.get(label, label)],
                    colors=[color],
                    radii=[radius],
                    show_labels=True,
                ),
            )
        movers = [self.layout[a] for a in sorted(active & inputs) if a in self.layout]
        targets = [self.layout[p] for p in sorted(inputs - active) if p in self.layout]
        if step is not None and movers and targets:
            origins = [m for m in movers for _ in targets]
            vectors = [(t[0] - m[0], t[1] - m[1]) for m in movers for t in targets]
            self.rec.log(
                "kitchen/space/motion",
                rr.Arrows2D(origins=origins, vectors=vectors, colors=[COLORS["active"]]),
            )
        else:
            self.rec.log("kitchen/space/motion", rr.Clear(recursive=False))

    # -- the run -------------------------------------------------------------

    def begin(self, kitchen: Kitchen, properties: Mapping[str, Any], probabilities) -> None:
        """Log the plan (static), the properties and the state before step 1."""
        rec, tree = self.rec, self.tree
        props = {k: v for k, v in properties.items() if v is not None}
        rec.send_property(PROPERTY, rr.AnyValues(**props))
        rec.log(
            "plan",
            rr.AnyValues(
                goal=_json(tree.goal.to_json()),
                steps=[_json(step_json(s)) for s in tree.steps],
                kitchen=[_json(n.to_json()) for n in kitchen.nodes],
                level=tree.level,
                human_steps=tree.human_steps,
                method=tree.method,
                success_probability=float(tree.success_probability),
                probabilities=[float(p) for p in probabilities],
            ),
            static=True,
        )
        # The tree as a graph: object and motion nodes, edges input -> motion -> output.
        objects: dict[str, Node] = {}
        edges: list[tuple[str, str]] = []
        for i, step in enumerate(tree.steps, start=1):
            mid = self._motion_ids[i - 1]
            for n in step.inputs:
                objects.setdefault(object_node_id(n, self.level), n)
                edges.append((object_node_id(n, self.level), mid))
            for n in step.outputs:
                objects.setdefault(object_node_id(n, self.level), n)
                edges.append((mid, object_node_id(n, self.level)))
        self._object_ids = sorted(objects)
        self._object_nodes = objects
        goal_id = object_node_id(tree.goal, self.level)
        ids = [*self._motion_ids, *self._object_ids]
        radii = [14.0] * len(self._motion_ids) + [
            16.0 if oid == goal_id else 8.0 for oid in self._object_ids
        ]
        rec.log(
            "tree",
            rr.GraphNodes(ids, radii=radii),
            rr.GraphEdges(edges, graph_type="directed"),
            static=True,
        )
        # Series styles and the kitchen counter are static too.
        rec.log(
            "metrics/probability/planned",
            rr.SeriesLines(colors=[COLORS["robot"]], names="planned success"),
            static=True,
        )
        rec.log(
            "metrics/probability/remaining",
            rr.SeriesLines(colors=[COLORS["done"]], names="remaining plan"),
            static=True,
        )
        rec.log(
            "metrics/attempts",
            rr.SeriesPoints(
                colors=[COLORS["human"]], names="attempts", markers="circle", marker_sizes=4.0
            ),
            static=True,
        )
        self.layout = kitchen_layout(self._labels | kitchen.labels())
        xs = [p[0] for p in self.layout.values()] or [1.0]
        ys = [p[1] for p in self.layout.values()] or [1.0]
        rec.log(
            "kitchen/space/counter",
            rr.Boxes2D(
                mins=[0.0, 0.0],
                sizes=[max(xs) + 1.0, max(ys) + 1.0],
                colors=[(90, 90, 90)],
                labels=["counter"],
            ),
            static=True,
        )
        self._at(0)
        planned = self.planned = math.prod(probabilities)
        rec.log("metrics/probability/planned", rr.Scalars(planned))
        rec.log("metrics/probability/remaining", rr.Scalars(planned))
        self._graph(kitchen)
        self._space(kitchen)
        rec.log(
            "kitchen/inventory",
            rr.TextDocument(
                _inventory_markdown("Kitchen at the start", kitchen), media_type="text/markdown"
            ),
        )
        who = ", ".join(
            f"{w}: {sum(1 for p in self.performer.values() if p == w)}"
            for w in sorted(set(self.performer.values()))
        )
        self._log_text(
            f"plan for {tree.goal}: {len(tree.steps)} steps ({who}); planned success {planned:.4g}"
        )
        self._flush()

    def step_started(self, instruction: Instruction, kitchen: Kitchen, remaining: float) -> None:
        """Log that ``instruction``'s performer starts an attempt."""
        self._at(instruction.index)
        self.performer[instruction.index] = instruction.performer
        self._graph(kitchen, running=instruction.index)
        self._space(kitchen, instruction.step)
        self._log_text(
            f"step {instruction.index}/{instruction.total}: {instruction.performer} "
            f"starts attempt {instruction.attempt}: {instruction.line()}"
        )

    def attempt(
        self,
        instruction: Instruction,
        outcome: str,
        remaining: float,
        attempts: int,
        **columns: Any,
    ) -> None:
        """Log the outcome of an attempt (one row of ``execution/attempts``; ``columns``
        are more of its fields, as ``start`` and ``end`` of a concurrent run)."""
        i, step = instruction.index, instruction.step
        self._at(i)
        self.status[i] = outcome
        self.rec.log(
            "execution/attempts",
            rr.AnyValues(
                seq=self._next_seq(),
                step=i,
                unit=step.unit,
                motion=step.motion,
                performer=instruction.performer,
                attempt=instruction.attempt,
                outcome=outcome,
                **columns,
            ),
        )
        self.rec.log("metrics/probability/planned", rr.Scalars(self.planned))
        self.rec.log("metrics/probability/remaining", rr.Scalars(remaining))
        self.rec.log("metrics/attempts", rr.Scalars(float(attempts)))
        level = {"done": "INFO", "skipped": "WARN"}.get(outcome, "ERROR")
        self._log_text(
            f"step {i}/{instruction.total}: {instruction.performer} attempt "
            f"{instruction.attempt}: {step.motion} {outcome}",
            level,
        )
        self._flush()

    def decision(self, decision: Decision, step: Step) -> None:
        """Log a failure policy's decision (one row of ``execution/decisions``)."""
        self._at(decision.step)
        fields: dict[str, Any] = dict(
            seq=self._next_seq(),
            step=decision.step,
            performer=decision.performer,
            attempt=decision.attempt,
            action=decision.action,
            reason=decision.reason,
        )
        if decision.to:
            fields["to"] = decision.to
            self.performer[decision.step] = decision.to
        self.rec.log("execution/decisions", rr.AnyValues(**fields))
        self._log_text(
            f"policy: step {decision.step} ({step.motion}): {decision.action}"
            f"{' to the ' + decision.to if decision.to else ''}: {decision.reason}",
            "WARN" if decision.action != "abort" else "ERROR",
        )

    def kitchen_changed(self, index: int, step: Step, kitchen: Kitchen, added, removed) -> None:
        """Log the kitchen after step ``index`` was done."""
        self._at(index)
        self._graph(kitchen)
        self._space(kitchen, step, made=added)
        self.rec.log(
            "kitchen/inventory",
            rr.TextDocument(
                _inventory_markdown(
                    f"Kitchen after step {index} ({step.motion})", kitchen, added, removed
                ),
                media_type="text/markdown",
            ),
        )
        self._flush()

    def finish(self, report: ExecutionReport) -> None:
        """Log the end of the run: its result row, a summary table and a last log line."""
        rec = self.rec
        self._at(max(self.index, 0))
        fields: dict[str, Any] = dict(
            status=report.status,
            goal_made=report.goal_made,
            left=[_json(s.to_json()) for s in report.left],
        )
        if report.reason:
            fields["reason"] = report.reason
        rec.log("execution/result", rr.AnyValues(**fields))
        lines = [f"## {report.status}: {self.tree.goal}", ""]
        if report.reason:
            lines += [report.reason, ""]
        lines += ["| step | motion | performer | attempts | outcome |", "|---|---|---|---|---|"]
        for s in report.steps:
            who = s.performer + (f" (planned: {s.planned_performer})" if s.handed_over else "")
            lines.append(f"| {s.step} | {s.motion} | {who} | {s.attempts} | {s.outcome} |")
        if report.left:
            lines += [
                "",
                "Left: " + "; ".join(f"{s.step}. {s.motion} ({s.why})" for s in report.left),
            ]
        rec.log("summary", rr.TextDocument("\n".join(lines) + "\n", media_type="text/markdown"))
        self._log_text(
            f"run {report.status}" + (f": {report.reason}" if report.reason else ""),
            "INFO" if report.status == "done" else "ERROR",
        )
