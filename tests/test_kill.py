"""Kill tests: SIGKILL, SIGTERM and SIGHUP during `merge -o`, `--cache` and `execute --log`.

Each command runs in a subprocess (on the bridge of ``FOONLOGIC_ENGINE``)
and gets the signal while it writes: for files, the moment its temporary
file ``.NAME.PID.tmp`` appears; for a recording, while the run waits at
an ``--interactive`` prompt after its first step.  What must hold:

- no corrupt output: a file is its old content or the whole new one;
- SIGTERM and SIGHUP are handled (exit 128 + signal, no temporary file
  left, a complete recording with status ``interrupted``);
- after SIGKILL the next run removes the stale temporary file, and a
  recording reads back as ``incomplete`` with its first step and a note;
- two runs given one ``--log`` never both write it.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from foonlogic import KnowledgeBase
from foonlogic.kb import EXAMPLES
from foonlogic.recordings import NO_END, read_recording

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_recording import rrd_verify  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
WEIGHTED = EXAMPLES / "weighted"
SIGNALS = ["SIGKILL", "SIGTERM", "SIGHUP"]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory) -> Path:
    """A FOON of 2,000 units (big enough that writing it takes a moment)."""
    path = tmp_path_factory.mktemp("synthetic") / "synthetic.txt"
    subprocess.run(
        [
            sys.executable,
            str(ROOT / "benchmarks" / "gen_synthetic.py"),
            "--units",
            "2000",
            "--seed",
            "7",
            "-o",
            str(path),
        ],
        check=True,
        capture_output=True,
        env=ENV,
        timeout=300,
    )
    return path


@pytest.fixture(scope="module")
def merged(synthetic, tmp_path_factory) -> str:
    """What ``merge synthetic -o`` writes when nothing stops it."""
    out = tmp_path_factory.mktemp("reference") / "reference.txt"
    _run("merge", str(synthetic), "-o", str(out))
    return out.read_text(encoding="utf-8")


def _popen(*argv, **kw) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "foonlogic", *argv],
        env=ENV,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        **kw,
    )


def _run(*argv) -> subprocess.CompletedProcess:
    run = subprocess.run(
        [sys.executable, "-m", "foonlogic", *argv],
        env=ENV,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    return run


def _temps(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def _signal_when(proc: subprocess.Popen, ready, signame: str, what: str) -> tuple[int, str]:
    """Send ``signame`` to ``proc`` as soon as ``ready()``; its exit status and stderr."""
    deadline = time.monotonic() + 300
    while not ready():
        if proc.poll() is not None:
            err = proc.stderr.read().decode(errors="replace")
            pytest.fail(f"the command ended before {what} (status {proc.returncode}): {err}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"no {what} within 300 s")
        time.sleep(0.002)
    proc.send_signal(getattr(signal, signame))
    try:
        status = proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    return status, proc.stderr.read().decode(errors="replace")


def _check_status(signame: str, status: int, err: str) -> None:
    signum = int(getattr(signal, signame))
    if signame == "SIGKILL":
        assert status == -signum
    else:  # handled: a clean end, one line
        assert status == 128 + signum, err
        assert f"stopped by {signame}" in err and "Traceback" not in err


@pytest.mark.parametrize("signame", SIGNALS)
def test_signal_during_merge_output(tmp_path, synthetic, merged, signame):
    out = tmp_path / "out.txt"
    out.write_text("the old universal FOON\n")
    proc = _popen("merge", str(synthetic), "-o", str(out))
    temp = tmp_path / f".out.txt.{proc.pid}.tmp"
    status, err = _signal_when(proc, temp.exists, signame, "the temporary file")
    _check_status(signame, status, err)
    assert out.read_text(encoding="utf-8") in ("the old universal FOON\n", merged)  # never half
    if signame != "SIGKILL":
        assert _temps(tmp_path) == []
    _run("merge", str(synthetic), "-o", str(out))  # the next run
    assert out.read_text(encoding="utf-8") == merged
    assert _temps(tmp_path) == []


@pytest.mark.parametrize("signame", SIGNALS)
def test_signal_while_writing_the_cache(tmp_path, synthetic, signame):
    cache = tmp_path / "cache"
    proc = _popen("stats", str(synthetic), "--cache", str(cache))

    def writing() -> bool:
        return cache.is_dir() and any(p.name.endswith(f".{proc.pid}.tmp") for p in cache.iterdir())

    status, err = _signal_when(proc, writing, signame, "the cache's temporary file")
    _check_status(signame, status, err)
    if signame != "SIGKILL":
        assert _temps(cache) == []
    for entry in cache.iterdir():  # a cache file there is whole: it loads
        if entry.suffix == ".cache":
            with KnowledgeBase() as kb:
                assert kb.load_cached([synthetic], entry) == "cache"
                assert len(kb) == 2000
    _run("stats", str(synthetic), "--cache", str(cache))  # the next run
    assert _temps(cache) == []
    [made] = [p for p in cache.iterdir() if p.suffix == ".cache"]
    with KnowledgeBase() as kb:
        assert kb.load_cached([synthetic], made) == "cache" and len(kb) == 2000


def _interactive_run(log: Path) -> tuple[subprocess.Popen, bytearray]:
    """``execute --interactive`` of the 3-step mashed potato, M = 2: the robot washes, then
    the run waits for the human's answer on step 2; its stdout collects in the buffer."""
    proc = _popen(
        "execute",
        "--foon",
        str(WEIGHTED),
        "--goal",
        str(WEIGHTED / "mashed_potato_goal.json"),
        "--kitchen",
        str(WEIGHTED / "mashed_potato_kitchen.json"),
        "--human-steps",
        "2",
        "--interactive",
        "--seed",
        "1",
        "--log",
        str(log),
        stdin=subprocess.PIPE,
    )
    seen = bytearray()

    def pump() -> None:
        while chunk := proc.stdout.read1(4096):
            seen.extend(chunk)

    threading.Thread(target=pump, daemon=True).start()
    return proc, seen


