"""Commands that run plans and look at their recordings: execute, run, replay, log.

``execute`` retrieves a task tree and runs it with a simulated robot and a
scripted (or interactive) human, writing a rerun recording; ``run`` is the
main job on the embedded examples with no arguments; ``replay`` opens a
recording in the rerun viewer (or, with ``--serve``, serves it over gRPC
and the web viewer, opening nothing); ``log summary`` reads one back.
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import shutil
import subprocess
import sys
import uuid
from pathlib import Path
from typing import Any

from ..kb import EXAMPLES, KnowledgeBase
from ..execution import (POLICIES, ExecutionReport, InteractiveHuman, ScriptedHuman,
                         SimulatedRobot, execute, make_policy)
from ..model import TaskTree
from .argtypes import human_steps, unit_interval, whole_number
from .common import CommandError, add_foon_option, foon_paths, open_kb, print_json
from .progress import progress_bar

__all__ = ["register", "EXIT_ABORTED", "EXIT_NO_TREE", "RRD_MAGIC", "MAIN_JOB", "print_steps", "viewer_command",
           "serve_command"]

EXIT_ABORTED = 3
"""Exit status of ``execute`` and ``run`` when the run was aborted (0 when done)."""

EXIT_NO_TREE = 2
"""Exit status of ``execute`` and ``run`` when the goal has no task tree (nothing is run)."""

RRD_MAGIC = b"RRF2"
"""The first bytes of a recording file of the rerun format this SDK reads."""

_EXIT_STATUS = (f"Exit status: 0 when every step was done; {EXIT_ABORTED} when the run was "
                f"aborted (the output says what was made and what is left); {EXIT_NO_TREE} when "
                "the goal has no task tree from this kitchen (the error says what the kitchen "
                "lacks; nothing is run or recorded); 1 on any other error (a one-line message "
                "on stderr); 130 on Ctrl-C. The recording is complete whenever a run started.")

LOG_FOLDER = Path("logs")
"""Where recordings go by default (relative to the current directory)."""

MAIN_JOB = {
    "foon": [EXAMPLES / "weighted"],
    "goal": EXAMPLES / "weighted" / "tea_goal.json",
    "kitchen": EXAMPLES / "weighted" / "tea_kitchen.json",
    "robot": "nao",
}
"""What ``foonlogic run`` does: the embedded examples (kb/examples/ and its weighted/ FOONs),
the sweetened tea of Figs. 7.1/7.2 from its example kitchen, for the bundled NAO profile."""


# -- parsers ---------------------------------------------------------------------

def _add_run_options(p: argparse.ArgumentParser, *, main_job: bool) -> None:
    import rerun as rr

    p.add_argument("--seed", type=whole_number, default=None, metavar="S",
                   help="seed of the simulated robot's (and scripted human's) random draws; "
                        "the same seed gives the same run (default: a fresh seed, printed and "
                        "recorded)" + ("; the main job uses 0" if main_job else ""))
    p.add_argument("--retries", type=whole_number, default=1, metavar="N",
                   help="how many more times a performer tries a failed step (default: 1)")
    p.add_argument("--on-failure", choices=POLICIES, default="human",
                   help="after the retries: 'retry' aborts, 'human' hands the step to the "
                        "human, 'abort' aborts at the first failure without retrying "
                        "(default: human)")
    p.add_argument("--human-rate", type=unit_interval, default=None, metavar="R",
                   help="success rate of the scripted human at every step, from 0 to 1 "
                        "(default: 1, as in the dissertation" +
                        ("" if main_job else "; with --human, the profile's rate of each step") +
                        ")")
    p.add_argument("--interactive", action="store_true",
                   help="ask a person at this terminal to do the human's steps "
                        "(answers: done / failed / skip)")
    p.add_argument("--log", dest="save", default=None, metavar="PATH",
                   help="where to write the recording (same as --save); an existing file is "
                        "never overwritten (default: logs/<goal>-<UTC timestamp>.rrd)")
    p.add_argument("--json", action="store_true",
                   help='print the outcome as JSON: {"status", "steps": [{"motion", "performer", '
                        '"attempts", "outcome", ...}], "recording", "left", ...}')
    group = p.add_argument_group("rerun options (the recording file is always written too)")
    rr.script_add_args(group)       # --headless, --connect, --serve, --url, --save, --stdout
    helps = {
        "--stdout": "also write the recording to standard output when the run ends, to pipe "
                    "into a viewer (`| rerun -`) or a file; the plan, the step table and "
                    "prompts then go to stderr (not with --json, and stdout must not be a "
                    "terminal)",
        "--connect": "also stream the run live to a rerun viewer at --url (started with "
                     "`rerun`); warns and records to the file only when nothing listens there",
        "--url": "--connect: the viewer's address (default: rerun+http://127.0.0.1:9876/proxy)",
        "--headless": "open no viewer (the default here: only the file is written)",
    }
    for action in group._group_actions:
        if action.option_strings and action.option_strings[0] in helps:
            action.help = helps[action.option_strings[0]]


def register(sub) -> None:
    p = sub.add_parser(
        "execute", help="plan a task tree and execute it with a robot and a human, recorded",
        description="Retrieve a task tree for GOAL from what the kitchen holds, then execute it "
                    "step by step: the robot's steps by a simulated robot (each succeeds with "
                    "its success rate, drawn from a seeded generator), the human's steps by a "
                    "scripted human or, with --interactive, by you. A failed step is retried, "
                    "handed to the human or ends the run, as --on-failure says. Every run is "
                    "written to a rerun recording (see `foonlogic replay` and "
                    "`foonlogic log summary`).",
        epilog=_EXIT_STATUS)
    add_foon_option(p)
    p.add_argument("--goal", required=True, metavar="GOAL",
                   help="the object to make: a JSON or FOON-text file holding one object, the "
                        "object inline (JSON or FOON text), or a bare label such as 'fork'; a "
                        "label without states stands for the one FOON object of that label (at "
                        "--level 1, for any of them); when the FOON has several, the error lists "
                        "them: give the states, e.g. '{\"label\": \"potato\", \"states\": "
                        "[\"mashed\"]}'")
    p.add_argument("--kitchen", required=True, metavar="KITCHEN",
                   help="what the kitchen holds: a JSON file (a list of objects, canonical or "
                        "course form) or FOON-text object blocks, or the same inline")
    p.add_argument("--robot", default=None, metavar="PROFILE",
                   help="robot profile: a file of motion success rates, or a bundled profile's "
                        "name such as 'nao' (default: the rates in the FOON, else 1)")
    p.add_argument("--human", default=None, metavar="PROFILE",
                   help="the human assistant's profile (same format as --robot): retrieval "
                        "plans with its rates, and the scripted human succeeds at each step with "
                        "the rate it gives, drawn from the seeded generator (default: the human "
                        "always succeeds; not with --human-rate)")
    p.add_argument("--human-steps", type=human_steps, default=0, metavar="M|auto",
                   help="how many steps the human does (the M least likely for the robot), or "
                        "'auto' to choose M where more help stops paying (default: 0)")
    p.add_argument("--method", choices=("optimal", "greedy", "planner"), default="optimal",
                   help="retrieval method (default: optimal); planner: a PDDL planner's plan "
                        "(see --planner)")
    p.add_argument("--planner", choices=("fast-downward", "pyperplan"), default="fast-downward",
                   help="--method planner: Fast Downward, optimal on the action costs (the "
                        "default), or pyperplan (no costs)")
    p.add_argument("--unlimited", action="append", default=[], metavar="LABEL",
                   help="kitchen items of this label never run out (faucet water, salt in a "
                        "shaker); repeat for several; see docs/semantics.md (default: none, "
                        "besides items marked \"unlimited\": true)")
    p.add_argument("--level", type=int, choices=(1, 2, 3), default=3,
                   help="hierarchy level of the retrieval (default: 3)")
    _add_run_options(p, main_job=False)
    p.set_defaults(func=cmd_execute)

    p = sub.add_parser(
        "run", help="the main job: plan and execute an embedded example, recorded under logs/",
        description="The whole pipeline on the embedded example knowledge base, with no "
                    "arguments: load kb/examples/, retrieve a task tree for the bundled example "
                    "goal, choose M (the human's steps) automatically for the bundled example "
                    "robot profile, execute it with the simulated robot and a scripted human, "
                    "write a recording under logs/, and print the plan, the step table and the "
                    "path of the recording.",
        epilog=_EXIT_STATUS)
    _add_run_options(p, main_job=True)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser(
        "replay", help="open a run recording in the rerun viewer",
        description="Open FILE.rrd in the rerun viewer. Where there is no display (no DISPLAY "
                    "or WAYLAND_DISPLAY on Linux), print how to look at it instead. With "
                    "--serve, open no viewer: serve the recording from this machine (a gRPC "
                    "server and the web viewer over HTTP) until Ctrl-C, SIGTERM or SIGHUP. A "
                    "file that is not a rerun recording is refused.")
    p.add_argument("file", metavar="FILE.rrd", help="the recording to open")
    how = p.add_mutually_exclusive_group()
    how.add_argument("--web", action="store_true",
                     help="serve the web viewer and open it in a browser instead of the native "
                          "viewer")
    how.add_argument("--serve", action="store_true",
                     help="open no viewer and no browser: serve the recording over gRPC (for "
                          "`rerun --connect URL` elsewhere) and the web viewer over HTTP, print "
                          "both addresses, and run until Ctrl-C, SIGTERM or SIGHUP, which stop "
                          "the server too (works without a display)")
    p.add_argument("--port", type=_port, default=9876, metavar="N",
                   help="--serve: the gRPC port (default: 9876; 0: a free one)")
    p.add_argument("--web-port", type=_port, default=9090, metavar="N",
                   help="--serve: the web viewer's HTTP port (default: 9090; 0: a free one)")
    p.add_argument("--bind", default="127.0.0.1", metavar="ADDRESS",
                   help="--serve: the address to listen on (default: 127.0.0.1, this machine "
                        "only; 0.0.0.0 for every interface)")
    p.add_argument("--print-command", action="store_true",
                   help="only print the command that opens the viewer (or, with --serve, serves)")
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("log", help="read run recordings back",
                       description="Read run recordings (.rrd) back with the rerun SDK.")
    logs = p.add_subparsers(dest="log_command", metavar="SUBCOMMAND")
    logs.required = True
    q = logs.add_parser(
        "summary", help="print a recording's step table and final result",
        description="Read FILE.rrd back with the rerun SDK (no side file) and print the run's "
                    "settings, its step table (step, motion, performer, attempts, outcome), "
                    "the policy decisions and the final result.")
    q.add_argument("file", metavar="FILE.rrd", help="the recording to read")
    q.add_argument("--json", action="store_true",
                   help="print the result as JSON, in the shape of `foonlogic execute --json`")
    q.set_defaults(func=cmd_log_summary)


# -- printing ----------------------------------------------------------------------

def print_steps(report: ExecutionReport, out=None) -> None:
    """Print the step table, the decisions, the outcome, what was made and what is left."""
    out = out or sys.stdout
    rows = [(str(s.step), s.motion,
             s.performer + (f" (for {s.planned_performer})" if s.handed_over else ""),
             str(s.attempts), s.outcome) for s in report.steps]
    head = ("step", "motion", "performer", "attempts", "outcome")
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(5)]
    fmt = "  ".join(["{:>%d}" % widths[0], "{:<%d}" % widths[1], "{:<%d}" % widths[2],
                     "{:>%d}" % widths[3], "{:<%d}" % widths[4]])
    print(fmt.format(*head).rstrip(), file=out)
    for r in rows:
        print(fmt.format(*r).rstrip(), file=out)
    for d in report.decisions:
        to = f" to the {d.to}" if d.to else ""
        print(f"  step {d.step}: {d.performer} attempt {d.attempt} failed -> {d.action}{to} ({d.reason})",
              file=out)
    line = f"{report.status}"
    if report.reason:
        line += f": {report.reason}"
    if report.status == "done":
        line += f"; {report.goal} " + ("made" if report.goal_made else "NOT in the kitchen")
    print(line, file=out)
    if report.status != "done":
        made = "; ".join(str(n) for n in report.made) or "nothing"
        print(f"made: {made}", file=out)
        left = "; ".join(f"{s.step}. {s.motion} ({s.performer}, {s.why})" for s in report.left)
        print(f"left: {left or 'nothing'}", file=out)


# -- the recording -------------------------------------------------------------------

def _recording_path(args, goal) -> Path:
    from ..recordings import new_log_path

    if args.save:
        path = Path(args.save)
        if path.exists():
            raise CommandError(f"{path} exists; a recording never overwrites a file "
                               "(give another --log path)")
        if not path.parent.is_dir():
            raise CommandError(f"no such folder for the recording: {path.parent}")
        return path
    return new_log_path(goal, LOG_FOLDER)


def _open_recording(args, path: Path, name: str):
    """The run's recording stream: the file at ``path``, plus a live viewer if asked."""
    import rerun as rr

    from ..viz.rerun import APPLICATION_ID, default_blueprint

    blueprint = default_blueprint()
    if not (args.connect or args.serve):
        setup = argparse.Namespace(**{**vars(args), "save": str(path), "stdout": False})
        rec = rr.script_setup(setup, APPLICATION_ID, recording_id=uuid.uuid4(),
                              default_blueprint=blueprint)
    else:
        rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
        sinks: list[Any] = [rr.FileSink(path)]
        server = None
        if args.connect and args.viewer_listens:
            sinks.append(rr.GrpcSink(args.url) if args.url else rr.GrpcSink())
        if args.serve:
            server = rr.GrpcServerSink()
            sinks.append(server)
        rec.set_sinks(*sinks, default_blueprint=blueprint)
        if server is not None:
            rr.serve_web_viewer(open_browser=True, connect_to=server.uri)
    rec.send_recording_name(name)
    return rec


