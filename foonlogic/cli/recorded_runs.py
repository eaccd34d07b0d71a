"""What ``execute`` and ``run`` share: running a plan from the command line, recorded.

The run options (the seed, retries and failure policy, the scripted or
interactive human, the recording's path and rerun's ``--connect`` and
``--serve``), their checks before any output (:func:`check_run_options`:
options that do not go together, busy ports, a viewer that does not
listen), the executors made from the seed, the recording
(:func:`foonlogic.viz.live.open_run_recording`) and, at the end, the step
table (:func:`print_steps`).  With ``--parallel`` the run is
:func:`foonlogic.execution.execute_parallel` (options and the clock's
printout: :mod:`.parallel`) and the recording has a lane per performer.
"""

from __future__ import annotations

import argparse
import secrets
import shutil
import sys
from pathlib import Path

from ..execution import (
    POLICIES,
    ExecutionReport,
    Executor,
    InteractionClosed,
    InteractiveHuman,
    ScriptedHuman,
    SimulatedRobot,
    execute,
    execute_parallel,
    make_policy,
)
from ..model import TaskTree
from ..serving import (
    DEFAULT_BIND,
    DEFAULT_VIEWER_URL,
    ServeError,
    listen_port,
    serve_recording,
    stop_process,
    viewer_listens,
)
from ..viz.live import LiveServer, open_run_recording
from ..viz.rerun import optimize_recording
from .argtypes import bind_address, port_number, unit_interval, whole_number
from .common import CommandError, print_json
from .parallel import add_parallel_options, print_timing
from .progress import progress_bar

__all__ = [
    "EXIT_ABORTED",
    "LOG_FOLDER",
    "add_run_options",
    "check_run_options",
    "execute_recorded",
    "print_steps",
]

EXIT_ABORTED = 3
"""Exit status of ``execute`` and ``run`` when the run was aborted (0 when done)."""

LOG_FOLDER = Path("logs")
"""Where recordings go by default (relative to the current directory)."""


def add_run_options(p: argparse.ArgumentParser, *, main_job: bool) -> None:
    """Add the options of a recorded run to ``p`` (``run``'s with ``main_job``)."""
    import rerun as rr

    p.add_argument(
        "--seed",
        type=whole_number,
        default=None,
        metavar="S",
        help="seed of the simulated robot's (and scripted human's) random draws; "
        "the same seed gives the same run (default: a fresh seed, printed and "
        "recorded)" + ("; the main job uses 0" if main_job else ""),
    )
    p.add_argument(
        "--retries",
        type=whole_number,
        default=1,
        metavar="N",
        help="how many more times a performer tries a failed step (default: 1)",
    )
    p.add_argument(
        "--on-failure",
        choices=POLICIES,
        default="human",
        help="after the retries: 'retry' aborts, 'human' hands the step to the "
        "human, 'abort' aborts at the first failure without retrying "
        "(default: human)",
    )
    p.add_argument(
        "--human-rate",
        type=unit_interval,
        default=None,
        metavar="R",
        help="success rate of the scripted human at every step, from 0 to 1 "
        "(default: 1, as in the dissertation"
        + ("" if main_job else "; with --human, the profile's rate of each step")
        + ")",
    )
    p.add_argument(
        "--interactive",
        action="store_true",
        help="ask a person at this terminal to do the human's steps "
        "(answers: done / failed / skip; another answer is asked again, up to "
        f"{InteractiveHuman.TERMINAL_TRIES} times at a terminal and "
        f"{InteractiveHuman.PIPE_TRIES} when the input is not one, then the run "
        "stops with an error, as when the input ends)",
    )
    p.add_argument(
        "--log",
        dest="log",
        default=None,
        metavar="PATH",
        help="where to write the recording (rerun's --save is the same option; "
        "giving both with different paths is an error); created exclusively: "
        "an existing file is never overwritten, and of two runs given the same "
        "path the second is refused; a device or FIFO is written directly; "
        "'-' is --stdout (default: logs/<goal>-<UTC timestamp>.rrd)",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help='print the outcome as JSON: {"status", "steps": [{"motion", "performer", '
        '"attempts", "outcome", ...}], "recording", "left", ...}; with '
        '--parallel also "timing" (the schedule, re-plans, lanes)',
    )
    add_parallel_options(p)
    group = p.add_argument_group("rerun options (the recording file is always written too)")
    # --headless, --connect, --serve, --url, --save, --stdout (typed for a parser; a group
    # has the add_argument it calls)
    rr.script_add_args(group)  # type: ignore[arg-type]
    helps = {
        "--stdout": "also write the recording to standard output when the run ends, to pipe "
        "into a viewer (`| rerun -`) or a file; the plan, the step table and "
        "prompts then go to stderr (not with --json, and stdout must not be a "
        "terminal)",
        "--connect": "also stream the run live to a rerun viewer at --url (started with "
        "`rerun`); warns and records to the file only when nothing listens there",
        "--url": "--connect: the viewer's address (default: rerun+http://127.0.0.1:9876/proxy)",
        "--headless": "open no viewer (the default here: only the file is written)",
        "--save": "the same as --log PATH",
    }
    helps["--serve"] = (
        "serve the run live while it goes on: a gRPC server (--port) and the "
        "web viewer (--web-port) on --bind, their addresses printed before the "
        "first step; when the run ends, the finished recording is served on the "
        "same addresses until Ctrl-C, SIGTERM or SIGHUP (no browser is opened)"
    )
    for action in group._group_actions:
        if action.option_strings and action.option_strings[0] in helps:
            action.help = helps[action.option_strings[0]]
    group.add_argument(
        "--bind",
        type=bind_address,
        default=DEFAULT_BIND,
        metavar="ADDRESS",
        help="--serve: the address to listen on (default: 127.0.0.1, this "
        "machine only; 0.0.0.0 for every interface)",
    )
    group.add_argument(
        "--port",
        type=port_number,
        default=9876,
        metavar="N",
        help="--serve: the gRPC port (default: 9876; 0: a free one)",
    )
    group.add_argument(
        "--web-port",
        type=port_number,
        default=9090,
        metavar="N",
        help="--serve: the web viewer's HTTP port (default: 9090; 0: a free one)",
    )


