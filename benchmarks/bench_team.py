"""Benchmark: the team optimum on the merged sample corpus (target: median under 10 ms).

The merged FOON-111 sample (../shared/foon-sample), a kitchen of all its
starting objects (objects no unit outputs), every object some unit
outputs as a goal; a team of 3 robots (the bundled NAO profile and two
seeded random profiles over the corpus's motions) and 1 human, timed
through Python (``foonlogic.team.team_retrieve``, profiles registered
once) for two kinds of limit: none (every step to its best performer)
and a human budget of 2 steps (the M-human rule over the robots).  A
limit on a robot (here: the arm takes at most 3 steps) takes the
``bound`` method when the limits do not bind on the unlimited optimum
(one retrieval and an assignment: with the unlimited human of rate 1.0
they never do) and the enumeration of every task tree when they do (the
same limit with a human budget of 2); those rows run on a seeded sample
of ``--limited-goals`` goals with ``--limited-timeout`` seconds each
(enumeration of the corpus's 50-unit trees does not end in any useful
time).  Wall-clock
and CPU time per goal; the first query of each kind builds retrieval's
indexes, so each kind is run once over all goals before it is timed.

    .venv/bin/python benchmarks/bench_team.py [--corpus ../shared/foon-sample] [--repeat 1]
        [--limited-goals 80] [--limited-timeout 2] [--only-limited]
"""

from __future__ import annotations

import argparse
import os
import platform
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks._common import cpu_model, load_average  # noqa: E402
from foonlogic import KnowledgeBase  # noqa: E402
from foonlogic.errors import QueryLimitError  # noqa: E402
from foonlogic.team import Performer, Team, register_team, team_retrieve  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--corpus", default=str(ROOT.parent / "shared" / "foon-sample"))
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--limited-goals",
        type=int,
        default=80,
        help="goals (a seeded sample) for the robot-limit row; 0: no such row",
    )
    ap.add_argument(
        "--limited-timeout",
        type=float,
        default=2.0,
        help="seconds per goal for the robot-limit row",
    )
    ap.add_argument("--only-limited", action="store_true", help="only the robot-limit rows")
    args = ap.parse_args()
    kb = KnowledgeBase([args.corpus])
    units = kb.units(3)
    outs = {n for u in units for n in u.outputs}
    ins = {n for u in units for n in u.inputs}
    kitchen = sorted(ins - outs, key=str)
    goals = sorted(outs, key=str)
    motions = sorted({u.motion.lower() for u in units})
    rng = random.Random(args.seed)
    tmp = Path(tempfile.mkdtemp())
    profiles = []
    for k in (1, 2):
        path = tmp / f"robot{k}.tsv"
        path.write_text(
            "".join(f"{m}\t{rng.choice([0.01, 0.5, 0.7, 0.8, 0.9, 0.95])}\n" for m in motions)
        )
        profiles.append(str(path))
    robots = (
        Performer("nao", profile="nao"),
        Performer("arm", profile=profiles[0]),
        Performer("mobile", profile=profiles[1]),
    )
    teams = {
        "no limits": Team(robots + (Performer("human", "human"),)),
        "human budget 2": Team(robots + (Performer("human", "human", max_steps=2),)),
    }
    limited = (
        Performer("nao", profile="nao"),
        Performer("arm", profile=profiles[0], max_steps=3),
        Performer("mobile", profile=profiles[1]),
    )
    if args.only_limited:
        teams.clear()
    if args.limited_goals:
        # the human (rate 1.0) unlimited: the arm's limit never binds (method bound)
        teams["robot limit (arm <= 3)"] = Team(limited + (Performer("human", "human"),))
        # with a human budget too: the limits bind (the human is best at every step)
        teams["robot limit (arm <= 3), human budget 2"] = Team(
            limited + (Performer("human", "human", max_steps=2),)
        )
    sample = sorted(
        random.Random(args.seed).sample(goals, min(args.limited_goals, len(goals))), key=str
    )
    print(
        f"{time.strftime('%Y-%m-%d')}, {platform.machine()} {cpu_model()}, {os.cpu_count()} "
        f"cores, Python {platform.python_version()}, load average "
        f"{' '.join(f'{x:.1f}' for x in load_average())}; {len(units)} units, "
        f"{len(kitchen)} kitchen objects, {len(goals)} goals"
    )
    print(
        "| limits | method(s) | found | median wall | median CPU | p95 wall | max wall | "
        "target (median < 10 ms) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for label, team in teams.items():
        members = register_team(kb, team)
        is_limited = label.startswith("robot limit")
        these, limit = (sample, args.limited_timeout) if is_limited else (goals, 10.0)
        if not is_limited:
            for g in these:  # warm: indexes, kitchen, graphs
                try:
                    team_retrieve(kb, g, kitchen, team, members=members)
                except QueryLimitError:
                    pass
        wall, cpu, found, methods, timeouts = [], [], 0, {}, 0
        for _ in range(args.repeat):
            for g in these:
                t0, c0 = time.perf_counter(), time.process_time()
                try:
                    plan = team_retrieve(kb, g, kitchen, team, members=members, timeout=limit)
                except QueryLimitError:
                    timeouts += 1
                    plan = None
                wall.append((time.perf_counter() - t0) * 1000)
                cpu.append((time.process_time() - c0) * 1000)
                if plan is not None:
                    found += plan.found
                    if plan.method:
                        methods[plan.method] = methods.get(plan.method, 0) + 1
        xs = sorted(wall)
        p95 = xs[max(0, int(round(0.95 * len(xs))) - 1)]
        med = statistics.median(wall)
        how = ", ".join(f"{m} {n}" if is_limited else m for m, n in sorted(methods.items()))
        print(
            f"| {label} | {how} | {found}/{len(wall)}"
            + (f" ({timeouts} over the {limit:g} s limit)" if timeouts else "")
            + f" | {med:.2f} ms | {statistics.median(cpu):.2f} ms | {p95:.1f} ms | "
            f"{xs[-1]:.0f} ms | {'met' if med < 10 else 'MISSED'} |"
        )
    kb.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