def _execute_recorded(args, tree: TaskTree, kitchen, properties: dict) -> int:
    import numpy as np
    import rerun as rr

    seed = args.seed if args.seed is not None else secrets.randbits(32)
    robot_rng, human_rng = np.random.default_rng(seed).spawn(2)
    robot = SimulatedRobot(robot_rng)
    # With a human profile the plan's steps carry the human's rates (rate None: follow them).
    profile = getattr(args, "human", None)
    rate = None if profile else (1.0 if args.human_rate is None else args.human_rate)
    out = sys.stderr if args.json or args.stdout else sys.stdout
    human = (InteractiveHuman(sys.stdin, out, rate=rate)
             if args.interactive else ScriptedHuman(rate, human_rng))
    policy = make_policy(args.on_failure, args.retries)
    path = _recording_path(args, tree.goal)
    properties = {**properties, "seed": seed, "interactive": bool(args.interactive),
                  "human": str(profile) if profile else "none", "human_rate": rate}
    if not args.json:
        from ..retrieval import plan_text
        print(plan_text(tree), file=out)
        print(f"seed {seed}; on failure: {policy.name} (retries {policy.retries})\n", file=out)
    bar = None
    if not args.interactive:
        bar = progress_bar(len(tree.steps), "executing", "step")
    try:
        rec = _open_recording(args, path, f"{tree.goal} ({path.stem})")
    except BaseException:
        if path.exists() and path.stat().st_size == 0:
            path.unlink()               # the name reserved by new_log_path
        raise
    try:
        report = execute(tree, kitchen, robot=robot, human=human, policy=policy, recording=rec,
                         properties=properties,
                         progress=(lambda _r: bar.update(1)) if bar is not None else None)
    except BaseException:
        _close(rec, args)
        print(f"foonlogic: the recording of this run is at {path}", file=sys.stderr)
        raise
    finally:
        if bar is not None:
            bar.close()
    _close(rec, args)
    rr.script_teardown(args)
    if args.stdout:
        with open(path, "rb") as recording:
            shutil.copyfileobj(recording, sys.stdout.buffer)
        sys.stdout.buffer.flush()
    report = _with_path(report, path)
    if args.interactive and not args.json:
        print(file=out)
    if args.json:
        print_json(report.to_json())
    else:
        print_steps(report, out)
        print(f"recording: {path}", file=out)
    return 0 if report.status == "done" else EXIT_ABORTED


