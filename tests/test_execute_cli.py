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
from foonlogic.cli.execute import EXIT_ABORTED
from foonlogic.execution import (AbortPolicy, HandOverPolicy, InteractiveHuman, SimulatedRobot,
                                 execute)
from foonlogic.kb import EXAMPLES
from foonlogic.recordings import read_recording
from foonlogic.viz.rerun import file_recording

sys.path.insert(0, str(Path(__file__).resolve().parent))
from toy_plans import KITCHEN, Scripted, juice_tree  # noqa: E402
from test_recording import rrd_verify  # noqa: E402

COMMANDS = ("execute", "run", "replay", "log")


@pytest.fixture
def recorded(tmp_path):
    """A finished toy run with one hand-over, recorded: (report, path)."""
    path = tmp_path / "toy.rrd"
    with file_recording(path) as rec:
        report = execute(juice_tree(rates=(0.0, 1.0, 1.0, 1.0)), KITCHEN, robot=SimulatedRobot(2),
                         policy=HandOverPolicy(1), recording=rec,
                         properties={"sources": ["toy.txt"], "robot": "toy-arm", "seed": 2})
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
    header = next(i for i, line in enumerate(lines) if line.split() == [
        "step", "motion", "performer", "attempts", "outcome"])
    rows = [line.split() for line in lines[header + 1:header + 1 + len(report.steps)]]
    assert rows[0] == ["1", "cut", "human", "(for", "robot)", "3", "done"]
    assert [r[1] for r in rows] == [s.motion for s in report.steps]
    assert "step 1: robot attempt 2 failed -> handover to the human" in out
    assert f"done; {report.goal} made" in out


def test_log_summary_of_an_aborted_run(tmp_path, capsys):
    path = tmp_path / "aborted.rrd"
    with file_recording(path) as rec:
        execute(juice_tree(), KITCHEN, robot=Scripted(["done", "failed"]), policy=AbortPolicy(),
                recording=rec)
    assert main(["log", "summary", str(path)]) == 0
    out = capsys.readouterr().out
    assert "aborted: robot failed pour; the policy is to abort" in out
    assert "left: 3. pour (robot, failed); 4. mix (robot, not reached)" in out
    assert "made: orange [halved]; squeezer [contains] {orange juice}" in out


@pytest.mark.parametrize("argv, message", [
    (["log", "summary", "missing.rrd"], "no such recording: missing.rrd"),
    (["replay", "missing.rrd"], "no such recording: missing.rrd"),
])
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
    return stat[stat.rindex(")") + 2:][:1] != "Z"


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


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux /proc")
def test_replay_serve_headless(recorded, tmp_path):
    """replay --serve on free ports: reachable, serves the recording itself, stops on Ctrl-C."""
    import os
    import re
    import signal
    import subprocess
    import urllib.request
    import warnings

    from foonlogic.errors import FoonPathError
    from foonlogic.recordings import RecordingError
    from test_recording import RERUN  # noqa: E402

    report, path = recorded
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["BROWSER"] = "false"                      # were a browser asked for, it would fail
    server = subprocess.Popen(
        [sys.executable, "-c", "import sys; from foonlogic.cli import main; sys.exit(main())",
         "replay", str(path), "--serve", "--port", "0", "--web-port", "0"],
        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env=env)
    client = None
    try:
        head = "".join(server.stdout.readline() for _ in range(3))
        web = re.search(r"web viewer: (http://127\.0\.0\.1:(\d+)/\S*)", head)
        grpc = re.search(r"gRPC: +(rerun\+http://127\.0\.0\.1:(\d+)/proxy)", head)
        assert web and grpc, head
        web_port, grpc_port = int(web.group(2)), int(grpc.group(2))

        def page():
            try:
                with urllib.request.urlopen(web.group(1), timeout=2) as reply:
                    return reply.status == 200
            except OSError:
                return False

        _until(page, 60, "the web viewer answers")
        # only the server runs (perhaps behind the rerun wrapper script), no viewer
        spawned = _descendants(server.pid)
        assert spawned and all("--serve-web" in cmd for cmd in spawned.values()), spawned
        assert not any("--web-viewer" in cmd for cmd in spawned.values())
        # a client saves what the server streams: the same run comes back
        saved = tmp_path / "served.rrd"
        client = subprocess.Popen([RERUN, "--bind", "127.0.0.1", "--port", "0", "--save",
                                   str(saved), grpc.group(1)], stdin=subprocess.DEVNULL,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)

        def same_run():
            with warnings.catch_warnings():       # a streamed file has no footer: rerun warns
                warnings.simplefilter("ignore")
                try:
                    back = read_recording(saved).report
                except (FoonPathError, RecordingError):     # not (all) there yet
                    return False
            return (back.status, back.steps, back.decisions) == (
                report.status, report.steps, report.decisions)

        _until(same_run, 60, "the served recording reaches a client")
        client.send_signal(signal.SIGINT)
        client.wait(timeout=30)
        server.send_signal(signal.SIGINT)            # Ctrl-C
        assert server.wait(timeout=30) == 0
        assert "stopped serving" in server.stderr.read()
        assert _refused(grpc_port) and _refused(web_port)
        _until(lambda: not any(_running(pid) for pid in spawned), 30,
               "every process of the server has ended")
    finally:
        for proc in (client, server):
            if proc is not None and proc.poll() is None:
                proc.kill()
                proc.wait()


