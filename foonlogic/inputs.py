"""Goals and kitchens as commands take them, checked against a knowledge base.

Every command that takes a goal (``retrieve``, ``plan``, ``execute``,
``run``, ``retrieve --substitute/--generalize``) reads it with
:func:`read_goal_arg`, so the same text means the same goal everywhere:

- a **file** in any form of :mod:`foonlogic.objects_io` (JSON, canonical
  or course form, or FOON-text object blocks), one goal or a list;
- the same **inline** (``'{"label": "juice", "states": ["fresh"]}'``, a
  JSON list, or FOON-text object blocks);
- a **bare label** such as ``juice``.

A goal given by its label alone (a bare label, a JSON object with only a
``label`` key, an object block without state lines) stands for *the* FOON
object of that label (:func:`resolve_goals`); when the FOON has several,
:class:`AmbiguousGoalError` lists them and says how to pick one.  At
level 1, where only labels count, such a goal is taken as it is.

Kitchen items whose label no FOON object has are found by
:func:`unmatched_kitchen`, each with the nearest labels the FOON knows
(a kitchen's typo ``mashr`` would otherwise silently change the plan).
They are checked on the parsed items, before and apart from retrieval.

Examples
--------
>>> kb = KnowledgeBase([EXAMPLES / "weighted" / "mashed_potato_fig7_3.txt"])
>>> goals = read_goal_arg("fork")
>>> [str(g) for g in resolve_goals(kb, goals)]
['fork [clean]']
>>> resolve_goals(kb, read_goal_arg("potato"))
Traceback (most recent call last):
...
foonlogic.inputs.AmbiguousGoalError: goal 'potato' names 5 FOON objects (potato [boiled], \
potato [mashed], potato [peeled], potato [washed, whole], potato [whole]); give its states, \
e.g. --goal '{"label": "potato", "states": ["boiled"]}'
>>> [u.to_json() for u in unmatched_kitchen(kb, [Node("fork"), Node("mashr")])]
[{'item': 2, 'label': 'mashr', 'nearest': ['masher', 'faucet', 'fork', 'peeler', 'pot']}]
>>> kb.close()
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from .errors import FoonError, shorten
from .kb import EXAMPLES, KnowledgeBase  # noqa: F401 - EXAMPLES for the doctest
from .model import Node
from .objects_io import (
    CourseObject,
    KitchenItem,
    NoSuchObjectsFile,
    ObjectsError,
    ObjectsFile,
    Unlimited,
    check_label,
    load_objects,
)
from .retrieval import goal_nodes

__all__ = [
    "AmbiguousGoalError",
    "UnmatchedItem",
    "read_goal_arg",
    "read_kitchen_arg",
    "resolve_goal",
    "resolve_goals",
    "unmatched_kitchen",
    "NEAREST_FOR",
]

NEAREST_FOR = 20
"""For how many unmatched kitchen items :func:`unmatched_kitchen` looks up the nearest
labels (each look-up compares the label with every label of the FOON, about 16 ms for the 221
labels of the examples and the FOON-111 sample; a kitchen from another domain could hold
thousands of unmatched items)."""


class AmbiguousGoalError(FoonError):
    """A goal given by its label names several FOON objects.

    Parameters
    ----------
    label : str
        The goal's label.
    candidates : tuple of Node
        The FOON objects of that label.
    where : str, optional
        ``FILE: item N`` for a goal of a file (None: a bare label).
    """

    def __init__(self, label: str, candidates: Sequence[Node], where: str | None = None):
        self.label = label
        self.candidates = tuple(candidates)
        self.where = where
        shown = ", ".join(str(n) for n in self.candidates[:10])
        if len(self.candidates) > 10:
            shown += f", and {len(self.candidates) - 10} more"
        example = json.dumps(
            {k: v for k, v in self.candidates[0].to_json().items() if v}, ensure_ascii=False
        )
        how = f"--goal '{example}'" if where is None else example
        prefix = f"{where}: " if where else ""
        super().__init__(
            f"{prefix}goal {shorten(label)!r} names {len(self.candidates)} FOON "
            f"objects ({shorten(shown)}); give its states, e.g. {shorten(how)}"
        )


@dataclass(frozen=True)
class UnmatchedItem:
    """A kitchen item whose label no FOON object has.

    Parameters
    ----------
    item : int
        Its position in the kitchen, counting from 1.
    label : str
        Its label.
    nearest : tuple of str
        The FOON labels nearest to it, best first (empty when none is near,
        and past the first :data:`NEAREST_FOR` unmatched items).
    """

    item: int
    label: str
    nearest: tuple[str, ...] = ()

    def to_json(self) -> dict:
        """``{"item", "label", "nearest"}``, as ``--json`` outputs list it."""
        return {"item": self.item, "label": self.label, "nearest": list(self.nearest)}

    def message(self, name: str) -> str:
        """``NAME: item N: 'label' matches no FOON object (nearest: ...)``."""
        near = f" (nearest: {shorten(', '.join(self.nearest))})" if self.nearest else ""
        return f"{name}: item {self.item}: {shorten(self.label)!r} matches no FOON object{near}"


def read_goal_arg(text: str) -> ObjectsFile:
    """The goals a ``--goal`` value names: a file, inline objects, or a bare label.

    A value that names no file and is not inline JSON or FOON text is a
    label, unless it looks like a path (it holds a folder separator or
    ends in ``.json`` or ``.txt``).  A bare label is an
    :class:`~foonlogic.objects_io.ObjectsFile` named ``--goal`` holding one
    label-only node.

    Raises
    ------
    ObjectsError, FoonSyntaxError
        For a file or inline text that is not goals (see
        :mod:`foonlogic.objects_io`), ``no such goal file`` for a path
        that names nothing, an empty list of goals, or a label that
        breaks the rules of labels.
    """
    try:
        goals = load_objects(text)
    except NoSuchObjectsFile:
        if os.sep in text or (os.altsep and os.altsep in text) or text.endswith((".json", ".txt")):
            raise ObjectsError(f"no such goal file: {shorten(text)}") from None
        label = check_label(text.strip(), "--goal")
        return ObjectsFile("--goal", (Node(label),), is_list=False, label_only=frozenset({0}))
    if not goals.items:
        raise ObjectsError(f"{goals.name}: holds no goal (an empty list); give at least one")
    return goals


def read_kitchen_arg(text: str) -> ObjectsFile:
    """The kitchen a ``--kitchen`` value names: a file or inline objects (an empty list is
    an empty kitchen).

    Raises
    ------
    ObjectsError, FoonSyntaxError
        As :func:`read_goal_arg`; ``--kitchen: no such file`` for a path
        that names nothing.
    """
    try:
        return load_objects(text)
    except NoSuchObjectsFile as exc:
        raise ObjectsError(f"--kitchen: {exc}") from None


def resolve_goal(
    kb: KnowledgeBase,
    goal: KitchenItem,
    *,
    level: int = 3,
    label_only: bool = False,
    where: str | None = None,
) -> KitchenItem:
    """``goal`` as retrieval takes it, checked against the FOON.

    A ``label_only`` node (at levels 2 and 3) becomes the one FOON object
    of its label; any other goal is returned as it is.

    Raises
    ------
    AmbiguousGoalError
        If a label-only goal names several FOON objects.
    UnknownLabelError
        If no FOON object matches the goal (with the nearest known ones).
    """
    if level == 1 or not label_only or not isinstance(goal, Node):
        goal_nodes(kb, goal, level=level)
        return goal
    nodes = list(dict.fromkeys(goal_nodes(kb, goal.label, level=1)))
    if len(nodes) == 1:
        return nodes[0]
    raise AmbiguousGoalError(goal.label, nodes, where)


def resolve_goals(kb: KnowledgeBase, goals: ObjectsFile, *, level: int = 3) -> list[KitchenItem]:
    """Every goal of ``goals`` resolved with :func:`resolve_goal` (the first error stops)."""
    return [
        resolve_goal(
            kb,
            g,
            level=level,
            label_only=i in goals.label_only,
            where=None if goals.name == "--goal" else goals.where(i),
        )
        for i, g in enumerate(goals.items)
    ]


def unmatched_kitchen(
    kb: KnowledgeBase, kitchen: Iterable[KitchenItem | str], *, nearest_for: int = NEAREST_FOR
) -> list[UnmatchedItem]:
    """The kitchen items whose label no FOON object has, with the nearest labels.

    A node's label must be a FOON label exactly; a course-form object's
    in lower case, as retrieval matches them (``kitchen_item_matches/3``).
    The nearest labels, for the first ``nearest_for`` such items, are those
    an unknown goal's "did you mean" names at level 1 (``nearest_objects/4``
    in ``kb/retrieval/matching.pl``, through the ``goal_nearest``
    endpoint): the FOON labels equal to it but for letter case, else the
    five that share the most words with it (``juice`` finds ``orange
    juice``), nearest in edit distance among those.
    """
    labels = {n.label for n in kb.objects(1)}
    lower = {label.lower() for label in labels}
    out: list[UnmatchedItem] = []
    for i, item in enumerate(kitchen, start=1):
        label = item if isinstance(item, str) else item.label
        inner = item.item if isinstance(item, Unlimited) else item
        known = label.lower() in lower if isinstance(inner, CourseObject) else label in labels
        if known:
            continue
        near: tuple[str, ...] = ()
        if len(out) < nearest_for:
            reply = kb.call("goal_nearest", goal=Node(label).to_json(), level=1)
            near = tuple(reply["nearest"])
        out.append(UnmatchedItem(i, label, near))
    return out
