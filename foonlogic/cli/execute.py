"""Commands that plan and run: execute, and run (the main job).

``execute`` retrieves a task tree and runs it with a simulated robot and a
scripted (or interactive) human, writing a rerun recording; ``run`` is the
main job on the embedded examples with no arguments; with ``--parallel``
either runs the plan's schedule concurrently (the options: :mod:`.parallel`).
What the two share (the run options, the executors, the recording, the
step table) is in :mod:`foonlogic.cli.recorded_runs`; ``replay`` and
``log summary`` are in :mod:`foonlogic.cli.replay`.
"""

from __future__ import annotations

import json
import sys
from typing import Any

from ..kb import EXAMPLES, default_kb_paths
from .argtypes import human_steps
from .common import (
    DEFAULT_KB_HELP,
    EXIT_NO_TREE,
    GOAL_HELP,
    CommandError,
    add_foon_option,
    add_unlimited_option,
    check_kitchen,
    foon_paths,
    open_kb,
)
from .parallel import parallel_durations
from .recorded_runs import EXIT_ABORTED, add_run_options, check_run_options, execute_recorded
from .teams import RobotAction, add_team_options, plan_team_text, team_from_args, team_plan

__all__ = ["register", "EXIT_ABORTED", "EXIT_NO_TREE", "MAIN_JOB"]

_EXIT_STATUS = (
    f"Exit status: 0 when every step was done; {EXIT_ABORTED} when the run was "
    f"aborted (the output says what was made and what is left); {EXIT_NO_TREE} when "
    "the goal has no task tree from this kitchen (the error says what the kitchen "
    "lacks; nothing is run or recorded); 1 on any other error (a one-line message "
    "on stderr); 130 on Ctrl-C. The recording is complete whenever a run started."
)

MAIN_JOB: dict[str, Any] = {
    "foon": default_kb_paths(),
    "goal": EXAMPLES / "weighted" / "tea_goal.json",
    "kitchen": EXAMPLES / "weighted" / "tea_kitchen.json",
    "robot": "nao",
}
"""What ``foonlogic run`` does: the default knowledge base (every bundled example FOON),
the sweetened tea of Figs. 7.1/7.2 from its example kitchen, for the bundled NAO profile."""


# -- parsers ---------------------------------------------------------------------


def register(sub) -> None:
    p = sub.add_parser(
        "execute",
        help="plan a task tree and execute it with a robot and a human, recorded",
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
        epilog=_EXIT_STATUS,
    )
    add_foon_option(p)
    p.add_argument("--goal", required=True, metavar="GOAL", help=GOAL_HELP + " (one goal)")
    p.add_argument(
        "--kitchen",
        required=True,
        metavar="KITCHEN",
        help="what the kitchen holds: a JSON file (a list of objects, canonical or "
        "course form) or FOON-text object blocks, or the same inline",
    )
    p.add_argument(
        "--robot",
        default=None,
        metavar="PROFILE",
        action=RobotAction,
        help="robot profile: a file of motion success rates, or a bundled profile's "
        "name such as 'nao' (default: the rates in the FOON, else 1); repeat "
        "it for a team of robots, each simulated with its own rates",
    )
    add_team_options(p)
    p.add_argument(
        "--human",
        default=None,
        metavar="PROFILE",
        help="the human assistant's profile (same format as --robot): retrieval "
        "plans with its rates, and the scripted human succeeds at each step with "
        "the rate it gives, drawn from the seeded generator (default: the human "
        "always succeeds; not with --human-rate)",
    )
    p.add_argument(
        "--human-steps",
        type=human_steps,
        default=0,
        metavar="M|auto",
        help="how many steps the human does (the M least likely for the robot), or "
        "'auto' to choose M where more help stops paying (default: 0)",
    )
    p.add_argument(
        "--method",
        choices=("optimal", "greedy", "planner"),
        default="optimal",
        help="retrieval method (default: optimal); planner: a PDDL planner's plan (see --planner)",
    )
    p.add_argument(
        "--planner",
        choices=("fast-downward", "pyperplan"),
        default="fast-downward",
        help="--method planner: Fast Downward, optimal on the action costs (the "
        "default), or pyperplan (no costs)",
    )
    add_unlimited_option(p)
    p.add_argument(
        "--level",
        type=int,
        choices=(1, 2, 3),
        default=3,
        help="hierarchy level of the retrieval (default: 3)",
    )
    add_run_options(p, main_job=False)
    p.set_defaults(func=cmd_execute)

    p = sub.add_parser(
        "run",
        help="the main job: plan and execute an embedded example, recorded under logs/",
        description="The whole pipeline on the embedded example knowledge base, with no "
        "arguments: load the bundled examples, retrieve a task tree for the bundled example "
        "goal, choose M (the human's steps) automatically for the bundled example "
        "robot profile, execute it with the simulated robot and a scripted human, "
        "write a recording under logs/, and print the plan, the step table and the "
        "path of the recording.",
        epilog=_EXIT_STATUS,
    )
    add_run_options(p, main_job=True)
    p.set_defaults(func=cmd_run)
    p.description += (
        " The knowledge base is the default one of every command: " + DEFAULT_KB_HELP[9:] + "."
    )


