"""Benchmark: retrieval on real-sized data with a real kitchen (issue 10's targets).

Inputs, made if missing (benchmarks/data/ is git-ignored):

- a synthetic universal FOON at FOON-111 scale in the label-only dialect
  of FOON course material (``gen_synthetic.py --units 2400 --dialect label
  --pantry 1000``), and a course-form ``kitchen.json`` for it
  (``gen_kitchen.py``: every starting object as the course tools write
  them, plus 350 objects the FOON does not hold);
- the merged sample corpus (../shared/foon-sample, 548 units) with such a
  kitchen (its 302 starting objects plus 300 foreign ones).

Goals: every object some unit outputs (a random sample of ``--goals`` of
them for the warm queries); those without a tree are explained.

Measured, each in a fresh process where it matters (wall clock and the
process's CPU time, which includes Prolog's: both bridges run it in
process):

1. preparing the kitchen (``KnowledgeBase.kitchen``), and the first query
   with it; the first query with the kitchen as a plain list (what every
   CLI call paid before);
2. warm exact optimal retrieval through Python with the prepared kitchen
   (``explain=False``), per goal;
3. goals with no tree, explained (default budget), per goal;
4. a naive breadth-first search in Python over the same FOON (the course
   tools' BFS: the goal's first producer, its inputs in turn, with
   pre-built dicts), per goal, in the same run, for the ratio;
5. ``foonlogic retrieve`` on 111 goals with explanations, one process,
   loading included.

Run:  .venv/bin/python benchmarks/bench_kitchens.py [--datasets synthetic sample]
With ``--before SRC`` (a checkout of an older foonlogic) every measure is
also taken with that code, for the before/after table; code without
``KnowledgeBase.kitchen`` is given plain lists.  Markdown for RESULTS.md
goes to stdout.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "benchmarks" / "data"
SAMPLE = Path(os.environ.get("FOONLOGIC_SAMPLE", "/work/shared/foon-sample"))


def _ensure_data() -> dict:
    DATA.mkdir(parents=True, exist_ok=True)
    py = sys.executable
    syn = DATA / "synthetic_2400_label.txt"
    if not syn.exists():
        subprocess.run(
            [
                py,
                str(ROOT / "benchmarks" / "gen_synthetic.py"),
                "--units",
                "2400",
                "--seed",
                "1",
                "--dialect",
                "label",
                "--pantry",
                "1000",
                "--vocabulary",
                str(SAMPLE),
                "-o",
                str(syn),
            ],
            check=True,
        )
    sets = {
        "synthetic": (syn, DATA / "kitchen_2400.json", DATA / "goals_2400.json", 350),
        "sample": (SAMPLE, DATA / "kitchen_sample.json", DATA / "goals_sample.json", 300),
    }
    for foon, kitchen, goals, foreign in sets.values():
        if not kitchen.exists() or not goals.exists():
            subprocess.run(
                [
                    py,
                    str(ROOT / "benchmarks" / "gen_kitchen.py"),
                    str(foon),
                    "--foreign",
                    str(foreign),
                    "-o",
                    str(kitchen),
                    "--goals",
                    str(goals),
                ],
                check=True,
            )
    return sets


# -- the measures, run in a child process (fresh Prolog) -----------------------------


def child(args) -> dict:
    sys.path.insert(0, args.src)
    import random

    from foonlogic.kb import KnowledgeBase
    from foonlogic.objects_io import read_objects
    from foonlogic.retrieval import retrieve

    out: dict = {}
    clock = lambda: (time.perf_counter(), time.process_time())  # noqa: E731

    def since(t):
        w, c = clock()
        return (w - t[0]) * 1000, (c - t[1]) * 1000

    t = clock()
    kb = KnowledgeBase([args.foon])
    out["load_ms"] = since(t)
    items = read_objects(args.kitchen)
    goals = read_objects(args.goals)
    out["items"], out["goals"], out["units"] = len(items), len(goals), len(kb)
    rng = random.Random(1)
    first = goals[rng.randrange(len(goals))]
    prepared = hasattr(kb, "kitchen")

    def first_query(kitchen) -> tuple:
        t = clock()
        try:
            retrieve(kb, first, kitchen, explain=False, timeout=args.timeout)
            return since(t)
        except Exception as exc:  # reported, with its time
            w, c = since(t)
            out["first_error"] = type(exc).__name__
            return w, c

    if args.mode == "first-list":
        out["first_ms"] = first_query(items)
        return out
    if prepared:
        t = clock()
        kitchen = kb.kitchen(items, timeout=args.timeout)
        out["prepare_ms"] = since(t)
        out["unmatched"] = len(kitchen.unmatched)
    else:
        kitchen = items
    out["first_ms"] = first_query(kitchen)
    sample = rng.sample(goals, min(args.n, len(goals)))
    warm, found, lacking = [], 0, []
    for g in sample:
        t = clock()
        tree = retrieve(kb, g, kitchen, explain=False, timeout=args.timeout)
        warm.append(since(t))
        found += tree.found
        if not tree.found:
            lacking.append(g)
    out["warm"], out["found"], out["sampled"] = warm, found, len(sample)
    expl, cut, errors = [], 0, 0
    for g in lacking[: args.explain]:
        t = clock()
        try:
            tree = retrieve(kb, g, kitchen, timeout=args.timeout)
            cut += bool(getattr(tree, "note", ""))
        except Exception:  # the old code's QueryLimitError
            errors += 1
        expl.append(since(t))
    out["explain"], out["cut_off"], out["explain_errors"] = expl, cut, errors
    out["bfs"] = bfs_times(kb, items, sample)
    return out


def bfs_times(kb, items, goals) -> list:
    """The course tools' BFS over the same FOON, per goal (ms), dicts built first."""
    from foonlogic.objects_io import CourseObject

    units = kb.units(3)
    producers: dict = {}
    for u in units:
        for n in u.outputs:
            producers.setdefault(n, []).append(u)
    nodes = {n for u in units for n in (*u.inputs, *u.outputs)}
    by_label: dict = {}
    for n in nodes:
        by_label.setdefault(n.label.lower(), []).append(n)
    have = set()
    for it in items:
        if isinstance(it, CourseObject):
            for n in by_label.get(it.label, ()):
                plain = tuple(sorted(s.label for s in n.states if s.relative is None))
                rel = {s.relative for s in n.states if s.relative is not None}
                cont_ok = (it.container is None and not rel) or it.container in rel
                states_ok = plain == it.states or (
                    n.ingredients
                    and any(tuple(x for x in plain if x != y) == it.states for y in plain)
                )
                if cont_ok and states_ok and tuple(sorted(n.ingredients)) == it.ingredients:
                    have.add(n)
        else:
            have.add(it)
    times, course_times = [], []
    for g in goals:
        t0 = time.perf_counter()
        _bfs(g, producers, have)
        times.append((time.perf_counter() - t0) * 1000)
    course = [
        (it.label, it.states, it.ingredients, it.container) if isinstance(it, CourseObject) else it
        for it in items
    ]
    in_kitchen = _CourseKitchen(course)
    for g in goals:
        t0 = time.perf_counter()
        _bfs(g, producers, in_kitchen)
        course_times.append((time.perf_counter() - t0) * 1000)
    return times, course_times


