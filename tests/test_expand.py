"""FOON expansion (foonlogic.expand, kb/generalize/expansion.pl)."""

from __future__ import annotations

from pathlib import Path

import pytest

from foonlogic.expand import expand, expansion_origins, expansion_table
from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.model import State
from foonlogic.similarity import get_source
from foonlogic.similarity.overrides import Overrides

FIXTURES = Path(__file__).parent / "fixtures" / "generalize"

SCORES = {
    ("kale", "lettuce"): 0.86,
    ("kale", "spinach"): 0.8,
    ("honey", "sugar"): 0.9,
    ("tomato", "cucumber"): 0.9,
    ("bowl", "pot"): 0.78,
}


@pytest.fixture
def source():
    return get_source("overrides", overrides=Overrides(SCORES))


@pytest.fixture
def kale_salad():
    kb = KnowledgeBase([EXAMPLES / "kale_salad.txt"])
    yield kb
    kb.close()


@pytest.fixture
def sweets():
    kb = KnowledgeBase([FIXTURES / "greens_and_sweets.txt"])
    yield kb
    kb.close()


def _labels(kb):
    return {n.label for u in kb.units() for n in u.inputs + u.outputs}


def test_kale_to_lettuce(kale_salad, source):
    result = expand(kale_salad, 0.85, source)
    try:
        assert result.regular_units == 3
        assert result.new_units == 3
        assert len(result.kb) == 6
        assert "lettuce" in _labels(result.kb)
        chop = [
            u
            for u in result.kb.units()
            if u.motion == "chop" and any(n.label == "lettuce" for n in u.inputs)
        ]
        assert len(chop) == 1
        lettuce = next(n for n in chop[0].inputs if n.label == "lettuce")
        assert lettuce.states == (State("whole"), State("on", "cutting board"))
        origins = expansion_origins(result.kb)
        assert len(origins) == 3
        assert all(str(subs[0]) == "used lettuce for kale (0.86)" for _, subs in origins.values())
    finally:
        result.kb.close()


def test_counts_grow_as_threshold_falls(kale_salad, source):
    sizes = []
    for t in (0.95, 0.85, 0.75):
        r = expand(kale_salad, t, source)
        sizes.append(len(r.kb))
        r.kb.close()
    assert sizes[0] < sizes[1] < sizes[2]
    assert sizes[0] == len(kale_salad)


def test_invalid_states_not_created(sweets, source):
    result = expand(sweets, 0.85, source)
    try:
        nodes = [n for u in result.kb.units() for n in u.inputs + u.outputs]
        honey_states = {s.label for n in nodes if n.label == "honey" for s in n.states}
        assert "granulated" not in honey_states  # honey is never granulated
        assert any(n.label == "sugar" and State("in", "jar") in n.states for n in nodes)
    finally:
        result.kb.close()


def test_vocabulary_and_unseen(kale_salad, source):
    r = expand(kale_salad, 0.79, source, unseen="reject")
    try:
        assert "spinach" not in _labels(r.kb) and "lettuce" not in _labels(r.kb)
    finally:
        r.kb.close()
    r = expand(kale_salad, 0.79, source, vocabulary=["spinach"])
    try:
        assert {"spinach", "lettuce"} <= _labels(r.kb)
    finally:
        r.kb.close()


def test_table_and_progress(kale_salad, source):
    seen = []
    rows = expansion_table(kale_salad, [0.9, 0.8], source, progress=seen.append, batch=2)
    assert sum(seen) == 2 * len(kale_salad)
    assert [(r.threshold, r.level) for r in rows] == [
        (0.9, 1),
        (0.9, 2),
        (0.9, 3),
        (0.8, 1),
        (0.8, 2),
        (0.8, 3),
    ]
    by = {(r.threshold, r.level): r for r in rows}
    for level in (1, 2, 3):
        assert by[(0.8, level)].total_nodes > by[(0.9, level)].total_nodes
        assert (
            by[(0.9, level)].total_nodes
            == by[(0.9, level)].object_nodes + by[(0.9, level)].motion_nodes
        )


def test_bad_arguments(kale_salad, source):
    with pytest.raises(ValueError, match="between 0 and 1"):
        expand(kale_salad, 1.5, source)
    with pytest.raises(ValueError, match="unseen"):
        expand(kale_salad, 0.9, source, unseen="maybe")
