"""Toy task trees and a scripted robot shared by the execution and recording tests.

Not a test module itself: tests put this folder on ``sys.path`` and import it
(pytest runs with ``--import-mode=importlib``, which does not).
"""

from __future__ import annotations

from foonlogic.execution import Instruction
from foonlogic.model import Node, State, Step, TaskTree

__all__ = [
    "node",
    "juice_tree",
    "summary",
    "Scripted",
    "KITCHEN",
    "WHOLE",
    "HALVED",
    "KNIFE",
    "SQUEEZER",
    "JUICE_IN",
    "GLASS",
    "GLASS_FULL",
    "SUGAR",
    "SWEET",
]


def node(label: str, *states: str, ingredients: tuple[str, ...] = ()) -> Node:
    return Node(label, tuple(State(s) for s in states), ingredients)


WHOLE = node("orange", "whole")
HALVED = node("orange", "halved")
KNIFE = node("knife", "clean")
SQUEEZER = node("squeezer", "empty")
JUICE_IN = node("squeezer", "contains", ingredients=("orange juice",))
GLASS = node("glass", "empty")
GLASS_FULL = node("glass", "contains", ingredients=("orange juice",))
SUGAR = node("sugar", "granulated")
SWEET = node("glass", "mixed", ingredients=("orange juice", "sugar"))

KITCHEN = (WHOLE, KNIFE, SQUEEZER, GLASS, SUGAR)


def juice_tree(
    rates=(0.6, 0.5, 0.7, 0.4), performers=("robot", "human", "robot", "robot")
) -> TaskTree:
    """Cut, squeeze, pour, mix: four steps, one for the human by default."""
    steps = (
        Step(11, "cut", (WHOLE, KNIFE), (HALVED, KNIFE), rates[0], performers[0]),
        Step(12, "squeeze", (HALVED, SQUEEZER), (JUICE_IN,), rates[1], performers[1]),
        Step(13, "pour", (JUICE_IN, GLASS), (SQUEEZER, GLASS_FULL), rates[2], performers[2]),
        Step(14, "mix", (GLASS_FULL, SUGAR), (SWEET,), rates[3], performers[3]),
    )
    return TaskTree(SWEET, steps, 0.0, sum(p == "human" for p in performers))


def summary(report):
    return [(s.step, s.motion, s.performer, s.attempts, s.outcome) for s in report.steps]


class Scripted:
    """A robot whose outcomes are given in advance, and which can raise."""

    performer = "robot"

    def __init__(self, outcomes, raise_at: int | None = None, exc: BaseException | None = None):
        self.outcomes = list(outcomes)
        self.raise_at = raise_at
        self.exc = exc
        self.seen: list[Instruction] = []

    def probability(self, step):
        return step.success_rate

    def perform(self, instruction):
        self.seen.append(instruction)
        if self.raise_at is not None and instruction.index == self.raise_at:
            raise self.exc
        return self.outcomes.pop(0) if self.outcomes else "done"
