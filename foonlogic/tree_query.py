"""Tree queries to Prolog: their arguments, the kitchen on its way, the call and the reply.

Every query that answers with task trees -- ``retrieve``, ``task_trees``,
``success_table``, ``missing_items`` (:mod:`foonlogic.retrieval`), the
planners' ``units_tree`` (:mod:`foonlogic.planning`), ``team_tree``
(:mod:`foonlogic.team`) -- goes through here:

- :func:`query_args` checks the common arguments and turns the goal into
  JSON; the kitchen's JSON is made once, and only if it is sent;
- :func:`query` and :func:`query_all` call the endpoint.  A kitchen of
  eight items or more goes to Prolog once per knowledge base
  (``kitchen_put``, under a digest of its JSON) and later queries send
  the digest; a prepared :class:`~foonlogic.kitchen.Kitchen` goes by its
  id.  An unknown goal's error names the nearest known objects
  (``goal_nearest``), an unknown profile's the known profiles;
- :func:`tree_from_json` reads a reply into a
  :class:`~foonlogic.model.TaskTree`.
"""

from __future__ import annotations

import hashlib
import json
import weakref
from collections.abc import Iterable
from typing import Any

from .engine.base import NoSolution
from .errors import FoonError, PrologError, UnknownLabelError
from .kb import KnowledgeBase
from .kitchen import Kitchen
from .model import Node, Step, TaskTree
from .objects_io import KitchenItem, object_to_json

__all__ = ["query_args", "query", "query_all", "tree_from_json"]


def query_args(
    goal: KitchenItem | str | dict,
    kitchen: Iterable[Any],
    level: int = 3,
    robot: str | None = None,
    human: str | None = None,
    human_steps: int = 0,
    timeout: float | None = 10.0,
    method: str = "optimal",
) -> dict:
    """The arguments of a tree query, checked: the goal as JSON, the kitchen on its way.

    Add an endpoint's own keys to the dict before :func:`query` sends it.

    Raises
    ------
    ValueError
        For a level other than 1, 2 or 3, or a timeout that is not positive.
    TypeError
        For a goal or kitchen item of no accepted kind
        (:func:`~foonlogic.objects_io.object_to_json`).
    """
    if level not in (1, 2, 3):
        raise ValueError(f"hierarchy level must be 1, 2 or 3, not {level!r}")
    if timeout is not None and not timeout > 0:
        raise ValueError(f"timeout must be a positive number of seconds or None, not {timeout!r}")
    return {
        "goal": object_to_json(goal),
        "kitchen": _Kitchen(kitchen),
        "level": int(level),
        "robot": robot,
        "human": human,
        "human_steps": int(human_steps),
        "timeout": timeout,
        "method": method,
    }


class _Kitchen:
    """A kitchen on its way to Prolog: JSON made once, and only if needed;
    a prepared :class:`~foonlogic.kitchen.Kitchen` goes by its id."""

    def __init__(self, items) -> None:
        self.prepared = items if isinstance(items, Kitchen) else None
        self.items = list(items)
        self._json: list | None = None
        if self.prepared is not None:
            self.key = None
            return
        try:
            self.key = tuple(self.items)
            hash(self.key)
        except TypeError:  # dicts: no identity shortcut
            self.key = None

    def json(self) -> list:
        if self._json is None:
            self._json = [object_to_json(k) for k in self.items]
        return self._json


# Kitchens go to Prolog once per knowledge base: kitchen_put keeps them
# under a digest of their JSON, and queries then send only the digest.
_KITCHENS: weakref.WeakKeyDictionary[KnowledgeBase, set[str]] = weakref.WeakKeyDictionary()


_DIGESTS: weakref.WeakKeyDictionary[KnowledgeBase, dict] = weakref.WeakKeyDictionary()


def _with_kitchen_id(kb: KnowledgeBase, args: dict) -> dict:
    kitchen: _Kitchen = args["kitchen"]
    out = dict(args)
    if kitchen.prepared is not None and kitchen.prepared.belongs_to(kb):
        del out["kitchen"]
        out["kitchen_id"] = kitchen.prepared.id
        return out
    if len(kitchen.items) < 8:  # small kitchens travel as they are
        out["kitchen"] = kitchen.json()
        return out
    digests = _DIGESTS.setdefault(kb, {})
    digest = digests.get(kitchen.key) if kitchen.key is not None else None
    if digest is None:
        text = json.dumps(kitchen.json(), sort_keys=True, ensure_ascii=True)
        digest = hashlib.sha1(text.encode("ascii")).hexdigest()
        if kitchen.key is not None:
            if len(digests) > 64:
                digests.clear()
            digests[kitchen.key] = digest
    known = _KITCHENS.setdefault(kb, set())
    if digest not in known:
        kb.call("kitchen_put", id=digest, kitchen=kitchen.json())
        known.add(digest)
    del out["kitchen"]
    out["kitchen_id"] = digest
    return out