class _CourseKitchen:
    """``obj in kitchen`` as the course tools check it: item by item, comparing the
    label, the plain states, the ingredients and the container (a node item: equality)."""

    def __init__(self, items) -> None:
        self.items = items

    def __contains__(self, n) -> bool:
        label = n.label.lower()
        plain = tuple(sorted(s.label for s in n.states if s.relative is None))
        rel = [s.relative for s in n.states if s.relative is not None]
        ingredients = tuple(sorted(n.ingredients))
        for item in self.items:
            if not isinstance(item, tuple):
                if item == n:
                    return True
                continue
            lab, st, ing, cont = item
            if (
                lab == label
                and ing == ingredients
                and (cont in rel if cont else not rel)
                and (
                    st == plain
                    or (bool(ingredients) and len(st) + 1 == len(plain) and set(st) < set(plain))
                )
            ):
                return True
        return False


def _bfs(goal, producers, kitchen):
    """Breadth-first from the goal: each object not in the kitchen takes its first
    producer whose inputs are all at hand, else its first producer; the inputs go on
    the queue.  Returns the units, or None when an object has no producer."""
    from collections import deque

    queue, seen, tree = deque([goal]), {goal}, []
    while queue:
        obj = queue.popleft()
        if obj in kitchen:
            continue
        cands = producers.get(obj)
        if not cands:
            return None
        unit = next((u for u in cands if all(i in kitchen for i in u.inputs)), cands[0])
        if unit not in tree:
            tree.append(unit)
        for i in unit.inputs:
            if i not in seen:
                seen.add(i)
                queue.append(i)
    return tree


