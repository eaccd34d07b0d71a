"""The explorer's index: objects per level, search order, neighbourhoods, FOON lines."""

from __future__ import annotations

import pytest

from foonlogic.explore.index import FoonIndex, foon_lines
from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.model import Node, State


@pytest.fixture(scope="module")
def index():
    kb = KnowledgeBase([EXAMPLES / "weighted" / "tea_fig7_1.txt"])
    yield FoonIndex(kb)
    kb.close()


@pytest.mark.parametrize(
    "node, lines",
    [
        (Node("spoon", (State("clean"),)), ["O\tspoon", "S\tclean"]),
        (
            Node("cup", (State("contains"), State("on", "tray")), ("tea", "sugar")),
            ["O\tcup", "S\tcontains\t{sugar,tea}", "S\ton\t[tray]"],
        ),
        (Node("cup", (State("hot"),), ("tea",)), ["O\tcup", "S\thot\t{tea}"]),
        (Node("cup", (), ("tea",)), ["O\tcup", "S\tcontains\t{tea}"]),
    ],
)
def test_foon_lines_put_ingredients_where_the_writer_does(node, lines):
    assert foon_lines(node) == lines


def test_search_ranks_exact_then_prefix_then_contains(index):
    texts = [o["text"] for o in index.search("tea", level=1)]
    assert texts[0] == "tea"
    ranks = [0 if t == "tea" else 1 if t.startswith("tea") else 2 for t in texts]
    assert ranks == sorted(ranks) == [0, 1, 1]
    assert all("tea" in t for t in texts)
    assert index.count_matches("tea", 1) == len(texts)
    assert index.search("no such thing", 3) == []
    # a match in the states only comes after the label matches
    states = [o["text"] for o in index.search("bottle", 3)]
    assert states and states[0].startswith("water") and "bottle" not in states[0].split(" [")[0]


def test_levels_merge_objects(index):
    cups3 = [o for o in index.search("tea cup", 3) if o["label"] == "tea cup"]
    cups1 = [o for o in index.search("tea cup", 1) if o["label"] == "tea cup"]
    assert len(cups3) > 1 and len(cups1) == 1
    assert cups1[0]["made_by"] >= max(o["made_by"] for o in cups3)


def test_neighbourhood_graph_is_bipartite(index):
    hood = index.neighbourhood(Node("tea cup"), 1)
    kinds = {n["id"]: n["kind"] for n in hood["graph"]["nodes"]}
    for e in hood["graph"]["edges"]:
        assert {kinds[e["source"]], kinds[e["target"]]} == {"object", "motion"}
    assert [n for n in hood["graph"]["nodes"] if n.get("focus")][0]["label"] == "tea cup"
    units = {u["id"] for u in hood["made_by"] + hood["used_by"]}
    assert {n["unit"] for n in hood["graph"]["nodes"] if n["kind"] == "motion"} == units


def test_unit_lookup(index):
    some = next(iter(index.all_units))
    assert index.unit(some)["id"] == some
    assert index.unit(10**9) is None