def _close(rec, args) -> None:
    """Close the recording; a live viewer that could not be reached is only warned about."""
    from ..viz.rerun import RecordingFlushError, close_recording

    try:
        close_recording(rec)
    except RecordingFlushError as exc:
        if not (args.connect or args.serve):
            raise
        print(f"foonlogic: warning: {exc}; the recording file is complete", file=sys.stderr)


def _with_path(report: ExecutionReport, path: Path) -> ExecutionReport:
    from dataclasses import replace
    return replace(report, recording=str(path))


# -- commands -------------------------------------------------------------------------

def _check_run_options(args) -> None:
    """Refuse options that do not go together, before any output; probe a --connect viewer."""
    if getattr(args, "human", None) and args.human_rate is not None:
        raise CommandError("give --human PROFILE or --human-rate R, not both")
    if args.stdout:
        if args.json:
            raise CommandError("--stdout and --json both write to standard output; give one")
        if sys.stdout.isatty():
            raise CommandError("--stdout writes the binary recording to standard output: pipe "
                               "it (| rerun -) or redirect it to a file")
    if args.save and Path(args.save).exists():
        raise CommandError(f"{args.save} exists; a recording never overwrites a file "
                           "(give another --log path)")
    args.viewer_listens = False
    if args.connect:
        url = args.url or DEFAULT_VIEWER_URL
        args.viewer_listens = viewer_listens(url)
        if not args.viewer_listens:
            print(f"foonlogic: warning: no viewer is listening at {url} (start one with "
                  "`rerun`); the run is recorded to the file only", file=sys.stderr)


