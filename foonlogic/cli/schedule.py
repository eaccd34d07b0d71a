"""``foonlogic schedule``: a parallel schedule of a task tree on its performers.

Retrieves the task tree as ``retrieve`` does (optimal by default, with M
human steps), then schedules it: steps between which no object passes
run at the same time on different performers.  Prints start, end and
performer per step, the makespan and the critical-path lower bound; with
``--plot`` draws a Gantt chart.  The scheduler is
:func:`foonlogic.schedule.schedule` (docs/schedules.md).
"""

from __future__ import annotations

import sys

from ..retrieval import plan_text
from ..schedule import DEFAULT_DURATION, EXACT_MAX, plan_durations, plot_schedule, schedule
from .argtypes import human_steps, plot_file, positive_number, whole_number
from .common import EXIT_NO_TREE, CommandError, print_json
from .retrieve import FORMS_HELP, add_planning_options, load_planning_inputs, retrieve_with
from .teams import plan_team_text, team_plan

__all__ = ["register", "EXIT_NO_TREE"]


def register(sub) -> None:
    p = sub.add_parser(
        "schedule",
        help="schedule a task tree's steps in parallel on its performers",
        description="Retrieve the task tree that makes the goal (as 'retrieve' does), then "
        "schedule its steps: a step starts when the steps it depends on (those "
        "whose outputs it takes) have ended and its performer is free, so steps "
        "of the robot and of the human without a dependency run at the same time. "
        "Durations come from each performer's profile (a 'duration' column), else "
        "the FOON's times of the unit, else --default-duration. Prints start, end "
        "and performer of every step, the makespan and the critical-path lower "
        "bound. Up to --exact-max steps the schedule is optimal (exhaustive "
        "search); above, list scheduling (a heuristic; it says how far it may be "
        "from the bound). " + FORMS_HELP,
        epilog="Exit status: 0 when the goal has a task tree (and it was scheduled), 2 when it "
        "has none (the output says what the kitchen lacks), 1 on errors.",
    )
    add_planning_options(p)
    p.add_argument(
        "--method",
        choices=("optimal", "greedy"),
        default="optimal",
        help="how the task tree is retrieved (default: optimal)",
    )
    p.add_argument(
        "--human-steps",
        type=human_steps,
        default=0,
        metavar="M|auto",
        help="give the M steps the robot is worst at to the human (default: 0); "
        "auto chooses M as 'plan' does",
    )
    p.add_argument(
        "--default-duration",
        type=positive_number,
        default=DEFAULT_DURATION,
        metavar="SECONDS",
        help="seconds of a step that neither a profile nor the FOON times "
        f"(default: {DEFAULT_DURATION:g})",
    )
    p.add_argument(
        "--exact-max",
        type=whole_number,
        default=EXACT_MAX,
        metavar="N",
        help=f"search exhaustively (optimal) up to N steps (default: {EXACT_MAX})",
    )
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        type=plot_file,
        help="also draw the schedule as a Gantt chart (the format is the extension: "
        ".png, .svg, .pdf, .jpg, ...; '-': a PNG on standard output)",
    )
    p.set_defaults(func=cmd_schedule)


def cmd_schedule(args) -> int:
    kb, goals, is_list, kitchen, robot, human = load_planning_inputs(args)
    if len(goals) != 1:
        raise CommandError(f"schedule takes one goal; {args.goal} holds {len(goals)}")
    team = args.team_obj
    if team is not None:
        plan, _ = team_plan(kb, goals[0], kitchen, team, args)
        tree = plan.tree
        profiles = {p.name: (f"team:{p.name}" if p.profile else None) for p in team.performers}
        text = plan_team_text(plan)
        plan_json = plan.to_json()
    else:
        tree = retrieve_with(args, kb, goals[0], kitchen, robot, human)
        profiles = {"robot": robot, "human": human}
        text = plan_text(tree)
        plan_json = tree.to_json()
    if not tree.found:
        if args.json:
            print_json(
                {"plan": plan_json, "schedule": None, "unmatched_kitchen": args.unmatched_kitchen}
            )
        else:
            print(text)
        return EXIT_NO_TREE
    durations = plan_durations(kb, tree, profiles, default=args.default_duration)
    from ..execution import plan_kitchen

    result = schedule(
        tree,
        kitchen=plan_kitchen(tree, kitchen, unlimited=args.unlimited),
        durations=durations,
        exact_max=args.exact_max,
    )
    if args.plot:
        try:
            plot_schedule(result, args.plot, title=str(tree.goal))
        except OSError as exc:
            raise CommandError(f"cannot write {args.plot}: {exc.strerror or exc}") from None
    if args.json:
        print_json(
            {
                "plan": plan_json,
                "schedule": result.to_json(),
                "unmatched_kitchen": args.unmatched_kitchen,
            }
        )
    else:
        print(text)
        print(result.text())
        if args.plot:
            print(f"wrote {args.plot}", file=sys.stderr)
    return 0
