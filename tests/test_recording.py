"""Run recordings: what execute() logs to a .rrd file, read back with the rerun SDK.

Every check reads the file back (foonlogic.recordings, built on rerun's
RrdReader) or hands it to `rerun rrd verify`; no viewer is started.
"""

from __future__ import annotations

import itertools
import shutil
import subprocess
import sys
from dataclasses import replace
from datetime import datetime, timezone
from pathlib import Path

import pytest
import rerun as rr

from foonlogic.errors import FoonPathError
from foonlogic.execution import (
    AbortPolicy,
    HandOverPolicy,
    RetryPolicy,
    SimulatedRobot,
    execute,
    make_policy,
)
from foonlogic.model import TaskTree
from foonlogic.recordings import RecordingError, new_log_path, read_recording, read_report
from foonlogic.viz.rerun import APPLICATION_ID, file_recording, motion_node_id, object_node_id

sys.path.insert(0, str(Path(__file__).resolve().parent))
from toy_plans import KITCHEN, KNIFE, SWEET, Scripted, juice_tree  # noqa: E402

RERUN = shutil.which("rerun", path=str(Path(sys.executable).parent)) or shutil.which("rerun")


def rrd_verify(path: Path) -> subprocess.CompletedProcess:
    assert RERUN, "the rerun executable comes with rerun-sdk"
    return subprocess.run(
        [RERUN, "rrd", "verify", str(path)],
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
        timeout=120,
    )


def fixed_clock():
    ticks = itertools.count()
    return lambda: 1_800_000_000.0 + next(ticks)


def run_recorded(path: Path, tree: TaskTree | None = None, **kwargs):
    kwargs.setdefault("robot", SimulatedRobot(3))
    kwargs.setdefault("clock", fixed_clock())
    kwargs.setdefault(
        "properties", {"sources": ["kb/examples/juice.txt"], "robot": "toy-arm", "seed": 3}
    )
    with file_recording(path, name="test run") as rec:
        return execute(tree or juice_tree(), KITCHEN, recording=rec, **kwargs)


def table(report):
    return [(s.step, s.motion, s.performer, s.attempts, s.outcome) for s in report.steps]


def test_read_back_matches_the_execution(tmp_path):
    path = tmp_path / "run.rrd"
    report = run_recorded(path, policy=make_policy("retry", 5))
    back = read_recording(path)
    assert back.application_id == APPLICATION_ID
    assert back.report == report
    assert table(back.report) == table(report)
    assert [t for s in back.report.steps for t in s.tries] == [
        t for s in report.steps for t in s.tries
    ]
    assert back.to_json() == {**report.to_json(), "recording": str(path)}
    assert rrd_verify(path).returncode == 0


def test_read_back_has_the_plan_and_the_kitchen(tmp_path):
    path = tmp_path / "run.rrd"
    tree = juice_tree()
    run_recorded(path, tree)
    back = read_recording(path)
    assert back.tree.steps == tree.steps and back.tree.goal == tree.goal
    assert set(back.kitchen) == set(KITCHEN)


def test_exactly_m_human_steps_without_handovers(tmp_path):
    tree = juice_tree(rates=(1.0, 1.0, 1.0, 1.0), performers=("human", "robot", "human", "robot"))
    path = tmp_path / "run.rrd"
    run_recorded(path, tree)
    back = read_report(path)
    assert back.decisions == ()
    assert sum(s.performer == "human" for s in back.steps) == tree.human_steps == 2
    assert [s.performer for s in back.steps] == [s.performer for s in tree.steps]


def test_the_graph_has_every_unit_and_object(tmp_path):
    tree = juice_tree()
    path = tmp_path / "run.rrd"
    run_recorded(path, tree)
    back = read_recording(path)
    motions = {motion_node_id(i, s) for i, s in enumerate(tree.steps, start=1)}
    objects = {object_node_id(n) for s in tree.steps for n in (*s.inputs, *s.outputs)}
    assert set(back.graph_nodes) == motions | objects
    assert all(f"unit {s.unit} " in motion_node_id(i, s) for i, s in enumerate(tree.steps, start=1))
    n_edges = sum(len(s.inputs) + len(s.outputs) for s in tree.steps)
    assert len(back.graph_edges) == n_edges
    for i, s in enumerate(tree.steps, start=1):
        for n in s.inputs:
            assert (object_node_id(n), motion_node_id(i, s)) in back.graph_edges
        for n in s.outputs:
            assert (motion_node_id(i, s), object_node_id(n)) in back.graph_edges


def test_recording_properties(tmp_path):
    path = tmp_path / "run.rrd"
    tree = juice_tree()
    run_recorded(path, tree, policy=make_policy("human", 2))
    props = read_recording(path).properties
    assert props["sources"] == ["kb/examples/juice.txt"]
    assert props["goal"] == str(SWEET)
    assert props["robot"] == "toy-arm"
    assert props["human_steps"] == tree.human_steps == 1
    assert props["seed"] == 3
    assert (props["policy"], props["retries"]) == ("human", 2)


