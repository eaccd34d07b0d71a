"""The kitchen while a plan runs: which objects are present, how many, in which states.

The rules are the execution semantics of ``kb/execution/semantics.pl`` (see
``docs/semantics.md`` and :mod:`foonlogic.semantics`), asked through
its endpoints, so the simulator, retrieval's post-pass and the PDDL
export agree.  A step may start only when every input is present
(compared at the task tree's hierarchy level).  When it is done, each
input that reappears among the outputs under the same label in other
states has changed into that output and one object of it leaves the
kitchen (none, if it is :class:`~foonlogic.objects_io.Unlimited`);
the outputs come in.  Inputs that reappear identical, or whose label is
not among the outputs (a carton poured from, a tool put aside), stay,
since the FOON annotation does not say they are used up.  An object
listed twice is two objects.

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

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..model import Node, Step, TaskTree
from ..objects_io import Unlimited

if TYPE_CHECKING:
    from ..kb import KnowledgeBase

__all__ = ["Kitchen", "Taken", "plan_kitchen", "leaf_inputs", "as_node"]


class Kitchen:
    """The objects present, keyed by their identity at ``level``, with their counts.

    Parameters
    ----------
    nodes : iterable of Node or Unlimited
        What the kitchen holds at the start; a node listed twice is two
        objects, an :class:`~foonlogic.objects_io.Unlimited` one never
        runs out.
    level : int
        The hierarchy level (1, 2 or 3) at which two nodes are the same object.
    kb : KnowledgeBase, optional
        Where to ask the semantics (by default an empty KB of this process).
    """

    def __init__(
        self,
        nodes: Iterable[Node | Unlimited] = (),
        level: int = 3,
        *,
        kb: KnowledgeBase | None = None,
    ):
        self.level = level
        self._kb = kb
        self._present: dict = {}  # key -> (node, count; None: unlimited)
        for item in nodes:
            node = as_node(item)
            key = node.key(level)
            first, count = self._present.get(key, (node, 0))
            if isinstance(item, Unlimited) or count is None:
                self._present[key] = (first, None)
            else:
                self._present[key] = (first, count + 1)

    @property
    def nodes(self) -> tuple[Node, ...]:
        """The objects present (one per kind), sorted by their text."""
        return tuple(sorted((n for n, _ in self._present.values()), key=str))

    def items(self) -> tuple[Node | Unlimited, ...]:
        """The objects present, one per object (an unlimited kind once, as Unlimited).

        ``Kitchen(k.items(), k.level)`` is a copy of ``k``.
        """
        out: list[Node | Unlimited] = []
        for node, count in sorted(self._present.values(), key=lambda e: str(e[0])):
            out.extend([Unlimited(node)] if count is None else [node] * count)
        return tuple(out)

    def count(self, node: Node) -> int | None:
        """How many objects of ``node``'s kind are present (None: unlimited)."""
        entry = self._present.get(node.key(self.level))
        return 0 if entry is None else entry[1]

    def labels(self) -> frozenset[str]:
        """The labels of the objects present."""
        return frozenset(n.label for n, _ in self._present.values())

    def has(self, node: Node) -> bool:
        """Whether ``node`` is present (at the kitchen's level)."""
        return node.key(self.level) in self._present

    def missing(self, nodes: Iterable[Node]) -> tuple[Node, ...]:
        """The nodes of ``nodes`` that are not present, in order."""
        return tuple(n for n in nodes if not self.has(n))

    def add(self, node: Node) -> bool:
        """Put one object ``node`` in the kitchen; False if one was there already."""
        key = node.key(self.level)
        first, count = self._present.get(key, (node, 0))
        self._present[key] = (first, None if count is None else count + 1)
        return count == 0

    def _effect(self, step: Step) -> dict:
        """The reply of the endpoint ``state_step`` for ``step`` on the objects of its kinds."""
        from ..semantics import semantics_kb

        keys = {n.key(self.level) for n in (*step.inputs, *step.outputs)}
        part = [
            {"object": node.to_json(), "count": count, "unlimited": count is None}
            for key, (node, count) in self._present.items()
            if key in keys
        ]
        reply = (self._kb or semantics_kb()).call(
            "state_step",
            level=self.level,
            state=part,
            step={
                "inputs": [n.to_json() for n in step.inputs],
                "outputs": [n.to_json() for n in step.outputs],
            },
        )
        if reply["missing"]:
            raise ValueError(
                f"step {step.motion} (unit {step.unit}) cannot start: not in the "
                "kitchen: " + ", ".join(str(Node.from_json(n)) for n in reply["missing"])
            )
        reply["keys"] = keys
        return reply

    def apply(self, step: Step) -> tuple[tuple[Node, ...], tuple[Node, ...]]:
        """Update the kitchen for ``step`` done; return ``(added, removed)``.

        ``added`` are the outputs that were not present before, ``removed``
        the inputs that changed into an output and of which none is left.
        The step's effects are those of ``kb/execution/semantics.pl`` (endpoint
        ``state_step``), asked about the objects of the step's kinds
        (no others can change).

        Raises
        ------
        ValueError
            If an input of ``step`` is not present.
        """
        reply = self._effect(step)
        for key in reply["keys"]:
            self._present.pop(key, None)
        for entry in reply["state"]:
            node = Node.from_json(entry["object"])
            self._present[node.key(self.level)] = (
                node,
                None if entry["unlimited"] else int(entry["count"]),
            )
        return (
            tuple(map(Node.from_json, reply["added"])),
            tuple(map(Node.from_json, reply["removed"])),
        )

    def take(self, step: Step) -> Taken:
        """Start ``step``: the objects it changes leave the kitchen now (its performer holds
        them); :meth:`put` brings its outputs in when it ends, :meth:`give_back` returns the
        objects when it fails.  The effects are those of :meth:`apply`, split in time.

        Raises
        ------
        ValueError
            If an input of ``step`` is not present.
        """
        reply = self._effect(step)
        after: dict = {}
        for entry in reply["state"]:
            node = Node.from_json(entry["object"])
            after[node.key(self.level)] = (
                node,
                None if entry["unlimited"] else int(entry["count"]),
            )
        out: list[tuple[Node, int | None]] = []
        held: list[tuple[Node, int]] = []
        for key in reply["keys"]:
            node0, before = self._present.get(key, (None, 0))
            node1, now = after.get(key, (node0, 0))
            if before is None:
                continue  # unlimited: stays what and where it was
            if now is None:
                out.append((node1, None))
            elif now < before:
                held.append((node0, before - now))
            elif now > before:
                out.append((node1, now - before))
        gone = []
        for node, n in held:
            key = node.key(self.level)
            first, count = self._present[key]
            if count - n > 0:
                self._present[key] = (first, count - n)
            else:
                del self._present[key]
                gone.append(node)
        return Taken(step, tuple(held), tuple(out), tuple(gone))

    def put(self, taken: Taken) -> tuple[tuple[Node, ...], tuple[Node, ...]]:
        """End ``taken``'s step done: its outputs come in; ``(added, removed)`` as :meth:`apply`
        (``removed``: the kinds that left when it started)."""
        added = [node for node, n in taken.outputs if self._add(node, n)]
        return tuple(added), taken.gone

    def give_back(self, taken: Taken) -> None:
        """End ``taken``'s step failed or skipped: the objects it held are back, as they were."""
        for node, n in taken.held:
            self._add(node, n)

    def _add(self, node: Node, n: int | None) -> bool:
        key = node.key(self.level)
        first, count = self._present.get(key, (node, 0))
        self._present[key] = (first, None if count is None or n is None else count + n)
        return count == 0


