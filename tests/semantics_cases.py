"""The fixture FOONs of tests/fixtures/semantics/ and their goals and kitchens."""

from __future__ import annotations

from pathlib import Path

from foonlogic.model import Node, State

FIX = Path(__file__).parent / "fixtures" / "semantics"


def n(label: str, *states: str) -> Node:
    return Node(label, tuple(State(s) for s in states))


SANDWICH = n("sandwich", "assembled")
KNIFE_KITCHEN = [
    n("tomato", "whole"),
    n("knife", "clean"),
    n("butter", "soft"),
    n("bread", "plain"),
    n("plate", "empty"),
]
SALAD = n("salad", "mixed")
SALAD_KITCHEN = [
    n("tomato", "whole"),
    n("onion", "whole"),
    n("knife", "clean"),
    n("bowl", "empty"),
    n("sink", "on"),
]
NOODLES = n("noodles", "cooked")
WATER = n("water", "in faucet")
NOODLE_KITCHEN = [n("pot", "empty"), n("kettle", "empty"), n("noodles", "dry")]
BATTER = n("batter", "mixed")
BOWL = n("bowl", "empty")
BATTER_KITCHEN = [n("egg", "whole"), n("flour", "dry")]
