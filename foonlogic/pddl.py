"""FOON → PDDL: a STRIPS domain and problem with action costs.

The actions say what the execution semantics of ``kb/execution/semantics.pl``
says (``docs/semantics.md``; their effects come from
:func:`foonlogic.semantics.unit_effects`), so a plan of a PDDL planner
executes in the simulator:

- every physical thing is its own PDDL object, typed by its label
  (``knife-1``; two bowls in the kitchen are ``bowl-1`` and ``bowl-2``;
  the FOON authors' converter made one constant per label, so salt and
  pepper in one shaker could not both be there);
- the *forms* an object can be in (a FOON node at the hierarchy level:
  states and ingredients) are constants; ``(in-form ?x f)`` says thing
  ``?x`` is in form ``f``;
- one action per functional unit: a parameter per input, each in its
  input form; a changed input leaves its form for its output's (the
  same knife, now dirty); an output of no input (the sandwich) is a
  thing of its own, a domain constant; an input that never runs out
  (``"unlimited"``) stays, and what it changes into is such a thing;
- the cost of a unit is ``round(-ln(rate) * scale)``: the cheapest plan
  is the most probable one (a unit of rate 0 gets no action);
- the goal is ``(goal-reached)``, set by a ``reach-goal`` action that
  needs some thing in a goal form (plain STRIPS, no quantifier).

Examples
--------
>>> from foonlogic.kb import EXAMPLES, KnowledgeBase
>>> from foonlogic.model import Node, State
>>> kb = KnowledgeBase([EXAMPLES / "orange_juice_squeezing.txt"])
>>> task = pddl_task(kb)
>>> task.domain.startswith("(define (domain foon)"), task.problem is None
(True, True)
>>> kb.close()
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .model import Node
from .semantics import Effects, unit_effects

if TYPE_CHECKING:
    from .kb import KnowledgeBase

__all__ = ["PddlTask", "pddl_task", "write_pddl", "COST_SCALE"]

COST_SCALE = 1000
"""Action costs are ``round(-ln(rate) * COST_SCALE)``."""


@dataclass(frozen=True)
class PddlTask:
    """A FOON as PDDL text, with the names needed to read a plan back.

    ``actions`` maps an action name to its unit id; ``goal_actions``
    are the ``reach-goal`` actions (no unit); ``problem`` is None for a
    domain written without goal or kitchen.
    """

    domain: str
    problem: str | None
    actions: dict[str, int]
    goal_actions: frozenset[str] = frozenset()
    units: tuple[int, ...] = ()
    forms: dict[str, str] = field(default_factory=dict)

    def unit_of(self, action: str) -> int | None:
        """The unit of a plan's action (None for a ``reach-goal`` action)."""
        return self.actions.get(action.lower())


def _slug(text: str) -> str:
    s = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "x"
    return s if s[0].isalpha() else "o-" + s


class _Names:
    """PDDL names for labels (types), forms and things, unique and readable."""

    def __init__(self, level: int):
        self.level = level
        self.types: dict[str, str] = {}
        self.forms: dict[Any, tuple[str, Node]] = {}
        self.used: set[str] = set()

    def _fresh(self, base: str) -> str:
        name, k = base, 1
        while name in self.used:
            k += 1
            name = f"{base}-{k}"
        self.used.add(name)
        return name

    def type(self, label: str) -> str:
        if label not in self.types:
            self.types[label] = self._fresh("t-" + _slug(label))
        return self.types[label]

    def form(self, node: Node) -> str:
        key = node.key(self.level)
        if key not in self.forms:
            self.type(node.label)
            self.forms[key] = (self._fresh(f"f{len(self.forms) + 1}-" + _slug(node.label)), node)
        return self.forms[key][0]

    def thing(self, base: str) -> str:
        return self._fresh(_slug(base))


def _unit(e: Effects) -> int:
    """The unit of ``e``: every effect of :func:`~foonlogic.semantics.unit_effects` has one
    (only :func:`~foonlogic.semantics.step_effects`, of steps given by hand, has none)."""
    if e.unit is None:
        raise ValueError(f"the effects of a step that is no FOON unit: {e}")
    return e.unit