# -- commands -------------------------------------------------------------------------


def cmd_execute(args) -> int:
    from ..inputs import read_goal_arg, read_kitchen_arg

    check_run_options(args)
    goal_file = read_goal_arg(args.goal)  # bad input fails before the FOON loads
    kitchen_file = read_kitchen_arg(args.kitchen)
    kb = open_kb(args.foon, args.cache_dir, args.strict)
    goal = _one_goal(kb, goal_file, args.level)
    check_kitchen(args, kb, kitchen_file)
    kitchen = list(kitchen_file.items)
    team = team_from_args(args)
    if team is not None:
        return _plan_and_execute_team(
            args, kb, goal, kitchen, team, sources=[str(p) for p in foon_paths(args.foon)]
        )
    return _plan_and_execute(
        args,
        kb,
        goal,
        kitchen,
        robot=args.robot,
        human_steps=args.human_steps,
        method=args.method,
        level=args.level,
        sources=[str(p) for p in foon_paths(args.foon)],
        human=args.human,
    )


def cmd_run(args) -> int:
    check_run_options(args)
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
        print(
            f"main job: {sum(len(kb.files(p)) for p in paths)} "
            f"example FOON files, goal {goal}, robot profile {MAIN_JOB['robot']}, "
            "human steps chosen automatically\n",
            file=sys.stderr if args.stdout else sys.stdout,
        )
    return _plan_and_execute(
        args,
        kb,
        goal,
        kitchen,
        robot=MAIN_JOB["robot"],
        human_steps="auto",
        method="optimal",
        level=3,
        sources=[str(p) for p in paths],
    )


def _plan_and_execute(
    args, kb, goal, kitchen, *, robot, human_steps, method, level, sources, human=None
) -> int:
    from ..execution.kitchen import plan_kitchen
    from ..retrieval import describe_missing, retrieve

    profile = _profile(kb, robot)
    human_profile = _profile(kb, human, name="human")
    unlimited = getattr(args, "unlimited", None) or ()
    tree = retrieve(
        kb,
        goal,
        kitchen,
        method=method,
        level=level,
        robot=profile,
        human_steps=human_steps,
        human=human_profile,
        unlimited=unlimited,
        planner=getattr(args, "planner", None) or "fast-downward",
    )
    if not tree.found:
        print(
            f"foonlogic: error: no task tree for {tree.goal}: {describe_missing(tree)}",
            file=sys.stderr,
        )
        return EXIT_NO_TREE
    properties = {
        "sources": sources,
        "robot": str(robot) if robot else "none",
        "human_steps_asked": str(human_steps),
    }
    durations = parallel_durations(kb, tree, args, robot=profile, human=human_profile)
    return execute_recorded(
        args,
        tree,
        plan_kitchen(tree, kitchen, unlimited=unlimited),
        properties,
        durations=durations,
    )


def _plan_and_execute_team(args, kb, goal, kitchen, team, *, sources) -> int:
    from ..execution.kitchen import plan_kitchen

    if args.human is not None and args.human_rate is not None:
        raise CommandError(
            "--human-rate is the rate of a human without a profile: not with --human"
        )
    plan, _ = team_plan(kb, goal, kitchen, team, args)
    if not plan.found:
        print(f"foonlogic: error: {plan_team_text(plan).splitlines()[-1]}", file=sys.stderr)
        return EXIT_NO_TREE
    properties = {
        "sources": sources,
        "robot": "team",
        "team": json.dumps(team.to_json()["performers"]),
        "team_method": plan.method or "",
        "human_steps_asked": str(args.human_steps),
    }
    durations = parallel_durations(kb, plan.tree, args, team)
    return execute_recorded(
        args,
        plan.tree,
        plan_kitchen(plan.tree, kitchen),
        properties,
        team=team,
        durations=durations,
    )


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
