"""Commands that plan: ``retrieve`` (task trees) and ``plan`` (the success table).

``retrieve`` finds the task tree that makes a goal from a kitchen, with
the greedy method of Algorithm 2, the optimal (weighted) method of
section 7.2, or every tree; ``plan`` prints, like Fig. 7.5, the best
success probability for every number of human steps, picks one and
prints that plan (and draws the table as a bar chart with ``--plot``).
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from typing import Any

from ..inputs import read_goal_arg, read_kitchen_arg, resolve_goals
from ..model import TaskTree
from ..retrieval import (
    choose_human_steps,
    describe_missing,
    plan_text,
    retrieve,
    success_table,
    task_trees,
)
from ..viz.success_table import plot_success_table
from ..weights import load_profile
from .argtypes import human_steps, output_file, plot_file, positive_number, unit_interval
from .common import (
    EXIT_NO_TREE,
    GOAL_HELP,
    CommandError,
    add_foon_option,
    add_unlimited_option,
    check_kitchen,
    goals_json,
    open_kb,
    percent,
    print_json,
)
from .progress import progress_bar
from .teams import RobotAction, add_team_options, plan_team, retrieve_team, team_from_args

__all__ = [
    "register",
    "EXIT_NO_TREE",
    "FORMS_HELP",
    "add_planning_options",
    "load_planning_inputs",
    "retrieve_with",
]

FORMS_HELP = (
    "Goals and kitchens are files (or inline text) in the canonical JSON form "
    '{"label": ..., "states": [...], "ingredients": [...]} (a state is a string or '
    '{"label": "in", "relative": "bowl"}), in the course form of FOON course tools '
    '(a "container" key: kitchen.json and goal_nodes.json are read as they are), or as '
    "FOON-text object blocks (O and S lines). A goal file holding a list answers "
    "each goal in turn, loading the FOON once. A goal may also be a bare label. Kitchen "
    "items that match no FOON object are warned about (with the nearest labels; "
    "listed as unmatched_kitchen in --json output); --strict makes them errors."
)


def add_planning_options(p: argparse.ArgumentParser) -> None:
    """The options of ``retrieve``, ``plan`` and ``schedule``: goal, kitchen, profiles, search."""
    add_foon_option(p)
    p.add_argument(
        "--goal",
        required=True,
        metavar="GOAL",
        help=GOAL_HELP + "; a list of goals is answered goal by goal",
    )
    p.add_argument(
        "--kitchen",
        required=True,
        metavar="KITCHEN",
        help="the objects the kitchen holds (same forms as --goal)",
    )
    p.add_argument(
        "--robot",
        metavar="PROFILE",
        default=None,
        action=RobotAction,
        help="robot profile: a file of motion success rates (label<TAB>rate lines) "
        "or a bundled profile's name (nao); default: the FOON's weighted motion "
        "lines, else every motion succeeds. Repeat it for a team of robots "
        "(each step to the best one; with --human and --human-steps M the "
        "human takes at most M steps)",
    )
    add_team_options(p)
    p.add_argument(
        "--human",
        metavar="PROFILE",
        default=None,
        help="the human assistant's profile (default: the human always succeeds)",
    )
    p.add_argument(
        "--level",
        type=int,
        choices=(1, 2, 3),
        default=3,
        help="hierarchy level at which objects are compared: 3 label, states and "
        "ingredients (default), 2 ignores ingredients, 1 labels only",
    )
    p.add_argument(
        "--timeout",
        type=positive_number,
        default=10.0,
        metavar="SECONDS",
        help="give up a search after this long, with an error (default: 10)",
    )
    p.add_argument(
        "--epsilon",
        type=unit_interval,
        default=0.2,
        metavar="E",
        help="--human-steps auto: stop delegating once further human steps would "
        "add less than E each, on average, to the success probability "
        "(default: 0.2)",
    )
    p.add_argument(
        "--target",
        type=unit_interval,
        default=0.5,
        metavar="P",
        help="--human-steps auto: the success probability to reach first "
        "(default: 0.5; if no M reaches it, the M of the best one)",
    )
    p.add_argument(
        "--max-human-steps",
        type=int,
        default=None,
        metavar="K",
        help="--human-steps auto: the most steps the human will take",
    )
    add_unlimited_option(p)
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    draw = p.add_argument_group(
        "drawing the task tree (one goal; object nodes green, motion nodes coloured by "
        "performer: robot blue, human orange)"
    )
    for fmt, what in (
        ("dot", "graphviz DOT text (needs nothing installed)"),
        ("svg", "SVG, drawn by graphviz"),
        ("png", "PNG, drawn by graphviz"),
    ):
        draw.add_argument(
            f"--{fmt}",
            metavar=f"OUT.{fmt}",
            default=None,
            type=_drawing_file,
            help=f"also write the task tree as {what}; '-' for stdout (default: not drawn)",
        )


def register(sub) -> None:
    p = sub.add_parser(
        "retrieve",
        help="find the task tree that makes a goal from a kitchen",
        description="Load FOON files (merged into one universal FOON) and retrieve the task "
        "tree that makes the goal from what the kitchen holds: the units in an "
        "executable order, each with its performer and success rate, and the "
        "tree's success probability. " + FORMS_HELP,
        epilog="Exit status: 0 when every goal has a task tree, 2 when some goal has none "
        "(the output says what the kitchen lacks), 1 for errors such as a goal that is "
        "not in the FOON.",
    )
    add_planning_options(p)
    p.add_argument(
        "--method",
        choices=("optimal", "greedy", "all", "planner"),
        default="optimal",
        help="optimal: the highest success probability (exact); greedy: Algorithm 2, "
        "the first unit whose inputs are all at hand; all: every task tree; "
        "planner: a PDDL planner's plan on the FOON's PDDL form (see --planner, "
        "docs/semantics.md)",
    )
    p.add_argument(
        "--planner",
        choices=("fast-downward", "pyperplan"),
        default="fast-downward",
        help="--method planner: Fast Downward, optimal on the action costs (the "
        "most probable plan; the default), or pyperplan (no costs: a short plan)",
    )
    p.add_argument(
        "--search-order",
        action="store_true",
        help="the search as if the kitchen only grew: the best tree (every tree "
        "with --method all) in the search's order, without the execution "
        "semantics that order it to execute as the kitchen changes, repair it "
        "or report the conflict, and by which optimal counts only trees that "
        "execute (docs/semantics.md; not with --method planner)",
    )
    p.add_argument(
        "--no-repair",
        action="store_true",
        help="the post-pass only reorders: a tree that no order makes executable "
        "is reported as a conflict, no restoring unit is added",
    )
    p.add_argument(
        "--human-steps",
        type=human_steps,
        default=0,
        metavar="M|auto",
        help="give the M steps the robot is worst at to a human (0 <= M <= N-1 for "
        "a tree of N steps); auto chooses M (see --epsilon, --target)",
    )
    p.add_argument(
        "--limit",
        type=int,
        default=100,
        metavar="N",
        help="--method all: print at most N trees per goal (default: 100)",
    )
    p.set_defaults(func=cmd_retrieve)

    p = sub.add_parser(
        "plan",
        help="print the success table for every number of human steps and the chosen plan",
        description="For every number M of human steps, the best task tree and its success "
        "probability (Fig. 7.5 of the dissertation); then the M chosen "
        "automatically and its plan. " + FORMS_HELP,
    )
    add_planning_options(p)
    p.add_argument(
        "--human-steps",
        type=human_steps,
        default="auto",
        metavar="M|auto",
        help="the plan to print: auto (default) chooses M from the table "
        "(see --epsilon, --target); a number M takes that row",
    )
    p.add_argument(
        "--all-rows",
        action="store_true",
        help="a row for every M for which some tree has more than M steps (by "
        "default the rows stop at the length of the best tree without help, "
        "minus one; the last rows of a full table can take long)",
    )
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        type=plot_file,
        help="also draw the table as a bar chart, the chosen M in red (the format is "
        "the extension: .png, .svg, .pdf, .jpg, ...)",
    )
    p.set_defaults(func=cmd_plan)


def _drawing_file(text: str):
    return text if text == "-" else output_file(text)


def _drawings(args) -> list[tuple[str, Any]]:
    """The (format, path) pairs asked for with --dot/--svg/--png, checked before any work."""
    out = [
        (fmt, getattr(args, fmt))
        for fmt in ("dot", "svg", "png")
        if getattr(args, fmt, None) is not None
    ]
    if sum(1 for _, p in out if p == "-") > 1:
        raise CommandError("only one of --dot/--svg/--png can write to stdout ('-')")
    if any(p == "-" for _, p in out) and args.json:
        raise CommandError("--json prints on stdout: write the drawing to a file, not '-'")
    if out and getattr(args, "method", None) == "all":
        raise CommandError("--dot/--svg/--png draw one task tree: not with --method all")
    if any(fmt != "dot" for fmt, _ in out):
        from ..viz.tree_graph import graphviz_available

        if not graphviz_available():
            raise CommandError(
                "--svg and --png need graphviz's dot program (Debian package "
                "graphviz, installed by scripts/setup.sh); --dot needs nothing"
            )
    return out


def _draw(drawings, trees: list) -> None:
    """Write the drawings of the one tree in ``trees`` (nothing for a tree not found)."""
    from ..viz.tree_graph import render_tree

    if not drawings:
        return
    if len(trees) != 1:
        raise CommandError("--dot/--svg/--png draw one task tree: give one goal")
    tree = trees[0]
    if not tree.found:
        print(f"no task tree for {tree.goal}: nothing drawn", file=sys.stderr)
        return
    for fmt, path in drawings:
        try:
            written = render_tree(tree, path, fmt)
        except (OSError, ValueError) as exc:
            raise CommandError(
                f"cannot write {path}: {getattr(exc, 'strerror', None) or exc}"
            ) from None
        if written is not None:
            print(f"wrote {written}", file=sys.stderr)


def load_planning_inputs(args):
    """``(kb, goals, is_list, kitchen, robot, human)`` read from the planning options.

    Bad goal and kitchen files fail before the FOON loads; the kitchen is
    prepared once for every goal (:meth:`~foonlogic.kb.KnowledgeBase.kitchen`).
    """
    goal_file = read_goal_arg(args.goal)  # bad input fails before the FOON loads
    kitchen_file = read_kitchen_arg(args.kitchen)
    team = team_from_args(args)
    kb = open_kb(args.foon, args.cache_dir, args.strict)
    args.team_obj = team
    if team is not None:
        goals = resolve_goals(kb, goal_file, level=args.level)
        args.unmatched_kitchen = check_kitchen(args, kb, kitchen_file)
        return kb, goals, goal_file.is_list, list(kitchen_file.items), None, None
    robot = load_profile(kb, args.robot) if args.robot else None
    human = load_profile(kb, args.human, name="human") if args.human else None
    goals = resolve_goals(kb, goal_file, level=args.level)  # unknown goals fail before output
    args.unmatched_kitchen = check_kitchen(args, kb, kitchen_file)
    # matched, passed over and made into a graph once for every goal
    kitchen = kb.kitchen(
        list(kitchen_file.items),
        level=args.level,
        robot=robot,
        human=human,
        timeout=getattr(args, "timeout", None) or 10,
    )
    return kb, goals, goal_file.is_list, kitchen, robot, human


def retrieve_with(args, kb, goal, kitchen, robot, human, method=None) -> TaskTree:
    """The task tree of ``goal`` as the planning options in ``args`` ask (retrieve, schedule).

    Options a command does not have (``schedule`` has no ``--search-order``,
    ``--no-repair`` or ``--planner``) keep :func:`~foonlogic.retrieval.retrieve`'s defaults;
    ``method`` overrides ``--method``.
    """
    return retrieve(
        kb,
        goal,
        kitchen,
        method=method or args.method,
        level=args.level,
        robot=robot,
        human=human,
        human_steps=args.human_steps,
        timeout=args.timeout,
        epsilon=args.epsilon,
        target=args.target,
        max_human_steps=args.max_human_steps,
        executable=not getattr(args, "search_order", False),
        repair=not getattr(args, "no_repair", False),
        unlimited=args.unlimited,
        planner=getattr(args, "planner", None) or "fast-downward",
    )


def _progress(n: int, desc: str):
    return progress_bar(n, desc, "goal")


def cmd_retrieve(args) -> int:
    if args.limit < 1:
        raise CommandError("--limit must be at least 1")
    drawings = _drawings(args)
    if args.search_order and args.method == "planner":
        raise CommandError("--search-order does not go with --method planner")
    kb, goals, is_list, kitchen, robot, human = load_planning_inputs(args)
    if args.team_obj is not None:
        return retrieve_team(args, kb, goals, is_list, kitchen)
    results: list[Any] = []
    bar = _progress(len(goals), "retrieving")
    try:
        for goal in goals:
            if args.method == "all":
                if args.human_steps == "auto":
                    raise CommandError(
                        "--human-steps auto chooses one tree; it does not go with --method all"
                    )
                trees = list(
                    task_trees(
                        kb,
                        goal,
                        kitchen,
                        level=args.level,
                        robot=robot,
                        human=human,
                        human_steps=args.human_steps,
                        limit=args.limit,
                        timeout=args.timeout,
                        executable=not args.search_order,
                        repair=not args.no_repair,
                        unlimited=args.unlimited,
                    )
                )
                if not trees:  # none executes: the best tree's conflict, as retrieve says it
                    trees = [retrieve_with(args, kb, goal, kitchen, robot, human, "optimal")]
                results.append(trees)
            else:
                results.append(retrieve_with(args, kb, goal, kitchen, robot, human))
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    found = all(_found(r) for r in results)
    if drawings and len(goals) != 1:
        raise CommandError("--dot/--svg/--png draw one task tree: give one goal")
    if args.json:
        out = [
            _all_json(goal, r, args.limit) if isinstance(r, list) else r.to_json()
            for goal, r in zip(goals, results, strict=True)
        ]
        print_json(goals_json(out, is_list, args.unmatched_kitchen))
    else:
        _text_out(drawings, _print_results, results, args)
    _draw(drawings, results)
    return 0 if found else EXIT_NO_TREE


def _text_out(drawings, fn, *a) -> None:
    """Run ``fn`` printing on stdout, or on stderr when a drawing goes to stdout."""
    if any(p == "-" for _, p in drawings):
        with contextlib.redirect_stdout(sys.stderr):
            fn(*a)
    else:
        fn(*a)


def _print_results(results, args) -> None:
    for i, r in enumerate(results):
        if i:
            print()
        if isinstance(r, list):
            if r and r[0].found:
                print(
                    f"{len(r)} task tree(s) for {r[0].goal}"
                    + (f" (the first {args.limit})" if len(r) >= args.limit else "")
                )
            for j, t in enumerate(r, start=1):
                print((f"#{j} " if t.found else "") + plan_text(t))
        else:
            print(plan_text(r))


def _all_json(goal, trees: list, limit: int) -> dict:
    """``retrieve --method all --json`` for one goal: every tree under ``"trees"``."""
    found = bool(trees) and trees[0].found
    return {
        "goal": trees[0].goal.to_json() if trees else goal.to_json(),
        "found": found,
        "trees": [t.to_json() for t in trees] if found else [],
        "missing": [] if found else [n.to_json() for n in trees[0].missing],
        "limit": limit,
        "truncated": found and len(trees) >= limit,
    }


def _found(r) -> bool:
    return all(t.found for t in r) if isinstance(r, list) else r.found


def cmd_plan(args) -> int:
    drawings = _drawings(args)
    kb, goals, is_list, kitchen, robot, human = load_planning_inputs(args)
    if args.plot and is_list and len(goals) > 1:
        raise CommandError("--plot draws one table: give one goal")
    if drawings and len(goals) != 1:
        raise CommandError("--dot/--svg/--png draw one task tree: give one goal")
    if args.team_obj is not None:
        return plan_team(args, kb, goals, is_list, kitchen)
    outputs: list[tuple[Any, list[TaskTree], int | None, TaskTree]] = []
    found = True
    bar = _progress(len(goals), "planning (a search per number of human steps)")
    with bar:
        for goal in goals:
            table = success_table(
                kb,
                goal,
                kitchen,
                level=args.level,
                robot=robot,
                human=human,
                timeout=args.timeout,
                max_human_steps=(
                    "best"
                    if args.all_rows is False and args.max_human_steps is None
                    else args.max_human_steps
                ),
                unlimited=args.unlimited,
            )
            if not table:
                tree = retrieve(
                    kb,
                    goal,
                    kitchen,
                    level=args.level,
                    robot=robot,
                    human=human,
                    timeout=args.timeout,
                )
                outputs.append((goal, table, None, tree))
                found = False
                bar.update(1)
                continue
            if args.human_steps == "auto":
                m = choose_human_steps(
                    table, epsilon=args.epsilon, target=args.target, max_steps=args.max_human_steps
                )
            elif args.human_steps < len(table):
                m = args.human_steps
            else:
                raise CommandError(
                    f"--human-steps {args.human_steps}: every task tree for "
                    f"{table[0].goal} has at most {len(table)} steps, and the human "
                    f"can take at most N-1 of N"
                )
            outputs.append((goal, table, m, table[m]))
            bar.update(1)
    if args.plot:
        goal, table, chosen, tree = outputs[0]
        if not table:
            raise CommandError(
                f"no task tree for {tree.goal}, nothing to plot: {describe_missing(tree)}"
            )
        assert chosen is not None  # a table has its chosen number of human steps
        plot_success_table(table, chosen, args.plot, title=f"{tree.goal}")
    if args.json:
        out = [
            {
                "goal": tree.goal.to_json(),
                "found": tree.found,
                "table": [t.to_json() for t in table],
                "chosen": m,
                "plan": tree.to_json(),
            }
            for goal, table, m, tree in outputs
        ]
        print_json(goals_json(out, is_list, args.unmatched_kitchen))
    else:
        _text_out(drawings, _print_plans, outputs, args)
    _draw(drawings, [tree for _, _, _, tree in outputs])
    return 0 if found else EXIT_NO_TREE


def _print_plans(outputs, args) -> None:
    for i, (_goal, table, m, tree) in enumerate(outputs):
        if i:
            print()
        if not table:
            print(plan_text(tree))
            continue
        print(f"success table for {tree.goal} (M = human steps):")
        print(f"  {'M':>3}  {'success':>10}  {'steps':>5}  units")
        for t in table:
            mark = "  <- chosen" if t.human_steps == m else ""
            print(
                f"  {t.human_steps:>3}  {percent(t.success_probability):>10}  "
                f"{len(t.steps):>5}  {' '.join(map(str, t.units))}{mark}"
            )
        if args.human_steps == "auto":
            print(
                f"chosen M = {m} (epsilon {args.epsilon}, target {args.target}"
                + (
                    f", at most {args.max_human_steps} human steps"
                    if args.max_human_steps is not None
                    else ""
                )
                + ")"
            )
        else:
            print(f"M = {m} (as asked)")
        print(plan_text(tree))
    if args.plot:
        print(f"wrote {args.plot}", file=sys.stderr)
