"""The execute, run, replay and log commands, run in-process through foonlogic.cli.main.

No test starts a viewer: replay is checked where there is no display
(it prints how) and with --print-command.
"""

from __future__ import annotations

import argparse
import io
import json
import sys
from pathlib import Path

import pytest

from foonlogic.cli import build_parser, main
from foonlogic.cli.execute import EXIT_ABORTED, EXIT_NO_TREE
from foonlogic.execution import (
    AbortPolicy,
    HandOverPolicy,
    InteractiveHuman,
    SimulatedRobot,
    execute,
)
from foonlogic.kb import EXAMPLES
from foonlogic.recordings import read_recording
from foonlogic.serving import viewer_listens
from foonlogic.viz.rerun import file_recording

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_recording import rrd_verify  # noqa: E402
from toy_plans import KITCHEN, Scripted, juice_tree  # noqa: E402

COMMANDS = ("execute", "run", "replay", "log")


@pytest.fixture
def recorded(tmp_path):
    """A finished toy run with one hand-over, recorded: (report, path)."""
    path = tmp_path / "toy.rrd"
    with file_recording(path) as rec:
        report = execute(
            juice_tree(rates=(0.0, 1.0, 1.0, 1.0)),
            KITCHEN,
            robot=SimulatedRobot(2),
            policy=HandOverPolicy(1),
            recording=rec,
            properties={"sources": ["toy.txt"], "robot": "toy-arm", "seed": 2},
        )
    return report, path


