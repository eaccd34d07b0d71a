"""The kitchen while a plan runs: which objects are present, in which states.

A step may start only when every input is present (compared at the task
tree's hierarchy level).  When it is done, each input that reappears
among the outputs under the same label has changed into that output and
leaves the kitchen; the outputs come in.  Inputs that are not among the
outputs (a carton poured from, a tool put aside) stay, since the FOON
annotation does not say they are used up.

Examples
--------
>>> from foonlogic.model import Node, State, Step
>>> whole, halved = Node("orange", (State("whole"),)), Node("orange", (State("halved"),))
>>> knife = Node("knife")
>>> k = Kitchen([whole, knife])
>>> cut = Step(1, "cut", (whole, knife), (halved, knife), 0.9)
>>> k.missing(cut.inputs)
()
>>> added, removed = k.apply(cut)
>>> [str(n) for n in k.nodes]
['knife', 'orange [halved]']
>>> [str(n) for n in added], [str(n) for n in removed]
(['orange [halved]'], ['orange [whole]'])
"""

from __future__ import annotations

from typing import Any
from collections.abc import Iterable

from ..model import Node, Step, TaskTree

__all__ = ["Kitchen", "plan_kitchen", "leaf_inputs", "as_node"]


class Kitchen:
    """The objects present, keyed by their identity at ``level``.

    Parameters
    ----------
    nodes : iterable of Node
        What the kitchen holds at the start.
    level : int
        The hierarchy level (1, 2 or 3) at which two nodes are the same object.
    """

    def __init__(self, nodes: Iterable[Node] = (), level: int = 3):
        self.level = level
        self._present: dict = {}
        for node in nodes:
            self._present.setdefault(node.key(level), node)

    @property
    def nodes(self) -> tuple[Node, ...]:
        """The objects present, sorted by their text."""
        return tuple(sorted(self._present.values(), key=str))

    def labels(self) -> frozenset[str]:
        """The labels of the objects present."""
        return frozenset(n.label for n in self._present.values())

    def has(self, node: Node) -> bool:
        """Whether ``node`` is present (at the kitchen's level)."""
        return node.key(self.level) in self._present

    def missing(self, nodes: Iterable[Node]) -> tuple[Node, ...]:
        """The nodes of ``nodes`` that are not present, in order."""
        return tuple(n for n in nodes if not self.has(n))

    def add(self, node: Node) -> bool:
        """Put ``node`` in the kitchen; False if it was there already."""
        key = node.key(self.level)
        if key in self._present:
            return False
        self._present[key] = node
        return True

    def apply(self, step: Step) -> tuple[tuple[Node, ...], tuple[Node, ...]]:
        """Update the kitchen for ``step`` done; return ``(added, removed)``.

        ``added`` are the outputs that were not present before, ``removed``
        the inputs that changed into an output and are gone.
        """
        out_labels = {n.label for n in step.outputs}
        out_keys = {n.key(self.level) for n in step.outputs}
        removed = []
        for node in step.inputs:
            key = node.key(self.level)
            if node.label in out_labels and key not in out_keys and key in self._present:
                removed.append(self._present.pop(key))
        added = [node for node in step.outputs if self.add(node)]
        return tuple(added), tuple(removed)


def as_node(item: Any) -> Node:
    """A kitchen item as a :class:`Node`: a node, a course-form object or a label."""
    if isinstance(item, Node):
        return item
    if isinstance(item, str):
        return Node(item)
    to_node = getattr(item, "as_node", None)
    if to_node is None:
        raise TypeError(f"a kitchen item is a Node, a course-form object or a label, not {item!r}")
    return to_node()


def leaf_inputs(tree: TaskTree) -> tuple[Node, ...]:
    """The inputs of ``tree`` that no earlier step makes: what must be in the kitchen."""
    state = Kitchen((), tree.level)
    leaves: list[Node] = []
    for step in tree.steps:
        for node in step.inputs:
            if not state.has(node):
                leaves.append(node)
                state.add(node)
        state.apply(step)
    return tuple(dict.fromkeys(leaves))


def plan_kitchen(tree: TaskTree, items: Iterable[Any]) -> tuple[Node, ...]:
    """The kitchen to execute ``tree`` in, from the items retrieval was given.

    Retrieval matched the tree's leaf inputs to kitchen items (perhaps a
    course-form object, or a substitute); they enter the kitchen in the
    FOON's words.  The other items come as they are, except those whose
    label a leaf input already has (the same object, written another way).
    """
    leaves = leaf_inputs(tree)
    labels = {n.label for n in leaves}
    others = [n for n in map(as_node, items) if n.label not in labels]
    return tuple(dict.fromkeys([*leaves, *others]))