DEFAULT_VIEWER_URL = "rerun+http://127.0.0.1:9876/proxy"
"""Where ``--connect`` streams without ``--url`` (rerun's default)."""


def viewer_listens(url: str, timeout: float = 1.0) -> bool:
    """Whether something accepts TCP connections at the host and port of the rerun ``url``.

    Raises
    ------
    CommandError
        If ``url`` is not a rerun gRPC address (``rerun[+http|+https]://HOST[:PORT]/proxy``).
    """
    import socket
    from urllib.parse import urlsplit

    try:
        parts = urlsplit(url)
        port = parts.port
    except ValueError as exc:
        raise CommandError(f"--url: not a rerun address: {url} ({exc})") from None
    if parts.scheme not in ("rerun", "rerun+http", "rerun+https") or not parts.hostname:
        raise CommandError(f"--url: not a rerun address: {url} (expected e.g. "
                           f"{DEFAULT_VIEWER_URL})")
    if port is None:
        port = 80 if parts.scheme == "rerun+http" else 443
    try:
        with socket.create_connection((parts.hostname, port), timeout=timeout):
            return True
    except OSError:
        return False


def cmd_execute(args) -> int:
    _check_run_options(args)
    kb = open_kb(args.foon, args.cache_dir)
    goal = _resolve_goal(kb, _read_goal(args.goal), args.level)
    kitchen = _read_kitchen(args.kitchen)
    return _plan_and_execute(args, kb, goal, kitchen, robot=args.robot, human_steps=args.human_steps,
                             method=args.method, level=args.level,
                             sources=[str(p) for p in foon_paths(args.foon)], human=args.human)