def check_run_options(args) -> None:
    """Refuse options that do not go together, before any output; probe a --connect viewer."""
    if (
        args.log
        and args.save
        and args.log != args.save
        and (
            "-" in (args.log, args.save) or Path(args.log).absolute() != Path(args.save).absolute()
        )
    ):
        raise CommandError(
            f"--log {args.log} and --save {args.save} both name the recording; give one of them"
        )
    args.save = args.log or args.save
    if args.save == "-":  # --log -: the recording goes to standard output
        args.save, args.stdout = None, True
        if args.json:
            raise CommandError("--log - and --json both write to standard output; give one")
    if getattr(args, "human", None) and args.human_rate is not None:
        raise CommandError("give --human PROFILE or --human-rate R, not both")
    if args.stdout:
        if args.json:
            raise CommandError("--stdout and --json both write to standard output; give one")
        if sys.stdout.isatty():
            raise CommandError(
                "--stdout writes the binary recording to standard output: pipe "
                "it (| rerun -) or redirect it to a file"
            )
    if args.save:
        from ..output import OutputError, output_target

        try:
            kind = output_target(args.save).kind
        except OutputError as exc:
            raise CommandError(f"--log: {exc}") from None
        if kind == "replace":
            raise CommandError(
                f"{args.save} exists; a recording never overwrites a file (give another --log path)"
            )
    if args.serve:  # busy ports: one line now, before any recording
        args.port = listen_port(args.bind, args.port, "--port")
        args.web_port = listen_port(args.bind, args.web_port, "--web-port")
        if args.port == args.web_port:
            args.web_port = listen_port(args.bind, 0, "--web-port")
    args.viewer_listens = False
    if args.connect:
        url = args.url or DEFAULT_VIEWER_URL
        try:
            args.viewer_listens = viewer_listens(url)
        except ServeError as exc:
            raise CommandError(f"--url: {exc}") from None
        if not args.viewer_listens:
            print(
                f"foonlogic: warning: no viewer is listening at {url} (start one with "
                "`rerun`); the run is recorded to the file only",
                file=sys.stderr,
            )