def _relevant(effects: list[Effects], goals: list[Node], level: int) -> list[Effects]:
    """The units that can contribute to a goal: backward closure over what they make."""
    wanted = {g.key(level) for g in goals}
    chosen: dict[int, Effects] = {}
    changed = True
    while changed:
        changed = False
        for e in effects:
            if e.unit in chosen:
                continue
            if any(n.key(level) in wanted for n in e.adds):
                chosen[_unit(e)] = e
                wanted.update(n.key(level) for n in e.needs)
                changed = True
    return [e for e in effects if e.unit in chosen]


def pddl_task(
    kb: KnowledgeBase,
    goal: Any = None,
    kitchen: Iterable[Any] | None = None,
    *,
    level: int = 3,
    robot: str | None = None,
    unlimited: Iterable[str] = (),
    relevant_only: bool = True,
    scale: int = COST_SCALE,
) -> PddlTask:
    """The PDDL domain (and, with a goal and a kitchen, the problem) of ``kb``'s FOON.

    Parameters
    ----------
    kb : KnowledgeBase
    goal : Node, CourseObject, dict or str, optional
        The object to make; with ``relevant_only`` only the units that
        can contribute to it (backward from the goal) become actions.
    kitchen : iterable, optional
        The kitchen items (see :mod:`foonlogic.objects_io`); each is one
        thing, an :class:`~foonlogic.objects_io.Unlimited` one never runs out.
    level : int
        Hierarchy level at which objects are compared.
    robot : str, optional
        The robot profile whose rates give the costs.
    unlimited : iterable of str
        Labels of kitchen items that never run out.
    relevant_only : bool
        False: every unit of the FOON becomes an action.
    scale : int
        Cost per unit of ``-ln(rate)``.

    Raises
    ------
    UnknownLabelError
        If no FOON object matches ``goal``.
    ValueError
        If only one of ``goal`` and ``kitchen`` is given.
    """
    from .objects_io import object_to_json
    from .retrieval import goal_nodes

    if (goal is None) != (kitchen is None):
        raise ValueError(
            "a PDDL problem needs both a goal and a kitchen (or neither, for the domain alone)"
        )
    effects = unit_effects(kb, None, level=level, robot=robot)
    goals = goal_nodes(kb, goal, level=level) if goal is not None else []
    if goal is not None and relevant_only:
        effects = _relevant(effects, goals, level)
    effects = [e for e in effects if e.rate is None or e.rate > 0]
    names = _Names(level)
    things: list[tuple[str, str, str]] = []  # (name, type, form)
    unlimited_keys: set = set()
    if kitchen is not None:
        payload = [object_to_json(i) for i in kitchen]
        needs = [n.to_json() for e in effects for n in e.needs]
        labels = {n.label for e in effects for n in (*e.needs, *e.adds)} | {g.label for g in goals}
        entered = kb.call(
            "kitchen_nodes",
            level=level,
            kitchen=payload,
            needs=needs,
            unlimited=sorted({u.lower() for u in unlimited}),
        )
        for d in entered:
            node = Node.from_json(d["object"])
            if node.label not in labels:
                continue  # plays no part in any action
            if d["unlimited"]:
                unlimited_keys.add(node.key(level))
            things.append((names.thing(node.label), names.type(node.label), names.form(node)))
    actions: dict[str, int] = {}
    constants: list[tuple[str, str]] = []
    blocks = []
    for e in effects:
        blocks.append(_action(e, names, unlimited_keys, actions, constants, scale))
    goal_blocks, goal_actions = [], []
    for i, g in enumerate(goals, start=1):
        name = f"reach-goal-{i}"
        goal_actions.append(name)
        goal_blocks.append(
            f"  (:action {name}\n    :parameters (?x - {names.type(g.label)})\n"
            f"    :precondition (in-form ?x {names.form(g)})\n"
            f"    :effect (goal-reached))"
        )
    form_lines = [f"  ;; {name}: {node}" for name, node in names.forms.values()]
    type_decl = " ".join(sorted(set(names.types.values())))
    const_decl = " ".join(f"{n} - {t}" for n, t in constants)
    form_decl = " ".join(name for name, _ in names.forms.values())
    domain = "\n".join(
        [
            "(define (domain foon)",
            "  (:requirements :strips :typing :action-costs)",
            f"  (:types {type_decl} - thing thing form)" if type_decl else "  (:types thing form)",
            "  (:constants"
            + (f" {const_decl}" if const_decl else "")
            + (f" {form_decl} - form" if form_decl else "")
            + ")",
            *form_lines,
            "  (:predicates (in-form ?x - thing ?f - form) (goal-reached))",
            "  (:functions (total-cost) - number)",
            *blocks,
            *goal_blocks,
            ")",
            "",
        ]
    )
    problem = None
    if goal is not None:
        objs = " ".join(f"{n} - {t}" for n, t, _ in things)
        init = " ".join(f"(in-form {n} {f})" for n, _, f in things)
        problem = "\n".join(
            [
                "(define (problem foon-goal)",
                "  (:domain foon)",
                f"  (:objects {objs})" if objs else "  (:objects)",
                f"  (:init {init} (= (total-cost) 0))",
                "  (:goal (goal-reached))",
                "  (:metric minimize (total-cost)))",
                "",
            ]
        )
    return PddlTask(
        domain,
        problem,
        actions,
        frozenset(goal_actions),
        tuple(_unit(e) for e in effects),
        {name: str(node) for name, node in names.forms.values()},
    )


