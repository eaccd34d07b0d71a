"""Retrieval that improvises: substitution at query time, and retrieval on FOON-GEN.

:func:`retrieve_substituted` searches the regular FOON but lets a needed
object the kitchen lacks be satisfied by a kitchen object that is similar
enough (or, with ``category=True``, of the same category); the knowledge
base does not grow, and the answer says "used lettuce for kale (0.86)".

:func:`retrieve_generalized` searches the generalized FOON (FOON-GEN,
:func:`foonlogic.generalize.generalize`) and degeneralizes the tree: every
category slot is filled with an object the kitchen holds, or the tree is
rejected and the next one tried; the answer says which object filled
which slot.

Examples
--------
>>> from foonlogic.kb import EXAMPLES
>>> from foonlogic.model import Node, State
>>> from foonlogic.similarity import get_source
>>> from foonlogic.similarity.overrides import Overrides
>>> kb = KnowledgeBase([EXAMPLES / "kale_salad.txt"])
>>> kitchen = [Node("lettuce", (State("whole"), State("on", "cutting board"))),
...            Node("knife", (State("clean"),)), Node("spoon", (State("clean"),)),
...            Node("bowl", (State("contains"),), ("tomato", "cucumber"))]
>>> salad = Node("salad", (State("mixed"), State("in", "bowl")))
>>> src = get_source("overrides", overrides=Overrides({("kale", "lettuce"): 0.86}))
>>> answer = retrieve_substituted(kb, salad, kitchen, threshold=0.85, source=src)
>>> [str(s) for s in answer.substitutions]
['used lettuce for kale (0.86)']
>>> answer.tree.found, len(answer.tree.steps)
(True, 3)
>>> kb.close()
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .expand import Substitution
from .generalize import Fill, generalize
from .kb import KnowledgeBase
from .model import Node, Step, TaskTree, node_from_any
from .similarity import SimilaritySource, cache_pairs, get_source

__all__ = ["SubstitutedTree", "GeneralizedTree", "retrieve_substituted", "retrieve_generalized"]


@dataclass(frozen=True)
class SubstitutedTree:
    """A task tree found with substitution, and the substitutions it relies on.

    The steps of ``tree`` name the objects actually used (lettuce, not
    kale); ``units`` are the ids of the regular units.
    """

    tree: TaskTree
    substitutions: tuple[Substitution, ...] = ()

    @property
    def found(self) -> bool:
        return self.tree.found

    def to_json(self) -> dict:
        d = self.tree.to_json()
        d["substitutions"] = [s.to_json() for s in self.substitutions]
        d["notes"] = [str(s) for s in self.substitutions]
        return d


@dataclass(frozen=True)
class GeneralizedTree:
    """A task tree found in FOON-GEN, made concrete.

    ``tree`` has the concrete steps; ``fills`` says which concrete object
    filled each category slot; ``general_units`` are the ids of the
    generalized units.
    """

    tree: TaskTree
    fills: tuple[Fill, ...] = ()
    general_units: tuple[int, ...] = ()

    @property
    def found(self) -> bool:
        return self.tree.found

    def to_json(self) -> dict:
        d = self.tree.to_json()
        d["fills"] = [f.to_json() for f in self.fills]
        return d


def _steps(rows: list[dict]) -> tuple[Step, ...]:
    return tuple(
        Step(
            r["unit"],
            r["motion"],
            tuple(Node.from_json(n) for n in r["inputs"]),
            tuple(Node.from_json(n) for n in r["outputs"]),
            float(r["success_rate"]),
            r.get("performer", "robot"),
        )
        for r in rows
    )


def _tree(goal: Node, reply: dict, method: str, level: int) -> TaskTree:
    if not reply.get("found"):
        return TaskTree(goal, found=False, level=level, method=method)
    steps = _steps(reply["steps"])
    return TaskTree(
        goal,
        steps,
        float(reply["probability"]),
        len(reply.get("human") or ()),
        True,
        (),
        level,
        method,
    )


def _args(goal, kitchen, method, level, timeout, robot) -> dict:
    return {
        "goal": node_from_any(goal).to_json(),
        "kitchen": [node_from_any(k).to_json() for k in kitchen],
        "method": method,
        "level": int(level),
        "timeout": float(timeout),
        "robot": robot,
    }


def retrieve_substituted(
    kb: KnowledgeBase,
    goal,
    kitchen: Iterable,
    *,
    threshold: float = 0.9,
    source: str | SimilaritySource = "wordnet",
    category: bool = False,
    similarity: bool = True,
    method: str = "optimal",
    level: int = 3,
    robot: str | None = None,
    timeout: float = 10.0,
) -> SubstitutedTree:
    """A task tree in which kitchen objects may stand for the needed objects the kitchen lacks.

    Parameters
    ----------
    kb : KnowledgeBase
        The regular FOON (not changed).
    goal, kitchen
        The goal and the kitchen objects (``Node``, label or JSON dict each).
    threshold : float
        The least similarity of a stand-in.
    source : str or SimilaritySource
        The similarity source; the pairs needed (every label of ``kb``
        against every kitchen label) are scored and cached first (read
        from the source's disk cache when scored before, see
        :mod:`foonlogic.similarity.cache`).
    category : bool
        Let an object of the same category stand in too.
    similarity : bool
        With False, only same-category objects stand in.
    method, level, robot, timeout
        As :func:`foonlogic.retrieval.retrieve`.

    Returns
    -------
    SubstitutedTree
        ``found`` False when even substitution gives no tree.
    """
    goal = node_from_any(goal)
    kitchen = [node_from_any(k) for k in kitchen]
    src = get_source(source) if isinstance(source, str) else source
    if similarity:
        labels = (
            {k.label for k in kitchen}
            | {i for k in kitchen for i in k.ingredients}
            | {s.relative for k in kitchen for s in k.states if s.relative}
        )
        cache_pairs(kb, src, kb.call("store_labels"), labels)
    args = _args(goal, kitchen, method, level, timeout, robot)
    args.update(
        threshold=float(threshold),
        source=src.name,
        category=bool(category),
        similarity=bool(similarity),
    )
    reply = kb.call("retrieve_substitute", **args)
    subs = tuple(
        Substitution(s["original"], s["used"], s["score"], s["category"])
        for s in reply.get("substitutions", ())
    )
    return SubstitutedTree(_tree(goal, reply, method, level), subs)


def retrieve_generalized(
    kb: KnowledgeBase,
    goal,
    kitchen: Iterable,
    *,
    gen: KnowledgeBase | None = None,
    method: str = "optimal",
    level: int = 3,
    robot: str | None = None,
    max_trees: int = 50,
    timeout: float = 10.0,
) -> GeneralizedTree:
    """A task tree found in FOON-GEN and filled with the kitchen's objects.

    Parameters
    ----------
    kb : KnowledgeBase
        The regular FOON.
    gen : KnowledgeBase, optional
        Its generalization (made with :func:`~foonlogic.generalize.generalize`
        and dropped afterwards if not given).
    method : str
        The retrieval method in FOON-GEN: ``"optimal"`` (default) tries the
        optimal tree, then the greedy one; ``"greedy"`` the greedy one;
        ``"all"`` up to ``max_trees`` trees, until one can be filled.

    Returns
    -------
    GeneralizedTree
        ``found`` False when no tree of FOON-GEN can be filled from the
        kitchen.

    Raises
    ------
    UnknownLabelError
        If the generalized goal is not in FOON-GEN.
    """
    goal = node_from_any(goal)
    kitchen = [node_from_any(k) for k in kitchen]
    own = gen is None
    g = generalize(kb) if gen is None else gen
    try:
        args = _args(goal, kitchen, method, level, timeout, robot)
        args["max_trees"] = int(max_trees)
        reply = g.call("retrieve_generalized", **args)
    finally:
        if own:
            g.close()
    fills = tuple(
        Fill(Node.from_json(f["slot"]), f["label"], f["how"]) for f in reply.get("fills", ())
    )
    return GeneralizedTree(_tree(goal, reply, method, level), fills, tuple(reply.get("units", ())))
