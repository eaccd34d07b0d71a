"""Team options shared by ``retrieve``, ``plan``, ``execute`` and ``schedule``.

``--team FILE`` names a team file (:func:`foonlogic.team.read_team`);
``--robot`` may be repeated: two or more robots make a team of them (and
of the human, ``--human PROFILE``, whose budget is ``--human-steps M``).
One ``--robot`` keeps the single-robot planning of section 7.3.
``args.robot`` always holds the last ``--robot`` given (what the
single-robot code reads), ``args.robots`` all of them.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..retrieval import choose_human_steps
from ..team import Performer, Team, TeamPlan, read_team, register_team, simple_team, team_retrieve
from ..viz.success_table import plot_success_table
from .common import EXIT_NO_TREE, CommandError, goals_json, percent, print_json

__all__ = [
    "retrieve_team",
    "plan_team",
    "RobotAction",
    "add_team_options",
    "team_from_args",
    "team_plan",
    "team_table",
    "plan_team_text",
]


class RobotAction(argparse.Action):
    """``--robot P`` repeatable: ``robots`` collects them, ``robot`` is the last."""

    def __call__(self, parser, namespace, values, option_string=None):
        robots = list(getattr(namespace, "robots", None) or [])
        robots.append(values)
        namespace.robots = robots
        setattr(namespace, self.dest, values)


def add_team_options(p: argparse.ArgumentParser) -> None:
    """Add ``--team FILE`` (``--robot`` must use :class:`RobotAction`)."""
    p.add_argument(
        "--team",
        metavar="FILE",
        default=None,
        help="plan for a team: a TOML or JSON file naming performers (robots and "
        "humans), their profiles and limits (max_steps); each step goes to a "
        "performer, the tree and the assignment maximising the success "
        "probability under the limits (docs/teams.md). Repeating --robot makes "
        "a team too",
    )


def team_from_args(args) -> Team | None:
    """The team the options ask for, or None for single-robot planning.

    Raises
    ------
    CommandError
        For ``--team`` with ``--robot`` or ``--human``, or with ``--human-steps``.
    """
    robots = list(getattr(args, "robots", None) or [])
    if args.team:
        if robots or getattr(args, "human", None):
            raise CommandError(
                "--team names every performer and profile: not with --robot or --human"
            )
        return read_team(args.team)
    if len(robots) > 1:
        m = args.human_steps
        join = bool(args.human) or m == "auto" or (isinstance(m, int) and m > 0)
        return simple_team(robots, args.human, (0 if m == "auto" else m) if join else None)
    return None


def _human(team: Team) -> Performer | None:
    humans = [p for p in team.performers if p.kind == "human"]
    return humans[0] if len(humans) == 1 else None


def team_table(
    kb, goal, kitchen, team: Team, *, level: int, timeout, max_m: int | None = None
) -> list[TeamPlan]:
    """Row ``M``: the team's best plan when its one human takes at most ``M`` steps.

    Rows go up to ``max_m`` (by default the length of row 0's tree minus 1).
    """
    human = _human(team)
    if human is None:
        raise CommandError("a table over human budgets needs a team with exactly one human")
    rows: list[tuple[Any, list[dict]]] = []
    m = 0
    while True:
        t = Team(
            tuple(
                Performer(p.name, p.kind, p.profile, m) if p is human else p
                for p in team.performers
            ),
            team.source,
        )
        members = (
            register_team(kb, t)
            if not rows
            else [
                {**d, "max_steps": m if d["name"] == human.name else d["max_steps"]}
                for d in rows[0][1]
            ]
        )
        plan = team_retrieve(kb, goal, kitchen, t, level=level, timeout=timeout, members=members)
        rows.append((plan, members))
        if not plan.found:
            break
        limit = max_m if max_m is not None else max(len(rows[0][0].tree.steps) - 1, 0)
        if m >= limit:
            break
        m += 1
    return [r[0] for r in rows]


def team_plan(kb, goal, kitchen, team: Team, args) -> tuple[TeamPlan, list[TeamPlan] | None]:
    """The team plan of ``retrieve``/``execute``/``schedule`` (and, for ``auto``, the table)."""
    if getattr(args, "method", "optimal") not in ("optimal",):
        raise CommandError(
            "a team plan is the optimum of tree and assignment: use --method optimal"
        )
    if args.human_steps == "auto" and not args.team and _human(team) is not None:
        table = team_table(
            kb,
            goal,
            kitchen,
            team,
            level=args.level,
            timeout=getattr(args, "timeout", 10.0),
            max_m=getattr(args, "max_human_steps", None),
        )
        found = [t for t in table if t.found]
        if not found:
            return table[0], table
        trees = [t.tree for t in found]
        m = choose_human_steps(
            trees,
            epsilon=getattr(args, "epsilon", 0.2),
            target=getattr(args, "target", 0.5),
            max_steps=getattr(args, "max_human_steps", None),
        )
        return found[m], table
    if args.team and args.human_steps not in (0, "auto"):
        raise CommandError(
            "--team: the humans' budgets are the team file's max_steps, not --human-steps"
        )
    return team_retrieve(
        kb, goal, kitchen, team, level=args.level, timeout=getattr(args, "timeout", 10.0)
    ), None


def plan_team_text(plan: TeamPlan) -> str:
    """The team and, per step, every performer's rate (the chosen one marked)."""
    from ..retrieval import describe_missing, plan_text

    lines = [plan.team.describe()]
    if not plan.found:
        why = (
            "no assignment of a tree's steps meets the team's limits"
            if plan.reason == "limits"
            else describe_missing(plan.tree, "the team")
        )
        lines.append(f"no task tree for {plan.tree.goal}: {why}")
        return "\n".join(lines)
    lines.append(plan_text(plan.tree) + (f"  [{plan.method}]" if plan.method else ""))
    names = plan.team.names
    if plan.rates:
        lines.append("  rates per step (* the performer chosen):")
        lines.append("  " + f"{'step':>6}  " + "  ".join(f"{n[:12]:>12}" for n in names))
        for i, (step, rates) in enumerate(zip(plan.tree.steps, plan.rates, strict=True), start=1):
            cells = [
                f"{100 * rates.get(n, 0):>10.4g}%" + ("*" if n == step.performer else " ")
                for n in names
            ]
            lines.append("  " + f"{i:>6}  " + " ".join(cells))
    return "\n".join(lines)


# -- the team forms of retrieve and plan ----------------------------------------------


def retrieve_team(args, kb, goals, is_list, kitchen) -> int:
    """``retrieve`` with a team: the best plan of tree and assignment for each goal."""
    if args.method != "optimal":
        raise CommandError(
            "a team plan is the optimum of tree and assignment: use --method optimal (the default)"
        )
    plans = [team_plan(kb, goal, kitchen, args.team_obj, args)[0] for goal in goals]
    if args.json:
        out = [p.to_json() for p in plans]
        print_json(goals_json(out, is_list, getattr(args, "unmatched_kitchen", None)))
    else:
        print("\n\n".join(plan_team_text(p) for p in plans))
    return 0 if all(p.found for p in plans) else EXIT_NO_TREE


def plan_team(args, kb, goals, is_list, kitchen) -> int:
    """``plan`` with a team: the table over the human's budget (one human), and the plan."""
    team: Team = args.team_obj
    outputs: list[tuple[Any, list | None, int | None]] = []
    for goal in goals:
        humans = [p for p in team.performers if p.kind == "human"]
        if len(humans) != 1:
            plan, _ = team_plan(kb, goal, kitchen, team, args)
            outputs.append((plan, None, None))
            continue
        cap = args.max_human_steps
        if args.team and humans[0].max_steps is not None:
            cap = humans[0].max_steps if cap is None else min(cap, humans[0].max_steps)
        rows = team_table(
            kb, goal, kitchen, team, level=args.level, timeout=args.timeout, max_m=cap
        )
        found = [t for t in rows if t.found]
        if not found:
            outputs.append((rows[0], None, None))
            continue
        if args.human_steps == "auto":
            k = choose_human_steps(
                [t.tree for t in found], epsilon=args.epsilon, target=args.target, max_steps=cap
            )
        elif args.human_steps < len(found):
            k = args.human_steps
        else:
            raise CommandError(
                f"--human-steps {args.human_steps}: the table for "
                f"{found[0].tree.goal} has {len(found)} rows (budgets 0 to "
                f"{len(found) - 1})"
            )
        outputs.append((found[k], found, k))
    if args.plot:
        plan, table, m = outputs[0]
        if table is None:
            raise CommandError(
                "--plot draws the table over the human's budget: the team needs "
                "exactly one human, and a task tree"
            )
        plot_success_table([t.tree for t in table], m, args.plot, title=str(plan.tree.goal))
    if args.json:
        out = [
            {
                "goal": plan.tree.goal.to_json(),
                "found": plan.found,
                "table": None
                if table is None
                else [{**t.to_json(), "human_steps": i} for i, t in enumerate(table)],
                "chosen": m,
                "plan": plan.to_json(),
            }
            for plan, table, m in outputs
        ]
        print_json(goals_json(out, is_list, getattr(args, "unmatched_kitchen", None)))
    else:
        for i, (plan, table, m) in enumerate(outputs):
            if i:
                print()
            if table is not None:
                print(f"success table for {plan.tree.goal} (M = most steps the human takes):")
                print(f"  {'M':>3}  {'success':>10}  {'steps':>5}  units")
                for k, t in enumerate(table):
                    mark = "  <- chosen" if k == m else ""
                    print(
                        f"  {k:>3}  {percent(t.tree.success_probability):>10}  "
                        f"{len(t.tree.steps):>5}  {' '.join(map(str, t.tree.units))}{mark}"
                    )
            print(plan_team_text(plan))
        if args.plot:
            print(f"wrote {args.plot}", file=sys.stderr)
    return 0 if all(p.found for p, _, _ in outputs) else EXIT_NO_TREE
