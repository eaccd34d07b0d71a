"""Commands that run plans: execute and run (replay and log: :mod:`.replay`).

``execute`` retrieves a task tree and runs it with a simulated robot and a
scripted (or interactive) human, writing a rerun recording; ``run`` is the
main job on the embedded examples with no arguments.  ``--parallel``
runs the plan's schedule concurrently (:mod:`.parallel`).
"""

from __future__ import annotations

import argparse
import json
import secrets
import shutil
import sys
import uuid
from pathlib import Path
from typing import Any

from ..kb import EXAMPLES, default_kb_paths
from ..execution import (POLICIES, ExecutionReport, Executor, InteractionClosed,
                         InteractiveHuman, ScriptedHuman, SimulatedRobot, execute,
                         execute_parallel, make_policy)
from ..model import TaskTree
from ..serving import (DEFAULT_BIND, DEFAULT_VIEWER_URL, ServeError, grpc_url, listen_port,
                       serve_command, serve_recording, start_web_viewer, stop_process,
                       viewer_command, viewer_listens, web_viewer_url)
from .argtypes import bind_address, human_steps, unit_interval, whole_number
from .common import (DEFAULT_KB_HELP, GOAL_HELP, CommandError, add_foon_option, check_kitchen,
                     foon_paths, open_kb, print_json)
from .parallel import add_parallel_options, parallel_durations, print_timing
from .progress import progress_bar
from .replay import RRD_MAGIC, _port, check_recording_file, print_steps
from .teams import RobotAction, add_team_options, plan_team_text, team_from_args, team_plan

__all__ = ["register", "EXIT_ABORTED", "EXIT_NO_TREE", "RRD_MAGIC", "MAIN_JOB", "print_steps",
           "check_recording_file", "viewer_command",
           "serve_command"]

EXIT_ABORTED = 3
"""Exit status of ``execute`` and ``run`` when the run was aborted (0 when done)."""

EXIT_NO_TREE = 2
"""Exit status of ``execute`` and ``run`` when the goal has no task tree (nothing is run)."""

_EXIT_STATUS = (f"Exit status: 0 when every step was done; {EXIT_ABORTED} when the run was "
                f"aborted (the output says what was made and what is left); {EXIT_NO_TREE} when "
                "the goal has no task tree from this kitchen (the error says what the kitchen "
                "lacks; nothing is run or recorded); 1 on any other error (a one-line message "
                "on stderr); 130 on Ctrl-C. The recording is complete whenever a run started.")

LOG_FOLDER = Path("logs")
"""Where recordings go by default (relative to the current directory)."""

