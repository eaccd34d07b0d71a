"""Which steps of a plan must wait for which: the dependency rules of parallel schedules.

A plan lists its steps in an executable order.  Two steps may run at the
same time unless one *depends* on the other; a rule gives the pairs
``(i, j)`` (0-based step indices, ``i < j``) meaning "``j`` starts after
``i`` ends".  :func:`dependencies` joins the pairs of every rule, by
default those of :data:`DEPENDENCY_RULES`:

- :func:`passes_object`: an object passes from ``i`` to ``j`` (an input
  of ``j`` that the kitchen did not hold at the start, and ``i`` outputs
  it);
- :func:`state_changes`: the execution semantics of ``kb/execution/semantics.pl``
  (``docs/semantics.md``), object by object: ``j`` waits for the step
  that made the very object it uses (the knife a washing step made clean
  again, although the kitchen held a clean knife at the start), and a
  step that changes an object (cutting makes the knife dirty) waits for
  every earlier step that needs that object as it was.

With both, every order of the steps that keeps the pairs executes under
the semantics, also when steps overlap in time: a step takes the objects
it changes when it starts and its outputs come in when it ends (the
concurrent runner, :func:`foonlogic.execution.execute_parallel`).

Examples
--------
>>> from foonlogic.model import Node, State, Step
>>> clean, dirty = Node("knife", (State("clean"),)), Node("knife", (State("dirty"),))
>>> t, ts = Node("tomato", (State("whole"),)), Node("tomato", (State("sliced"),))
>>> o, os_ = Node("onion", (State("whole"),)), Node("onion", (State("sliced"),))
>>> steps = [Step(1, "slice", (t, clean), (ts, dirty), 1.0),
...          Step(2, "wash", (dirty,), (clean,), 1.0),
...          Step(3, "slice", (o, clean), (os_, dirty), 1.0)]
>>> sorted(passes_object(steps, [t, o, clean]))     # the clean knife was there at the start
[(0, 1)]
>>> sorted(state_changes(steps, [t, o, clean]))     # ... but step 3 uses the washed one
[(0, 1), (1, 2)]
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

from .model import Node, Step

if TYPE_CHECKING:
    from .kb import KnowledgeBase

__all__ = ["DependencyRule", "DEPENDENCY_RULES", "passes_object", "state_changes", "dependencies"]

DependencyRule = Callable[[Sequence[Step], Sequence[Any], int], Iterable[tuple[int, int]]]
"""A rule of dependencies: ``rule(steps, kitchen, level)`` gives pairs ``(i, j)`` of
0-based step indices, ``j`` to start after ``i`` ends."""


def _node(item: Any) -> Node:
    from .execution.kitchen import as_node

    return as_node(item)


def _unlimited(item: Any) -> bool:
    from .objects_io import Unlimited

    return isinstance(item, Unlimited)


def passes_object(
    steps: Sequence[Step], kitchen: Sequence[Any], level: int = 3
) -> set[tuple[int, int]]:
    """``(i, j)`` when an object passes from step ``i`` to step ``j``.

    An input of ``j`` that the kitchen did not hold at the start is
    made by the earlier steps that output it; ``j`` depends on every one
    of them (a step that outputs an object unchanged hands it on too).

    Examples
    --------
    >>> a, b, c = Node("a"), Node("b"), Node("c")
    >>> steps = [Step(1, "x", (a,), (b,), 1.0), Step(2, "y", (a,), (c,), 1.0),
    ...          Step(3, "z", (b, c), (a,), 1.0)]
    >>> sorted(passes_object(steps, [a]))
    [(0, 2), (1, 2)]
    """
    have = {_node(n).key(level) for n in kitchen}
    makers: dict = {}
    pairs: set[tuple[int, int]] = set()
    for j, step in enumerate(steps):
        for node in step.inputs:
            key = node.key(level)
            if key not in have:
                pairs.update((i, j) for i in makers.get(key, ()))
        for node in step.outputs:
            makers.setdefault(node.key(level), []).append(j)
    return pairs


class _Object:
    """One physical object while the plan is followed: who made it, who used it as it is."""

    __slots__ = ("maker", "users")

    def __init__(self, maker: int):
        self.maker = maker  # the step that made it; -1: the kitchen held it
        self.users: list[int] = []  # steps that needed it and kept it


def state_changes(
    steps: Sequence[Step],
    kitchen: Sequence[Any],
    level: int = 3,
    *,
    kb: KnowledgeBase | None = None,
) -> set[tuple[int, int]]:
    """The pairs the execution semantics asks for, object by object.

    The plan is followed in its order on a kitchen of single objects (an
    item listed twice is two objects; an
    :class:`~foonlogic.objects_io.Unlimited` one never runs out and ties
    no steps together).  Each step's effects come from
    ``kb/execution/semantics.pl`` (:func:`foonlogic.semantics.step_effects`): for
    every object it needs, the step takes the oldest one of its kind
    present, and

    - depends on the step that made that object (none if the kitchen held it);
    - if it *changes* the object (the object is gone after it), every
      earlier step that needed the same object and kept it must end
      before it starts;
    - each output that comes in is a new object, made by this step.

    A step whose object is not there in the plan's order (the plan does
    not execute in this order) gets no pair for it; the runner reports
    such a step as blocked.

    Parameters
    ----------
    steps : sequence of Step
        The plan, in an executable order.
    kitchen : sequence of Node or Unlimited
        What the kitchen holds at the start.
    level : int
        The hierarchy level at which objects are compared.
    kb : KnowledgeBase, optional
        Where to ask the semantics (default: the process's empty KB).
    """
    if not steps:
        return set()
    present: dict[Any, list[_Object]] = {}
    endless: set = set()
    for item in kitchen:
        key = _node(item).key(level)
        if _unlimited(item):
            endless.add(key)
        else:
            present.setdefault(key, []).append(_Object(-1))
    pairs: set[tuple[int, int]] = set()
    for j, (needs, changed, adds) in enumerate(_effect_keys(steps, level, kb)):
        for key in needs:
            if key in endless or not present.get(key):
                continue
            objects = present[key]
            obj = objects[0]
            if obj.maker >= 0:
                pairs.add((obj.maker, j))
            if key in changed:
                objects.pop(0)
                pairs.update((u, j) for u in obj.users if u != j)
            else:
                obj.users.append(j)
        for key in adds:
            if key not in endless:
                present.setdefault(key, []).append(_Object(j))
    return pairs


def _effect_keys(
    steps: Sequence[Step], level: int, kb: KnowledgeBase | None
) -> list[tuple[list, set, list]]:
    """Per step, from ``step_effects/4`` of ``kb/execution/semantics.pl`` (the endpoint
    ``step_effect_positions`` of ``kb/api/team_api.pl``): the keys of the objects it needs, of
    those it changes, and of its outputs that come in.

    Each distinct object is sent once and named by its index, and the answer is indices:
    a 500-step plan costs one query of a few tens of milliseconds.
    """
    from .semantics import semantics_kb

    index: dict[Any, int] = {}
    objects: list[dict] = []
    keys: list[Any] = []

    def at(node: Node) -> int:
        k = node.key(3)
        if k not in index:
            index[k] = len(objects)
            objects.append(node.to_json())
            keys.append(node.key(level))
        return index[k]

    payload = [
        {"inputs": [at(n) for n in s.inputs], "outputs": [at(n) for n in s.outputs]} for s in steps
    ]
    reply = (kb or semantics_kb()).call(
        "step_effect_positions", level=int(level), objects=objects, steps=payload
    )
    return [
        (
            [keys[i] for i in e["needs"]],
            {keys[i] for i in e["changes"]},
            [keys[i] for i in e["adds"]],
        )
        for e in reply
    ]


DEPENDENCY_RULES: list[DependencyRule] = [passes_object, state_changes]
"""The rules :func:`dependencies` joins by default (append a rule to use it in every call)."""


def dependencies(
    steps: Sequence[Step],
    kitchen: Iterable[Any] = (),
    level: int = 3,
    *,
    rules: Sequence[DependencyRule] | None = None,
) -> set[tuple[int, int]]:
    """The pairs ``(i, j)`` (0-based, ``i`` before ``j`` in the plan) of all ``rules``.

    Raises
    ------
    ValueError
        If a rule gives a pair that is not of two steps, or that goes
        against the plan's order (the plan is executable in that order,
        so every dependency must point forward).
    """
    kitchen = list(kitchen)
    out: set[tuple[int, int]] = set()
    for rule in DEPENDENCY_RULES if rules is None else rules:
        for i, j in rule(steps, kitchen, level):
            if not (0 <= i < j < len(steps)):
                raise ValueError(
                    f"dependency rule {getattr(rule, '__name__', rule)!r} gave "
                    f"({i}, {j}): a dependency is (i, j) with i < j, two steps "
                    f"of the plan's {len(steps)}"
                )
            out.add((int(i), int(j)))
    return out
