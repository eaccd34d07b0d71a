"""The random-search experiment of section 6.4: REG vs EXP vs GEN (and SUB).

In each of ``trials`` trials a kitchen is drawn as a random subset of the
*starting-object pool* (the objects no unit makes) and ``goals`` goal
objects are drawn among the objects some unit makes; a task tree is then
searched for every goal with each method:

- ``REG``: the regular FOON;
- ``EXP``: the expanded FOON (FOON-EXP, :func:`foonlogic.expand.expand`);
- ``GEN``: the generalized FOON (FOON-GEN), with degeneralization, so a
  success is a tree whose category slots the kitchen's objects fill;
- ``SUB``: the regular FOON with substitution at query time
  (:mod:`foonlogic.substitution`).

The successes per trial (Table 6.5) and the average retrieval time per
method (Table 6.4) are the results; every retrieval is kept as a row
for the CSV.  Everything random comes from ``numpy.random.default_rng(seed)``:
the same seed gives the same kitchens and goals.

Examples
--------
>>> from foonlogic.kb import EXAMPLES
>>> from foonlogic.similarity import get_source
>>> kb = KnowledgeBase([EXAMPLES])
>>> res = random_search(kb, trials=2, goals=3, seed=1, methods=("REG", "GEN"),
...                     source=get_source("overrides"))
>>> [(t.trial, t.method) for t in res.trials]
[(1, 'REG'), (1, 'GEN'), (2, 'REG'), (2, 'GEN')]
>>> len(res.rows)
12
>>> kb.close()
"""

from __future__ import annotations

import csv
import logging
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .expand import expand
from .generalize import generalize
from .kb import KnowledgeBase
from .model import Node
from .output import open_output
from .similarity import SimilaritySource, cache_pairs, get_source

__all__ = [
    "METHODS",
    "GoalRow",
    "TrialResult",
    "RandomSearchResult",
    "starting_pool",
    "goal_pool",
    "random_search",
    "plot_successes",
]

log = logging.getLogger(__name__)

METHODS = ("REG", "EXP", "GEN", "SUB")
"""The methods compared, in table order."""

PUBLISHED_MS = {"REG": 2240.2, "EXP": 18690.9, "GEN": 837.7}
"""Table 6.4: average time over trials (ms) on FOON-65."""

PUBLISHED_SUCCESSES = {
    "REG": (22, 18, 4, 30, 1, 2, 19, 13, 28, 22),
    "EXP": (28, 20, 15, 33, 7, 10, 26, 15, 22, 23),
    "GEN": (39, 41, 39, 42, 42, 39, 43, 44, 35, 36),
}
"""Table 6.5: successes out of 50 goals in each of 10 trials, on FOON-65."""


@dataclass(frozen=True)
class GoalRow:
    """One retrieval: a goal of a trial searched with one method."""

    trial: int
    method: str
    goal: str
    found: bool
    ms: float
    units: int
    limit: bool = False

    def to_json(self) -> dict:
        return {
            "trial": self.trial,
            "method": self.method,
            "goal": self.goal,
            "found": self.found,
            "ms": round(self.ms, 3),
            "units": self.units,
            "limit": self.limit,
        }


@dataclass(frozen=True)
class TrialResult:
    """A method's results in one trial."""

    trial: int
    method: str
    successes: int
    goals: int
    mean_ms: float


