"""Benchmark: plans that execute, and PDDL planners as a method (issue 14).

On the merged sample corpus (../shared/foon-sample) with a kitchen of all
its starting objects (objects no unit outputs), for every object some
unit outputs as goal:

1. *stalls*: the optimal tree as the search returns it
   (``executable=False``) and after the post-pass of ``kb/execution/semantics.pl``
   (the default), each run in the simulator with every step succeeding;
   how many stall ("cannot start"), how many the post-pass reordered,
   repaired or reported as a conflict;
2. *planners*: per goal, optimal retrieval (with the post-pass) against
   Fast Downward (optimal, on the action costs) and pyperplan through
   unified-planning: time (ms), plan length, success probability and the
   share of goals each solves.  Without a profile every rate is 1.0, so
   the NAO profile is used (costs differ).

Run:  .venv/bin/python benchmarks/bench_semantics.py [--sections stalls planners]
      [--goals N] [--every N] [--planners fast-downward pyperplan] [--corpus DIR]
Markdown tables for benchmarks/RESULTS.md go to stdout.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import sys
import time
from datetime import date
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks._common import cpu_model, mem_total, swipl_version  # noqa: E402
from foonlogic.execution import SimulatedRobot, execute, plan_kitchen  # noqa: E402
from foonlogic.experiment import goal_pool, starting_pool  # noqa: E402
from foonlogic.kb import KnowledgeBase  # noqa: E402
from foonlogic.planning import PlannerError  # noqa: E402
from foonlogic.retrieval import retrieve  # noqa: E402
from foonlogic.tree_query import query, query_args, tree_from_json  # noqa: E402
from foonlogic.weights import load_profile  # noqa: E402


def machine() -> str:
    return (
        f"{date.today().isoformat()}, {cpu_model()}, {mem_total()} RAM, Python "
        f"{platform.python_version()}, {swipl_version()}"
    )


def stalls(tree, kitchen) -> bool:
    """Whether ``tree`` stalls in the simulator with every step succeeding."""
    report = execute(tree, plan_kitchen(tree, kitchen), robot=SimulatedRobot(0))
    return report.status != "done"


def old_post_pass(kb, goal, kitchen, tree):
    """What the post-pass made of the search's best tree before the search counted only trees
    that execute: the tree through the post-pass (the ``units_tree`` endpoint)."""
    args = query_args(goal, kitchen, 3, None, None, 0, 10.0, "optimal")
    args.update(units=list(tree.units), post_pass=True)
    return tree_from_json(query(kb, "units_tree", args))


def section_stalls(kb, kitchen, goals) -> None:
    print("## Plans that execute (`benchmarks/bench_semantics.py --sections stalls`)\n")
    print(machine() + ".\n")
    print(
        f"Merged sample corpus: {len(kb)} units, kitchen of all {len(kitchen)} starting "
        f"objects, every one of the {len(goals)} objects some unit outputs as goal, optimal "
        "retrieval, no profile; each tree run in the simulator with every step succeeding.\n"
    )
    load0 = os.getloadavg()
    search = {"trees": 0, "stall": 0}
    rows = {
        name: {"trees": 0, "stall": 0, "as_found": 0, "reordered": 0, "repaired": 0, "conflict": 0}
        for name in ("post-pass", "optimal")
    }
    rescued, worse = 0, 0
    ms, cpu = [], []
    for g in goals:
        t0 = retrieve(kb, g, kitchen, executable=False)
        if t0.found:
            search["trees"] += 1
            search["stall"] += stalls(t0, kitchen)
            old = old_post_pass(kb, g, kitchen, t0)
        else:
            old = t0
        w0, c0 = time.perf_counter(), time.process_time()
        new = retrieve(kb, g, kitchen)
        ms.append((time.perf_counter() - w0) * 1000)
        cpu.append((time.process_time() - c0) * 1000)
        for name, t in (("post-pass", old), ("optimal", new)):
            row = rows[name]
            if t.reason == "conflict":
                row["conflict"] += 1
            elif t.found:
                row["trees"] += 1
                row[t.order] += 1
                row["stall"] += stalls(t, kitchen)
        if old.reason == "conflict" and new.found:
            rescued += 1
        if old.found and new.found and new.success_probability < old.success_probability - 1e-12:
            worse += 1
    load1 = os.getloadavg()
    print(
        "| retrieval | trees returned | stall in the simulator | as found | reordered | "
        "repaired | reported as conflict |"
    )
    print("|---|---|---|---|---|---|---|")
    print(f"| search only (`executable=False`) | {search['trees']} | {search['stall']} | | | | |")
    for name, label in (
        ("post-pass", "search's best tree, then the post-pass (before)"),
        ("optimal", "optimal counting only trees that execute (now)"),
    ):
        r = rows[name]
        print(
            f"| {label} | {r['trees']} | {r['stall']} | {r['as_found']} | {r['reordered']} | "
            f"{r['repaired']} | {r['conflict']} |"
        )
    print(
        f"\nGoals whose best tree conflicts and that now get a tree that executes: {rescued}; "
        f"goals whose tree is now less probable than before: {worse} (must be 0).\n"
    )
    print(
        f"Optimal retrieval with the semantics through Python "
        f"({os.environ.get('FOONLOGIC_ENGINE', 'janus')}): median "
        f"{statistics.median(ms):.1f} ms wall / {statistics.median(cpu):.1f} ms CPU, "
        f"p95 {sorted(ms)[int(0.95 * (len(ms) - 1))]:.1f} ms, max {max(ms):.1f} ms per goal; "
        f"load average {load0[0]:.2f} before, {load1[0]:.2f} after.\n"
    )


def section_planners(kb, kitchen, goals, planners=("fast-downward", "pyperplan")) -> None:
    print(
        "## Optimal retrieval vs PDDL planners (`benchmarks/bench_semantics.py --sections "
        "planners`)\n"
    )
    print(machine() + ".\n")
    load_profile(kb, "nao")
    print(
        f"Merged sample corpus, kitchen of all {len(kitchen)} starting objects, "
        f"{len(goals)} goals (objects some unit outputs), NAO profile; the planners through "
        "unified-planning on the goal's PDDL task (`foonlogic.pddl`), time including "
        "writing and reading the PDDL; 10 s per goal.\n"
    )
    rows = {}
    per_goal: dict[str, list] = {}
    methods: list[tuple[str, dict[str, Any]]] = [
        ("optimal (executable trees)", {"method": "optimal"})
    ]
    if "fast-downward" in planners:
        methods.append(
            ("Fast Downward (optimal)", {"method": "planner", "planner": "fast-downward"})
        )
    if "pyperplan" in planners:
        methods.append(("pyperplan", {"method": "planner", "planner": "pyperplan"}))
    load0 = os.getloadavg()
    for name, kwargs in methods:
        times, lengths, probs, solved, errors = [], [], [], 0, 0
        found_p: list[float | None] = []
        per_goal[name] = found_p
        for g in goals:
            t0 = time.perf_counter()
            try:
                tree = retrieve(kb, g, kitchen, robot="nao", timeout=10.0, **kwargs)
            except PlannerError:
                errors += 1
                found_p.append(None)
                continue
            finally:
                times.append((time.perf_counter() - t0) * 1000)
            found_p.append(tree.success_probability if tree.found else None)
            if tree.found:
                solved += 1
                lengths.append(len(tree.steps))
                probs.append(tree.success_probability)
        rows[name] = (times, lengths, probs, solved, errors)
    print(
        "| method | solved | median time (ms) | p95 | max | median length | mean length | "
        "mean probability |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, (times, lengths, probs, solved, errors) in rows.items():
        st = sorted(times)
        print(
            f"| {name} | {solved} of {len(goals)} ({100 * solved / len(goals):.0f}%)"
            + (f", {errors} errors" if errors else "")
            + f" | {statistics.median(st):.0f} | {st[max(0, math.ceil(0.95 * len(st)) - 1)]:.0f} | "
            f"{st[-1]:.0f} | {statistics.median(lengths) if lengths else 0:g} | "
            f"{statistics.mean(lengths) if lengths else 0:.1f} | "
            f"{statistics.mean(probs) if probs else 0:.4f} |"
        )
    print(f"\nLoad average {load0[0]:.2f} before, {os.getloadavg()[0]:.2f} after.")
    if "Fast Downward (optimal)" not in per_goal:
        print()
        return
    opt, fd = per_goal["optimal (executable trees)"], per_goal["Fast Downward (optimal)"]
    both = [(a, b) for a, b in zip(opt, fd, strict=True) if a is not None and b is not None]
    same = sum(abs(a - b) <= 1e-9 * max(1.0, b) for a, b in both)
    better = sum(b > a + 1e-9 for a, b in both)
    only_fd = sum(a is None and b is not None for a, b in zip(opt, fd, strict=True))
    only_opt = sum(a is not None and b is None for a, b in zip(opt, fd, strict=True))
    print(
        f"\nGoals both solve: {len(both)}; the same probability: {same}; Fast Downward's plan "
        f"more probable: {better}. Solved by Fast Downward only: {only_fd}; by optimal "
        f"retrieval only: {only_opt}.\n"
    )


def section_planner_profile(kb, kitchen, goals) -> None:
    """Where the planner method's time goes, per phase, for Fast Downward (the steps of
    :func:`foonlogic.planning.solve_task`, with its engines and reader made once)."""
    import unified_planning.shortcuts as up
    from unified_planning.io import PDDLReader

    from foonlogic import planning
    from foonlogic.pddl import pddl_task

    print(
        "## Where the planner method's time goes (`benchmarks/bench_semantics.py --sections "
        "planner-profile`)\n"
    )
    print(machine() + ".\n")
    load_profile(kb, "nao")
    up.get_environment().credits_stream = None
    phases: dict[str, list[float]] = {k: [] for k in ("pddl", "parse", "solve", "validate")}
    cpu: dict[str, list[float]] = {k: [] for k in phases}
    sizes = []
    load0 = os.getloadavg()
    for g in goals:
        w, c = time.perf_counter(), time.process_time()
        task = pddl_task(kb, g, kitchen, robot="nao")
        phases["pddl"].append(time.perf_counter() - w)
        cpu["pddl"].append(time.process_time() - c)
        sizes.append(len(task.actions))
        w, c = time.perf_counter(), time.process_time()
        problem = planning._reader(PDDLReader).parse_problem_string(task.domain, task.problem)
        phases["parse"].append(time.perf_counter() - w)
        cpu["parse"].append(time.process_time() - c)
        w, c = time.perf_counter(), time.process_time()
        result = planning._engine("fast-downward-opt").solve(problem, timeout=10.0)
        phases["solve"].append(time.perf_counter() - w)
        cpu["solve"].append(time.process_time() - c)
        w, c = time.perf_counter(), time.process_time()
        if result.plan is not None:
            planning._engine("sequential_plan_validator").validate(problem, result.plan)
        phases["validate"].append(time.perf_counter() - w)
        cpu["validate"].append(time.process_time() - c)
    load1 = os.getloadavg()
    print(
        f"{len(goals)} goals, NAO profile; actions per task: median "
        f"{statistics.median(sizes):g}, max {max(sizes)}; load average {load0[0]:.2f} before, "
        f"{load1[0]:.2f} after. CPU is this process's (the planner's own processes are not "
        "in it).\n"
    )
    print("| phase | median wall (ms) | median CPU (ms) | max wall (ms) |")
    print("|---|---|---|---|")
    for k in phases:
        print(
            f"| {k} | {1000 * statistics.median(phases[k]):.0f} | "
            f"{1000 * statistics.median(cpu[k]):.0f} | {1000 * max(phases[k]):.0f} |"
        )
    print()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--sections",
        nargs="+",
        choices=("stalls", "planners", "planner-profile"),
        default=["stalls", "planners"],
    )
    ap.add_argument("--corpus", type=Path, default=ROOT.parent.parent / "shared" / "foon-sample")
    ap.add_argument("--goals", type=int, default=None, help="only the first N goals")
    ap.add_argument(
        "--every",
        type=int,
        default=1,
        metavar="N",
        help="planners: every Nth goal only (default: 1, every goal)",
    )
    ap.add_argument(
        "--planners",
        nargs="+",
        choices=("fast-downward", "pyperplan"),
        default=["fast-downward", "pyperplan"],
        help="planners: the planners compared with optimal retrieval (default: both)",
    )
    args = ap.parse_args()
    corpus = args.corpus if args.corpus.exists() else Path("/work/shared/foon-sample")
    kb = KnowledgeBase([corpus])
    kitchen, goals = starting_pool(kb), goal_pool(kb)
    if args.goals:
        goals = goals[: args.goals]
    if "stalls" in args.sections:
        section_stalls(kb, kitchen, goals)
    if "planners" in args.sections:
        section_planners(kb, kitchen, goals[:: args.every], args.planners)
    if "planner-profile" in args.sections:
        section_planner_profile(kb, kitchen, goals[:: args.every])


if __name__ == "__main__":
    main()
