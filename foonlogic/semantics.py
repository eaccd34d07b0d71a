"""The execution semantics: what a functional unit does to the kitchen.

The rules live in one place, ``kb/execution/semantics.pl`` (stated in
``docs/semantics.md``); this module is their Python face, used by the
simulator (:mod:`foonlogic.execution.kitchen`) and the PDDL export
(:mod:`foonlogic.pddl`).  In short, at the tree's hierarchy level: a
unit *needs* its inputs; an input that reappears identical among the
outputs, or whose label is not among them, is *kept*; an input whose
label reappears in other states is *changed* (gone, its output there);
the other outputs come in.  An :class:`~foonlogic.objects_io.Unlimited`
kitchen item is never used up; an item listed twice is two objects.

Examples
--------
>>> from foonlogic.model import Node, State
>>> knife, dirty = Node("knife", (State("clean"),)), Node("knife", (State("dirty"),))
>>> board, tomato = Node("cutting board"), Node("tomato", (State("whole"),))
>>> e = step_effects([((tomato, knife, board), (Node("tomato", (State("sliced"),)), dirty))])[0]
>>> [(str(a), str(b)) for a, b in e.changes]
[('tomato [whole]', 'tomato [sliced]'), ('knife [clean]', 'knife [dirty]')]
>>> [str(n) for n in e.keeps]
['cutting board']
"""

from __future__ import annotations

import threading
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .model import Node

if TYPE_CHECKING:
    from .kb import KnowledgeBase

__all__ = ["Effects", "unit_effects", "step_effects", "semantics_kb"]


@dataclass(frozen=True)
class Effects:
    """What one step does (``effects/4`` of ``kb/execution/semantics.pl``).

    ``needs`` must be present to start it (one per object), ``keeps``
    stay as they are, ``changes`` pairs each changed input with the
    output it becomes, ``adds`` are the outputs that come in.
    """

    needs: tuple[Node, ...]
    keeps: tuple[Node, ...]
    changes: tuple[tuple[Node, Node], ...]
    adds: tuple[Node, ...]
    unit: int | None = None
    motion: str | None = None
    rate: float | None = None

    @classmethod
    def from_json(cls, d: dict) -> Effects:
        return cls(
            tuple(map(Node.from_json, d["needs"])),
            tuple(map(Node.from_json, d["keeps"])),
            tuple((Node.from_json(c["from"]), Node.from_json(c["to"])) for c in d["changes"]),
            tuple(map(Node.from_json, d["adds"])),
            d.get("unit"),
            d.get("motion"),
            None if d.get("rate") is None else float(d["rate"]),
        )

    @property
    def uses_up(self) -> tuple[Node, ...]:
        """The inputs that are gone after the step (unless unlimited)."""
        return tuple(a for a, _ in self.changes)


_LOCK = threading.Lock()
_KB: KnowledgeBase | None = None


def semantics_kb() -> KnowledgeBase:
    """An empty knowledge base of this process for questions that need no FOON.

    The simulator asks it what a step does when no retrieval KB is at
    hand (a tree built by hand or read from a file).
    """
    global _KB
    with _LOCK:
        if _KB is None:
            from .kb import KnowledgeBase

            _KB = KnowledgeBase(store="foonlogic_semantics")
        return _KB


def unit_effects(
    kb: KnowledgeBase,
    units: Iterable[int] | None = None,
    *,
    level: int = 3,
    robot: str | None = None,
) -> list[Effects]:
    """The effects of FOON units (all units with ``units=None``), in order.

    Each comes with the unit's motion and its success rate under the
    robot profile ``robot`` (None: the FOON's own rates, else 1.0).

    Examples
    --------
    >>> from foonlogic.kb import EXAMPLES, KnowledgeBase
    >>> juice = KnowledgeBase([EXAMPLES / "orange_juice_squeezing.txt"])
    >>> e = unit_effects(juice, [1])[0]
    >>> e.unit, len(e.needs) >= len(e.keeps)
    (1, True)
    >>> juice.close()
    """
    args: dict[str, Any] = {
        "level": int(level),
        "robot": robot,
        "units": None if units is None else [int(u) for u in units],
    }
    return [Effects.from_json(d) for d in kb.call("unit_effects", **args)]


def step_effects(
    steps: Sequence[tuple[Sequence[Node], Sequence[Node]]],
    *,
    level: int = 3,
    kb: KnowledgeBase | None = None,
) -> list[Effects]:
    """The effects of steps given as ``(inputs, outputs)`` pairs."""
    kb = kb or semantics_kb()
    payload = [
        {"inputs": [n.to_json() for n in ins], "outputs": [n.to_json() for n in outs]}
        for ins, outs in steps
    ]
    return [Effects.from_json(d) for d in kb.call("step_effects", level=int(level), steps=payload)]
