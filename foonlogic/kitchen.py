"""Kitchens as values: a kitchen prepared once against a knowledge base.

Retrieval matches every kitchen item against the FOON's objects, makes
the forward pass over the FOON from what the kitchen holds, and builds
the FOON's graph for that kitchen; a :class:`Kitchen` does all of it once
(``kitchen_prepare/3`` in ``kb/retrieval/api.pl``), so that each later query
pays for its own search only.  It is accepted wherever a list of kitchen
items is (:func:`~foonlogic.retrieval.retrieve`,
:func:`~foonlogic.retrieval.task_trees`,
:func:`~foonlogic.retrieval.success_table`,
:func:`~foonlogic.retrieval.missing_items`, execution), with the same
answers, and iterates over its items like the list it was made from.

(Not to be confused with :class:`foonlogic.execution.Kitchen`, the
objects present while a plan runs.)

Examples
--------
>>> from foonlogic import KnowledgeBase, Node, State
>>> from foonlogic.kb import EXAMPLES
>>> from foonlogic.objects_io import read_objects
>>> from foonlogic.retrieval import retrieve
>>> kb = KnowledgeBase([EXAMPLES / "weighted" / "mashed_potato_fig7_3.txt"])
>>> items = read_objects(EXAMPLES / "weighted" / "mashed_potato_kitchen.json")
>>> kitchen = kb.kitchen(items + [Node("zester")])
>>> len(kitchen), kitchen.unmatched
(7, (Node(label='zester', states=(), ingredients=()),))
>>> retrieve(kb, Node("potato", (State("mashed"),)), kitchen).units
(1, 2, 3)
>>> kitchen.close()
>>> kb.close()
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .kb import KnowledgeBase

__all__ = ["Kitchen"]

# Ids of kitchens that were garbage-collected, per knowledge base: they are
# dropped in Prolog by the next call that prepares or drops a kitchen (a
# finalizer never calls into Prolog itself, which may be busy).
_PENDING: weakref.WeakKeyDictionary[Any, list[str]] = weakref.WeakKeyDictionary()
_LOCK = threading.Lock()


def _forget_later(kb_ref: weakref.ref, kitchen_id: str) -> None:
    kb = kb_ref()
    if kb is not None:
        with _LOCK:
            _PENDING.setdefault(kb, []).append(kitchen_id)


def _drop_pending(kb: KnowledgeBase) -> None:
    with _LOCK:
        ids = _PENDING.pop(kb, [])
    if ids:
        kb.call("kitchen_drop", ids=ids)


class Kitchen:
    """A kitchen prepared once for retrieval in one knowledge base.

    Made by :meth:`foonlogic.kb.KnowledgeBase.kitchen`.  Preparing matches
    the items at ``level`` and builds the FOON's graph for the ``robot``
    and ``human`` profiles; other levels and profiles are prepared by the
    first query that asks for them.  Loading more FOON into the knowledge
    base keeps the kitchen valid: its next query matches it again.

    Parameters
    ----------
    kb : KnowledgeBase
    items : iterable
        :class:`~foonlogic.model.Node`, :class:`~foonlogic.objects_io.CourseObject`,
        their JSON dicts, or labels.
    level : int
        The hierarchy level to prepare (1, 2 or 3).
    robot, human : str, optional
        Names of loaded profiles to build the graph for.
    timeout : float or None
        Seconds allowed for preparing (None: no limit).

    Raises
    ------
    QueryLimitError
        If preparing takes longer than ``timeout``.
    UnknownLabelError
        For an unknown profile.
    """

    def __init__(
        self,
        kb: KnowledgeBase,
        items: Iterable[Any],
        *,
        level: int = 3,
        robot: str | None = None,
        human: str | None = None,
        timeout: float | None = 10.0,
    ) -> None:
        from .objects_io import object_to_json

        if level not in (1, 2, 3):
            raise ValueError(f"hierarchy level must be 1, 2 or 3, not {level!r}")
        self.items: tuple = tuple(items)
        self.level = level
        _drop_pending(kb)
        reply = kb.call(
            "kitchen_prepare",
            kitchen=[object_to_json(i) for i in self.items],
            level=level,
            robot=robot,
            human=human,
            timeout=timeout,
        )
        self.id: str = str(reply["id"])
        self._kb = weakref.ref(kb)
        self._unmatched = {level: tuple(self.items[i] for i in reply["unmatched"])}
        self._closed = False
        self._finalizer = weakref.finalize(self, _forget_later, self._kb, self.id)

    def belongs_to(self, kb: KnowledgeBase) -> bool:
        """Whether the kitchen was prepared in ``kb`` (and is not closed)."""
        return not self._closed and self._kb() is kb

    @property
    def unmatched(self) -> tuple:
        """The items that stand for no FOON object at the kitchen's level, in order.

        For a user's warning: such an item can never take part in a task
        tree (a misspelt label, a state the FOON never has the object in).
        """
        return self.unmatched_at(self.level)

    def unmatched_at(self, level: int) -> tuple:
        """The items that stand for no FOON object at ``level`` (1, 2 or 3)."""
        kb = self._live_kb()
        positions = kb.call("kitchen_unmatched", kitchen_id=self.id, level=int(level))
        found = tuple(self.items[i] for i in positions)
        self._unmatched[level] = found
        return found

    def close(self) -> None:
        """Forget the prepared kitchen in Prolog (its items stay readable)."""
        if self._closed:
            return
        self._closed = True
        self._finalizer.detach()
        kb = self._kb()
        if kb is not None and getattr(kb, "store", None) is not None:
            try:
                kb.call("kitchen_drop", ids=[self.id])
            except Exception:  # the store is gone: nothing to drop
                pass

    def _live_kb(self) -> KnowledgeBase:
        kb = self._kb()
        if kb is None or self._closed:
            raise ValueError("this kitchen is closed, or its knowledge base is gone")
        return kb

    def __enter__(self) -> Kitchen:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __iter__(self) -> Iterator:
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)

    def __contains__(self, item: object) -> bool:
        return item in self.items

    def __repr__(self) -> str:
        return f"<Kitchen {self.id}: {len(self.items)} items, level {self.level}>"
