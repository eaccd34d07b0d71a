"""Benchmark: scheduling 500-step plans (target: under 100 ms), and the heuristic's quality.

Random executable plans (step i makes one object from 1-3 earlier
objects or kitchen items; durations 1-30 s) of 500 steps are scheduled
by list scheduling on 2, 4 and 8 performers, each step free to go to any
of them or fixed to one; the CPU time of ``foonlogic.schedule.schedule``
(CPU, not wall-clock: the shared machine is often loaded; with its
default dependency rules, the state rule's query to Prolog included, and
of that the time of ``dependencies()`` alone) and the makespan against
the lower bound are reported.  One plan is scheduled before the timing,
so the first query's start of the process's semantics knowledge base is
not counted.  Then, on small
random cases, how often list scheduling alone is optimal (against the
exhaustive search).

    .venv/bin/python benchmarks/bench_schedule.py [--steps 500] [--plans 20]
"""

from __future__ import annotations

import argparse
import os
import platform
import random
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks._common import cpu_model, load_average  # noqa: E402
from foonlogic.model import Node, State, Step, TaskTree  # noqa: E402
from foonlogic.schedule import dependencies, schedule  # noqa: E402


def random_plan(rng: random.Random, n: int, performers, width: int = 8):
    kitchen = [Node(f"item {k}") for k in range(width)]
    made: list[Node] = []
    steps = []
    for i in range(n):
        pool = kitchen + made[-40:]  # recipes use recent intermediates
        ins = tuple(rng.sample(pool, rng.randint(1, min(3, len(pool)))))
        out = Node(f"thing {i}", (State("made"),))
        steps.append(Step(i + 1, "pour", ins, (out,), 1.0, rng.choice(performers)))
        made.append(out)
    return TaskTree(made[-1], tuple(steps)), kitchen


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--plans", type=int, default=20)
    ap.add_argument("--small", type=int, default=300, help="small cases for the optimality rate")
    args = ap.parse_args()
    print(
        f"{time.strftime('%Y-%m-%d')}, {platform.machine()} {cpu_model()}, {os.cpu_count()} "
        f"cores, Python {platform.python_version()}, load average "
        f"{' '.join(f'{x:.1f}' for x in load_average())}"
    )
    warm, kitchen0 = random_plan(random.Random(-1), args.steps, ["p0"])
    schedule(warm, kitchen=kitchen0, durations=1.0)
    print(
        "| performers | assignment | steps | median CPU time | max CPU time "
        "| of which dependencies (median) | makespan / lower bound (median, max) | target |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for k in (2, 4, 8):
        names = [f"p{j}" for j in range(k)]
        for mode in ("fixed", "free"):
            times, ratios, deps = [], [], []
            for seed in range(args.plans):
                rng = random.Random(seed)
                tree, kitchen = random_plan(rng, args.steps, names)
                table = [float(rng.randint(1, 30)) for _ in range(args.steps)]
                speed = {p: 1.0 + 0.25 * j for j, p in enumerate(names)}
                t0 = time.process_time()
                s = schedule(
                    tree,
                    kitchen=kitchen,
                    durations=lambda i, st, p, table=table, speed=speed: table[i] * speed[p],
                    performers=names if mode == "free" else None,
                )
                times.append(time.process_time() - t0)
                ratios.append(s.makespan / s.lower_bound)
                t0 = time.process_time()
                dependencies(tree.steps, kitchen)
                deps.append(time.process_time() - t0)
            med = statistics.median(times) * 1000
            print(
                f"| {k} | {mode} | {args.steps} | {med:.1f} ms | {max(times) * 1000:.1f} ms | "
                f"{statistics.median(deps) * 1000:.1f} ms | "
                f"{statistics.median(ratios):.3f}, {max(ratios):.3f} | < 100 ms "
                f"{'met' if med < 100 else 'MISSED'} |"
            )
    same = 0
    worst = 1.0
    for seed in range(args.small):
        rng = random.Random(10_000 + seed)
        n = rng.randint(2, 8)
        names = ["r1", "r2", "h"][: rng.randint(1, 3)]
        tree, kitchen = random_plan(rng, n, names, width=3)
        el = {i + 1: tuple(rng.sample(names, rng.randint(1, len(names)))) for i in range(n)}
        table = {(i, p): float(rng.randint(1, 9)) for i in range(n) for p in names}
        d = lambda i, st, p, table=table: table[(i, p)]  # noqa: E731
        exact = schedule(tree, kitchen=kitchen, durations=d, performers=el)
        heur = schedule(tree, kitchen=kitchen, durations=d, performers=el, exact_max=0)
        same += heur.makespan <= exact.makespan + 1e-9
        worst = max(worst, heur.makespan / exact.makespan)
    print(
        f"small cases (2-8 steps, 1-3 performers): list scheduling optimal in {same} of "
        f"{args.small}; worst makespan / optimum {worst:.3f}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