def test_blueprint_and_logs_are_in_the_file(tmp_path):
    path = tmp_path / "run.rrd"
    report = run_recorded(path, juice_tree(rates=(1.0, 1.0, 1.0, 1.0)))
    back = read_recording(path)
    assert back.has_blueprint and back.timeline == "step"
    assert set(back.views) == {
        ("Graph", "Task tree", "tree"),
        ("2D", "Kitchen", "kitchen/space"),
        ("TextLog", "Steps and decisions", "log"),
        ("TimeSeries", "Success probability", "metrics/probability"),
        ("TimeSeries", "Attempts", "metrics/attempts"),
        ("TextDocument", "Inventory", "kitchen/inventory"),
        ("TextDocument", "Result", "summary"),
        ("Dataframe", "Attempts table", "execution"),
    }
    assert back.log[0].startswith("plan for glass [mixed]")
    assert back.log[-1] == "run done"
    assert sum("starts attempt" in line for line in back.log) == len(report.steps)
    # one inventory at the start and one after each done step, the last holding the goal
    assert len(back.inventories) == 1 + len(report.steps)
    assert "| glass **(new)** | mixed | orange juice, sugar |" in back.inventories[-1]


def test_same_seed_same_log_contents(tmp_path):
    a, b = tmp_path / "a.rrd", tmp_path / "b.rrd"
    run_recorded(a, robot=SimulatedRobot(11), policy=RetryPolicy(6))
    run_recorded(b, robot=SimulatedRobot(11), policy=RetryPolicy(6))
    ra, rb = read_recording(a), read_recording(b)
    assert ra.recording_id != rb.recording_id
    assert ra.report == rb.report
    assert ra.attempts == rb.attempts
    assert ra.log == rb.log and ra.inventories == rb.inventories
    assert ra.properties == rb.properties


def test_retry_then_succeed_is_logged(tmp_path):
    path = tmp_path / "run.rrd"
    report = run_recorded(path, robot=Scripted(["failed", "done"]), policy=RetryPolicy(1))
    back = read_recording(path)
    assert back.report.status == "done"
    assert table(back.report)[0] == (1, "cut", "robot", 2, "done")
    assert [(d.step, d.action, d.reason) for d in back.report.decisions] == [
        (1, "retry", "retry 1 of 1")
    ]
    assert any(line.startswith("policy: step 1 (cut): retry") for line in back.log)
    assert back.report == report


def test_handover_is_logged(tmp_path):
    path = tmp_path / "run.rrd"
    report = run_recorded(
        path, juice_tree(rates=(0.0, 1.0, 1.0, 1.0)), policy=HandOverPolicy(retries=0)
    )
    back = read_report(path)
    assert back == report
    cut = back.steps[0]
    assert (cut.planned_performer, cut.performer, cut.attempts) == ("robot", "human", 2)
    assert [(d.action, d.to) for d in back.decisions] == [("handover", "human")]
    # M was 1; the hand-over makes a second human step, and the log says why
    assert sum(s.performer == "human" for s in back.steps) == 2


def test_abort_leaves_a_valid_recording_and_what_is_left(tmp_path):
    path = tmp_path / "run.rrd"
    report = run_recorded(path, robot=Scripted(["done", "failed"]), policy=AbortPolicy())
    assert report.status == "aborted"
    assert rrd_verify(path).returncode == 0
    back = read_report(path)
    assert back.status == "aborted" and back.reason == report.reason
    assert [(s.step, s.motion, s.why) for s in back.left] == [
        (3, "pour", "failed"),
        (4, "mix", "not reached"),
    ]
    assert back.made == report.made and len(back.made) == 2
    assert back.left == report.left


@pytest.mark.parametrize(
    "exc", [RuntimeError("arm fault"), KeyboardInterrupt()], ids=["exception", "ctrl-c"]
)
def test_interrupted_run_leaves_a_valid_recording(tmp_path, exc):
    path = tmp_path / "run.rrd"
    with pytest.raises(type(exc)):
        run_recorded(path, robot=Scripted([], raise_at=3, exc=exc))
    result = rrd_verify(path)
    assert result.returncode == 0, result.stderr
    back = read_report(path)
    assert back.status == "interrupted"
    assert back.reason == (
        "RuntimeError: arm fault"
        if isinstance(exc, RuntimeError)
        else "interrupted by the user (Ctrl-C)"
    )
    assert table(back) == [
        (1, "cut", "robot", 1, "done"),
        (2, "squeeze", "human", 1, "done"),
        (3, "pour", "robot", 1, "interrupted"),
    ]
    assert [(s.step, s.why) for s in back.left] == [(3, "interrupted"), (4, "not reached")]


