"""FOON compression (FOON-GEN, section 6.3) and degeneralization.

Every object label has at most one category (``kb/data/categories.pl``);
:func:`generalize` makes a new knowledge base whose units name categories
instead of objects, duplicates merged, and :func:`compression_stats`
compares the two as section 6.3.1 does.  :func:`degeneralize` turns a
task tree found in the generalized FOON back into concrete objects that
the kitchen holds (the open question of section 6.6.1).

Examples
--------
>>> from foonlogic.kb import EXAMPLES
>>> kb = KnowledgeBase([EXAMPLES])
>>> category_of(kb, "lettuce"), category_of(kb, "plate")
('leafy vegetables', 'dishware')
>>> gen = generalize(kb)
>>> stats = compression_stats(kb, gen)
>>> stats.uncategorised
()
>>> stats.general_labels < stats.regular_labels
True
>>> gen.close(); kb.close()
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any

from .kb import KnowledgeBase
from .model import Node, State, Stats, Step, node_from_any

__all__ = [
    "CompressionStats",
    "Fill",
    "Degeneralized",
    "generalize",
    "compression_stats",
    "category_of",
    "categories",
    "category_parents",
    "uncategorised",
    "load_categories",
    "generalize_node",
    "degeneralize",
    "degeneralizations",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class CompressionStats:
    """A regular FOON against its generalization, per level (section 6.3.1)."""

    regular: tuple[Stats, Stats, Stats]
    general: tuple[Stats, Stats, Stats]
    regular_labels: int
    general_labels: int
    categories_used: int
    uncategorised: tuple[str, ...]

    def to_json(self) -> dict:
        return {
            "levels": {
                str(r.level): {"regular": r.to_json(), "general": g.to_json()}
                for r, g in zip(self.regular, self.general, strict=True)
            },
            "regular_labels": self.regular_labels,
            "general_labels": self.general_labels,
            "categories_used": self.categories_used,
            "uncategorised": list(self.uncategorised),
        }


def _stats(d: dict) -> Stats:
    return Stats(d["level"], d["object_nodes"], d["motion_nodes"], d["total_nodes"], d["units"])


def categories(kb: KnowledgeBase) -> dict[str, str]:
    """Every label with a category, mapped to it."""
    return {label: cat for label, cat in kb.call("categories")}


def category_parents(kb: KnowledgeBase) -> dict[str, list[str]]:
    """Every category with a parent, mapped to its parents."""
    out: dict[str, list[str]] = {}
    for child, parent in kb.call("category_parents"):
        out.setdefault(child, []).append(parent)
    return out


def category_of(kb: KnowledgeBase, label: str) -> str | None:
    """The category of ``label``, or None if it has none."""
    from .engine.base import NoSolution

    try:
        return kb.call("label_category", label=label)
    except NoSolution:
        return None


def uncategorised(kb: KnowledgeBase) -> list[str]:
    """The labels ``kb`` mentions (objects, ingredients, related objects) without a category."""
    return list(kb.call("uncategorised"))


def load_categories(kb: KnowledgeBase, path: os.PathLike | str) -> None:
    """Add the ``object_category/2`` and ``category_parent/2`` facts of a file.

    Categories are global to the Prolog process (every KB sees them).

    Raises
    ------
    FoonPathError
        If the file does not exist.
    PrologError
        If the file gives a label a second category.
    """
    kb.call("load_categories", path=str(os.path.abspath(path)))


def generalize_node(node: Node, cats: dict[str, str]) -> Node:
    """``node`` with its label, ingredients and related objects replaced by categories."""

    def g(label: str) -> str:
        return cats.get(label, label)

    states = tuple(
        State(s.label, g(s.relative)) if s.relative is not None else s for s in node.states
    )
    return Node(g(node.label), states, tuple(g(i) for i in node.ingredients))


def generalize(kb: KnowledgeBase, target: KnowledgeBase | None = None) -> KnowledgeBase:
    """The generalized FOON of ``kb`` (FOON-GEN), in a new knowledge base.

    ``target``, if given, is emptied and filled instead.  ``kb`` is not
    changed.  The units of the result remember the regular units they
    came from (see :func:`degeneralize`).
    """
    out = target if target is not None else KnowledgeBase(engine=kb.engine)
    kb.call("generalize_store", target=out.store)
    out.generalized_from = kb
    return out


def compression_stats(regular: KnowledgeBase, general: KnowledgeBase) -> CompressionStats:
    """Compare a regular FOON with its generalization at every level."""
    d = regular.call("compression_stats", regular=regular.store, general=general.store)
    levels = d["levels"]
    reg = (
        _stats(levels["1"]["regular"]),
        _stats(levels["2"]["regular"]),
        _stats(levels["3"]["regular"]),
    )
    gen = (
        _stats(levels["1"]["general"]),
        _stats(levels["2"]["general"]),
        _stats(levels["3"]["general"]),
    )
    return CompressionStats(
        reg,
        gen,
        d["regular_labels"],
        d["general_labels"],
        d["categories_used"],
        tuple(d["uncategorised"]),
    )


@dataclass(frozen=True)
class Fill:
    """A category slot of a generalized tree and the concrete label that fills it.

    ``how`` is ``"kitchen"`` (an object the kitchen holds, or what it
    becomes), ``"goal"`` (the goal itself) or ``"knowledge"`` (made on the
    way, named after the regular FOON's units).
    """

    slot: Node
    label: str
    how: str

    def __str__(self) -> str:
        return f"{self.label} for {self.slot} ({self.how})"

    def to_json(self) -> dict:
        return {"slot": self.slot.to_json(), "label": self.label, "how": self.how}


@dataclass(frozen=True)
class Degeneralized:
    """A generalized task tree made concrete: the fills and the concrete steps."""

    fills: tuple[Fill, ...]
    steps: tuple[Step, ...]

    def to_json(self) -> dict:
        return {
            "fills": [f.to_json() for f in self.fills],
            "steps": [s.to_json() for s in self.steps],
        }


def _degeneralized(d: dict, rates: dict[int, float]) -> Degeneralized:
    fills = tuple(Fill(Node.from_json(f["slot"]), f["label"], f["how"]) for f in d["fills"])
    steps = tuple(
        Step(
            s["unit"],
            s["motion"],
            tuple(Node.from_json(n) for n in s["inputs"]),
            tuple(Node.from_json(n) for n in s["outputs"]),
            rates.get(s["unit"], 1.0),
        )
        for s in d["steps"]
    )
    return Degeneralized(fills, steps)


def degeneralizations(
    gen: KnowledgeBase,
    units: Iterable[int],
    goal,
    kitchen: Iterable,
    limit: int = 10,
    rates: dict[int, float] | None = None,
) -> Iterator[Degeneralized]:
    """Yield the ways to fill the category slots of a generalized tree.

    Parameters
    ----------
    gen : KnowledgeBase
        A generalized FOON made by :func:`generalize`.
    units : iterable of int
        The tree's units in ``gen``, in executable order.
    goal, kitchen
        The concrete goal and kitchen (``Node``, label or JSON dict each).
    limit : int
        At most this many fillings.
    rates : dict, optional
        Success rates per unit, copied into the steps.

    Yields
    ------
    Degeneralized
        None at all if some slot the kitchen must fill has no kitchen
        object of its category in the needed states: the tree is refused.
    """
    args: dict[str, Any] = {
        "units": [int(u) for u in units],
        "goal": node_from_any(goal).to_json(),
        "kitchen": [node_from_any(k).to_json() for k in kitchen],
    }
    for d in gen.call_all("degeneralize", limit=limit, **args):
        yield _degeneralized(d, rates or {})


def degeneralize(
    gen: KnowledgeBase,
    units: Iterable[int],
    goal,
    kitchen: Iterable,
    rates: dict[int, float] | None = None,
) -> Degeneralized | None:
    """The first filling of a generalized tree (see :func:`degeneralizations`), or None."""
    return next(iter(degeneralizations(gen, units, goal, kitchen, limit=1, rates=rates)), None)