def _action(
    e: Effects, names: _Names, unlimited_keys: set, actions: dict, constants: list, scale: int
) -> str:
    level = names.level
    name = f"u{e.unit}-{_slug(e.motion or 'unit')}"
    actions[name] = e.unit
    params, pre, eff = [], [], []
    var: dict = {}
    for i, n in enumerate(e.needs, start=1):
        v = f"?x{i}"
        var[n.key(level)] = v
        params.append(f"{v} - {names.type(n.label)}")
        pre.append(f"(in-form {v} {names.form(n)})")
    targets = set()
    for src, dst in e.changes:
        if src.key(level) in unlimited_keys:
            continue  # it stays; dst is a new thing below
        v = var[src.key(level)]
        targets.add(dst.key(level))
        eff.append(f"(not (in-form {v} {names.form(src)}))")
        eff.append(f"(in-form {v} {names.form(dst)})")
    for n in e.adds:
        if n.key(level) in targets:
            continue
        c = names.thing(f"{n.label}-u{e.unit}")
        constants.append((c, names.type(n.label)))
        eff.append(f"(in-form {c} {names.form(n)})")
    rate = 1.0 if e.rate is None else e.rate
    cost = max(0, round(-math.log(rate) * scale)) if rate < 1 else 0
    eff.append(f"(increase (total-cost) {cost})")
    lines = [
        f"  ;; unit {e.unit} ({e.motion}), success rate {rate:g}",
        f"  (:action {name}",
        f"    :parameters ({' '.join(params)})",
        f"    :precondition (and {' '.join(pre)})" if pre else "    :precondition (and)",
        f"    :effect (and {' '.join(eff)}))",
    ]
    return "\n".join(lines)


def write_pddl(task: PddlTask, folder: os.PathLike | str) -> list[Path]:
    """Write ``domain.pddl`` (and ``problem.pddl``) into ``folder``; return the paths.

    Each file is written to a temporary file beside it and renamed into
    place, so a failure leaves no half-written file.

    Raises
    ------
    NotADirectoryError
        If ``folder`` exists and is not a folder.
    """
    out = Path(folder)
    if out.exists() and not out.is_dir():
        raise NotADirectoryError(f"{out}: not a folder")
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for fname, text in (("domain.pddl", task.domain), ("problem.pddl", task.problem)):
        if text is None:
            continue
        path = out / fname
        if path.exists() and not path.is_file():
            raise IsADirectoryError(f"{path}: not a regular file")
        tmp = out / f".{fname}.tmp{os.getpid()}"
        try:
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, path)
        finally:
            if tmp.exists():
                tmp.unlink()
        written.append(path)
    return written