# -- execute and run (retrieval on the embedded examples) ------------------------------

WEIGHTED = EXAMPLES / "weighted"
POTATO = ["--foon", str(WEIGHTED / "mashed_potato_fig7_3.txt"),
          "--goal", str(WEIGHTED / "mashed_potato_goal.json"),
          "--kitchen", str(WEIGHTED / "mashed_potato_kitchen.json")]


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
    assert m == props["human_steps"] >= 1                  # NAO needs help with the tea
    assert sum(s.performer == "human" for s in back.tree.steps) == m
    handed = sum(s.handed_over for s in back.report.steps)
    assert sum(s.performer == "human" for s in back.report.steps) == m + handed
    # what it printed: the plan, the step table, the outcome, the recording
    assert f"task tree for {back.tree.goal}" in out
    assert f"{m} by the human" in out
    table = out[out.index("step  motion"):]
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
    status = main(["execute", *POTATO, "--robot", "nao", "--human-steps", "1", "--seed", "5",
                   "--on-failure", "retry", "--retries", "20", "--json"])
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
    path.write_text("# a robot that fails everything\n"
                    + "".join(f"{m}\t0\n" for m in ("wash", "peel", "boil", "mash")))
    return path


def test_execute_abort_reports_what_is_left(workdir, clumsy, capsys):
    log = workdir / "clumsy.rrd"
    status = main(["execute", *POTATO, "--robot", str(clumsy), "--seed", "1",
                   "--on-failure", "abort", "--log", str(log)])
    out = capsys.readouterr().out
    assert status == EXIT_ABORTED
    assert rrd_verify(log).returncode == 0
    back = read_recording(log)
    plan = back.tree.steps
    assert f"aborted: robot failed {plan[0].motion}; the policy is to abort" in out
    left = "; ".join(f"{i}. {s.motion} (robot, {'failed' if i == 1 else 'not reached'})"
                     for i, s in enumerate(plan, start=1))
    assert f"left: {left}" in out
    assert "made: nothing" in out
    assert f"recording: {log}" in out
    assert [s.why for s in back.report.left] == ["failed"] + ["not reached"] * (len(plan) - 1)


def test_execute_hands_over_to_the_human(workdir, clumsy, capsys):
    status = main(["execute", *POTATO, "--robot", str(clumsy), "--seed", "1", "--retries", "0",
                   "--on-failure", "human", "--json"])
    printed = json.loads(capsys.readouterr().out)
    assert status == 0
    assert [(s["performer"], s["planned_performer"], s["attempts"]) for s in printed["steps"]] == [
        ("human", "robot", 2)] * 3
    assert [d["action"] for d in printed["decisions"]] == ["handover"] * 3


@pytest.fixture
def clumsy_human(workdir) -> Path:
    """A human profile under which every motion succeeds one time in five."""
    path = workdir / "clumsy_human.tsv"
    path.write_text("# a human who mostly fails\n*\t0.2\n")
    return path


