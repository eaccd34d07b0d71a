"""The ``pddl`` command: write a FOON as a PDDL domain and problem.

See ``docs/semantics.md`` (FOON → PDDL) for what the files say.
"""

from __future__ import annotations

import sys

from ..objects_io import read_goals, read_objects
from ..pddl import COST_SCALE, pddl_task, write_pddl
from ..weights import load_profile
from .common import CommandError, add_foon_option, open_kb

__all__ = ["register"]


def register(sub) -> None:
    p = sub.add_parser(
        "pddl",
        help="write a FOON as a PDDL domain (and problem) for a planner",
        description="Write the FOON as STRIPS PDDL with action costs: domain.pddl (one action "
        "per functional unit, the execution semantics of docs/semantics.md: "
        "changed inputs leave their state, every physical thing its own object) "
        "and, with --goal and --kitchen, problem.pddl (the kitchen's things, the "
        "goal). The cost of a unit is round(-ln(success rate) * "
        f"{COST_SCALE}), so the cheapest plan is the most probable one.",
        epilog="Exit status: 0 when the files are written, 1 for errors (a goal not in the "
        "FOON, a bad kitchen file, an output path that is not a folder).",
    )
    add_foon_option(p)
    p.add_argument(
        "--goal",
        default=None,
        metavar="GOAL",
        help="the object to make (a file or inline, as for retrieve; one object); "
        "with it only the units relevant to the goal become actions (see "
        "--all-units); without --goal and --kitchen, the domain of the whole FOON",
    )
    p.add_argument(
        "--kitchen",
        default=None,
        metavar="KITCHEN",
        help="the objects the kitchen holds (as for retrieve; an object listed twice "
        'is two things, "unlimited": true one that never runs out)',
    )
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="DIR",
        help="the folder to write domain.pddl and problem.pddl into (made if missing)",
    )
    p.add_argument(
        "--robot",
        default=None,
        metavar="PROFILE",
        help="robot profile whose success rates give the costs (a file or a bundled "
        "profile's name; default: the FOON's own rates, else 1: cost 0)",
    )
    p.add_argument(
        "--level",
        type=int,
        choices=(1, 2, 3),
        default=3,
        help="hierarchy level at which objects are compared (default: 3)",
    )
    p.add_argument(
        "--unlimited",
        action="append",
        default=[],
        metavar="LABEL",
        help="kitchen items of this label never run out; repeat for several (default: none)",
    )
    p.add_argument(
        "--all-units",
        action="store_true",
        help="with --goal: every unit of the FOON becomes an action, not only those "
        "relevant to the goal",
    )
    p.set_defaults(func=cmd_pddl)


def cmd_pddl(args) -> int:
    if (args.goal is None) != (args.kitchen is None):
        raise CommandError("--goal and --kitchen go together (neither: the domain alone)")
    if args.output == "-":
        raise CommandError("-o names a folder for two files; '-' (stdout) is not one")
    goal = kitchen = None
    if args.goal is not None:
        goals, _ = read_goals(args.goal)
        if len(goals) != 1:
            raise CommandError(f"--goal: give one object, not {len(goals)}")
        goal = goals[0]
        kitchen = read_objects(args.kitchen)
    kb = open_kb(args.foon, args.cache_dir)
    robot = load_profile(kb, args.robot) if args.robot else None
    task = pddl_task(
        kb,
        goal,
        kitchen,
        level=args.level,
        robot=robot,
        unlimited=args.unlimited,
        relevant_only=not args.all_units,
    )
    try:
        paths = write_pddl(task, args.output)
    except OSError as exc:
        raise CommandError(f"cannot write {args.output}: {exc.strerror or exc}") from None
    print(
        f"{len(task.actions)} action(s), {len(task.forms)} object form(s): "
        + ", ".join(str(p) for p in paths),
        file=sys.stdout,
    )
    return 0
