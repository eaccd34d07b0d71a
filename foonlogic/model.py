"""Values of the FOON model: states, object nodes, units, task trees.

All values are frozen dataclasses with tuple fields, hashable and
comparable, so they can go in sets and serve as dictionary keys.  Each
converts to and from the canonical JSON form used by the command line
and by the Prolog side (see ``docs/formats.md``).

Examples
--------
>>> orange = Node("orange", (State("whole"), State("in", "colander")))
>>> orange.key(1), orange.key(2)
('orange', ('orange', (State(label='whole', relative=None),
                       State(label='in', relative='colander'))))
>>> str(orange)
'orange [whole, in [colander]]'
>>> Node.from_json(orange.to_json()) == orange
True
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "State",
    "Node",
    "ObjectUse",
    "Unit",
    "Stats",
    "Step",
    "TaskTree",
    "node_from_any",
]


@dataclass(frozen=True, order=True)
class State:
    """A state of an object, optionally with a related object.

    ``S in [bowl]`` in a FOON file is ``State("in", "bowl")``; ``S whole``
    is ``State("whole")``.
    """

    label: str
    relative: str | None = None

    def to_json(self) -> Any:
        """The canonical JSON form: a string, or ``{"label", "relative"}``."""
        if self.relative is None:
            return self.label
        return {"label": self.label, "relative": self.relative}

    @classmethod
    def from_json(cls, value: Any) -> State:
        """Read a state from its JSON form (string or dict)."""
        if isinstance(value, str):
            return cls(value)
        if isinstance(value, dict) and isinstance(value.get("label"), str):
            rel = value.get("relative")
            if rel is not None and not isinstance(rel, str):
                raise ValueError(f"a state's relative must be a string: {value!r}")
            return cls(value["label"], rel)
        raise ValueError(f"a state is a string or {{'label', 'relative'}}, not {value!r}")

    def __str__(self) -> str:
        return self.label if self.relative is None else f"{self.label} [{self.relative}]"


def _sort_key_state(state: State) -> tuple:
    # Prolog's standard order puts atoms (plain states) before compounds
    # (states with a related object); keep the same order on both sides.
    return (state.relative is not None, state.label, state.relative or "")


@dataclass(frozen=True)
class Node:
    """An object node: label, states and ingredients.

    States and ingredients are sets: they are stored sorted and without
    duplicates, so equal nodes compare equal whatever order they were
    written in.
    """

    label: str
    states: tuple[State, ...] = ()
    ingredients: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        states = tuple(sorted(set(self.states), key=_sort_key_state))
        object.__setattr__(self, "states", states)
        object.__setattr__(self, "ingredients", tuple(sorted(set(self.ingredients))))

    def key(self, level: int) -> Any:
        """The node's identity at hierarchy ``level`` (1, 2 or 3)."""
        if level == 1:
            return self.label
        if level == 2:
            return (self.label, self.states)
        if level == 3:
            return (self.label, self.states, self.ingredients)
        raise ValueError(f"hierarchy level must be 1, 2 or 3, not {level!r}")

    def at_level(self, level: int) -> Node:
        """This node with the details ``level`` ignores removed."""
        if level == 1:
            return Node(self.label)
        if level == 2:
            return Node(self.label, self.states)
        self.key(level)
        return self

    def to_json(self) -> dict:
        """The canonical JSON object ``{"label", "states", "ingredients"}``."""
        return {
            "label": self.label,
            "states": [s.to_json() for s in self.states],
            "ingredients": list(self.ingredients),
        }

    @classmethod
    def from_json(cls, value: Any) -> Node:
        """Read a node from its canonical JSON object."""
        if not isinstance(value, dict) or not isinstance(value.get("label"), str):
            raise ValueError(f"an object is a JSON object with a string 'label', not {value!r}")
        states = value.get("states") or []
        ingredients = value.get("ingredients") or []
        if not isinstance(states, list) or not isinstance(ingredients, list):
            raise ValueError(f"'states' and 'ingredients' must be lists in {value!r}")
        for ing in ingredients:
            if not isinstance(ing, str):
                raise ValueError(f"ingredients must be strings in {value!r}")
        return cls(value["label"], tuple(State.from_json(s) for s in states), tuple(ingredients))

    def __str__(self) -> str:
        text = self.label
        if self.states:
            text += " [" + ", ".join(str(s) for s in self.states) + "]"
        if self.ingredients:
            text += " {" + ", ".join(self.ingredients) + "}"
        return text


def node_from_any(value: Any) -> Node:
    """A :class:`Node` from a Node, a label string or a canonical JSON dict."""
    if isinstance(value, Node):
        return value
    if isinstance(value, str):
        return Node(value)
    return Node.from_json(value)


@dataclass(frozen=True)
class ObjectUse:
    """One object of a unit with the extras the annotation gave it."""

    role: str
    position: int
    node: Node
    active: int | None = None
    goal: bool = False
    recipe_category: int | None = None


@dataclass(frozen=True)
class Unit:
    """A functional unit: input objects, one motion, output objects."""

    id: int
    motion: str
    inputs: tuple[Node, ...]
    outputs: tuple[Node, ...]
    starred: bool = False
    time: tuple[str, str] | None = None
    performer: str | None = None
    success_rate: float | None = None
    sources: tuple[str, ...] = ()
    objects: tuple[ObjectUse, ...] = field(default=(), compare=False, repr=False)

    @classmethod
    def from_json(cls, d: dict) -> Unit:
        """Read a unit from the JSON schema of ``kb/core/writer.pl``."""
        uses = []
        for role, key in (("input", "inputs"), ("output", "outputs")):
            for pos, obj in enumerate(d[key], start=1):
                uses.append(
                    ObjectUse(
                        role,
                        pos,
                        Node.from_json(obj),
                        obj.get("active"),
                        bool(obj.get("goal")),
                        obj.get("recipe_category"),
                    )
                )
        time = d.get("time")
        return cls(
            id=d["id"],
            motion=d["motion"],
            inputs=tuple(u.node for u in uses if u.role == "input"),
            outputs=tuple(u.node for u in uses if u.role == "output"),
            starred=bool(d.get("starred")),
            time=(time["start"], time["end"]) if time else None,
            performer=d.get("performer"),
            success_rate=d.get("success_rate"),
            sources=tuple(d.get("sources") or ()),
            objects=tuple(uses),
        )