def _subparsers(parser: argparse.ArgumentParser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            yield from action.choices.items()


@pytest.mark.parametrize("command", COMMANDS)
def test_every_option_has_help(command):
    parsers = dict(_subparsers(build_parser()))
    todo = [(command, parsers[command])]
    while todo:
        name, parser = todo.pop()
        assert parser.description, f"{name} has no description"
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                todo.extend((f"{name} {k}", v) for k, v in action.choices.items())
            else:
                assert action.help, f"{name}: {action.option_strings or action.dest} has no help"


def test_log_summary_json_is_the_execution_report(recorded, capsys):
    report, path = recorded
    assert main(["log", "summary", str(path), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == {**report.to_json(), "recording": str(path)}
    assert set(printed) >= {"status", "steps", "recording", "left"}
    assert all(set(s) >= {"motion", "performer", "attempts", "outcome"} for s in printed["steps"])


def test_log_summary_table(recorded, capsys):
    report, path = recorded
    assert main(["log", "summary", str(path)]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert "robot: toy-arm" in lines and "sources: toy.txt" in lines and "seed: 2" in lines
    header = next(
        i
        for i, line in enumerate(lines)
        if line.split() == ["step", "motion", "performer", "attempts", "outcome"]
    )
    rows = [line.split() for line in lines[header + 1 : header + 1 + len(report.steps)]]
    assert rows[0] == ["1", "cut", "human", "(for", "robot)", "3", "done"]
    assert [r[1] for r in rows] == [s.motion for s in report.steps]
    assert "step 1: robot attempt 2 failed -> handover to the human" in out
    assert f"done; {report.goal} made" in out


def test_log_summary_of_an_aborted_run(tmp_path, capsys):
    path = tmp_path / "aborted.rrd"
    with file_recording(path) as rec:
        execute(
            juice_tree(),
            KITCHEN,
            robot=Scripted(["done", "failed"]),
            policy=AbortPolicy(),
            recording=rec,
        )
    assert main(["log", "summary", str(path)]) == 0
    out = capsys.readouterr().out
    assert "aborted: robot failed pour; the policy is to abort" in out
    assert "left: 3. pour (robot, failed); 4. mix (robot, not reached)" in out
    assert "made: orange [halved]; squeezer [contains] {orange juice}" in out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["log", "summary", "missing.rrd"], "no such recording: missing.rrd"),
        (["replay", "missing.rrd"], "no such recording: missing.rrd"),
        (["replay", "missing.rrd", "--serve"], "no such recording: missing.rrd"),
    ],
)
def test_missing_file_is_one_line_error(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err == f"foonlogic: error: {message}\n"


def test_log_summary_of_a_file_that_is_not_a_recording(tmp_path, capsys):
    junk = tmp_path / "junk.rrd"
    junk.write_text("hello")
    assert main(["log", "summary", str(junk)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("foonlogic: error: ") and "junk.rrd" in err and err.count("\n") == 1


@pytest.mark.parametrize(
    "options", [[], ["--print-command"], ["--serve"], ["--web"], ["--serve", "--print-command"]]
)
@pytest.mark.parametrize(
    "content, message",
    [
        (b"hello, I am text\n", "not a rerun recording (.rrd)"),
        (b"", "an empty file"),
        (b"RRF1\x00\x00\x00\x00", "older rerun format"),
    ],
)
def test_replay_refuses_a_file_that_is_not_a_recording(
    tmp_path, monkeypatch, capsys, options, content, message
):
    import subprocess

    started = []
    monkeypatch.setattr(subprocess, "call", lambda *a, **k: started.append(a) or 0)
    monkeypatch.setattr(subprocess, "Popen", lambda *a, **k: started.append(a))
    junk = tmp_path / "notes.rrd"
    junk.write_bytes(content)
    assert main(["replay", str(junk), *options]) == 1
    captured = capsys.readouterr()
    assert captured.out == "" and started == []
    assert captured.err == f"foonlogic: error: {junk}: {message}\n" or (
        captured.err.startswith(f"foonlogic: error: {junk}: ")
        and message in captured.err
        and captured.err.count("\n") == 1
    ), captured.err


def test_replay_without_display_prints_how(recorded, monkeypatch, capsys):
    _, path = recorded
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    called = []
    monkeypatch.setattr("subprocess.call", lambda *a, **k: called.append(a) or 0)
    assert main(["replay", str(path)]) == 0
    out = capsys.readouterr().out
    assert "no display" in out
    assert f"rerun {path}" in out and "--web-viewer" in out
    assert f"foonlogic log summary {path}" in out
    assert called == []


def test_replay_print_command(recorded, capsys):
    _, path = recorded
    assert main(["replay", str(path), "--print-command"]) == 0
    command = capsys.readouterr().out.split()
    assert Path(command[0]).name == "rerun" and command[-1] == str(path)
    assert Path(command[0]).exists()


def test_replay_with_display_starts_the_viewer(recorded, monkeypatch):
    _, path = recorded
    monkeypatch.setenv("DISPLAY", ":0")
    called = []
    monkeypatch.setattr("subprocess.call", lambda cmd, **k: called.append(cmd) or 0)
    assert main(["replay", str(path)]) == 0
    assert len(called) == 1 and called[0][-1] == str(path) and Path(called[0][0]).name == "rerun"


def _descendants(pid: int) -> dict[int, list[str]]:
    """The command lines of the descendants of process ``pid`` (Linux /proc), by pid."""
    out: dict[int, list[str]] = {}
    todo = [pid]
    while todo:
        parent = todo.pop()
        try:
            tasks = list(Path(f"/proc/{parent}/task").iterdir())
        except OSError:
            continue
        for task in tasks:
            try:
                children = [int(c) for c in (task / "children").read_text().split()]
            except OSError:
                continue
            for child in children:
                try:
                    line = Path(f"/proc/{child}/cmdline").read_bytes().decode()
                except OSError:
                    continue
                out[child] = line.split("\0")[:-1]
                todo.append(child)
    return out


def _running(pid: int) -> bool:
    """Whether process ``pid`` runs (exists and is no zombie waiting to be reaped)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rindex(")") + 2 :][:1] != "Z"


def _refused(port: int) -> bool:
    import socket

    with socket.socket() as sock:
        return sock.connect_ex(("127.0.0.1", port)) != 0


def _until(check, seconds: float, what: str):
    import time

    end = time.monotonic() + seconds
    while True:
        value = check()
        if value:
            return value
        if time.monotonic() > end:
            pytest.fail(f"not within {seconds} s: {what}")
        time.sleep(0.2)


def _headless_env() -> dict:
    import os

    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["BROWSER"] = "false"  # were a browser asked for, it would fail
    return env


@pytest.fixture
def serving():
    """Start ``foonlogic replay FILE --serve`` on free ports: a function of the recording path.

    It returns ``(process, web_url, web_port, grpc_url, grpc_port, spawned)`` once the web
    viewer answers; ``spawned`` maps the server's child processes to their command lines.
    Whatever a test does, the finaliser kills foonlogic's process group and the process
    group of every child it spawned, so no server outlives the test.
    """
    import os
    import re
    import signal
    import subprocess
    import urllib.request

    started: list[tuple[subprocess.Popen, dict]] = []

    def start(path):
        server = subprocess.Popen(
            [
                sys.executable,
                "-c",
                "import sys; from foonlogic.cli import main; sys.exit(main())",
                "replay",
                str(path),
                "--serve",
                "--port",
                "0",
                "--web-port",
                "0",
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=_headless_env(),
            start_new_session=True,
        )
        spawned: dict[int, list[str]] = {}
        started.append((server, spawned))
        head = "".join(server.stdout.readline() for _ in range(3))
        web = re.search(r"web viewer: (http://127\.0\.0\.1:(\d+)/\S*)", head)
        grpc = re.search(r"gRPC: +(rerun\+http://127\.0\.0\.1:(\d+)/proxy)", head)
        assert web and grpc, head + server.stderr.read() if server.poll() is not None else head

        def page():
            spawned.update(_descendants(server.pid))
            try:
                with urllib.request.urlopen(web.group(1), timeout=2) as reply:
                    return reply.status == 200
            except OSError:
                return False

        _until(page, 60, "the web viewer answers")
        spawned.update(_descendants(server.pid))
        return server, web.group(1), int(web.group(2)), grpc.group(1), int(grpc.group(2)), spawned

    yield start
    for server, spawned in started:
        spawned.update(_descendants(server.pid))
        for pid in [server.pid, *spawned]:
            if pid == server.pid or _running(pid):
                for kill in (os.killpg, os.kill):
                    try:
                        kill(pid, signal.SIGKILL)
                    except OSError:
                        pass
        if server.poll() is None:
            server.wait()
        for stream in (server.stdout, server.stderr):
            stream.close()


needs_proc = pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux /proc")


@needs_proc
def test_replay_serve_headless(recorded, tmp_path, serving):
    """replay --serve on free ports: reachable, serves the recording itself, stops on Ctrl-C."""
    import signal
    import subprocess
    import warnings

    from test_recording import RERUN  # noqa: E402

    from foonlogic.errors import FoonPathError
    from foonlogic.recordings import RecordingError

    report, path = recorded
    env = _headless_env()
    server, _web, web_port, grpc_url, grpc_port, spawned = serving(path)
    client = None
    try:
        # only the server runs (the rerun binary, or the wrapper script and it), no viewer
        assert spawned and all("--serve-web" in cmd for cmd in spawned.values()), spawned
        assert not any("--web-viewer" in cmd for cmd in spawned.values())
        # a client saves what the server streams: the same run comes back
        saved = tmp_path / "served.rrd"
        client = subprocess.Popen(
            [RERUN, "--bind", "127.0.0.1", "--port", "0", "--save", str(saved), grpc_url],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            env=env,
        )

        def same_run():
            with warnings.catch_warnings():  # a streamed file has no footer: rerun warns
                warnings.simplefilter("ignore")
                try:
                    back = read_recording(saved).report
                except (FoonPathError, RecordingError):  # not (all) there yet
                    return False
            return (back.status, back.steps, back.decisions) == (
                report.status,
                report.steps,
                report.decisions,
            )

        _until(same_run, 60, "the served recording reaches a client")
        client.send_signal(signal.SIGINT)
        client.wait(timeout=30)
        server.send_signal(signal.SIGINT)  # Ctrl-C
        assert server.wait(timeout=30) == 0
        assert "stopped serving" in server.stderr.read()
        assert _refused(grpc_port) and _refused(web_port)
        _until(
            lambda: not any(_running(pid) for pid in spawned),
            30,
            "every process of the server has ended",
        )
    finally:
        if client is not None and client.poll() is None:
            client.kill()
            client.wait()


@needs_proc
@pytest.mark.parametrize("signame", ["SIGTERM", "SIGHUP"])
def test_replay_serve_stops_its_server_on_sigterm_and_sighup(recorded, serving, signame):
    """`kill`, `timeout` (SIGTERM) or a closed terminal (SIGHUP) stop the server as Ctrl-C does."""
    import signal

    _, path = recorded
    server, _web, web_port, _grpc, grpc_port, spawned = serving(path)
    assert spawned
    server.send_signal(getattr(signal, signame))
    assert server.wait(timeout=30) == 0
    assert "stopped serving" in server.stderr.read()
    _until(
        lambda: not any(_running(pid) for pid in spawned),
        30,
        "every process of the server has ended",
    )
    assert _refused(grpc_port) and _refused(web_port)


@needs_proc
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_replay_serve_server_dies_with_a_killed_foonlogic(recorded, serving):
    """Even SIGKILL (no handler runs) leaves no server behind: the kernel ends the child."""
    import signal

    _, path = recorded
    server, _web, web_port, _grpc, grpc_port, spawned = serving(path)
    assert spawned
    server.send_signal(signal.SIGKILL)
    assert server.wait(timeout=30) == -signal.SIGKILL
    _until(
        lambda: not any(_running(pid) for pid in spawned),
        30,
        "every process of the server has ended",
    )
    _until(lambda: _refused(grpc_port) and _refused(web_port), 30, "the ports are closed")


# -- execute and run (retrieval on the embedded examples) ------------------------------

WEIGHTED = EXAMPLES / "weighted"
POTATO = [
    "--foon",
    str(WEIGHTED / "mashed_potato_fig7_3.txt"),
    "--goal",
    str(WEIGHTED / "mashed_potato_goal.json"),
    "--kitchen",
    str(WEIGHTED / "mashed_potato_kitchen.json"),
]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """Run commands in an empty folder, so that default recordings land in its logs/."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _recordings(folder: Path) -> list[Path]:
    return sorted((folder / "logs").glob("*.rrd"))


def test_run_main_job(workdir, capsys):
    status = main(["run"])
    out = capsys.readouterr().out
    assert status in (0, EXIT_ABORTED)
    [path] = _recordings(workdir)
    assert path.name.startswith("tea-") and path.stat().st_size > 0
    assert rrd_verify(path).returncode == 0
    back = read_recording(path)
    props = back.properties
    assert (props["robot"], props["seed"], props["human_steps_asked"]) == ("nao", 0, "auto")
    assert str(EXAMPLES) in props["sources"]
    m = back.tree.human_steps
    assert m == props["human_steps"] >= 1  # NAO needs help with the tea
    assert sum(s.performer == "human" for s in back.tree.steps) == m
    handed = sum(s.handed_over for s in back.report.steps)
    assert sum(s.performer == "human" for s in back.report.steps) == m + handed
    # what it printed: the plan, the step table, the outcome, the recording
    assert f"task tree for {back.tree.goal}" in out
    assert f"{m} by the human" in out
    table = out[out.index("step  motion") :]
    for s in back.report.steps:
        assert f"{s.step}  {s.motion}" in table
    assert f"recording: logs/{path.name}" in out
    assert (status == 0) == (back.report.status == "done")


def test_run_twice_same_seed_same_outcome_new_file(workdir, capsys):
    main(["run", "--json"])
    first = json.loads(capsys.readouterr().out)
    main(["run", "--json"])
    second = json.loads(capsys.readouterr().out)
    assert first["recording"] != second["recording"]
    assert len(_recordings(workdir)) == 2
    assert {**first, "recording": None} == {**second, "recording": None}


def test_execute_json_is_what_log_summary_reads(workdir, capsys):
    status = main(
        [
            "execute",
            *POTATO,
            "--robot",
            "nao",
            "--human-steps",
            "1",
            "--seed",
            "5",
            "--on-failure",
            "retry",
            "--retries",
            "20",
            "--json",
        ]
    )
    printed = json.loads(capsys.readouterr().out)
    assert status == 0 and printed["status"] == "done"
    assert [s["motion"] for s in printed["steps"]] == ["wash", "boil", "mash"]
    assert [s["performer"] for s in printed["steps"]] == ["robot", "robot", "human"]
    assert printed["human_steps"] == 1 and printed["left"] == []
    path = Path(printed["recording"])
    assert path.parent == Path("logs") and path.exists()
    assert main(["log", "summary", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == printed


@pytest.fixture
def clumsy(workdir) -> Path:
    """A robot profile under which every motion of the potato FOON fails."""
    path = workdir / "clumsy.tsv"
    path.write_text(
        "# a robot that fails everything\n"
        + "".join(f"{m}\t0\n" for m in ("wash", "peel", "boil", "mash"))
    )
    return path


def test_execute_abort_reports_what_is_left(workdir, clumsy, capsys):
    log = workdir / "clumsy.rrd"
    status = main(
        [
            "execute",
            *POTATO,
            "--robot",
            str(clumsy),
            "--seed",
            "1",
            "--on-failure",
            "abort",
            "--log",
            str(log),
        ]
    )
    out = capsys.readouterr().out
    assert status == EXIT_ABORTED
    assert rrd_verify(log).returncode == 0
    back = read_recording(log)
    plan = back.tree.steps
    assert f"aborted: robot failed {plan[0].motion}; the policy is to abort" in out
    left = "; ".join(
        f"{i}. {s.motion} (robot, {'failed' if i == 1 else 'not reached'})"
        for i, s in enumerate(plan, start=1)
    )
    assert f"left: {left}" in out
    assert "made: nothing" in out
    assert f"recording: {log}" in out
    assert [s.why for s in back.report.left] == ["failed"] + ["not reached"] * (len(plan) - 1)


def test_execute_hands_over_to_the_human(workdir, clumsy, capsys):
    status = main(
        [
            "execute",
            *POTATO,
            "--robot",
            str(clumsy),
            "--seed",
            "1",
            "--retries",
            "0",
            "--on-failure",
            "human",
            "--json",
        ]
    )
    printed = json.loads(capsys.readouterr().out)
    assert status == 0
    assert [(s["performer"], s["planned_performer"], s["attempts"]) for s in printed["steps"]] == [
        ("human", "robot", 2)
    ] * 3
    assert [d["action"] for d in printed["decisions"]] == ["handover"] * 3


@pytest.fixture
def clumsy_human(workdir) -> Path:
    """A human profile under which every motion succeeds one time in five."""
    path = workdir / "clumsy_human.tsv"
    path.write_text("# a human who mostly fails\n*\t0.2\n")
    return path


def test_execute_human_profile_sets_the_scripted_humans_rates(workdir, clumsy_human, capsys):
    argv = [
        *POTATO,
        "--robot",
        "nao",
        "--human",
        str(clumsy_human),
        "--human-steps",
        "1",
        "--seed",
        "1",
        "--on-failure",
        "retry",
        "--retries",
        "30",
        "--json",
    ]
    runs = []
    for _ in range(2):
        assert main(["execute", *argv]) == 0
        runs.append(json.loads(capsys.readouterr().out))
    assert {**runs[0], "recording": None} == {**runs[1], "recording": None}  # seeded
    back = read_recording(runs[0]["recording"])
    [planned] = [s for s in back.tree.steps if s.performer == "human"]
    assert planned.success_rate == planned.human_rate == 0.2  # the profile's rate, planned
    assert back.properties["human"] == str(clumsy_human)
    human = [a for a in back.attempts if a.performer == "human"]
    assert len(human) > 1  # failed, then retried
    assert [a.outcome for a in human] == ["failed"] * (len(human) - 1) + ["done"]
    step = next(s for s in back.report.steps if s.performer == "human")
    assert (
        step.attempts == len(human) and back.report == read_recording(runs[1]["recording"]).report
    )
    assert [
        (d.step, d.performer, d.action) for d in back.report.decisions if d.performer == "human"
    ] == [(step.step, "human", "retry")] * (len(human) - 1)
    assert main(["log", "summary", runs[0]["recording"]]) == 0
    out = capsys.readouterr().out
    assert f"step {step.step}: human attempt 1 failed -> retry" in out
    # the same run without the profile: the human always succeeds
    assert main(["execute", *[a for a in argv if a != str(clumsy_human) and a != "--human"]]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert [s["attempts"] for s in plain["steps"] if s["performer"] == "human"] == [1]


def test_execute_never_overwrites_a_log(workdir, capsys):
    log = workdir / "taken.rrd"
    log.write_text("keep me")
    assert main(["execute", *POTATO, "--seed", "1", "--log", str(log)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("foonlogic: error: ") and "exists" in err and err.count("\n") == 1
    assert log.read_text() == "keep me"
    assert not (workdir / "logs").exists()


def test_execute_interactive_through_the_prompt(workdir, capsys, monkeypatch):
    # the robot never fails (rates 1); the human does the mash: a bad answer, a failure, then done
    monkeypatch.setattr(sys, "stdin", io.StringIO("maybe\nfailed\ndone\n"))
    status = main(
        [
            "execute",
            *POTATO,
            "--human-steps",
            "1",
            "--seed",
            "2",
            "--interactive",
            "--on-failure",
            "retry",
            "--retries",
            "1",
        ]
    )
    out = capsys.readouterr().out
    assert status == 0
    assert out.count("Please do step 3 of 3: mash") == 2
    assert "please answer done, failed or skip (not 'maybe')" in out
    assert out.count(InteractiveHuman.prompt) == 3
    [path] = _recordings(workdir)
    mash = read_recording(path).report.steps[-1]
    assert (mash.motion, mash.performer, mash.attempts, mash.outcome) == (
        "mash",
        "human",
        2,
        "done",
    )


def test_execute_interactive_input_closed(workdir, capsys, monkeypatch):
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    assert main(["execute", *POTATO, "--human-steps", "1", "--seed", "2", "--interactive"]) == 1
    err = capsys.readouterr().err
    assert "foonlogic: error: no answer for step 3 (mash): input closed" in err
    [path] = _recordings(workdir)
    assert rrd_verify(path).returncode == 0
    back = read_recording(path).report
    assert back.status == "interrupted" and back.steps[-1].outcome == "interrupted"


def test_ctrl_c_mid_plan_leaves_a_valid_recording(workdir, capsys, monkeypatch):
    calls = []
    real = SimulatedRobot.perform

    def perform(self, instruction):
        calls.append(instruction.index)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(self, instruction)

    monkeypatch.setattr(SimulatedRobot, "perform", perform)
    assert main(["execute", *POTATO, "--seed", "3"]) == 130
    err = capsys.readouterr().err
    [path] = _recordings(workdir)
    assert f"the recording of this run is at {path.relative_to(workdir)}" in err
    assert rrd_verify(path).returncode == 0
    back = read_recording(path).report
    assert back.status == "interrupted" and back.reason == "interrupted by the user (Ctrl-C)"
    assert [s.outcome for s in back.steps][-1] == "interrupted"


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["--goal", "cake", "--kitchen", str(WEIGHTED / "mashed_potato_kitchen.json")],
            "unknown goal",
        ),
        (
            ["--goal", str(WEIGHTED / "mashed_potato_goal.json"), "--kitchen", "nowhere.json"],
            "--kitchen: no such file: nowhere.json",
        ),
        (
            [
                "--goal",
                str(WEIGHTED / "mashed_potato_goal.json"),
                "--kitchen",
                str(WEIGHTED / "mashed_potato_kitchen.json"),
                "--robot",
                "r2d2",
            ],
            "no such profile file or bundled profile: r2d2",
        ),
        (
            [
                "--goal",
                str(WEIGHTED / "mashed_potato_goal.json"),
                "--kitchen",
                str(WEIGHTED / "mashed_potato_kitchen.json"),
                "--stdout",
                "--json",
            ],
            "--stdout and --json both write to standard output",
        ),
        (
            [
                "--goal",
                str(WEIGHTED / "mashed_potato_goal.json"),
                "--kitchen",
                str(WEIGHTED / "mashed_potato_kitchen.json"),
                "--connect",
                "--url",
                "http://127.0.0.1:9876",
            ],
            "--url: not a rerun address: http://127.0.0.1:9876",
        ),
        (
            [
                "--goal",
                str(WEIGHTED / "mashed_potato_goal.json"),
                "--kitchen",
                str(WEIGHTED / "mashed_potato_kitchen.json"),
                "--human",
                "nao",
                "--human-rate",
                "0.5",
            ],
            "give --human PROFILE or --human-rate R, not both",
        ),
        (
            [
                "--goal",
                str(WEIGHTED / "mashed_potato_goal.json"),
                "--kitchen",
                str(WEIGHTED / "mashed_potato_kitchen.json"),
                "--human",
                "butler",
            ],
            "no such profile file or bundled profile: butler",
        ),
    ],
)
def test_execute_user_errors_are_one_line(workdir, capsys, argv, message):
    assert main(["execute", "--foon", str(WEIGHTED / "mashed_potato_fig7_3.txt"), *argv]) == 1
    captured = capsys.readouterr()
    err = captured.err
    assert err.startswith("foonlogic: error: ") and message in err
    assert err.count("\n") == 1, err
    assert captured.out == ""
    assert _recordings(workdir) == []


def test_execute_no_task_tree_is_exit_status_2(workdir, capsys):
    argv = ["execute", *POTATO[:4], "--kitchen", '[{"label": "fork", "states": ["clean"]}]']
    assert main(argv) == EXIT_NO_TREE == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith(
        "foonlogic: error: no task tree for potato [mashed]: the robot would need: "
    )
    assert _recordings(workdir) == [] and not (workdir / "logs").exists()


@pytest.mark.parametrize("command", ["execute", "run"])
def test_help_lists_every_exit_status(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    epilog = text[text.index("Exit status:") :]
    for status, meaning in [
        (0, "every step was done"),
        (EXIT_ABORTED, "aborted"),
        (EXIT_NO_TREE, "no task tree"),
        (1, "other error"),
        (130, "Ctrl-C"),
    ]:
        assert f"{status} when" in epilog or f"{status} on" in epilog, (status, epilog)
        assert meaning in epilog


def test_run_stdout_streams_the_recording_and_prints_on_stderr(workdir, capsysbinary):
    status = main(["run", "--stdout"])
    captured = capsysbinary.readouterr()
    [path] = _recordings(workdir)
    assert captured.out == path.read_bytes() and captured.out[:4] == b"RRF2"
    piped = workdir / "piped.rrd"
    piped.write_bytes(captured.out)
    assert read_recording(piped).report == read_recording(path).report
    err = captured.err.decode()
    assert err.startswith("main job: ") and "step  motion" in err
    assert f"recording: logs/{path.name}" in err
    assert (status == 0) == (read_recording(path).report.status == "done")


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--json"], "--stdout and --json both write to standard output; give one"),
        ([], "--stdout writes the binary recording to standard output: pipe it"),
    ],
)
def test_run_stdout_refused_before_any_output(workdir, capsys, monkeypatch, extra, message):
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True)
    assert main(["run", "--stdout", *extra]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith(f"foonlogic: error: {message}")
    assert captured.err.count("\n") == 1
    assert not (workdir / "logs").exists()


def _free_port() -> int:
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def test_viewer_listens_probes_the_address():
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        sock.listen()
        port = sock.getsockname()[1]
        assert viewer_listens(f"rerun+http://127.0.0.1:{port}/proxy")
    assert not viewer_listens(f"rerun+http://127.0.0.1:{_free_port()}/proxy")


def test_run_connect_with_no_viewer_warns_and_records_the_file(workdir, capsys, monkeypatch):
    import rerun as rr

    def no_sink(*args, **kwargs):
        raise AssertionError("no gRPC sink where nothing listens")

    monkeypatch.setattr(rr, "GrpcSink", no_sink)
    url = f"rerun+http://127.0.0.1:{_free_port()}/proxy"
    status = main(["run", "--connect", "--url", url])
    captured = capsys.readouterr()
    warnings = [line for line in captured.err.splitlines() if "warning" in line]
    assert warnings == [
        f"foonlogic: warning: no viewer is listening at {url} (start one with "
        "`rerun`); the run is recorded to the file only"
    ]
    assert status in (0, EXIT_ABORTED)
    [path] = _recordings(workdir)
    assert rrd_verify(path).returncode == 0
    assert f"recording: logs/{path.name}" in captured.out


# -- a goal given by its label alone ------------------------------------------------------

JUICE_FOON = """# one unit: squeeze an orange
O\torange
S\twhole
O\tsqueezer
S\tclean
M\tsqueeze\tAssumed\tAssumed
O\tjuice
S\tfresh
//
"""
JUICE_KITCHEN = (
    '[{"label": "orange", "states": ["whole"]}, {"label": "squeezer", "states": ["clean"]}]'
)


def test_execute_bare_label_goal_is_the_one_object_of_that_label(workdir, capsys):
    foon = workdir / "juice.txt"
    foon.write_text(JUICE_FOON)
    for goal in ("juice", '{"label": "juice"}'):
        assert (
            main(
                [
                    "execute",
                    "--foon",
                    str(foon),
                    "--goal",
                    goal,
                    "--kitchen",
                    JUICE_KITCHEN,
                    "--seed",
                    "1",
                    "--json",
                ]
            )
            == 0
        )
        printed = json.loads(capsys.readouterr().out)
        assert [s["motion"] for s in printed["steps"]] == ["squeeze"]
        back = read_recording(printed["recording"])
        assert str(back.tree.goal) == "juice [fresh]" and back.report.goal_made


def test_execute_ambiguous_bare_label_lists_the_objects(workdir, capsys):
    from foonlogic.retrieval import goal_nodes

    foon = WEIGHTED / "mashed_potato_fig7_3.txt"
    assert (
        main(
            [
                "execute",
                "--foon",
                str(foon),
                "--goal",
                "potato",
                "--kitchen",
                str(WEIGHTED / "mashed_potato_kitchen.json"),
            ]
        )
        == 1
    )
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    err = captured.err
    assert err.startswith("foonlogic: error: goal 'potato' names ")
    from foonlogic.kb import KnowledgeBase

    fresh = KnowledgeBase()
    fresh.load_many([foon])
    nodes = goal_nodes(fresh, "potato", level=1)
    assert len(nodes) > 1 and all(str(n) in err for n in nodes)
    assert "give its states, e.g. --goal '{" in err
    assert _recordings(workdir) == []


@pytest.mark.parametrize("name", ["goal.txt", "goal.json", "goal"])
def test_execute_goal_file_without_objects_says_so(workdir, capsys, name):
    # an existing file with no object in it is not "no such goal file", nor a label
    goal = workdir / name
    goal.write_text("// nothing but a comment\n" if name != "goal.json" else "[]")
    code = main(
        [
            "execute",
            "--foon",
            str(WEIGHTED / "mashed_potato_fig7_3.txt"),
            "--goal",
            str(goal),
            "--kitchen",
            str(WEIGHTED / "mashed_potato_kitchen.json"),
        ]
    )
    err = capsys.readouterr().err
    assert code == 1 and err.count("\n") == 1
    assert str(goal) in err and "no such goal file" not in err and "unknown goal" not in err
    assert _recordings(workdir) == []