def _forget_kitchens(kb: KnowledgeBase) -> None:
    _KITCHENS.pop(kb, None)


def _retrying(kb: KnowledgeBase, args: dict, run):
    try:
        try:
            return run(_with_kitchen_id(kb, args))
        except PrologError as exc:
            if exc.type == "existence" and exc.data.get("kind") == "kitchen_id":
                _forget_kitchens(kb)  # the store lost it: send it again
                args["kitchen"].prepared = None
                return run(_with_kitchen_id(kb, args))
            raise
    except (UnknownLabelError, PrologError) as exc:
        raise _better_error(kb, args, exc) from exc


def query(kb: KnowledgeBase, name: str, args: dict) -> Any:
    """The reply of the endpoint ``name`` to ``args`` (from :func:`query_args`).

    The kitchen goes by its digest once Prolog holds it (sent again if
    the store lost it).

    Raises
    ------
    UnknownLabelError
        For an unknown goal (naming the nearest known objects) or profile.
    PrologError, QueryLimitError
        As the endpoint raises them.
    """
    return _retrying(kb, args, lambda a: kb.call(name, **a))


def query_all(kb: KnowledgeBase, name: str, args: dict, offset: int, limit: int) -> list:
    """Up to ``limit`` replies of the endpoint ``name``, after the first ``offset`` ones."""
    return _retrying(kb, args, lambda a: kb.call_all(name, offset=offset, limit=limit, **a))


def _better_error(kb: KnowledgeBase, args: dict, exc: FoonError) -> FoonError:
    """An unknown goal gets the nearest known objects; an unknown profile its name."""
    if isinstance(exc, UnknownLabelError):
        try:
            near = kb.call("goal_nearest", goal=args["goal"], level=args["level"])
            return UnknownLabelError(near["text"], tuple(near["nearest"]), kind="goal")
        except (FoonError, NoSolution):
            return exc
    if (
        isinstance(exc, PrologError)
        and exc.type == "existence"
        and exc.data.get("kind") == "robot_profile"
    ):
        from .weights import profiles

        name = str(exc.data.get("what", ""))
        return UnknownLabelError(name, tuple(p.name for p in profiles(kb)), kind="robot profile")
    return exc


_NODES: dict = {}


def _node(d: dict) -> Node:
    """``Node.from_json``, remembered: a warm query's tree holds the same nodes again."""
    try:
        key = (
            d["label"],
            tuple(
                s if isinstance(s, str) else (s["label"], s.get("relative")) for s in d["states"]
            ),
            tuple(d["ingredients"]),
        )
        node = _NODES.get(key)
    except (KeyError, TypeError):
        return Node.from_json(d)
    if node is None:
        if len(_NODES) > 100_000:
            _NODES.clear()
        node = _NODES[key] = Node.from_json(d)
    return node


def tree_from_json(d: dict) -> TaskTree:
    """The :class:`~foonlogic.model.TaskTree` of an endpoint's reply (equal nodes shared)."""
    steps = tuple(
        Step(
            s["unit"],
            s["motion"],
            tuple(_node(n) for n in s["inputs"]),
            tuple(_node(n) for n in s["outputs"]),
            float(s["success_rate"]),
            s["performer"],
            float(s["robot_rate"]),
            tuple(_node(n) for n in s.get("active") or ()),
            None if s.get("human_rate") is None else float(s["human_rate"]),
        )
        for s in d["units"]
    )
    subs = tuple(
        (
            _node(u["needed"]),
            _node(u["have"]) if isinstance(u["have"], dict) else Node(str(u["have"])),
            u["note"],
        )
        for u in d.get("substitutions") or ()
    )
    return TaskTree(
        goal=_node(d["goal"]),
        steps=steps,
        success_probability=float(d["success_probability"]),
        human_steps=int(d["human_steps"]),
        found=bool(d["found"]),
        missing=tuple(_node(n) for n in d.get("missing") or ()),
        level=int(d.get("level", 3)),
        method=str(d.get("method", "optimal")),
        missing_alternatives=tuple(
            tuple(_node(n) for n in alt) for alt in d.get("missing_alternatives") or ()
        ),
        reason=str(d.get("reason") or ""),
        substitutions=subs,
        note=str(d.get("note") or ""),
        order=str(d.get("order") or ""),
        restoring_units=tuple(int(u) for u in d.get("restoring_units") or ()),
        conflict=str((d.get("conflict") or {}).get("text") or ""),
        planner=d.get("planner"),
    )