@dataclass(frozen=True)
class Stats:
    """The size of a FOON at one hierarchy level (Table 3.1's columns)."""

    level: int
    object_nodes: int
    motion_nodes: int
    total_nodes: int
    units: int

    def to_json(self) -> dict:
        return {
            "object_nodes": self.object_nodes,
            "motion_nodes": self.motion_nodes,
            "total_nodes": self.total_nodes,
            "units": self.units,
        }


@dataclass(frozen=True)
class Step:
    """One unit of a task tree, as a step to execute.

    ``success_rate`` is the planned performer's rate; ``robot_rate`` and
    ``human_rate`` are the robot's and the human's for the step (None when
    not known).  ``active`` lists the objects in motion (FOON's motion
    identifier, the ``1`` of ``O<id> label 1``): inputs first, then
    outputs that are not among the inputs; empty when the annotation does
    not say (the label-only dialect).
    """

    unit: int
    motion: str
    inputs: tuple[Node, ...]
    outputs: tuple[Node, ...]
    success_rate: float
    performer: str = "robot"
    robot_rate: float | None = None
    """The robot's rate for the step (equal to ``success_rate`` for a robot step)."""
    active: tuple[Node, ...] = ()
    """The objects in motion, inputs first (see the class docstring)."""
    human_rate: float | None = None
    """The human's rate for the step (equal to ``success_rate`` for a human step)."""

    @property
    def moving_inputs(self) -> tuple[Node, ...]:
        """The inputs in motion, in input order."""
        return tuple(n for n in self.inputs if n in self.active)

    def to_json(self) -> dict:
        return {
            "unit": self.unit,
            "motion": self.motion,
            "inputs": [n.to_json() for n in self.inputs],
            "outputs": [n.to_json() for n in self.outputs],
            "success_rate": self.success_rate,
            "performer": self.performer,
            "active": [n.to_json() for n in self.active],
        }


@dataclass(frozen=True)
class TaskTree:
    """A task tree: the steps that make ``goal`` from a kitchen, in order.

    ``found`` is False for a goal that cannot be made; ``missing`` then
    lists the leaf objects that would be needed and are not in the
    kitchen, ``missing_alternatives`` the sets any one of which would
    do (best first) and ``reason`` why nothing was found: ``"missing"``
    (objects lack) or ``"human_steps"`` (no tree has more than
    ``human_steps`` units).  ``substitutions`` lists the kitchen items a
    retrieval matcher used for objects the kitchen lacks, as
    ``(needed, have, note)``.  ``note`` says when the answer is partial:
    the search for what the kitchen lacks was cut off by its share of the
    time limit, and the sets given are what it had found by then.

    Retrieval's post-pass (``docs/semantics.md``) says in ``order`` how
    the tree was made executable: ``"as_found"``, ``"reordered"`` or
    ``"repaired"`` (with the units it added in ``restoring_units``); ""
    when not asked.  A tree that cannot execute comes with ``found``
    False, ``reason == "conflict"`` and ``conflict`` saying why ("step 2
    (unit 5) needs knife [clean], which step 1 (unit 4) changes into
    knife [dirty]").  ``planner`` names the planner that made the plan
    (``method == "planner"``).
    """

    goal: Node
    steps: tuple[Step, ...] = ()
    success_probability: float = 0.0
    human_steps: int = 0
    found: bool = True
    missing: tuple[Node, ...] = ()
    level: int = 3
    method: str = "optimal"
    missing_alternatives: tuple[tuple[Node, ...], ...] = ()
    reason: str = ""
    substitutions: tuple[tuple[Node, Node, str], ...] = ()
    note: str = ""
    order: str = ""
    restoring_units: tuple[int, ...] = ()
    conflict: str = ""
    planner: str | None = None

    @property
    def units(self) -> tuple[int, ...]:
        """The unit ids of the steps, first to last."""
        return tuple(s.unit for s in self.steps)

    def to_json(self) -> dict:
        """The JSON form (docs/schemas/task_tree.json): ``steps`` in order, each with its ``unit``.

        ``units`` is the same list without the unit ids, the name of this
        release's predecessor, kept for one release (deprecated).
        """
        steps = [
            {
                "unit": s.unit,
                "motion": s.motion,
                "inputs": [n.to_json() for n in s.inputs],
                "outputs": [n.to_json() for n in s.outputs],
                "success_rate": s.success_rate,
                "performer": s.performer,
            }
            for s in self.steps
        ]
        return {
            "found": self.found,
            "goal": self.goal.to_json(),
            "steps": steps,
            "units": [{k: v for k, v in step.items() if k != "unit"} for step in steps],
            "success_probability": self.success_probability,
            "human_steps": self.human_steps,
            "missing": [n.to_json() for n in self.missing],
            **({"note": self.note} if self.note else {}),
            **(
                {"order": self.order, "restoring_units": list(self.restoring_units)}
                if self.order
                else {}
            ),
            **({"reason": self.reason, "conflict": self.conflict} if self.conflict else {}),
            **({"planner": self.planner} if self.planner else {}),
        }