@dataclass(frozen=True)
class Taken:
    """What a started step holds (:meth:`Kitchen.take`): ``held`` objects and counts taken
    from the kitchen, ``outputs`` to bring in when it ends (count None: unlimited), ``gone``
    the kinds of which nothing was left."""

    step: Step
    held: tuple[tuple[Node, int], ...]
    outputs: tuple[tuple[Node, int | None], ...]
    gone: tuple[Node, ...]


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
    made: set = set()
    leaves: list[Node] = []
    for step in tree.steps:
        for node in step.inputs:
            if node.key(tree.level) not in made:
                leaves.append(node)
                made.add(node.key(tree.level))
        made.update(n.key(tree.level) for n in step.outputs)
    return tuple(dict.fromkeys(leaves))


def plan_kitchen(
    tree: TaskTree,
    items: Iterable[Any],
    *,
    unlimited: Iterable[str] = (),
    kb: KnowledgeBase | None = None,
) -> tuple[Node | Unlimited, ...]:
    """The kitchen to execute ``tree`` in, from the items retrieval was given.

    Each item enters as the first input of the tree's steps it stands for
    (retrieval's matcher, ``kitchen_item_matches/3``: a course-form
    object, another way of writing the same node), else as itself, in
    order; an item listed twice is two objects.  Items marked
    :class:`~foonlogic.objects_io.Unlimited`, or whose label is in
    ``unlimited``, come back as :class:`~foonlogic.objects_io.Unlimited`.
    """
    from ..objects_io import object_to_json
    from ..semantics import semantics_kb

    try:
        payload = [object_to_json(i) for i in items]
    except TypeError as exc:
        raise TypeError(
            f"a kitchen item is a Node, a course-form object or a label: {exc}"
        ) from None
    needs = [n.to_json() for s in tree.steps for n in s.inputs]
    reply = (kb or semantics_kb()).call(
        "kitchen_nodes", level=tree.level, kitchen=payload, needs=needs, unlimited=list(unlimited)
    )
    return tuple(
        Unlimited(Node.from_json(d["object"])) if d["unlimited"] else Node.from_json(d["object"])
        for d in reply
    )