def run_child(
    src: str, mode: str, foon, kitchen, goals, n: int, explain: int, timeout: float
) -> dict:
    env = dict(os.environ, PYTHONPATH=src)
    cmd = [
        sys.executable,
        __file__,
        "--child",
        mode,
        "--src",
        src,
        "--foon",
        str(foon),
        "--kitchen",
        str(kitchen),
        "--goal-file",
        str(goals),
        "--n",
        str(n),
        "--explain",
        str(explain),
        "--timeout",
        str(timeout),
    ]
    run = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=7200)
    if run.returncode != 0:
        raise SystemExit(f"child failed: {run.stderr[-3000:]}")
    return json.loads(run.stdout.strip().splitlines()[-1])


def run_cli(src: str, foon, kitchen, goals_file: Path, n: int = 111) -> tuple:
    goals = json.loads(goals_file.read_text())
    import random

    pick = random.Random(111).sample(goals, min(n, len(goals)))
    tmp = DATA / f"goals_{goals_file.stem}_{n}.json"
    tmp.write_text(json.dumps(pick))
    env = dict(os.environ, PYTHONPATH=src)
    t0, c0 = time.perf_counter(), os.times()
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "foonlogic",
            "retrieve",
            "--foon",
            str(foon),
            "--goal",
            str(tmp),
            "--kitchen",
            str(kitchen),
            "--json",
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=3600,
        cwd=src,
    )  # -m puts the working folder first

    wall = time.perf_counter() - t0
    c1 = os.times()
    cpu = (c1.children_user - c0.children_user) + (c1.children_system - c0.children_system)
    answered = 0
    try:
        out = json.loads(run.stdout)  # {"goals": [...]} (a list before issue 12)
        answered = len(out["goals"] if isinstance(out, dict) else out)
    except ValueError:
        pass
    err = run.stderr.strip().splitlines()[-1] if run.returncode == 1 and run.stderr.strip() else ""
    return wall, cpu, run.returncode, answered, len(pick), err


# -- the report -----------------------------------------------------------------------


