"""How often motions, objects and states occur (section 3.3, Fig. 3.4).

Counts are over the functional units that are distinct at a hierarchy
level (``kb/analysis/network.pl``), so a level-1 count of motions counts level-1
motion nodes (Table 3.1's column):

- **motions**: units per motion label; the share is of all motion nodes.
- **objects**: units that use each object (as an input, an output or
  both), objects identified at the level; the share is of all units.
- **states**: object occurrences (an object of a unit, input or output)
  carrying a state label (``in [bowl]`` counts as ``in``); the share is
  of all object occurrences.

Examples
--------
>>> from foonlogic.kb import KnowledgeBase, EXAMPLES
>>> with KnowledgeBase([EXAMPLES / "tea.txt"]) as kb:
...     motion_frequency(kb).rows
(MotionCount(motion='stir', count=1, share=1.0),)
"""

from __future__ import annotations

from dataclasses import dataclass

from ..kb import KnowledgeBase, _level
from ..model import Node

__all__ = [
    "MotionCount",
    "ObjectCount",
    "StateCount",
    "Frequency",
    "motion_frequency",
    "object_frequency",
    "state_frequency",
]


@dataclass(frozen=True)
class MotionCount:
    """A motion label, its number of motion nodes and their share of all."""

    motion: str
    count: int
    share: float

    def to_json(self) -> dict:
        """``{"motion", "count", "share"}``."""
        return {"motion": self.motion, "count": self.count, "share": round(self.share, 6)}


@dataclass(frozen=True)
class ObjectCount:
    """An object, the number of units using it (as input, as output) and their share."""

    node: Node
    count: int
    inputs: int
    outputs: int
    share: float

    def to_json(self) -> dict:
        """``{"label", "states", "ingredients", "count", "inputs", "outputs", "share"}``."""
        d = self.node.to_json()
        return {
            "label": d["label"],
            "states": d["states"],
            "ingredients": d["ingredients"],
            "count": self.count,
            "inputs": self.inputs,
            "outputs": self.outputs,
            "share": round(self.share, 6),
        }


@dataclass(frozen=True)
class StateCount:
    """A state label, the object occurrences carrying it and their share."""

    state: str
    count: int
    share: float

    def to_json(self) -> dict:
        """``{"state", "count", "share"}``."""
        return {"state": self.state, "count": self.count, "share": round(self.share, 6)}


@dataclass(frozen=True)
class Frequency:
    """Counts at a level, most frequent first.

    Attributes
    ----------
    level : int
    total : int
        What the shares are shares of (motion nodes, units, occurrences).
    distinct : int
        How many different motions (objects, states) there are in all.
    rows : tuple
        The counts kept (all, or the top N), most frequent first.
    """

    level: int
    total: int
    distinct: int
    rows: tuple

    @property
    def covered(self) -> float:
        """The share of the total the kept rows account for.

        Meaningful for motions (each motion node has one label: Fig. 3.4's
        85%); objects and states can exceed 1, as a unit has several.
        """
        return sum(r.count for r in self.rows) / self.total if self.total else 0.0

    def to_json(self) -> list[dict]:
        """The rows as JSON objects, most frequent first."""
        return [r.to_json() for r in self.rows]


def _share(n: int, total: int) -> float:
    return n / total if total else 0.0


def motion_frequency(kb: KnowledgeBase, level: int = 1, top: int | None = None) -> Frequency:
    """Motion labels by their number of motion nodes at ``level``, most frequent first.

    Raises
    ------
    ValueError
        For a level other than 1, 2 and 3, or a negative ``top``.
    """
    d = kb.call("motion_counts", level=_level(level))
    rows = [
        MotionCount(r["motion"], int(r["count"]), _share(int(r["count"]), d["total"]))
        for r in d["motions"]
    ]
    return Frequency(level, int(d["total"]), len(rows), tuple(rows[: _top(top)]))


def object_frequency(kb: KnowledgeBase, level: int = 1, top: int | None = None) -> Frequency:
    """Objects (identified at ``level``) by the number of units using them.

    Raises
    ------
    ValueError
        For a level other than 1, 2 and 3, or a negative ``top``.
    """
    d = kb.call("object_counts", level=_level(level))
    rows = [
        ObjectCount(
            Node.from_json(r).at_level(level),
            int(r["units"]),
            int(r["inputs"]),
            int(r["outputs"]),
            _share(int(r["units"]), d["units"]),
        )
        for r in d["objects"]
    ]
    return Frequency(level, int(d["units"]), len(rows), tuple(rows[: _top(top)]))


def state_frequency(kb: KnowledgeBase, level: int = 1, top: int | None = None) -> Frequency:
    """State labels by the number of object occurrences carrying them.

    Raises
    ------
    ValueError
        For a level other than 1, 2 and 3, or a negative ``top``.
    """
    d = kb.call("state_counts", level=_level(level))
    rows = [
        StateCount(r["state"], int(r["count"]), _share(int(r["count"]), d["occurrences"]))
        for r in d["states"]
    ]
    return Frequency(level, int(d["occurrences"]), len(rows), tuple(rows[: _top(top)]))


def _top(top: int | None) -> int | None:
    if top is None:
        return None
    if top < 0:
        raise ValueError(f"top must be 0 or more, not {top}")
    return top
