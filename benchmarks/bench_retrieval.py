"""Benchmark: task-tree retrieval latency (greedy and optimal), the random
search of section 6.4, and scaling to synthetic FOONs.

1. The merged sample corpus (../shared/foon-sample) with a kitchen of all
   its starting objects (objects no unit outputs), for every object some
   unit outputs: greedy and optimal retrieval (M = 0..3 human steps)
   timed in Prolog (benchmarks/bench_retrieval.pl, plain swipl) and
   through Python (foonlogic.retrieval.retrieve), without a profile and
   with the bundled NAO profile.  Targets: greedy median < 1 ms in Prolog
   and < 5 ms through Python; optimal median < 50 ms; nothing over 2 s.
2. The random-search experiment of section 6.4 on the regular network:
   trials of 50 random goals, each trial's kitchen a random half of the
   starting-object pool; successes and average time per retrieval,
   against Table 6.4's 2240 ms for FOON-REG.
3. Scaling: the synthetic 10k- and 100k-unit FOONs of
   benchmarks/gen_synthetic.py (made if missing), a sample of goals with
   the starting objects as kitchen, in Prolog.

Run:  .venv/bin/python benchmarks/bench_retrieval.py [--sections corpus random synthetic]
Markdown tables for benchmarks/RESULTS.md go to stdout.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import add_random_search_args, cpu_model, load_average, swipl, swipl_version  # noqa: E402

from foonlogic.engine import get_engine  # noqa: E402
from foonlogic.kb import EXAMPLES, KnowledgeBase  # noqa: E402
from foonlogic.retrieval import retrieve  # noqa: E402
from foonlogic.weights import load_profile  # noqa: E402

NAO = EXAMPLES / "robots" / "nao.tsv"
TABLE_6_4_REG_MS = 2240.2


def stats(ms: list[float]) -> tuple[float, float, float]:
    xs = sorted(ms)
    p95 = xs[max(0, int(round(0.95 * len(xs))) - 1)]
    return statistics.median(xs), p95, xs[-1]


def fmt(ms: list[float]) -> str:
    med, p95, mx = stats(ms)
    return f"{med:.2f} | {p95:.1f} | {mx:.1f}"


def machine() -> str:
    return (
        f"{date.today().isoformat()}, {platform.machine()}, {os.cpu_count()} cores "
        f"({cpu_model()}), Python {platform.python_version()}, {swipl_version()}, "
        f"engine {get_engine().name}, load average {load_average()[0]:.1f} at the start"
    )


def prolog_bench(
    paths, profile, ms, sample="all", timeout=7200, query_timeout=None, first="greedy"
) -> dict:
    env = dict(os.environ)
    env["FOONLOGIC_BENCH_FIRST"] = first
    if query_timeout is not None:
        env["FOONLOGIC_BENCH_TIMEOUT"] = str(query_timeout)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out.json"
        cmd = [
            swipl(),
            "-g",
            "main",
            "-t",
            "halt",
            str(ROOT / "benchmarks" / "bench_retrieval.pl"),
            "--",
            str(out),
            str(profile),
            ",".join(map(str, ms)),
            str(sample),
            *map(str, paths),
        ]
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
        if run.returncode != 0 or not out.exists():
            raise SystemExit(f"swipl failed: {run.stderr[-2000:]}")
        return json.loads(out.read_text())


def starting_and_goals(kb: KnowledgeBase):
    units = kb.units(3)
    outs = {n for u in units for n in u.outputs}
    ins = {n for u in units for n in u.inputs}
    return sorted(ins - outs, key=str), sorted(outs, key=str)


def python_bench(kb, kitchen, goals, robot, ms) -> dict:
    out = {}
    for name, kwargs in [("greedy", {"method": "greedy"})] + [
        (f"optimal_m{m}", {"method": "optimal", "human_steps": m}) for m in ms
    ]:
        times, found = [], 0
        for g in goals:
            t0 = time.perf_counter()
            tree = retrieve(kb, g, kitchen, robot=robot, **kwargs)
            times.append((time.perf_counter() - t0) * 1000)
            found += tree.found
        out[name] = {"ms": times, "found": found}
    return out


def section_corpus(corpus: Path, ms) -> None:
    print("## Task-tree retrieval latency (`benchmarks/bench_retrieval.py`)\n")
    print(machine() + ".\n")
    kb = KnowledgeBase([corpus])
    load_profile(kb, NAO)
    kitchen, goals = starting_and_goals(kb)
    print(
        f"Merged sample corpus: {len(kb)} units, kitchen of all {len(kitchen)} starting objects, "
        f"every one of the {len(goals)} objects some unit outputs as goal (milliseconds, "
        "wall clock; Python times include the bridge, the JSON both ways and, for goals with "
        "no tree, the search for what the kitchen lacks).\n"
    )
    print(
        "| profile | method | trees found | Prolog median | p95 | max | Python median | p95 | max |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for label, prof, robot in (("none (rates 1.0)", "none", None), ("NAO", str(NAO), "nao")):
        pl = prolog_bench([corpus], prof, ms)
        py = python_bench(kb, kitchen, goals, robot, ms)
        rows = [("greedy", pl["greedy"], py["greedy"])] + [
            (f"optimal, M = {m}", pl["optimal"][f"optimal_m{m}"], py[f"optimal_m{m}"]) for m in ms
        ]
        for name, a, b in rows:
            assert a["found"] == b["found"], (name, a["found"], b["found"])
            print(
                f"| {label} | {name} | {a['found']} of {len(goals)} | {fmt(a['ms'])} | "
                f"{fmt(b['ms'])} |"
            )
        print(
            f"\n(first query of a fresh store, building the level index: "
            f"{pl['first_query_ms']:.0f} ms)\n"
            if label == "NAO"
            else "",
            end="",
        )
    kb.close()


def section_random(corpus: Path, trials: int, per_trial: int, fraction: float, seed: int) -> None:
    kb = KnowledgeBase([corpus])
    pool, goals = starting_and_goals(kb)
    rng = np.random.default_rng(seed)
    rows = {"greedy": [], "optimal": []}
    successes = {"greedy": [], "optimal": []}
    for _ in range(trials):
        kitchen = [
            pool[i] for i in sorted(rng.choice(len(pool), int(fraction * len(pool)), replace=False))
        ]
        trial_goals = [goals[i] for i in rng.choice(len(goals), per_trial, replace=False)]
        for method in rows:
            ok = 0
            for g in trial_goals:
                t0 = time.perf_counter()
                tree = retrieve(kb, g, kitchen, method=method, explain=False)
                rows[method].append((time.perf_counter() - t0) * 1000)
                ok += tree.found
            successes[method].append(ok)
    print(
        f"### Random search on FOON-REG (section 6.4): {trials} trials x {per_trial} goals, "
        f"kitchens of {int(fraction * len(pool))} of the {len(pool)} starting objects, "
        f"seed {seed}\n"
    )
    print(
        "| method | average time per retrieval (ms) | median | max | Table 6.4, REG (ms) | "
        "mean successes of 50 | successes per trial |"
    )
    print("|---|---|---|---|---|---|---|")
    for method, ms in rows.items():
        med, _, mx = stats(ms)
        print(
            f"| {method} | {statistics.mean(ms):.2f} | {med:.2f} | {mx:.1f} | {TABLE_6_4_REG_MS} | "
            f"{statistics.mean(successes[method]):.1f} | "
            f"{' '.join(map(str, successes[method]))} |"
        )
    print()
    kb.close()


def section_synthetic(sizes, sample: int, ms) -> None:
    print(
        f"### Scaling: synthetic FOONs (`benchmarks/gen_synthetic.py --seed 1`), {sample} random "
        "goals, kitchen of all starting objects, Prolog, no profile, 120 s limit per query\n"
    )
    print(
        "| units | load (s) | starting objects | first query (ms), greedy / optimal | method | "
        "trees found | median | p95 | max |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for n in sizes:
        name = f"synthetic_{n // 1000}k.txt"
        path = ROOT / "benchmarks" / "data" / name
        if not path.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
            subprocess.run(
                [
                    sys.executable,
                    str(ROOT / "benchmarks" / "gen_synthetic.py"),
                    "--units",
                    str(n),
                    "--seed",
                    "1",
                    "-o",
                    str(path),
                ],
                check=True,
            )
        pl = prolog_bench([path], "none", ms, sample=sample, query_timeout=120)
        # a fresh process whose first query is optimal (index, kitchen and
        # the whole FOON's graph), with the default 10 s limit
        first_opt = prolog_bench([path], "none", [0], sample=1, query_timeout=120, first="optimal")[
            "first_query_ms"
        ]
        rows = [("greedy", pl["greedy"])] + [
            (f"optimal, M = {m}", pl["optimal"][f"optimal_m{m}"]) for m in ms
        ]
        for i, (label, r) in enumerate(rows):
            head = (
                f"| {pl['units']} | {pl['load_s']:.1f} | {pl['kitchen']} | "
                f"{pl['first_query_ms']:.0f} / {first_opt:.0f} |"
                if i == 0
                else "| | | | |"
            )
            print(f"{head} {label} | {r['found']} of {pl['goals']} | {fmt(r['ms'])} |")
    print()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--sections",
        nargs="+",
        default=["corpus", "random", "synthetic"],
        choices=["corpus", "random", "synthetic"],
        help="which benchmarks to run (default: all three)",
    )
    ap.add_argument(
        "--human-steps",
        type=int,
        nargs="+",
        default=[0, 1, 2, 3],
        metavar="M",
        help="human-step counts M timed for the optimal method (default: 0 1 2 3)",
    )
    add_random_search_args(
        ap,
        "directory of FOON files merged into the corpus",
        "random seed of the random-search trials (default: %(default)s)",
    )
    ap.add_argument(
        "--synthetic",
        type=int,
        nargs="+",
        default=[10000, 100000],
        metavar="N",
        help="sizes in units of the synthetic FOONs (made in benchmarks/data/ if "
        "missing; default: 10000 100000)",
    )
    ap.add_argument(
        "--synthetic-goals",
        type=int,
        default=200,
        help="random goals timed per synthetic FOON (default: %(default)s)",
    )
    args = ap.parse_args()
    corpus = Path(args.corpus)
    if "corpus" in args.sections:
        section_corpus(corpus, args.human_steps)
    if "random" in args.sections:
        section_random(corpus, args.trials, args.goals, args.kitchen_fraction, args.seed)
    if "synthetic" in args.sections:
        section_synthetic(args.synthetic, args.synthetic_goals, [0, 1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