def test_recording_cut_short_reads_as_incomplete(tmp_path):
    from foonlogic.execution.kitchen import Kitchen
    from foonlogic.viz.rerun import RunRecorder

    tree = juice_tree()
    path = tmp_path / "cut.rrd"
    with file_recording(path) as rec:
        RunRecorder(rec, tree, clock=fixed_clock()).begin(
            Kitchen(KITCHEN), {"goal": "x"}, [0.5] * 4
        )
    back = read_report(path)
    assert back.status == "incomplete" and back.steps == ()
    assert [s.step for s in back.left] == [1, 2, 3, 4]


def test_not_a_recording(tmp_path):
    with pytest.raises(FoonPathError, match="no such recording"):
        read_recording(tmp_path / "none.rrd")
    junk = tmp_path / "junk.rrd"
    junk.write_bytes(b"this is not rerun data at all" * 10)
    with pytest.raises(RecordingError, match="junk.rrd"):
        read_recording(junk)
    other = tmp_path / "other.rrd"
    with file_recording(other) as rec:
        rec.log("points", rr.Points2D([[0, 0]]))
    with pytest.raises(RecordingError, match="not a foonlogic run recording"):
        read_recording(other)


def test_new_log_path_never_overwrites(tmp_path):
    now = datetime(2026, 5, 4, 3, 2, 1, tzinfo=timezone.utc)
    first = new_log_path(SWEET, tmp_path / "logs", now=now)
    second = new_log_path(SWEET, tmp_path / "logs", now=now)
    assert first.name == "glass-20260504T030201Z.rrd"
    assert second.name == "glass-20260504T030201Z-2.rrd"
    assert first.exists() and second.exists()
    assert (
        new_log_path("orange juice / fresh?", tmp_path, now=now).name
        == "orange_juice_fresh-20260504T030201Z.rrd"
    )


def test_a_failing_recording_does_not_hide_the_error(tmp_path, monkeypatch):
    from foonlogic.viz.rerun import RunRecorder

    def broken(self, *args):
        raise OSError("disk full")

    monkeypatch.setattr(RunRecorder, "attempt", broken)
    path = tmp_path / "run.rrd"
    with pytest.raises(OSError, match="disk full"):
        run_recorded(path)
    assert rrd_verify(path).returncode == 0
    back = read_report(path)
    assert back.status == "interrupted" and back.reason == "OSError: disk full"


def _colors_at(path: Path, entity: str, step: int) -> list[tuple[int, int, int]]:
    """The Points2D colours logged at ``entity`` on ``step``, read with rerun's RrdReader."""
    from rerun.chunk import RrdReader

    out = []
    for chunk in RrdReader(path).stream():
        if chunk.entity_path != entity:
            continue
        batch = chunk.to_record_batch()
        names = batch.schema.names
        if "step" not in names or "Points2D:colors" not in names:
            continue
        steps = batch.column(names.index("step")).to_pylist()
        colors = batch.column(names.index("Points2D:colors")).to_pylist()
        out += [
            tuple((c >> s) & 255 for s in (24, 16, 8))
            for t, cs in zip(steps, colors, strict=True)
            if t == step
            for c in cs
        ]
    return out


def test_spatial_view_highlights_active_and_passive_objects(tmp_path):
    from foonlogic.viz.rerun import COLORS

    path = tmp_path / "run.rrd"
    tree = juice_tree(rates=(1.0, 1.0, 1.0, 1.0))
    cut, *rest = tree.steps
    tree = replace(tree, steps=(replace(cut, active=(KNIFE,)), *rest))  # the knife moves
    run_recorded(path, tree)
    assert read_recording(path).tree.steps == tree.steps  # the plan keeps what moves
    entity = lambda label: str(rr.new_entity_path(["kitchen", "space", "objects", label]))  # noqa: E731
    assert COLORS["active"] in _colors_at(path, entity("knife"), 1)
    assert COLORS["passive"] in _colors_at(path, entity("orange"), 1)
    assert COLORS["active"] not in _colors_at(path, entity("glass"), 1)
    assert COLORS["made"] in _colors_at(path, entity("glass"), 4)  # the mix makes the goal


def test_failed_human_attempts_at_the_plans_rate_are_recorded(tmp_path):
    from foonlogic.execution import ScriptedHuman

    tree = juice_tree(rates=(1.0, 0.25, 1.0, 1.0))  # the human squeezes at 0.25
    squeeze = tree.steps[1]
    tree = replace(
        tree,
        steps=(tree.steps[0], replace(squeeze, human_rate=0.25, robot_rate=0.9), *tree.steps[2:]),
    )
    path = tmp_path / "run.rrd"
    report = run_recorded(path, tree, human=ScriptedHuman(None, 4), policy=RetryPolicy(30))
    back = read_recording(path)
    assert back.report == report and back.tree.steps == tree.steps
    human = [(a.step, a.outcome) for a in back.attempts if a.performer == "human"]
    assert len(human) > 1 and human[-1] == (2, "done")
    assert set(human[:-1]) == {(2, "failed")}
    assert [d.action for d in back.report.decisions] == ["retry"] * (len(human) - 1)
    assert (
        sum("human attempt" in line and "squeeze failed" in line for line in back.log)
        == len(human) - 1
    )