@dataclass(frozen=True)
class RandomSearchResult:
    """Everything a :func:`random_search` run measured."""

    trials: tuple[TrialResult, ...]
    rows: tuple[GoalRow, ...]
    methods: tuple[str, ...]
    config: dict = field(default_factory=dict)
    sizes: dict = field(default_factory=dict)

    def successes(self, method: str) -> list[int]:
        """Successes per trial of ``method`` (a row of Table 6.5)."""
        return [t.successes for t in self.trials if t.method == method]

    def mean_ms(self, method: str) -> float:
        """The average over trials of the mean retrieval time (Table 6.4)."""
        ms = [t.mean_ms for t in self.trials if t.method == method]
        return float(np.mean(ms)) if ms else float("nan")

    def time_table(self) -> str:
        """Table 6.4 as text, with the published figures beside."""
        lines = [f"{'FOON':<6}{'average time over trials (ms)':>31}{'dissertation (FOON-65)':>25}"]
        for m in self.methods:
            pub = PUBLISHED_MS.get(m)
            lines.append(f"{m:<6}{self.mean_ms(m):>31.2f}{(f'{pub:.1f}' if pub else '-'):>25}")
        return "\n".join(lines)

    def success_table(self) -> str:
        """Table 6.5 as text: successes out of the goals, per trial."""
        n = max((t.trial for t in self.trials), default=0)
        goals = self.config.get("goals", "?")
        head = (
            f"{'FOON':<6}" + "".join(f"{'#' + str(i):>6}" for i in range(1, n + 1)) + f"{'mean':>8}"
        )
        lines = [f"successes out of {goals} goals per trial", head]
        for m in self.methods:
            s = self.successes(m)
            lines.append(f"{m:<6}" + "".join(f"{v:>6}" for v in s) + f"{np.mean(s):>8.1f}")
        return "\n".join(lines)

    def write_csv(self, path: os.PathLike | str) -> None:
        """Save every retrieval as a CSV row (trial, method, goal, found, ms, units, limit)."""
        with open_output(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(GoalRow(0, "", "", False, 0.0, 0).to_json()))
            w.writeheader()
            for r in self.rows:
                w.writerow(r.to_json())

    def to_json(self) -> dict:
        return {
            "config": self.config,
            "sizes": self.sizes,
            "trials": [t.__dict__ for t in self.trials],
            "mean_ms": {m: self.mean_ms(m) for m in self.methods},
        }


def starting_pool(kb: KnowledgeBase) -> list[Node]:
    """The objects some unit takes and no unit makes (level 3), sorted by text."""
    made: set[Node] = set()
    used: set[Node] = set()
    for u in kb.units(3):
        made.update(u.outputs)
        used.update(u.inputs)
    return sorted(used - made, key=str)


def goal_pool(kb: KnowledgeBase) -> list[Node]:
    """The objects some unit makes (level 3), sorted by text: the possible goals."""
    return sorted({n for u in kb.units(3) for n in u.outputs}, key=str)


def _retrieve(kb: KnowledgeBase, mode: str, goal: Node, kitchen: list[dict], extra: dict) -> dict:
    return kb.call("experiment_retrieve", mode=mode, goal=goal.to_json(), kitchen=kitchen, **extra)