def test_execute_human_profile_sets_the_scripted_humans_rates(workdir, clumsy_human, capsys):
    argv = [*POTATO, "--robot", "nao", "--human", str(clumsy_human), "--human-steps", "1",
            "--seed", "1", "--on-failure", "retry", "--retries", "30", "--json"]
    runs = []
    for _ in range(2):
        assert main(["execute", *argv]) == 0
        runs.append(json.loads(capsys.readouterr().out))
    assert {**runs[0], "recording": None} == {**runs[1], "recording": None}   # seeded
    back = read_recording(runs[0]["recording"])
    [planned] = [s for s in back.tree.steps if s.performer == "human"]
    assert planned.success_rate == planned.human_rate == 0.2     # the profile's rate, planned
    assert back.properties["human"] == str(clumsy_human)
    human = [a for a in back.attempts if a.performer == "human"]
    assert len(human) > 1                                          # failed, then retried
    assert [a.outcome for a in human] == ["failed"] * (len(human) - 1) + ["done"]
    step = next(s for s in back.report.steps if s.performer == "human")
    assert step.attempts == len(human) and back.report == read_recording(
        runs[1]["recording"]).report
    assert [(d.step, d.performer, d.action) for d in back.report.decisions
            if d.performer == "human"] == [(step.step, "human", "retry")] * (len(human) - 1)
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
    status = main(["execute", *POTATO, "--human-steps", "1", "--seed", "2", "--interactive",
                   "--on-failure", "retry", "--retries", "1"])
    out = capsys.readouterr().out
    assert status == 0
    assert out.count("Please do step 3 of 3: mash") == 2
    assert "please answer done, failed or skip (not 'maybe')" in out
    assert out.count(InteractiveHuman.prompt) == 3
    [path] = _recordings(workdir)
    mash = read_recording(path).report.steps[-1]
    assert (mash.motion, mash.performer, mash.attempts, mash.outcome) == ("mash", "human", 2, "done")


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
    assert back.status == "interrupted" and back.reason == "KeyboardInterrupt"
    assert [s.outcome for s in back.steps][-1] == "interrupted"


@pytest.mark.parametrize("argv, message", [
    (["--goal", "cake", "--kitchen", str(WEIGHTED / "mashed_potato_kitchen.json")], "unknown goal"),
    (["--goal", str(WEIGHTED / "mashed_potato_goal.json"), "--kitchen", '[{"label": "fork"}]'],
     "no task tree for potato [mashed]: the robot would need"),
    (["--goal", str(WEIGHTED / "mashed_potato_goal.json"), "--kitchen", "nowhere.json"],
     "--kitchen: no such file: nowhere.json"),
    (["--goal", str(WEIGHTED / "mashed_potato_goal.json"),
      "--kitchen", str(WEIGHTED / "mashed_potato_kitchen.json"), "--robot", "r2d2"],
     "no such profile file or bundled profile: r2d2"),
    (["--goal", str(WEIGHTED / "mashed_potato_goal.json"),
      "--kitchen", str(WEIGHTED / "mashed_potato_kitchen.json"), "--stdout"],
     "--stdout is not supported"),
    (["--goal", str(WEIGHTED / "mashed_potato_goal.json"),
      "--kitchen", str(WEIGHTED / "mashed_potato_kitchen.json"), "--human", "nao",
      "--human-rate", "0.5"], "give --human PROFILE or --human-rate R, not both"),
    (["--goal", str(WEIGHTED / "mashed_potato_goal.json"),
      "--kitchen", str(WEIGHTED / "mashed_potato_kitchen.json"), "--human", "butler"],
     "no such profile file or bundled profile: butler"),
])
def test_execute_user_errors_are_one_line(workdir, capsys, argv, message):
    assert main(["execute", "--foon", str(WEIGHTED / "mashed_potato_fig7_3.txt"), *argv]) == 1
    err = capsys.readouterr().err
    assert err.startswith("foonlogic: error: ") and message in err
    assert err.count("\n") == 1, err
    assert _recordings(workdir) == []
