"""Task-tree retrieval: greedy, optimal and every tree, with human steps.

The search runs in Prolog (``kb/retrieval/``, whose module
documentation states the problem and proves the methods exact); this
module is its Python face.  A *task tree* is a set of functional units
that makes a goal object from what a kitchen holds, given in an
executable order (every input is in the kitchen or made by an earlier
step), with its success probability: the product of the success rates of
its steps under a robot profile (:mod:`foonlogic.weights`).  With ``M``
human steps the ``M`` steps the robot is worst at go to a human
assistant, who succeeds with rate 1.0 unless a human profile says
otherwise (section 7.3 of the dissertation).

Goals and kitchen items are :class:`~foonlogic.model.Node` values,
:class:`~foonlogic.objects_io.CourseObject` values (the course form), or
their JSON dicts; a plain string is a node with that label and no states.

Examples
--------
>>> from foonlogic.kb import EXAMPLES
>>> from foonlogic.model import State
>>> from foonlogic.objects_io import read_objects
>>> kb = KnowledgeBase([EXAMPLES / "weighted" / "mashed_potato_fig7_3.txt"])
>>> kitchen = read_objects(EXAMPLES / "weighted" / "mashed_potato_kitchen.json")
>>> goal = Node("potato", (State("mashed"),))
>>> [round(t.success_probability, 6) for t in success_table(kb, goal, kitchen)]
[0.285, 0.8075, 0.95]
>>> retrieve(kb, goal, kitchen, human_steps=1).units
(1, 4, 5)
>>> choose_human_steps(success_table(kb, goal, kitchen))
1
>>> kb.close()
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Iterator, Sequence

from .errors import UnknownLabelError
from .kb import KnowledgeBase
from .kitchen import Kitchen
from .model import Node, TaskTree
from .objects_io import KitchenItem, object_to_json
from .tree_query import query, query_all, query_args, tree_from_json

__all__ = [
    "task_trees",
    "retrieve",
    "success_table",
    "choose_human_steps",
    "missing_items",
    "describe_missing",
    "plan_text",
    "goal_nodes",
    "METHODS",
]

log = logging.getLogger(__name__)

METHODS = ("optimal", "greedy", "planner")
"""The methods of :func:`retrieve`; :func:`task_trees` gives every tree."""


def task_trees(
    kb: KnowledgeBase,
    goal: KitchenItem | str,
    kitchen: Iterable[KitchenItem | str],
    *,
    level: int = 3,
    robot: str | None = None,
    human_steps: int = 0,
    human: str | None = None,
    limit: int | None = None,
    timeout: float | None = 10.0,
) -> Iterator[TaskTree]:
    """Yield every task tree that makes ``goal`` from ``kitchen``.

    Each tree is a set of units (a unit that makes two needed objects is
    in it once), yielded once, in the order of the Prolog backtracking
    query ``task_tree/4`` with ``method(all)`` (Algorithm 3's path trees);
    with ``human_steps`` only the trees of more than that many units.

    Parameters
    ----------
    kb : KnowledgeBase
    goal : Node, CourseObject, dict or str
        The object to make.
    kitchen : iterable
        The objects available.
    level : int
        Hierarchy level at which objects are compared (1, 2 or 3).
    robot, human : str, optional
        Names of profiles registered with :func:`foonlogic.weights.load_profile`.
    human_steps : int
        Steps given to the human in each tree.
    limit : int, optional
        Stop after this many trees.
    timeout : float or None
        Seconds allowed to find each next tree (None: no limit).

    Yields
    ------
    TaskTree

    Raises
    ------
    UnknownLabelError
        If no FOON object matches ``goal`` (with the nearest known ones),
        or for an unknown profile; raised when iteration starts.
    QueryLimitError
        If finding a tree takes longer than ``timeout``.
    """
    args = query_args(goal, kitchen, level, robot, human, human_steps, timeout, "all")
    offset, page = 0, 16
    while limit is None or offset < limit:
        size = page if limit is None else min(page, limit - offset)
        replies = query_all(kb, "task_trees", args, offset, size)
        for reply in replies:
            yield tree_from_json(reply)
        if len(replies) < size:
            return
        offset += len(replies)
        page = min(page * 2, 1024)


def retrieve(
    kb: KnowledgeBase,
    goal: KitchenItem | str,
    kitchen: Iterable[KitchenItem | str],
    *,
    method: str = "optimal",
    level: int = 3,
    robot: str | None = None,
    human_steps: int | str = 0,
    human: str | None = None,
    timeout: float | None = 10.0,
    epsilon: float = 0.2,
    target: float = 0.5,
    max_human_steps: int | None = None,
    explain: bool = True,
    explain_timeout: float | str | None = "auto",
    executable: bool = True,
    repair: bool = True,
    unlimited: Iterable[str] = (),
    planner: str = "fast-downward",
) -> TaskTree:
    """The task tree that makes ``goal`` from ``kitchen``, or why there is none.

    ``method="optimal"`` gives a tree of the highest success probability
    (exactly: ties keep the first found), ``"greedy"`` the tree of
    Algorithm 2, ``"planner"`` the plan of a PDDL planner on the FOON's
    PDDL form (:func:`foonlogic.planning.plan`; ``planner`` is
    ``"fast-downward"`` or ``"pyperplan"``).

    With ``executable`` (the default) the tree found goes through the
    post-pass of ``kb/execution/semantics.pl`` (``docs/semantics.md``): its steps
    come in an order that executes as the kitchen changes
    (``order == "reordered"`` when that differs from the search's), or,
    with ``repair``, with units added that restore a used-up object
    (``order == "repaired"``, counted in the probability), or the tree
    is reported as a conflict (``found`` False, ``reason ==
    "conflict"``).  ``unlimited`` names labels of kitchen items that
    never run out (as ``"unlimited": true`` on an item does).
    ``human_steps="auto"`` picks the number of human steps
    with :func:`choose_human_steps` (parameters ``epsilon``, ``target``,
    ``max_human_steps``) from :func:`success_table`, whose rows go up to
    ``max_human_steps`` (by default the length of the best tree without
    help, minus one).  With ``explain``
    False a failure comes back at once, without searching for what the
    kitchen lacks (``missing`` is then empty).  That search has its own
    budget, ``explain_timeout`` seconds (``"auto"``: a quarter of
    ``timeout``, at most 1 s; None: no limit of its own): cut off, it
    returns the sets it has found so far with a ``note``, never an error.
    ``kitchen`` may be a prepared :class:`~foonlogic.kitchen.Kitchen`
    (:meth:`~foonlogic.kb.KnowledgeBase.kitchen`), which is matched and
    made into a graph once for all its queries.

    Returns
    -------
    TaskTree
        With ``found`` False when no tree exists: ``missing`` and
        ``missing_alternatives`` then say what the kitchen lacks
        (``reason == "missing"``), or every tree is too short for
        ``human_steps`` (``reason == "human_steps"``).

    Raises
    ------
    UnknownLabelError
        If no FOON object matches ``goal``, or for an unknown profile.
    QueryLimitError
        If the search takes longer than ``timeout`` seconds.
    ValueError
        For an unknown method or a bad ``human_steps``.
    """
    if method not in METHODS:
        raise ValueError(
            f"method must be one of {', '.join(METHODS)} (task_trees() gives every "
            f"tree), not {method!r}"
        )
    if not isinstance(kitchen, Kitchen):
        kitchen = list(kitchen)
    unlimited = tuple(unlimited)  # an iterator too: read below more than once
    post = {
        "executable": bool(executable),
        "repair": bool(repair),
        "unlimited": sorted({str(u).lower() for u in unlimited}),
    }
    if human_steps == "auto":
        if method == "optimal":
            table = success_table(
                kb,
                goal,
                kitchen,
                level=level,
                robot=robot,
                human=human,
                timeout=timeout,
                max_human_steps=("best" if max_human_steps is None else max_human_steps),
                executable=executable,
                repair=repair,
                unlimited=unlimited,
            )
            found = [t for t in table if t.found]
            if not found:
                return retrieve(
                    kb,
                    goal,
                    kitchen,
                    level=level,
                    robot=robot,
                    human=human,
                    timeout=timeout,
                    executable=executable,
                    repair=repair,
                    unlimited=unlimited,
                )
            return table[
                choose_human_steps(table, epsilon=epsilon, target=target, max_steps=max_human_steps)
            ]

        def with_help(m: int) -> TaskTree:
            return retrieve(
                kb,
                goal,
                kitchen,
                method=method,
                level=level,
                robot=robot,
                human=human,
                human_steps=m,
                timeout=timeout,
                executable=executable,
                repair=repair,
                unlimited=unlimited,
                planner=planner,
            )

        tree = with_help(0)
        if not tree.found:
            return tree
        table = [tree, *(with_help(m) for m in range(1, len(tree.steps)))]
        return table[
            choose_human_steps(table, epsilon=epsilon, target=target, max_steps=max_human_steps)
        ]
    if not isinstance(human_steps, int) or isinstance(human_steps, bool) or human_steps < 0:
        raise ValueError(f"human_steps must be a number >= 0 or 'auto', not {human_steps!r}")
    if method == "planner":
        from .planning import plan

        return plan(
            kb,
            goal,
            kitchen,
            planner=planner,
            level=level,
            robot=robot,
            human=human,
            human_steps=human_steps,
            unlimited=unlimited,
            timeout=timeout,
        )
    args = query_args(goal, kitchen, level, robot, human, human_steps, timeout, method)
    args["explain"] = bool(explain)
    if explain_timeout is None:
        args["explain_timeout"] = "inf"
    elif explain_timeout != "auto":
        if (
            isinstance(explain_timeout, bool)
            or not isinstance(explain_timeout, (int, float))
            or not explain_timeout > 0
        ):
            raise ValueError(
                f"explain_timeout must be a positive number of seconds, None or "
                f"'auto', not {explain_timeout!r}"
            )
        args["explain_timeout"] = float(explain_timeout)
    args.update(post)
    return tree_from_json(query(kb, "retrieve", args))


def success_table(
    kb: KnowledgeBase,
    goal: KitchenItem | str,
    kitchen: Iterable[KitchenItem | str],
    *,
    robot: str | None = None,
    level: int = 3,
    human: str | None = None,
    timeout: float | None = 10.0,
    max_human_steps: int | str | None = None,
    executable: bool = True,
    repair: bool = True,
    unlimited: Iterable[str] = (),
) -> list[TaskTree]:
    """The optimal tree for every number of human steps (Fig. 7.5).

    Entry ``M`` is the best tree with ``M`` human steps; the list stops
    at the last ``M`` for which some tree has more than ``M`` units, or
    at ``max_human_steps``: a number, or ``"best"`` for the length of the
    best tree without help minus one (the most a human can take of it).
    The best tree may change with ``M`` (Fig. 7.3).  ``[]`` if there is
    no tree.  ``timeout`` bounds the whole table: its last rows can take
    long on large FOONs, as showing that no tree has more than ``M``
    units means seeing every tree.
    """
    args = query_args(goal, kitchen, level, robot, human, 0, timeout, "optimal")
    if max_human_steps is not None:
        if max_human_steps != "best" and (
            not isinstance(max_human_steps, int) or max_human_steps < 0
        ):
            raise ValueError(
                f"max_human_steps must be a number >= 0 or 'best', not {max_human_steps!r}"
            )
        args["max_human_steps"] = max_human_steps
    args.update(
        executable=bool(executable),
        repair=bool(repair),
        unlimited=sorted({str(u).lower() for u in unlimited}),
    )
    return [tree_from_json(d) for d in query(kb, "success_table", args)]


def choose_human_steps(
    table: Sequence[TaskTree],
    *,
    epsilon: float = 0.2,
    target: float = 0.5,
    max_steps: int | None = None,
) -> int:
    """The number of human steps to ask for, from a :func:`success_table`.

    Section 7.3 asks for the ``M`` whose success rate "does not
    significantly improve over the prior value M - 1".  Precisely, with
    ``P(M)`` the table's success probabilities (entries above
    ``max_steps``, the most the human accepts, are ignored), ``M`` is

    - the smallest ``M`` with ``P(M) >= target`` (the plan is likely
      enough) after which no further delegation pays: for every later
      entry ``M'``, ``(P(M') - P(M)) / (M' - M) < epsilon`` (each extra
      human step would add less than ``epsilon`` on average, so a plateau
      followed by a jump is not mistaken for the end);
    - if no entry reaches ``target``: the smallest ``M`` of the highest
      ``P(M)``.

    The defaults reproduce the dissertation's choices: ``M = 1`` for
    Fig. 7.3 (80.75%; the next step adds 14.25 points) and ``M = 4`` for
    the tea of Figs. 7.1/7.2 (68.59%; the next adds 17.1, the next two
    10.8 each on average).  ``choose_human_steps/3`` in
    ``kb/retrieval/api.pl`` is the same rule.

    Raises
    ------
    ValueError
        For an empty table (there is no tree).

    Examples
    --------
    >>> table = [TaskTree(Node("g"), success_probability=p) for p in (0.285, 0.8075, 0.95)]
    >>> choose_human_steps(table), choose_human_steps(table, epsilon=0.1)
    (1, 2)
    """
    probs = [
        (m, t.success_probability)
        for m, t in enumerate(table)
        if max_steps is None or m <= max_steps
    ]
    if not probs:
        raise ValueError("the success table is empty: there is no task tree")
    for m, p in probs:
        if p >= target and all((p2 - p) / (m2 - m) < epsilon for m2, p2 in probs if m2 > m):
            return m
    best = max(p for _, p in probs)
    return min(m for m, p in probs if p == best)


def missing_items(
    kb: KnowledgeBase,
    goal: KitchenItem | str,
    kitchen: Iterable[KitchenItem | str],
    *,
    level: int = 3,
    timeout: float | None = 10.0,
) -> list[tuple[Node, ...]]:
    """Sets of objects the kitchen lacks for the goal, best first; ``[]`` if none lack.

    Adding every object of any one set makes a task tree possible.  The
    sets are those of the candidate trees that miss the fewest objects
    (leaf objects, which no unit makes), then with the best probability.
    """
    args = query_args(goal, kitchen, level, None, None, 0, timeout, "optimal")
    return [tuple(Node.from_json(n) for n in alt) for alt in query(kb, "missing_items", args)]


def goal_nodes(kb: KnowledgeBase, goal: KitchenItem | str, *, level: int = 3) -> list[Node]:
    """The FOON objects ``goal`` stands for at ``level``.

    Raises
    ------
    UnknownLabelError
        If there is none, naming the goal and the nearest known objects.
    """
    args = {"goal": object_to_json(goal), "level": int(level)}
    nodes = [Node.from_json(d) for d in kb.call("goal_nodes", **args)]
    if not nodes:
        near = kb.call("goal_nearest", **args)
        raise UnknownLabelError(near["text"], tuple(near["nearest"]), kind="goal")
    return nodes


def describe_missing(tree: TaskTree, who: str = "the robot") -> str:
    """Say in words why ``tree`` was not found.

    Examples
    --------
    >>> from foonlogic.model import State
    >>> t = TaskTree(Node("tea"), found=False, reason="missing", missing_alternatives=(
    ...     (Node("stove", (State("off"),)),), (Node("electric kettle", (State("empty"),)),)))
    >>> describe_missing(t)
    'the robot would need: a stove [off] or an electric kettle [empty]'
    """
    if tree.found:
        return ""
    if tree.reason == "no_plan":
        return f"{tree.planner or 'the planner'} found no plan ({tree.conflict})"
    if tree.reason == "conflict":
        return (
            f"the task tree found does not execute as the kitchen changes: {tree.conflict}"
            " (no order of its steps, nor a unit that restores the object, avoids it)"
        )
    if tree.reason == "human_steps":
        return (
            f"no task tree for {tree.goal} has more than {tree.human_steps} steps; "
            f"the human can take at most N-1 of a tree's N steps"
        )
    alts = tree.missing_alternatives or ((tree.missing,) if tree.missing else ())
    note = f" ({tree.note})" if tree.note else ""
    if not alts:
        if tree.note:
            return f"{who} cannot make {tree.goal} here{note}"
        return f"{who} cannot make {tree.goal} here, and no missing object would help"
    parts = [" and ".join(_article(n) for n in alt) for alt in alts]
    return f"{who} would need: " + " or ".join(parts) + note


def plan_text(tree: TaskTree) -> str:
    """A numbered, readable plan (what ``foonlogic retrieve`` prints)."""
    if not tree.found:
        return f"no task tree for {tree.goal}: {describe_missing(tree)}"
    method = f"planner {tree.planner}" if tree.planner else tree.method
    lines = [
        f"task tree for {tree.goal} ({method}, level {tree.level}): "
        f"{len(tree.steps)} step(s), success probability {_percent(tree.success_probability)}"
        + (f", {tree.human_steps} by the human" if tree.human_steps else "")
    ]
    if not tree.steps:
        lines.append("  the kitchen already holds it")
    for i, s in enumerate(tree.steps, start=1):
        ins = ", ".join(str(n) for n in s.inputs)
        outs = ", ".join(str(n) for n in s.outputs)
        lines.append(
            f"  {i:>2}. [{s.performer:<5} {_percent(s.success_rate):>7}] {s.motion}: "
            f"{ins} -> {outs}"
        )
    for needed, have, note in tree.substitutions:
        lines.append(f"  used {have} for {needed} ({note})")
    if tree.order == "reordered":
        lines.append("  (steps reordered so that each finds its objects as the kitchen changes)")
    elif tree.order == "repaired":
        lines.append(
            "  (units added to restore used-up objects: "
            + ", ".join(str(u) for u in tree.restoring_units)
            + ")"
        )
    return "\n".join(lines)


# -- internals ---------------------------------------------------------------


def _percent(p: float) -> str:
    return f"{100 * p:.4g}%"


def _article(node: Node) -> str:
    return ("an " if node.label[:1].lower() in "aeiou" else "a ") + str(node)