def random_search(
    kb: KnowledgeBase,
    *,
    trials: int = 10,
    goals: int = 50,
    kitchen_fraction: float = 0.5,
    seed: int = 0,
    methods: Sequence[str] = METHODS,
    threshold: float = 0.9,
    source: str | SimilaritySource = "wordnet",
    retrieval: str = "greedy",
    timeout: float = 10.0,
    exp: KnowledgeBase | None = None,
    gen: KnowledgeBase | None = None,
    progress: Callable[[int], None] | None = None,
) -> RandomSearchResult:
    """Run the random-search experiment on ``kb``.

    Parameters
    ----------
    kb : KnowledgeBase
        The regular FOON (REG).
    trials, goals : int
        ``trials`` trials of ``goals`` random goals each (10 and 50 in the
        dissertation); fewer goals if the FOON makes fewer objects.
    kitchen_fraction : float
        The share of the starting-object pool each kitchen holds.
    seed : int
        Seed of the random kitchens and goals.
    methods : sequence of str
        Some of ``"REG"``, ``"EXP"``, ``"GEN"``, ``"SUB"``.
    threshold : float
        Similarity threshold of EXP and SUB.
    source : str or SimilaritySource
        Similarity source of EXP and SUB.
    retrieval : str
        The retrieval method: ``"greedy"`` (Algorithm 2, as the
        dissertation) or ``"optimal"``.
    timeout : float
        Seconds per retrieval; a search past it counts as no tree.
    exp, gen : KnowledgeBase, optional
        Ready FOON-EXP / FOON-GEN of ``kb`` (made here, and dropped after,
        when needed and not given).
    progress : callable, optional
        Called with 1 after each retrieval (``trials * goals *
        len(methods)`` calls in all).

    Returns
    -------
    RandomSearchResult
    """
    methods = tuple(m.upper() for m in methods)
    bad = [m for m in methods if m not in METHODS]
    if bad:
        raise ValueError(f"unknown method(s) {', '.join(bad)}; choose from {', '.join(METHODS)}")
    if not 0.0 < kitchen_fraction <= 1.0:
        raise ValueError(f"kitchen_fraction is in (0, 1], not {kitchen_fraction!r}")
    if trials < 1 or goals < 1:
        raise ValueError("trials and goals must be at least 1")
    src = get_source(source) if isinstance(source, str) else source
    rng = np.random.default_rng(seed)
    pool, targets = starting_pool(kb), goal_pool(kb)
    sizes: dict = {"REG": len(kb), "pool": len(pool), "goal_pool": len(targets)}
    own: list[KnowledgeBase] = []
    try:
        if "EXP" in methods and exp is None:
            t0 = time.perf_counter()
            exp = expand(kb, threshold, src).kb
            own.append(exp)
            sizes["EXP_seconds"] = time.perf_counter() - t0
        if "GEN" in methods and gen is None:
            t0 = time.perf_counter()
            gen = generalize(kb)
            own.append(gen)
            sizes["GEN_seconds"] = time.perf_counter() - t0
        if exp is not None:
            sizes["EXP"] = len(exp)
        if gen is not None:
            sizes["GEN"] = len(gen)
        if "SUB" in methods:
            cache_pairs(
                kb,
                src,
                kb.call("store_labels"),
                {n.label for n in pool} | {i for n in pool for i in n.ingredients},
            )
        base = {"method": retrieval, "timeout": float(timeout), "level": 3}
        sub = dict(base, threshold=float(threshold), source=src.name, category=False)
        rows: list[GoalRow] = []
        results: list[TrialResult] = []
        k = min(goals, len(targets))
        n_kitchen = max(1, int(round(kitchen_fraction * len(pool))))
        for trial in range(1, trials + 1):
            kitchen_idx = rng.choice(len(pool), size=n_kitchen, replace=False)
            goal_idx = rng.choice(len(targets), size=k, replace=False)
            kitchen = [pool[i].to_json() for i in sorted(kitchen_idx)]
            chosen = [targets[i] for i in goal_idx]
            for method in methods:
                store, mode, extra = {
                    "REG": (kb, "reg", base),
                    "EXP": (exp, "reg", base),
                    "GEN": (gen, "gen", base),
                    "SUB": (kb, "sub", sub),
                }[method]
                found, times = 0, []
                assert store is not None  # made above for each method asked for
                for g in chosen:
                    r = _retrieve(store, mode, g, kitchen, extra)
                    rows.append(
                        GoalRow(
                            trial,
                            method,
                            str(g),
                            bool(r["found"]),
                            float(r["ms"]),
                            int(r["units"]),
                            bool(r["limit"]),
                        )
                    )
                    found += bool(r["found"])
                    times.append(float(r["ms"]))
                    if progress is not None:
                        progress(1)
                results.append(TrialResult(trial, method, found, k, float(np.mean(times))))
        config = {
            "trials": trials,
            "goals": k,
            "kitchen_fraction": kitchen_fraction,
            "kitchen_size": n_kitchen,
            "seed": seed,
            "threshold": threshold,
            "source": src.name,
            "retrieval": retrieval,
            "timeout": timeout,
        }
        return RandomSearchResult(tuple(results), tuple(rows), methods, config, sizes)
    finally:
        for k_ in own:
            k_.close()


def plot_successes(result: RandomSearchResult, path: os.PathLike | str) -> None:
    """Save a bar chart of the successes per trial and method (Table 6.5) as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    n = max(t.trial for t in result.trials)
    x = np.arange(1, n + 1)
    width = 0.8 / len(result.methods)
    fig, ax = plt.subplots(figsize=(max(6, n * 0.8), 4))
    for i, m in enumerate(result.methods):
        ax.bar(
            x + (i - (len(result.methods) - 1) / 2) * width,
            result.successes(m),
            width,
            label=f"{m} ({result.mean_ms(m):.1f} ms)",
        )
    ax.set_xticks(x)
    ax.set_ylim(0, max(1, int(result.config.get("goals") or 1)))
    locator = ax.yaxis.get_major_locator()
    if isinstance(locator, MaxNLocator):  # the default AutoLocator is one
        locator.set_params(integer=True)
    ax.set_xlabel("trial")
    ax.set_ylabel(f"goals solved (of {result.config.get('goals')})")
    ax.set_title("Random-search experiment (section 6.4)")
    ax.legend()
    fig.tight_layout()
    with open_output(path, "wb") as f:
        fig.savefig(
            f,
            format=Path(str(path)).suffix.lower().lstrip(".") or "png",  # the extension
            dpi=120,
        )
    plt.close(fig)