def med_max(xs) -> str:
    if not xs:
        return "-"
    return f"{statistics.median(xs):.2f} / {max(xs):.1f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--datasets",
        nargs="+",
        default=["synthetic", "sample"],
        choices=["synthetic", "sample"],
        help="which inputs (default: both)",
    )
    ap.add_argument(
        "--goals",
        type=int,
        default=400,
        metavar="N",
        help="goals sampled for the warm queries (default: %(default)s)",
    )
    ap.add_argument(
        "--explained",
        type=int,
        default=60,
        metavar="N",
        help="goals without a tree explained (default: %(default)s)",
    )
    ap.add_argument(
        "--before",
        metavar="SRC",
        default=None,
        help="also measure the foonlogic checkout at SRC (before the change)",
    )
    ap.add_argument(
        "--before-goals",
        type=int,
        default=100,
        metavar="N",
        help="goals for the warm queries of --before (default: %(default)s)",
    )
    ap.add_argument(
        "--before-explained",
        type=int,
        default=8,
        metavar="N",
        help="goals explained with --before (default: %(default)s)",
    )
    ap.add_argument("--no-cli", action="store_true", help="skip the CLI measure")
    ap.add_argument("--only-cli", action="store_true", help="only the CLI measure")
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--src", default=str(ROOT), help=argparse.SUPPRESS)
    ap.add_argument("--foon", help=argparse.SUPPRESS)
    ap.add_argument("--kitchen", help=argparse.SUPPRESS)
    ap.add_argument("--goal-file", dest="goals_file", help=argparse.SUPPRESS)
    ap.add_argument("--n", type=int, default=400, help=argparse.SUPPRESS)
    ap.add_argument("--explain", type=int, default=60, help=argparse.SUPPRESS)
    ap.add_argument("--timeout", type=float, default=10.0, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        ns = argparse.Namespace(
            src=args.src,
            mode=args.child,
            foon=args.foon,
            kitchen=args.kitchen,
            goals=args.goals_file,
            n=args.n,
            explain=args.explain,
            timeout=args.timeout,
        )
        print(json.dumps(child(ns)))
        return 0
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from _common import cpu_model, load_average, swipl_version

    sets = _ensure_data()
    print(
        f"{time.strftime('%Y-%m-%d %H:%M')} UTC, {os.cpu_count()} cores ({cpu_model()}), "
        f"Python {sys.version.split()[0]}, {swipl_version()}, engine "
        f"{os.environ.get('FOONLOGIC_ENGINE', 'janus')}, load average "
        f"{load_average()[0]:.1f} at the start.\n"
    )
    codes = [("after", str(ROOT), args.goals, args.explained)]
    if args.before:
        codes.insert(0, ("before", args.before, args.before_goals, args.before_explained))
    print(
        "| data | code | units | items (unmatched) | load (ms) | prepare (ms) | first query, "
        "prepared (ms) | first query, plain list (ms) | warm optimal median / max (ms) | "
        "trees | BFS, dicts, median / max (ms) | BFS, course kitchen check, median / max (ms) "
        "| ratio BFS / warm median (dicts / course) | explained median / max "
        "(ms) | cut off | errors |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    cli_rows = []
    for name in args.datasets:
        foon, kitchen, goals, _ = sets[name]
        for label, src, n, expl in codes:
            if args.only_cli:
                cli_rows.append((name, label, *run_cli(src, foon, kitchen, goals)))
                continue
            timeout = 10.0 if label == "after" else 100.0
            r = run_child(src, "all", foon, kitchen, goals, n, expl, timeout)
            f = run_child(src, "first-list", foon, kitchen, goals, n, expl, timeout)
            warm = [w for w, _ in r["warm"]]
            warm_cpu = [c for _, c in r["warm"]]
            bfs, course_bfs = r["bfs"]
            prep = r.get("prepare_ms")
            ratio = statistics.median(bfs) / statistics.median(warm)
            cratio = statistics.median(course_bfs) / statistics.median(warm)

            def first(x):
                return f"{x['first_ms'][0]:.0f} (CPU {x['first_ms'][1]:.0f})" + (
                    f" {x['first_error']}" if "first_error" in x else ""
                )

            print(
                f"| {name} | {label} | {r['units']} | {r['items']} ({r.get('unmatched', '-')}) "
                f"| {r['load_ms'][0]:.0f} | "
                + (f"{prep[0]:.0f} (CPU {prep[1]:.0f})" if prep else "-")
                + f" | {first(r)} | {first(f)} | {med_max(warm)} (CPU median "
                f"{statistics.median(warm_cpu):.2f}) | "
                f"{r['found']} of {r['sampled']} | {med_max(bfs)} | {med_max(course_bfs)} | "
                f"{ratio:.2f} / {cratio:.2f} | "
                f"{med_max([w for w, _ in r['explain']])} | {r['cut_off']} of "
                f"{len(r['explain'])} | {r['explain_errors']} |"
            )
            if not args.no_cli:
                cli_rows.append((name, label, *run_cli(src, foon, kitchen, goals)))
    if cli_rows:
        print(
            "\n| data | code | `foonlogic retrieve`, 111 goals with explanations, one process "
            "(s, wall / CPU) | exit status | answers | last error line |"
        )
        print("|---|---|---|---|---|---|")
        for name, label, wall, cpu, code, answered, asked, err in cli_rows:
            print(
                f"| {name} | {label} | {wall:.1f} / {cpu:.1f} | {code} | {answered} of "
                f"{asked} | {err[:80]} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
