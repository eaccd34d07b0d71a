"""The random-search experiment (foonlogic.experiment) on a tiny configuration."""

from __future__ import annotations

import csv

import pytest

from foonlogic.experiment import METHODS, goal_pool, plot_successes, random_search, starting_pool
from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.similarity import get_source
from foonlogic.similarity.overrides import Overrides

SCORES = {("kale", "lettuce"): 0.86, ("orange", "lemon"): 0.9, ("bowl", "cup"): 0.9}


@pytest.fixture(scope="module")
def kb():
    k = KnowledgeBase([EXAMPLES])
    yield k
    k.close()


@pytest.fixture(scope="module")
def source():
    return get_source("overrides", overrides=Overrides(SCORES))


def test_pools(kb):
    pool, goals = starting_pool(kb), goal_pool(kb)
    made = {n for u in kb.units() for n in u.outputs}
    assert pool and goals
    assert not set(pool) & made  # nothing in the pool is made by a unit
    assert set(goals) == made


def test_runs_end_to_end(kb, source, tmp_path):
    res = random_search(
        kb, trials=3, goals=4, seed=7, kitchen_fraction=0.8, source=source, threshold=0.85
    )
    assert res.methods == METHODS
    assert [(t.trial, t.method) for t in res.trials] == [(i, m) for i in (1, 2, 3) for m in METHODS]
    assert len(res.rows) == 3 * 4 * len(METHODS)
    for t in res.trials:
        assert 0 <= t.successes <= t.goals == 4
        assert t.mean_ms >= 0
    # the expanded FOON holds the regular one, so it solves at least as much
    for reg, exp in zip(res.successes("REG"), res.successes("EXP"), strict=True):
        assert exp >= reg
    assert res.sizes["EXP"] >= res.sizes["REG"] >= res.sizes["GEN"]
    assert "REG" in res.time_table() and "2240.2" in res.time_table()
    assert res.success_table().splitlines()[1].split()[:4] == ["FOON", "#1", "#2", "#3"]
    path = tmp_path / "rows.csv"
    res.write_csv(path)
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(res.rows)
    assert {r["method"] for r in rows} == set(METHODS)
    png = tmp_path / "successes.png"
    plot_successes(res, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_seeded(kb, source):
    a = random_search(kb, trials=2, goals=3, seed=3, methods=("REG", "GEN"), source=source)
    b = random_search(kb, trials=2, goals=3, seed=3, methods=("REG", "GEN"), source=source)
    assert [(r.goal, r.found) for r in a.rows] == [(r.goal, r.found) for r in b.rows]


def test_full_kitchen_solves_more(kb, source):
    small = random_search(
        kb, trials=2, goals=5, seed=1, kitchen_fraction=0.2, methods=("REG",), source=source
    )
    full = random_search(
        kb, trials=2, goals=5, seed=1, kitchen_fraction=1.0, methods=("REG",), source=source
    )
    assert sum(full.successes("REG")) >= sum(small.successes("REG"))
    assert sum(full.successes("REG")) > 0


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"methods": ("REG", "FOO")}, "unknown method"),
        ({"kitchen_fraction": 0}, "kitchen_fraction"),
        ({"trials": 0}, "at least 1"),
    ],
)
def test_bad_arguments(kb, source, kwargs, match):
    with pytest.raises(ValueError, match=match):
        random_search(kb, source=source, **kwargs)