def execute_recorded(
    args, tree: TaskTree, kitchen, properties: dict, team=None, durations=None
) -> int:
    """Execute ``tree`` from ``kitchen`` as ``args`` say, recorded; print and return the status.

    The executors are drawn from one seed (each of a ``team``'s performers
    gets its own generator); the recording holds ``properties`` too.  With
    ``--parallel`` the schedule runs on a simulated clock, its steps taking
    ``durations`` (:func:`.parallel.parallel_durations`).  With
    ``--serve`` the finished recording is served until a signal.
    """
    import numpy as np

    seed = args.seed if args.seed is not None else secrets.randbits(32)
    robot_rng, human_rng = np.random.default_rng(seed).spawn(2)
    robot = SimulatedRobot(robot_rng)
    # With a human profile the plan's steps carry the human's rates (rate None: follow them).
    profile = getattr(args, "human", None)
    rate = None if profile else (1.0 if args.human_rate is None else args.human_rate)
    out = sys.stderr if args.json or args.stdout else sys.stdout
    human = (
        InteractiveHuman(sys.stdin, out, rate=rate)
        if args.interactive
        else ScriptedHuman(rate, human_rng)
    )
    handover = "human"
    extra: dict[str, Executor] | None = None
    if team is not None:
        # one executor per performer, each with its own generator spawned from the seed
        extra = {}
        rngs = np.random.default_rng(seed).spawn(len(team.performers) + 2)[2:]
        for p, rng in zip(team.performers, rngs, strict=True):
            if p.kind == "robot":
                extra[p.name] = SimulatedRobot(rng, performer=p.name)
            else:
                h_rate = (
                    None
                    if (p.profile and args.human_rate is None)
                    else (1.0 if args.human_rate is None else args.human_rate)
                )
                extra[p.name] = (
                    InteractiveHuman(sys.stdin, out, rate=h_rate, performer=p.name)
                    if args.interactive
                    else ScriptedHuman(h_rate, rng, performer=p.name)
                )
        humans = [p.name for p in team.performers if p.kind == "human"]
        handover = humans[0] if humans else handover
        rate = None
    if team is not None and args.on_failure == "human" and not humans:
        policy = make_policy("retry", args.retries)
        print(
            "foonlogic: warning: the team has no human to hand failed steps to: --on-failure retry",
            file=sys.stderr,
        )
    else:
        policy = make_policy(args.on_failure, args.retries, to=handover)
    path, claimed = _recording_path(args, tree.goal)
    properties = {
        **properties,
        "seed": seed,
        "interactive": bool(args.interactive),
        "human": str(profile) if profile else "none",
        "human_rate": rate,
    }
    if not args.json:
        from ..retrieval import plan_text

        if team is not None:
            print(team.describe(), file=out)
        print(plan_text(tree), file=out)
        print(f"seed {seed}; on failure: {policy.name} (retries {policy.retries})\n", file=out)
    bar = None
    if not args.interactive:
        bar = progress_bar(len(tree.steps), "executing", "step")
    lanes = None
    if args.parallel:
        lanes = [*(team.names if team is not None else ()), *(s.performer for s in tree.steps)]
        if policy.name == "human":
            lanes.append(handover)
        lanes = list(dict.fromkeys(lanes))

    viewer = (args.url or DEFAULT_VIEWER_URL) if args.connect and args.viewer_listens else None
    live = LiveServer(args.bind, args.port, args.web_port) if args.serve else None
    try:
        opened = open_run_recording(
            path, f"{tree.goal} ({path.stem})", connect=viewer, serve=live, out=out, lanes=lanes
        )
        rec, args.web_viewer = opened.stream, opened.web_viewer
    except BaseException:
        _stop_web_viewer(args)
        if claimed and path.is_file() and path.stat().st_size == 0:
            path.unlink()  # the name claimed for this run, never a device
        raise
    try:
        tick = (lambda _r: bar.update(1)) if bar is not None else None
        if args.parallel:
            report = execute_parallel(
                tree,
                kitchen,
                robot=robot,
                human=human,
                policy=policy,
                recording=rec,
                properties=properties,
                executors=extra,
                durations=durations,
                performers=lanes,
                exact_max=args.exact_max,
                progress=tick,
            )
        else:
            report = execute(
                tree,
                kitchen,
                robot=robot,
                human=human,
                policy=policy,
                recording=rec,
                properties=properties,
                executors=extra,
                progress=tick,
            )
    except InteractionClosed as exc:
        _close(rec, args)  # the person stopped answering: one line says it all
        raise CommandError(f"{exc}; the run so far is recorded in {path}") from None
    except BaseException:
        _close(rec, args)
        _stop_web_viewer(args)
        print(f"foonlogic: the recording of this run is at {path}", file=sys.stderr)
        raise
    finally:
        if bar is not None:
            bar.close()
    _close(rec, args)
    _stop_web_viewer(args)
    optimize_recording(path)  # the run ended: its per-attempt chunks merged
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
        print_timing(report, out)
        print(f"recording: {path}", file=out)
    status = 0 if report.status == "done" else EXIT_ABORTED
    if args.serve:  # the finished recording, on the same addresses
        serve_recording(
            path, bind=args.bind, port=args.port, web_port=args.web_port, out=out, wait_for_ports=10
        )
    return status


def print_steps(report: ExecutionReport, out=None) -> None:
    """Print the step table, the decisions, the outcome, what was made and what is left."""
    out = out or sys.stdout
    rows = [
        (
            str(s.step),
            s.motion,
            s.performer + (f" (for {s.planned_performer})" if s.handed_over else ""),
            str(s.attempts),
            s.outcome,
        )
        for s in report.steps
    ]
    head = ("step", "motion", "performer", "attempts", "outcome")
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(5)]
    fmt = "  ".join(f"{{:{align}{w}}}" for align, w in zip("><<><", widths, strict=True))
    print(fmt.format(*head).rstrip(), file=out)
    for r in rows:
        print(fmt.format(*r).rstrip(), file=out)
    for d in report.decisions:
        to = f" to the {d.to}" if d.to else ""
        print(
            f"  step {d.step}: {d.performer} attempt {d.attempt} failed -> "
            f"{d.action}{to} ({d.reason})",
            file=out,
        )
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


def _recording_path(args, goal) -> tuple[Path, bool]:
    """Where the recording goes, claimed (created exclusively); and whether it was created."""
    from ..log_files import claim_log_path, new_log_path

    if args.save:
        return claim_log_path(args.save)
    return new_log_path(goal, LOG_FOLDER), True


def _stop_web_viewer(args) -> None:
    proc = getattr(args, "web_viewer", None)
    if proc is not None:
        args.web_viewer = None
        stop_process(proc, timeout=5)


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
