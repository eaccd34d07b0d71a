"""A finished run's recording is optimized (chunks merged) and reads back the same.

The recorder flushes after every attempt (a killed run keeps its steps), so
a finished file is rewritten with ``rerun rrd optimize``
(:func:`foonlogic.viz.rerun.optimize_recording`); only regular files are,
and a failure leaves the file as it was.
"""

from __future__ import annotations

import os
import shutil

import pytest

from foonlogic.learn import simulate_runs
from foonlogic.model import Node, State, Step, TaskTree
from foonlogic.recordings import read_attempts, read_recording
from foonlogic.viz.rerun import optimize_recording


def _chunks(path) -> int:
    from rerun.chunk import RrdReader

    return sum(1 for _ in RrdReader(path).stream())


def _tree() -> tuple[TaskTree, list[Node]]:
    node = lambda i: Node("dough", (State(f"stage {i}"),))  # noqa: E731
    steps = tuple(
        Step(i + 1, m, (node(i),), (node(i + 1),), 0.5)
        for i, m in enumerate(["pour", "stir", "knead", "roll"])
    )
    return TaskTree(node(4), steps, 0.5**4), [node(0)]


@pytest.fixture
def recording(tmp_path):
    """A simulated run's recording (simulate_runs writes through file_recording: optimized)."""
    tree, kitchen = _tree()
    (path,) = simulate_runs([tree], kitchen, {i: 0.4 for i in range(1, 5)}, 1, tmp_path, seed=5)
    return path


def test_a_finished_run_is_optimized_and_reads_back_the_same(recording, tmp_path, monkeypatch):
    # the same seeded run written without optimizing, as a killed run's file is left
    import foonlogic.viz.rerun as viz

    monkeypatch.setattr(viz, "optimize_recording", lambda path, **kw: False)
    tree, kitchen = _tree()
    raw_dir = tmp_path / "raw"
    raw_dir.mkdir()
    (raw,) = simulate_runs([tree], kitchen, {i: 0.4 for i in range(1, 5)}, 1, raw_dir, seed=5)
    monkeypatch.undo()
    assert _chunks(recording) * 3 < _chunks(raw)  # merged
    assert recording.stat().st_size < raw.stat().st_size
    got, want = read_attempts(recording), read_attempts(raw)
    assert (got.steps, got.attempts, got.properties) == (want.steps, want.attempts, want.properties)
    assert read_recording(recording).report == read_recording(raw).report
    assert optimize_recording(recording)  # optimizing again is harmless
    again = read_attempts(recording)
    assert (again.steps, again.attempts) == (got.steps, got.attempts)


def test_only_regular_files_are_rewritten(recording, tmp_path):
    link = tmp_path / "link.rrd"
    link.symlink_to(recording)
    before = recording.read_bytes()
    assert not optimize_recording(link)  # a link is not renamed over
    assert link.is_symlink() and recording.read_bytes() == before
    fifo = tmp_path / "pipe.rrd"
    os.mkfifo(fifo)
    assert not optimize_recording(fifo)  # never opened: no reader would block
    assert fifo.exists() and not fifo.is_file()
    assert not optimize_recording(tmp_path / "missing.rrd")


def test_a_failing_optimizer_leaves_the_file_as_it_was(recording, tmp_path, monkeypatch):
    fake = tmp_path / "bin"
    fake.mkdir()
    tool = fake / "rerun"
    tool.write_text("#!/bin/sh\nexit 3\n")
    tool.chmod(0o755)
    monkeypatch.setattr(shutil, "which", lambda name, path=None: str(tool))
    before = recording.read_bytes()
    assert not optimize_recording(recording)
    assert recording.read_bytes() == before
    assert [p.name for p in recording.parent.iterdir() if p.name.startswith(".")] == []