def cmd_run(args) -> int:
    _check_run_options(args)
    paths = [EXAMPLES, *MAIN_JOB["foon"]]
    kb = KnowledgeBase()
    kb.load_many(paths)
    goal = _read_goal(str(MAIN_JOB["goal"]))
    kitchen = _read_kitchen(str(MAIN_JOB["kitchen"]))
    if args.seed is None:
        args.seed = 0
    if not args.json:
        print(f"main job: {len(kb.files(EXAMPLES)) + sum(len(kb.files(p)) for p in MAIN_JOB['foon'])} "
              f"example FOON files, goal {goal}, robot profile {MAIN_JOB['robot']}, "
              "human steps chosen automatically\n", file=sys.stderr if args.stdout else sys.stdout)
    return _plan_and_execute(args, kb, goal, kitchen, robot=MAIN_JOB["robot"], human_steps="auto",
                             method="optimal", level=3, sources=[str(p) for p in paths])


def _plan_and_execute(args, kb, goal, kitchen, *, robot, human_steps, method, level, sources,
                      human=None) -> int:
    from ..execution.kitchen import plan_kitchen
    from ..retrieval import describe_missing, retrieve

    profile = _profile(kb, robot)
    human_profile = _profile(kb, human, name="human")
    unlimited = getattr(args, "unlimited", None) or ()
    tree = retrieve(kb, goal, kitchen, method=method, level=level, robot=profile,
                    human_steps=human_steps, human=human_profile, unlimited=unlimited,
                    planner=getattr(args, "planner", None) or "fast-downward")
    if not tree.found:
        print(f"foonlogic: error: no task tree for {tree.goal}: {describe_missing(tree)}",
              file=sys.stderr)
        return EXIT_NO_TREE
    properties = {"sources": sources, "robot": str(robot) if robot else "none",
                  "human_steps_asked": str(human_steps)}
    return _execute_recorded(args, tree, plan_kitchen(tree, kitchen, unlimited=unlimited),
                             properties)