@pytest.mark.parametrize("signame", SIGNALS)
def test_signal_at_an_interactive_prompt_leaves_a_readable_recording(tmp_path, signame):
    log = tmp_path / "run.rrd"
    proc, seen = _interactive_run(log)
    status, err = _signal_when(
        proc, lambda: b"done / failed / skip" in seen, signame, "the prompt of step 2"
    )
    _check_status(signame, status, err)
    rec = read_recording(log)  # readable, plan and first step included
    assert [(s.step, s.motion, s.outcome) for s in rec.report.steps][:1] == [(1, "wash", "done")]
    assert rec.tree.steps and len(rec.tree.steps) == 3
    if signame == "SIGKILL":
        assert rec.report.status == "incomplete"
        assert "killed" in rec.report.reason and rec.notes == (NO_END,)
        summary = _run("log", "summary", str(log))
        assert f"note: {NO_END}" in summary.stdout and "incomplete" in summary.stdout
        assert "RerunWarning" not in summary.stderr and "site-packages" not in summary.stderr
    else:
        assert rrd_verify(log).returncode == 0  # complete, footer and all
        assert rec.report.status == "interrupted" and rec.notes == ()
        assert rec.report.reason == f"stopped by {signame}"
        assert [s.outcome for s in rec.report.steps] == ["done", "interrupted"]
        assert f"the recording of this run is at {log}" in err
    assert _temps(tmp_path) == []


def test_two_runs_on_one_log_never_both_write_it(tmp_path):
    log = tmp_path / "same.rrd"
    argv = [
        "execute",
        "--foon",
        str(WEIGHTED),
        "--goal",
        str(WEIGHTED / "mashed_potato_goal.json"),
        "--kitchen",
        str(WEIGHTED / "mashed_potato_kitchen.json"),
        "--seed",
        "2",
        "--log",
        str(log),
    ]
    runs = [_popen(*argv) for _ in range(2)]
    results = [
        (p.wait(timeout=600), p.stdout.read().decode(), p.stderr.read().decode()) for p in runs
    ]
    statuses = sorted(r[0] for r in results)
    assert statuses == [0, 1], results
    [(_, out, _)] = [r for r in results if r[0] == 0]
    [(_, _, err)] = [r for r in results if r[0] == 1]
    assert f"recording: {log}" in out
    assert f"{log} exists; a recording never overwrites a file" in err and "Traceback" not in err
    assert rrd_verify(log).returncode == 0
    assert read_recording(log).report.status == "done"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["same.rrd"]