MAIN_JOB: dict[str, Any] = {
    "foon": default_kb_paths(),
    "goal": EXAMPLES / "weighted" / "tea_goal.json",
    "kitchen": EXAMPLES / "weighted" / "tea_kitchen.json",
    "robot": "nao",
}
"""What ``foonlogic run`` does: the default knowledge base (every bundled example FOON),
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
                        "(answers: done / failed / skip; another answer is asked again, up to "
                        f"{InteractiveHuman.TERMINAL_TRIES} times at a terminal and "
                        f"{InteractiveHuman.PIPE_TRIES} when the input is not one, then the run "
                        "stops with an error, as when the input ends)")
    p.add_argument("--log", dest="log", default=None, metavar="PATH",
                   help="where to write the recording (rerun's --save is the same option; "
                        "giving both with different paths is an error); created exclusively: "
                        "an existing file is never overwritten, and of two runs given the same "
                        "path the second is refused; a device or FIFO is written directly; "
                        "'-' is --stdout (default: logs/<goal>-<UTC timestamp>.rrd)")
    p.add_argument("--json", action="store_true",
                   help='print the outcome as JSON: {"status", "steps": [{"motion", "performer", '
                        '"attempts", "outcome", ...}], "recording", "left", ...}; with '
                        '--parallel also "timing" (the schedule, re-plans, lanes)')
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
    helps["--serve"] = ("serve the run live while it goes on: a gRPC server (--port) and the "
                        "web viewer (--web-port) on --bind, their addresses printed before the "
                        "first step; when the run ends, the finished recording is served on the "
                        "same addresses until Ctrl-C, SIGTERM or SIGHUP (no browser is opened)")
    for action in group._group_actions:
        if action.option_strings and action.option_strings[0] in helps:
            action.help = helps[action.option_strings[0]]
    group.add_argument("--bind", type=bind_address, default=DEFAULT_BIND, metavar="ADDRESS",
                       help="--serve: the address to listen on (default: 127.0.0.1, this "
                            "machine only; 0.0.0.0 for every interface)")
    group.add_argument("--port", type=_port, default=9876, metavar="N",
                       help="--serve: the gRPC port (default: 9876; 0: a free one)")
    group.add_argument("--web-port", type=_port, default=9090, metavar="N",
                       help="--serve: the web viewer's HTTP port (default: 9090; 0: a free one)")


def register(sub) -> None:
    p = sub.add_parser(
        "execute", help="plan a task tree and execute it with a robot and a human, recorded",
        description="Retrieve a task tree for GOAL from what the kitchen holds, then execute it "
                    "step by step: the robot's steps by a simulated robot (each succeeds with "
                    "its success rate, drawn from a seeded generator), the human's steps by a "
                    "scripted human or, with --interactive, by you. A failed step is retried, "
                    "handed to the human or ends the run, as --on-failure says. With "
                    "--parallel the plan's schedule runs instead, steps without a dependency "
                    "at the same time on different performers (--team, --robot A --robot B, "
                    "or the robot and the human), on a simulated clock. Every run is "
                    "written to a rerun recording (see `foonlogic replay` and "
                    "`foonlogic log summary`).",
        epilog=_EXIT_STATUS)
    add_foon_option(p)
    p.add_argument("--goal", required=True, metavar="GOAL", help=GOAL_HELP + " (one goal)")
    p.add_argument("--kitchen", required=True, metavar="KITCHEN",
                   help="what the kitchen holds: a JSON file (a list of objects, canonical or "
                        "course form) or FOON-text object blocks, or the same inline")
    p.add_argument("--robot", default=None, metavar="PROFILE", action=RobotAction,
                   help="robot profile: a file of motion success rates, or a bundled profile's "
                        "name such as 'nao' (default: the rates in the FOON, else 1); repeat "
                        "it for a team of robots, each simulated with its own rates")
    add_team_options(p)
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
                    "arguments: load the bundled examples, retrieve a task tree for the bundled example "
                    "goal, choose M (the human's steps) automatically for the bundled example "
                    "robot profile, execute it with the simulated robot and a scripted human, "
                    "write a recording under logs/, and print the plan, the step table and the "
                    "path of the recording.",
        epilog=_EXIT_STATUS)
    _add_run_options(p, main_job=True)
    p.set_defaults(func=cmd_run)
    p.description += " The knowledge base is the default one of every command: " + DEFAULT_KB_HELP[9:] + "."

# -- printing ----------------------------------------------------------------------

# -- the recording -------------------------------------------------------------------

def _recording_path(args, goal) -> tuple[Path, bool]:
    """Where the recording goes, claimed (created exclusively); and whether it was created."""
    from ..recordings import claim_log_path, new_log_path

    if args.save:
        return claim_log_path(args.save)
    return new_log_path(goal, LOG_FOLDER), True


def _open_recording(args, path: Path, name: str, out=None, lanes=None):
    """The run's recording stream: the file at ``path``, plus a live viewer if asked.

    With ``--serve`` the gRPC server listens on ``--bind``/``--port`` and the
    web viewer is started (``args.web_viewer``); both addresses are printed
    on ``out`` at once.
    """
    import rerun as rr

    from ..viz.rerun import APPLICATION_ID, default_blueprint

    blueprint = default_blueprint(lanes)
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
            try:
                server = rr.GrpcServerSink(bind_ip=args.bind, port=args.port)
                sinks.append(server)
                rec.set_sinks(*sinks, default_blueprint=blueprint)
            except (RuntimeError, OSError) as exc:
                raise ServeError(f"cannot listen on {args.bind} port {args.port} ({exc}); give "
                                 "another --port, or 0 for a free one") from None
            grpc = grpc_url(args.bind, args.port)
            args.web_viewer = start_web_viewer(grpc, args.bind, args.web_port)
            print(f"serving the run live (Ctrl-C or SIGTERM stops)\n"
                  f"  web viewer: {web_viewer_url(args.bind, args.web_port, grpc)}\n"
                  f"  gRPC:       {grpc}   (rerun --connect {grpc})", file=out or sys.stdout,
                  flush=True)
        else:
            rec.set_sinks(*sinks, default_blueprint=blueprint)
    rec.send_recording_name(name)
    return rec


def _execute_recorded(args, tree: TaskTree, kitchen, properties: dict, team=None,
                      durations=None) -> int:
    import numpy as np

    seed = args.seed if args.seed is not None else secrets.randbits(32)
    robot_rng, human_rng = np.random.default_rng(seed).spawn(2)
    robot = SimulatedRobot(robot_rng)
    # With a human profile the plan's steps carry the human's rates (rate None: follow them).
    profile = getattr(args, "human", None)
    rate = None if profile else (1.0 if args.human_rate is None else args.human_rate)
    out = sys.stderr if args.json or args.stdout else sys.stdout
    human = (InteractiveHuman(sys.stdin, out, rate=rate)
             if args.interactive else ScriptedHuman(rate, human_rng))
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
                h_rate = None if (p.profile and args.human_rate is None) else (
                    1.0 if args.human_rate is None else args.human_rate)
                extra[p.name] = (InteractiveHuman(sys.stdin, out, rate=h_rate, performer=p.name)
                                 if args.interactive else
                                 ScriptedHuman(h_rate, rng, performer=p.name))
        humans = [p.name for p in team.performers if p.kind == "human"]
        handover = humans[0] if humans else handover
        rate = None
    if team is not None and args.on_failure == "human" and not humans:
        policy = make_policy("retry", args.retries)
        print("foonlogic: warning: the team has no human to hand failed steps to: "
              "--on-failure retry", file=sys.stderr)
    else:
        policy = make_policy(args.on_failure, args.retries, to=handover)
    path, claimed = _recording_path(args, tree.goal)
    properties = {**properties, "seed": seed, "interactive": bool(args.interactive),
                  "human": str(profile) if profile else "none", "human_rate": rate}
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
    try:
        rec = _open_recording(args, path, f"{tree.goal} ({path.stem})", out, lanes)
    except BaseException:
        _stop_web_viewer(args)
        if claimed and path.is_file() and path.stat().st_size == 0:
            path.unlink()               # the name claimed for this run, never a device
        raise
    try:
        tick = (lambda _r: bar.update(1)) if bar is not None else None
        if args.parallel:
            report = execute_parallel(tree, kitchen, robot=robot, human=human, policy=policy,
                                      recording=rec, properties=properties, executors=extra,
                                      durations=durations, performers=lanes,
                                      exact_max=args.exact_max, progress=tick)
        else:
            report = execute(tree, kitchen, robot=robot, human=human, policy=policy,
                             recording=rec, properties=properties, executors=extra,
                             progress=tick)
    except InteractionClosed as exc:
        _close(rec, args)           # the person stopped answering: one line says it all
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
    if args.serve:                      # the finished recording, on the same addresses
        serve_recording(path, bind=args.bind, port=args.port, web_port=args.web_port, out=out,
                        wait_for_ports=10)
    return status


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


# -- commands -------------------------------------------------------------------------

def _check_run_options(args) -> None:
    """Refuse options that do not go together, before any output; probe a --connect viewer."""
    if args.log and args.save and args.log != args.save and (
            "-" in (args.log, args.save)
            or Path(args.log).absolute() != Path(args.save).absolute()):
        raise CommandError(f"--log {args.log} and --save {args.save} both name the recording; "
                           "give one of them")
    args.save = args.log or args.save
    if args.save == "-":                # --log -: the recording goes to standard output
        args.save, args.stdout = None, True
        if args.json:
            raise CommandError("--log - and --json both write to standard output; give one")
    if getattr(args, "human", None) and args.human_rate is not None:
        raise CommandError("give --human PROFILE or --human-rate R, not both")
    if args.stdout:
        if args.json:
            raise CommandError("--stdout and --json both write to standard output; give one")
        if sys.stdout.isatty():
            raise CommandError("--stdout writes the binary recording to standard output: pipe "
                               "it (| rerun -) or redirect it to a file")
    if args.save:
        from ..output import OutputError, output_target
        try:
            kind = output_target(args.save).kind
        except OutputError as exc:
            raise CommandError(f"--log: {exc}") from None
        if kind == "replace":
            raise CommandError(f"{args.save} exists; a recording never overwrites a file "
                               "(give another --log path)")
    if args.serve:                      # busy ports: one line now, before any recording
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
            print(f"foonlogic: warning: no viewer is listening at {url} (start one with "
                  "`rerun`); the run is recorded to the file only", file=sys.stderr)


def cmd_execute(args) -> int:
    from ..inputs import read_goal_arg, read_kitchen_arg

    _check_run_options(args)
    goal_file = read_goal_arg(args.goal)        # bad input fails before the FOON loads
    kitchen_file = read_kitchen_arg(args.kitchen)
    kb = open_kb(args.foon, args.cache_dir, args.strict)
    goal = _one_goal(kb, goal_file, args.level)
    check_kitchen(args, kb, kitchen_file)
    kitchen = list(kitchen_file.items)
    team = team_from_args(args)
    if team is not None:
        return _plan_and_execute_team(args, kb, goal, kitchen, team,
                                      sources=[str(p) for p in foon_paths(args.foon)])
    return _plan_and_execute(args, kb, goal, kitchen, robot=args.robot, human_steps=args.human_steps,
                             method=args.method, level=args.level,
                             sources=[str(p) for p in foon_paths(args.foon)], human=args.human)


def cmd_run(args) -> int:
    _check_run_options(args)
    paths = MAIN_JOB["foon"]
    kb = open_kb(paths)
    from ..inputs import read_goal_arg, read_kitchen_arg

    goal = _one_goal(kb, read_goal_arg(str(MAIN_JOB["goal"])), 3)
    kitchen_file = read_kitchen_arg(str(MAIN_JOB["kitchen"]))
    check_kitchen(args, kb, kitchen_file)
    kitchen = list(kitchen_file.items)
    if args.seed is None:
        args.seed = 0
    if not args.json:
        print(f"main job: {sum(len(kb.files(p)) for p in paths)} "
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
    durations = parallel_durations(kb, tree, args, robot=profile, human=human_profile)
    return _execute_recorded(args, tree, plan_kitchen(tree, kitchen, unlimited=unlimited),
                             properties, durations=durations)


def _plan_and_execute_team(args, kb, goal, kitchen, team, *, sources) -> int:
    from ..execution.kitchen import plan_kitchen

    if args.human is not None and args.human_rate is not None:
        raise CommandError("--human-rate is the rate of a human without a profile: not with "
                           "--human")
    plan, _ = team_plan(kb, goal, kitchen, team, args)
    if not plan.found:
        print(f"foonlogic: error: {plan_team_text(plan).splitlines()[-1]}", file=sys.stderr)
        return EXIT_NO_TREE
    properties = {"sources": sources, "robot": "team",
                  "team": json.dumps(team.to_json()["performers"]),
                  "team_method": plan.method or "", "human_steps_asked": str(args.human_steps)}
    durations = parallel_durations(kb, plan.tree, args, team)
    return _execute_recorded(args, plan.tree, plan_kitchen(plan.tree, kitchen), properties,
                             team=team, durations=durations)


def _one_goal(kb, goals, level: int):
    """The one goal of ``goals`` (an ObjectsFile), resolved (:mod:`foonlogic.inputs`)."""
    from ..inputs import resolve_goals

    if len(goals.items) != 1:
        raise CommandError(f"{goals.name} holds {len(goals.items)} objects; give one goal")
    return resolve_goals(kb, goals, level=level)[0]


def _profile(kb, name_or_path, name=None):
    if name_or_path is None:
        return None
    from ..weights import load_profile
    return load_profile(kb, name_or_path, name=name)