def viewer_command(path: os.PathLike | str, web: bool = False) -> list[str]:
    """The command that opens ``path`` in the rerun viewer (the ``rerun`` of this Python)."""
    rerun = shutil.which("rerun", path=str(Path(sys.executable).parent)) or shutil.which("rerun")
    base = [rerun] if rerun else [sys.executable, "-m", "rerun"]
    return [*base, *(["--web-viewer"] if web else []), str(path)]


def serve_command(path: os.PathLike | str, port: int, web_port: int,
                  bind: str = "127.0.0.1", *, direct: bool = False) -> list[str]:
    """The command that serves ``path`` over gRPC on ``port`` and the web viewer on ``web_port``.

    It opens no viewer and no browser (``rerun --serve-web``).  With
    ``direct``, the command runs the rerun binary itself rather than the
    ``rerun`` wrapper script (which runs it as a child of its own), when the
    binary is found: then a signal sent to the command reaches the server.
    """
    binary = _rerun_binary() if direct else None
    base = [binary] if binary else viewer_command(path)[:-1]
    return [*base, "--serve-web", "--bind", bind, "--port", str(port),
            "--web-viewer-port", str(web_port), str(path)]


def _rerun_binary() -> str | None:
    """The rerun executable the ``rerun`` wrapper of the SDK runs, if it is there."""
    if os.environ.get("RERUN_CLI_PATH"):
        return os.environ["RERUN_CLI_PATH"]
    try:
        import rerun_cli
    except ImportError:
        return None
    binary = Path(rerun_cli.__file__).parent / ("rerun.exe" if os.name == "nt" else "rerun")
    return str(binary) if binary.is_file() and os.access(binary, os.X_OK) else None


def _die_with_parent():
    """A ``preexec_fn`` that has Linux kill the child when this process dies, else None.

    ``prctl(PR_SET_PDEATHSIG, SIGKILL)``: even a SIGKILLed foonlogic leaves no
    server behind.  The C library is looked up here, before the fork.
    """
    if not sys.platform.startswith("linux"):
        return None
    import ctypes
    import signal

    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
    parent = os.getpid()

    def preexec() -> None:
        prctl(1, int(signal.SIGKILL), 0, 0, 0)          # PR_SET_PDEATHSIG
        if os.getppid() != parent:                      # the parent died before the call
            os._exit(1)
    return preexec


class _Stopped(Exception):
    """SIGTERM or SIGHUP arrived while serving."""


def _port(text: str) -> int:
    port = whole_number(text)
    if port > 65535:
        raise argparse.ArgumentTypeError(f"a port is a number from 0 to 65535, not {text!r}")
    return port


def _listen_port(bind: str, port: int, option: str) -> int:
    """``port`` if it is free on ``bind`` (a free one for 0); else a CommandError."""
    import socket

    family = socket.AF_INET6 if ":" in bind else socket.AF_INET
    try:
        with socket.socket(family, socket.SOCK_STREAM) as sock:
            sock.bind((bind, port))
            return sock.getsockname()[1]
    except OSError as exc:
        if port == 0:
            raise CommandError(f"cannot listen on {bind} ({exc.strerror or exc})") from None
        raise CommandError(f"cannot listen on {bind} port {port} ({exc.strerror or exc}); "
                           f"give another {option}, or 0 for a free one") from None


