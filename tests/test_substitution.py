"""Substitution at query time and retrieval on FOON-GEN (foonlogic.substitution)."""

from __future__ import annotations

import pytest

from foonlogic.expand import expand
from foonlogic.generalize import generalize
from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.model import Node, State
from foonlogic.retrieval import retrieve
from foonlogic.similarity import get_source
from foonlogic.similarity.overrides import Overrides
from foonlogic.substitution import retrieve_generalized, retrieve_substituted

SCORES = {
    ("kale", "lettuce"): 0.86,
    ("kale", "spinach"): 0.8,
    ("kale", "carrot"): 0.5,
    ("bowl", "pot"): 0.88,
}
SALAD = Node("salad", (State("mixed"), State("in", "bowl")))
ON_BOARD = (State("whole"), State("on", "cutting board"))


def kitchen(veg: str, container: str = "bowl") -> list[Node]:
    return [
        Node(veg, ON_BOARD),
        Node("knife", (State("clean"),)),
        Node("spoon", (State("clean"),)),
        Node(container, (State("contains"),), ("tomato", "cucumber")),
    ]


@pytest.fixture
def source():
    return get_source("overrides", overrides=Overrides(SCORES))


@pytest.fixture
def salad_kb():
    kb = KnowledgeBase([EXAMPLES / "kale_salad.txt"])
    yield kb
    kb.close()


def test_regular_foon_cannot(salad_kb):
    assert not retrieve(salad_kb, SALAD, kitchen("lettuce")).found
    assert retrieve(salad_kb, SALAD, kitchen("kale")).found


def test_reports_substitutions(salad_kb, source):
    answer = retrieve_substituted(
        salad_kb, SALAD, kitchen("lettuce"), threshold=0.85, source=source
    )
    assert answer.found
    assert [str(s) for s in answer.substitutions] == ["used lettuce for kale (0.86)"]
    assert answer.tree.steps[0].inputs[1].label == "lettuce"  # the steps name what is used
    assert "lettuce" in answer.tree.steps[1].outputs[0].ingredients
    assert answer.to_json()["notes"] == ["used lettuce for kale (0.86)"]
    assert len(salad_kb) == 3  # no blow-up of the KB


def test_no_substitution_needed(salad_kb, source):
    answer = retrieve_substituted(salad_kb, SALAD, kitchen("kale"), threshold=0.85, source=source)
    assert answer.found and answer.substitutions == ()


def test_same_category(salad_kb, source):
    answer = retrieve_substituted(
        salad_kb, SALAD, kitchen("escarole"), threshold=0.85, source=source, category=True
    )
    assert answer.found
    assert [str(s) for s in answer.substitutions] == [
        "used escarole for kale (same category: leafy vegetables)"
    ]
    assert not retrieve_substituted(
        salad_kb, SALAD, kitchen("escarole"), threshold=0.85, source=source
    ).found


@pytest.mark.parametrize(
    "veg, container, threshold",
    [
        ("lettuce", "bowl", 0.85),
        ("spinach", "bowl", 0.85),
        ("spinach", "bowl", 0.75),
        ("carrot", "bowl", 0.85),
        ("kale", "bowl", 0.95),
        ("lettuce", "bowl", 0.9),
    ],
)
def test_same_solvability_as_expansion(salad_kb, source, veg, container, threshold):
    k = kitchen(veg, container)
    exp = expand(salad_kb, threshold, source, vocabulary=[n.label for n in k]).kb
    try:
        by_expansion = retrieve(exp, SALAD, k).found
    finally:
        exp.close()
    by_substitution = retrieve_substituted(
        salad_kb, SALAD, k, threshold=threshold, source=source
    ).found
    assert by_substitution == by_expansion


def test_generalized_retrieval_fills_slots(salad_kb):
    gen = generalize(salad_kb)
    try:
        answer = retrieve_generalized(salad_kb, SALAD, kitchen("lettuce"), gen=gen)
        assert answer.found
        fills = {(f.slot.label, f.label) for f in answer.fills}
        assert ("leafy vegetables", "lettuce") in fills
        assert ("salads", "salad") in fills
        assert answer.tree.steps[-1].outputs[-1] == SALAD
        labels = {n.label for n in kitchen("lettuce")}
        assert all(f.label in labels for f in answer.fills if f.how == "kitchen")
        # no leafy vegetable in the kitchen: the tree cannot be filled
        assert not retrieve_generalized(salad_kb, SALAD, kitchen("carrot"), gen=gen).found
    finally:
        gen.close()


def test_generalized_rejects_wrong_member():
    # the kitchen has a lemon, not an orange: FOON-GEN can halve a citrus
    # fruit, but the goal is a halved orange, which no kitchen object fills
    with KnowledgeBase([EXAMPLES / "orange_juice_squeezing.txt"]) as kb:
        halved = Node("orange", (State("halved"), State("on", "cutting board")))
        base = [
            Node("knife", (State("clean"),)),
            Node("cutting board", (State("contains"), State("on", "surface")), ("orange",)),
        ]
        for fruit, ok in (("orange", True), ("lemon", False)):
            k = base + [Node(fruit, (State("whole"), State("on", "cutting board")))]
            assert retrieve_generalized(kb, halved, k).found is ok
