"""Benchmark: FOON expansion and the random-search experiment (section 6.4).

On the merged sample corpus (../shared/foon-sample):

1. FOON-EXP for the similarity thresholds 0.95, 0.9 and 0.85 (WordNet):
   the time to expand (scoring the label pairs included) and the node
   counts per level, like Tables 6.1/6.2;
2. FOON-GEN: the time to generalize and its size;
3. the random-search experiment at the dissertation's scale (10 trials of
   50 goals): successes per trial (Table 6.5) and the average retrieval
   time per method (Table 6.4: REG 2240 ms, EXP 18691 ms, GEN 838 ms).

Run:  .venv/bin/python benchmarks/bench_random_search.py [--trials 10 --goals 50 ...]
The tables are printed as Markdown for benchmarks/RESULTS.md; the rows
go to benchmarks/data/ (git-ignored).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from datetime import date
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import add_random_search_args  # noqa: E402

from foonlogic.expand import expand  # noqa: E402
from foonlogic.experiment import PUBLISHED_MS, PUBLISHED_SUCCESSES, random_search  # noqa: E402
from foonlogic.generalize import compression_stats, generalize  # noqa: E402
from foonlogic.kb import KnowledgeBase  # noqa: E402
from foonlogic.similarity import get_source  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_random_search_args(ap, "directory of FOON files merged into FOON-REG")
    ap.add_argument(
        "--timeout",
        type=float,
        default=5.0,
        help="seconds per search; a search past it counts as unsolved (default: %(default)s)",
    )
    ap.add_argument(
        "--thresholds",
        type=float,
        nargs="+",
        default=[0.95, 0.9, 0.85],
        help="similarity thresholds for the expansion table (default: 0.95 0.9 0.85)",
    )
    ap.add_argument(
        "--exp-threshold",
        type=float,
        default=0.9,
        help="threshold of FOON-EXP and SUB in the random search (default: %(default)s)",
    )
    ap.add_argument("--source", default="wordnet", help="similarity source (default: %(default)s)")
    ap.add_argument(
        "--retrieval",
        default="greedy",
        choices=["greedy", "optimal"],
        help="retrieval method of the searches (default: %(default)s)",
    )
    ap.add_argument(
        "--out",
        default=str(ROOT / "benchmarks" / "data"),
        help="directory for the per-search rows (default: %(default)s)",
    )
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    engine = os.environ.get("FOONLOGIC_ENGINE", "janus")
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, engine {engine}; {date.today().isoformat()}"
    )
    t0 = time.perf_counter()
    src = get_source(args.source)
    print(f"similarity source {args.source} loaded in {time.perf_counter() - t0:.1f} s")
    kb = KnowledgeBase([args.corpus])
    print(f"corpus: {len(kb)} units")

    print("\n### FOON-EXP size and expansion time\n")
    print("| threshold | level | object nodes | motion nodes | total nodes | expansion time (s) |")
    print("|---|---|---|---|---|---|")
    exp_keep = None
    for t in args.thresholds:
        r = expand(kb, t, src)
        for level in (1, 2, 3):
            s = r.kb.stats(level)
            print(
                f"| {t:g} | {level} | {s.object_nodes} | {s.motion_nodes} | {s.total_nodes} | "
                f"{r.seconds:.1f} |"
            )
        sys.stdout.flush()
        if abs(t - args.exp_threshold) < 1e-9:
            exp_keep = r.kb
        else:
            r.kb.close()
    if exp_keep is None:
        exp_keep = expand(kb, args.exp_threshold, src).kb

    t0 = time.perf_counter()
    gen = generalize(kb)
    gs = compression_stats(kb, gen)
    print(f"\n### FOON-GEN\n\ngeneralized in {time.perf_counter() - t0:.2f} s")
    print("| level | regular units | general units | regular object nodes | general object nodes |")
    print("|---|---|---|---|---|")
    for r_, g_ in zip(gs.regular, gs.general, strict=True):
        print(f"| {r_.level} | {r_.units} | {g_.units} | {r_.object_nodes} | {g_.object_nodes} |")
    sys.stdout.flush()

    done = [0]
    total = args.trials * args.goals * 4

    def progress(n: int) -> None:
        done[0] += n
        if done[0] % 100 == 0 or done[0] == total:
            print(
                f"  {done[0]}/{total} retrievals, {time.perf_counter() - t0:.0f} s",
                file=sys.stderr,
                flush=True,
            )

    t0 = time.perf_counter()
    res = random_search(
        kb,
        trials=args.trials,
        goals=args.goals,
        kitchen_fraction=args.kitchen_fraction,
        seed=args.seed,
        threshold=args.exp_threshold,
        source=src,
        retrieval=args.retrieval,
        timeout=args.timeout,
        exp=exp_keep,
        gen=gen,
        progress=progress,
    )
    wall = time.perf_counter() - t0
    res.write_csv(out / "random_search.csv")
    c = res.config
    print(
        f"\n### Random search ({c['trials']} trials x {c['goals']} goals, kitchens of "
        f"{c['kitchen_size']} of {res.sizes['pool']} starting objects, {c['retrieval']}, "
        f"timeout {c['timeout']:g} s, EXP at {c['threshold']:g}; {wall:.0f} s in all)\n"
    )
    print(
        "| FOON | units | average time (ms) | Table 6.4 (ms) | mean successes of "
        f"{c['goals']} | Table 6.5 mean of 50 | searches past the limit |"
    )
    print("|---|---|---|---|---|---|---|")
    for m in res.methods:
        succ = res.successes(m)
        pub = PUBLISHED_SUCCESSES.get(m)
        limits = sum(r.limit for r in res.rows if r.method == m)
        units = res.sizes.get(m, res.sizes["REG"])
        print(
            f"| {m} | {units} | {res.mean_ms(m):.1f} | {PUBLISHED_MS.get(m, '-')} | "
            f"{sum(succ) / len(succ):.1f} | "
            f"{(sum(pub) / len(pub)) if pub else '-'} | {limits} |"
        )
    print("\nsuccesses per trial:\n")
    print("| FOON | " + " | ".join(f"#{i}" for i in range(1, c["trials"] + 1)) + " |")
    print("|---|" + "---|" * c["trials"])
    for m in res.methods:
        print(f"| {m} | " + " | ".join(str(v) for v in res.successes(m)) + " |")
    exp_keep.close()
    gen.close()
    kb.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
