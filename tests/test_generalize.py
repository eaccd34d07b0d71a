"""Categories and FOON compression (foonlogic.generalize, kb/generalize/category.pl)."""

from __future__ import annotations

from pathlib import Path

import pytest

from foonlogic.generalize import (
    categories,
    category_of,
    category_parents,
    compression_stats,
    generalize,
    generalize_node,
    uncategorised,
)
from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.model import Node, State

FIXTURES = Path(__file__).parent / "fixtures" / "generalize"


@pytest.fixture
def greens():
    kb = KnowledgeBase([FIXTURES / "greens_and_sweets.txt"])
    yield kb
    kb.close()


def test_every_example_label_has_a_category():
    with KnowledgeBase([EXAMPLES, EXAMPLES / "weighted"]) as kb:
        assert uncategorised(kb) == []


def test_every_sample_label_has_a_category(foon_sample_dir):
    with KnowledgeBase([foon_sample_dir]) as kb:
        assert uncategorised(kb) == []
        labels = kb.call("store_labels")
        assert len(labels) > 200


def test_one_category_per_label_and_parents():
    with KnowledgeBase() as kb:
        cats = categories(kb)
        parents = category_parents(kb)
    assert cats["lettuce"] == cats["kale"] == "leafy vegetables"
    assert cats["carrot"] == "root vegetables"
    assert "vegetables" in parents["leafy vegetables"]
    assert "vegetables" in parents["root vegetables"]
    assert not set(cats) & set(cats.values())  # no category is also a label


def test_category_of_unknown():
    with KnowledgeBase() as kb:
        assert category_of(kb, "zorblax") is None
        assert set(kb.call("label_in_categories", label="lettuce")) == {
            "leafy vegetables",
            "vegetables",
            "produce",
            "foods",
        }


def test_compression_merges_units(greens):
    gen = generalize(greens)
    try:
        assert len(greens) == 5  # the regular KB is unchanged
        assert len(gen) == 4  # chop lettuce and chop kale become one
        chop = [u for u in gen.units() if u.motion == "chop"]
        assert len(chop) == 1
        assert {n.label for n in chop[0].inputs} == {"cutlery", "leafy vegetables"}
        stats = compression_stats(greens, gen)
        assert [s.units for s in stats.regular] == [5, 5, 5]
        assert stats.general[2].units == 4
        assert stats.general[2].object_nodes < stats.regular[2].object_nodes
        assert stats.uncategorised == ()
        assert stats.to_json()["levels"]["3"]["general"]["units"] == 4
    finally:
        gen.close()


def test_generalize_node_matches_prolog(greens):
    cats = categories(greens)
    node = Node("bowl", (State("contains"),), ("salt", "black pepper"))
    assert generalize_node(node, cats) == Node("open containers", (State("contains"),), ("spices",))
    lettuce = Node("lettuce", (State("whole"), State("on", "cutting board")))
    gen = generalize(greens)
    try:
        assert generalize_node(lettuce, cats) in gen.objects(3)
    finally:
        gen.close()


def test_generalize_sample_corpus(foon_sample_dir):
    with KnowledgeBase([foon_sample_dir]) as kb:
        gen = generalize(kb)
        try:
            stats = compression_stats(kb, gen)
            for reg, g in zip(stats.regular, stats.general, strict=True):
                assert g.units <= reg.units
                assert g.object_nodes < reg.object_nodes
            assert stats.categories_used == stats.general_labels
        finally:
            gen.close()


# -- degeneralization -------------------------------------------------------

from foonlogic.generalize import degeneralizations, degeneralize  # noqa: E402

SALAD = Node("salad", (State("mixed"), State("in", "bowl")))


def _salad_kitchen(veg: str) -> list[Node]:
    return [
        Node(veg, (State("whole"), State("on", "cutting board"))),
        Node("knife", (State("clean"),)),
        Node("bowl", (State("contains"),), ("tomato", "cucumber")),
        Node("spoon", (State("clean"),)),
    ]


@pytest.fixture
def salad_gen():
    kb = KnowledgeBase([EXAMPLES / "kale_salad.txt"])
    gen = generalize(kb)
    order = {u.motion: u.id for u in gen.units()}
    yield gen, [order["chop"], order["pick-and-place"], order["mix"]]
    gen.close()
    kb.close()


def test_degeneralize_fills_with_kitchen_objects(salad_gen):
    gen, units = salad_gen
    kitchen = _salad_kitchen("lettuce")
    d = degeneralize(gen, units, SALAD, kitchen)
    assert d is not None
    labels = {k.label for k in kitchen}
    assert all(f.label in labels for f in d.fills if f.how == "kitchen")
    leafy = [f for f in d.fills if f.slot.label == "leafy vegetables"]
    assert {f.label for f in leafy} == {"lettuce"}
    assert any(f.how == "goal" and f.label == "salad" for f in d.fills)
    assert d.steps[0].inputs[1] == kitchen[0]  # kitchen objects enter as they are
    assert d.steps[-1].outputs[-1] == SALAD
    assert "lettuce" in d.steps[1].outputs[0].ingredients


def test_degeneralize_refuses_what_it_cannot_fill(salad_gen):
    gen, units = salad_gen
    assert degeneralize(gen, units, SALAD, _salad_kitchen("carrot")) is None


def test_degeneralize_alternatives(salad_gen):
    gen, units = salad_gen
    kitchen = _salad_kitchen("lettuce") + [
        Node("kale", (State("whole"), State("on", "cutting board")))
    ]
    got = {
        next(f.label for f in d.fills if f.slot.label == "leafy vegetables")
        for d in degeneralizations(gen, units, SALAD, kitchen)
    }
    assert got == {"kale", "lettuce"}
