"""Benchmark: object centrality of a universal FOON at the three levels.

Loads FOON files (default: the sample corpus ``../shared/foon-sample``),
then per hierarchy level times, best of ``--repeat`` runs:

- ``projection``: the one-mode projection fetched from Prolog (``projection/3``);
- ``kappa1``: the spectral radius, per strongly connected component;
- ``katz``: the dense solve of ``(I - alpha A^T) x = 1``;
- ``eigen``: the strong-connectivity check (and the eigenvector where defined);
- ``total``: :func:`foonlogic.analysis.centrality` end to end.

Usage::

    .venv/bin/python benchmarks/bench_centrality.py [--foon PATH ...] [--repeat 3]

Results go in benchmarks/RESULTS.md by hand (machine and date with them).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from functools import partial
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from foonlogic.analysis import (  # noqa: E402
    centrality,
    eigenvector_centrality,
    katz_centrality,
    projection,
    spectral_radius,
)
from foonlogic.kb import KnowledgeBase  # noqa: E402


def best(fn, repeat: int) -> tuple[float, object]:
    times, value = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - t)
    return min(times), value


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--foon",
        nargs="+",
        default=[str(ROOT.parent / "shared" / "foon-sample")],
        help="FOON files or folders (default: ../shared/foon-sample)",
    )
    p.add_argument("--repeat", type=int, default=3, help="runs per measurement (best is kept)")
    args = p.parse_args(argv)
    kb = KnowledgeBase()
    t = time.perf_counter()
    for path in args.foon:
        kb.load(path)
    load = time.perf_counter() - t
    print(
        f"# {platform.node()} {platform.processor() or platform.machine()}, "
        f"{os.cpu_count()} cores, Python {platform.python_version()}, engine {kb.engine.name}"
    )
    print(f"# {len(kb)} units loaded in {load:.2f} s from {', '.join(args.foon)}")
    print("| level | objects | edges | kappa1 | projection | kappa1 | katz | eigen | total |")
    print("|---|---|---|---|---|---|---|---|---|")
    for level in (1, 2, 3):
        t_proj, g = best(partial(projection, kb, level), args.repeat)
        t_k, k = best(partial(spectral_radius, g), args.repeat)
        t_katz, _ = best(partial(katz_centrality, g, kappa1=k), args.repeat)
        t_eig, _ = best(partial(eigenvector_centrality, g), args.repeat)
        t_all, _ = best(partial(centrality, kb, level), args.repeat)
        print(
            f"| {level} | {len(g.nodes)} | {len(g.edges)} | {k:.3f} | {1000 * t_proj:.0f} ms "
            f"| {1000 * t_k:.0f} ms | {1000 * t_katz:.0f} ms | {1000 * t_eig:.0f} ms "
            f"| {1000 * t_all:.0f} ms |"
        )
    kb.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