def _serve(args, path: Path) -> int:
    """Serve ``path`` with the rerun executable until it stops or Ctrl-C; no viewer opens."""
    import signal
    import threading
    from urllib.parse import quote

    port = _listen_port(args.bind, args.port, "--port")
    web_port = _listen_port(args.bind, args.web_port, "--web-port")
    if port == web_port:
        web_port = _listen_port(args.bind, 0, "--web-port")
    command = serve_command(path, port, web_port, args.bind)
    if args.print_command:
        print(" ".join(_quote(c) for c in command))
        return 0
    host = "127.0.0.1" if args.bind in ("0.0.0.0", "::", "") else args.bind
    host = f"[{host}]" if ":" in host else host
    grpc = f"rerun+http://{host}:{port}/proxy"
    print(f"serving {path} (Ctrl-C or SIGTERM stops)\n"
          f"  web viewer: http://{host}:{web_port}/?url={quote(grpc, safe='')}\n"
          f"  gRPC:       {grpc}   (rerun --connect {grpc})", flush=True)
    env = {**os.environ, "RUST_LOG": os.environ.get("RUST_LOG", "warn")}
    # The rerun binary itself where it is found (the `rerun` script runs it as a child), in
    # a process group of its own that every signal below goes to. On Linux the kernel also
    # kills it when this process dies, even by SIGKILL.
    run = serve_command(path, port, web_port, args.bind, direct=True)
    group = hasattr(os, "killpg")
    try:
        proc = subprocess.Popen(run, stdin=subprocess.DEVNULL, env=env, start_new_session=group,
                                preexec_fn=_die_with_parent())
    except (OSError, subprocess.SubprocessError) as exc:
        raise CommandError(f"cannot start rerun ({exc}); try: "
                           f"{' '.join(_quote(c) for c in command)}") from exc

    def signal_all(sig) -> None:
        try:
            os.killpg(proc.pid, sig) if group else proc.send_signal(sig)
        except ProcessLookupError:
            pass

    stopping = []

    def stop(signum, _frame) -> None:
        if not stopping:                # a second signal waits for the first to finish
            stopping.append(signum)
            raise _Stopped(signum)

    # SIGTERM (kill, timeout, systemd) and SIGHUP (the terminal closed) stop the server as
    # Ctrl-C does; by default they would end this process alone.
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for name in ("SIGTERM", "SIGHUP"):
            if hasattr(signal, name):
                previous[name] = signal.signal(getattr(signal, name), stop)
    try:
        status = proc.wait()
    except (KeyboardInterrupt, _Stopped):
        signal_all(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            signal_all(signal.SIGKILL if group else signal.SIGTERM)
            proc.wait()
        print("stopped serving", file=sys.stderr)
        return 0
    finally:
        if proc.poll() is None:         # any other exception: never leave the server behind
            signal_all(signal.SIGKILL if group else signal.SIGTERM)
            proc.wait()
        for name, handler in previous.items():
            signal.signal(getattr(signal, name), handler)
    if status != 0:
        raise CommandError(f"the rerun server stopped with exit status {status}")
    return 0


def _has_display() -> bool:
    if sys.platform.startswith(("win", "darwin")):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_recording_file(path: Path) -> None:
    """Refuse, in one line, a file that is not a recording this rerun can read.

    Only the first bytes are read (a recording of the current format starts
    with :data:`RRD_MAGIC`); :func:`foonlogic.recordings.read_recording` reads it all.

    Raises
    ------
    CommandError
        If there is no such file or it is not such a recording.
    """
    if not path.is_file():
        raise CommandError(f"no such recording: {path}")
    try:
        with open(path, "rb") as f:
            head = f.read(len(RRD_MAGIC))
    except OSError as exc:
        raise CommandError(f"cannot read {path} ({exc.strerror or exc})") from None
    if head == RRD_MAGIC:
        return
    if head in (b"RRF0", b"RRF1"):
        raise CommandError(f"{path}: a recording of an older rerun format, which this rerun "
                           "cannot open")
    what = "an empty file" if not head else "not a rerun recording (.rrd)"
    raise CommandError(f"{path}: {what}")


def cmd_replay(args) -> int:
    path = Path(args.file)
    check_recording_file(path)
    if args.serve:
        return _serve(args, path)
    command = viewer_command(path, args.web)
    shown = " ".join(_quote(c) for c in command)
    if args.print_command:
        print(shown)
        return 0
    if not args.web and not _has_display():
        print(f"no display here (DISPLAY and WAYLAND_DISPLAY are unset), so no viewer can open.\n"
              f"To look at {path}:\n"
              f"  - on a machine with a display:  rerun {_quote(str(path))}\n"
              f"  - in a browser, served from here:  {' '.join(_quote(c) for c in viewer_command(path, True))}\n"
              f"  - as text:  foonlogic log summary {_quote(str(path))}")
        return 0
    try:
        return subprocess.call(command)
    except OSError as exc:
        raise CommandError(f"cannot start the rerun viewer ({exc}); try: {shown}") from exc


def cmd_log_summary(args) -> int:
    from ..recordings import read_recording

    rec = read_recording(args.file)
    if args.json:
        print_json(rec.to_json())
        return 0
    props = rec.properties
    print(f"recording {rec.path}")
    print(f"goal: {props.get('goal', rec.tree.goal)}")
    for key in ("sources", "robot", "human_steps", "seed", "policy", "retries", "level", "method"):
        if key in props:
            value = props[key]
            if isinstance(value, list):
                value = ", ".join(str(v) for v in value)
            print(f"{key}: {value}")
    print()
    print_steps(rec.report)
    return 0


def _quote(text: str) -> str:
    import shlex
    return shlex.quote(text)


def _read_goal(text: str):
    """The goal a ``--goal`` value names: a file or inline object (JSON, FOON text), or a label."""
    from ..objects_io import ObjectsError, read_objects

    try:
        items = read_objects(text)
    except ObjectsError as exc:
        if os.path.exists(text):         # a file that holds no usable object: say what is wrong
            raise CommandError(str(exc)) from None
        if os.sep in text or text.endswith((".json", ".txt")):
            raise CommandError(f"no such goal file: {text}") from None
        return text                      # a bare label
    if len(items) != 1:
        where = f"{text} holds" if os.path.exists(text) else "--goal names"
        raise CommandError(f"{where} {len(items)} objects; give one goal")
    return items[0]


def _resolve_goal(kb, goal, level: int):
    """A goal given by its label alone, as the one FOON object of that label.

    At level 1 (labels only) the goal is left as it is.  A goal with states
    or ingredients is left too (retrieval says when it is not in the FOON).

    Raises
    ------
    CommandError
        If several FOON objects have the label (they are listed).
    UnknownLabelError
        If none has it.
    """
    from ..model import Node
    from ..retrieval import goal_nodes

    if level == 1:
        return goal
    if isinstance(goal, Node):
        if goal.states or goal.ingredients:
            return goal
        label = goal.label
    elif isinstance(goal, str):
        label = goal
    else:
        return goal
    nodes = list(dict.fromkeys(goal_nodes(kb, label, level=1)))
    if len(nodes) == 1:
        return nodes[0]
    listed = ", ".join(str(n) for n in nodes)
    example = json.dumps({k: v for k, v in nodes[0].to_json().items() if v}, ensure_ascii=False)
    raise CommandError(f"goal {label!r} names {len(nodes)} FOON objects ({listed}); give its "
                       f"states, e.g. --goal '{example}'")


def _read_kitchen(text: str) -> list:
    """The kitchen items a ``--kitchen`` value names (a file, or inline JSON or FOON text)."""
    from ..objects_io import ObjectsError, read_objects

    try:
        return read_objects(text)
    except ObjectsError as exc:
        raise CommandError(f"--kitchen: {exc}") from None


def _profile(kb, name_or_path, name=None):
    if name_or_path is None:
        return None
    from ..weights import load_profile
    return load_profile(kb, name_or_path, name=name)
