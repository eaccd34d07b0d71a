"""Reading goals and kitchens: JSON (canonical and course form) and FOON text.

A goal or kitchen file holds objects in one of three forms:

- the **canonical** JSON form ``{"label", "states", "ingredients"}``,
  where a state is a string or ``{"label", "relative"}`` and every state
  of the object is listed (see :class:`foonlogic.model.Node`);
- the **course** form used by FOON course tools for ``kitchen.json`` and
  ``goal_nodes.json``, recognised by its ``container`` key:
  ``{"label", "states", "ingredients", "container"}``, where ``states``
  holds only the plain states, ``ingredients`` what the object's
  ``{...}`` state holds and ``container`` the related object of its
  ``[...]`` state (or null) -- read into a :class:`CourseObject`;
- **FOON text** object blocks: ``O`` lines with their ``S`` lines, in
  either dialect, optionally separated by ``//``.

A JSON file holds one object or a list of objects (the two forms may be
mixed).  In a kitchen, ``"unlimited": true`` on an object marks an item
that never runs out (faucet water, salt in a shaker; read into an
:class:`Unlimited`), see ``docs/semantics.md``; an object listed twice
is two objects (two bowls).

Examples
--------
>>> objs = parse_objects('[{"label": "knife", "states": ["clean"], "ingredients": []},'
...                      ' {"label": "Onion", "states": ["whole"], "ingredients": [],'
...                      '  "container": "bowl"}]')
>>> [str(o) for o in objs]
['knife [clean]', 'onion [whole] (in bowl)']
>>> [str(o) for o in parse_objects("O\\tbowl\\nS\\tcontains\\t{egg,salt}\\nS\\ton\\t[table]\\n")]
['bowl [contains, on [table]] {egg, salt}']
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Union

from .errors import FoonError, FoonSyntaxError
from .model import Node, State

__all__ = ["CourseObject", "Unlimited", "KitchenItem", "object_from_json", "object_to_json",
           "parse_objects", "read_objects", "read_goals", "ObjectsError"]


class ObjectsError(FoonError):
    """A goal or kitchen file is not in any form foonlogic reads."""


@dataclass(frozen=True)
class CourseObject:
    """An object in the course form of FOON course tools.

    It stands for a FOON object when the labels agree in lower case, the
    plain states (state lines without ``{...}`` or ``[...]``) are
    ``states``, the ingredients are ``ingredients`` and ``container`` is
    the related object of a ``[...]`` state (None: there is none); see
    ``kitchen_item_matches/3`` in ``kb/retrieval.pl`` for levels 1 and 2.
    """

    label: str
    states: tuple[str, ...] = ()
    ingredients: tuple[str, ...] = ()
    container: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "label", self.label.lower())
        object.__setattr__(self, "states", tuple(sorted(set(self.states))))
        object.__setattr__(self, "ingredients", tuple(sorted(set(self.ingredients))))

    def to_json(self) -> dict:
        """The course JSON form, ``container`` included (null when None)."""
        return {"label": self.label, "states": list(self.states),
                "ingredients": list(self.ingredients), "container": self.container}

    @classmethod
    def from_json(cls, value: Any) -> "CourseObject":
        """Read a course-form object (a dict with a ``container`` key)."""
        if not isinstance(value, dict) or not isinstance(value.get("label"), str):
            raise ValueError(f"an object is a JSON object with a string 'label', not {value!r}")
        states = value.get("states") or []
        ingredients = value.get("ingredients") or []
        container = value.get("container")
        if not all(isinstance(s, str) for s in states):
            raise ValueError(f"the states of a course-form object are strings: {value!r}")
        if not all(isinstance(i, str) for i in ingredients):
            raise ValueError(f"ingredients must be strings in {value!r}")
        if container is not None and not isinstance(container, str):
            raise ValueError(f"'container' must be a string or null in {value!r}")
        return cls(value["label"], tuple(states), tuple(ingredients), container)

    def as_node(self) -> Node:
        """The closest canonical node: the container as a state ``in [container]``."""
        states = tuple(State(s) for s in self.states)
        if self.container is not None:
            states += (State("in", self.container),)
        return Node(self.label, states, self.ingredients)

    def __str__(self) -> str:
        text = str(Node(self.label, tuple(State(s) for s in self.states), self.ingredients))
        if self.container is not None:
            text += f" (in {self.container})"
        return text


@dataclass(frozen=True)
class Unlimited:
    """A kitchen item that never runs out: ``"unlimited": true`` in a kitchen file.

    Using it up (a unit that changes it, see ``docs/semantics.md``) leaves
    it in the kitchen: water from a faucet, salt from a shaker.

    Examples
    --------
    >>> water = object_from_json({"label": "water", "states": [{"label": "in",
    ...                           "relative": "faucet"}], "unlimited": True})
    >>> str(water), water.to_json()["unlimited"]
    ('water [in [faucet]] (unlimited)', True)
    """

    item: Union[Node, CourseObject]

    @property
    def label(self) -> str:
        return self.item.label

    def as_node(self) -> Node:
        """The item's node (see :meth:`CourseObject.as_node`)."""
        return self.item if isinstance(self.item, Node) else self.item.as_node()

    def to_json(self) -> dict:
        """The item's JSON form with ``"unlimited": true``."""
        return {**self.item.to_json(), "unlimited": True}

    def __str__(self) -> str:
        return f"{self.item} (unlimited)"


KitchenItem = Union[Node, CourseObject, Unlimited]
"""What a kitchen holds and what a goal names: a node or a course-form object
(a kitchen item may be :class:`Unlimited`)."""


def object_from_json(value: Any) -> KitchenItem:
    """A :class:`Node` or, for a dict with a ``container`` key, a :class:`CourseObject`.

    With ``"unlimited": true`` the object comes as an :class:`Unlimited`.

    Raises
    ------
    ValueError
        If ``value`` is neither form, or ``unlimited`` is not true or false.
    """
    if isinstance(value, dict) and "unlimited" in value:
        flag = value["unlimited"]
        if not isinstance(flag, bool):
            raise ValueError(f"'unlimited' must be true or false in {value!r}")
        inner = object_from_json({k: v for k, v in value.items() if k != "unlimited"})
        return Unlimited(inner) if flag else inner
    if isinstance(value, dict) and "container" in value:
        return CourseObject.from_json(value)
    return Node.from_json(value)


def object_to_json(item: KitchenItem | str) -> dict:
    """The JSON form of a kitchen item (a string is a bare label)."""
    if isinstance(item, str):
        return Node(item).to_json()
    return item.to_json()


def parse_objects(text: str, name: str = "<objects>") -> list[KitchenItem]:
    """Parse objects from JSON text or FOON-text object blocks.

    Raises
    ------
    FoonSyntaxError
        For malformed JSON (with its line) or a malformed object block.
    ObjectsError
        For JSON that holds something other than objects.
    """
    text = text.removeprefix("\ufeff")         # a byte order mark is no part of the text
    stripped = text.lstrip()
    if not stripped:
        raise FoonSyntaxError(name, 1, "", "the file is empty: expected JSON objects or "
                                           "FOON-text object blocks (O and S lines)")
    if stripped.startswith(("{", "[")):
        try:
            value = json.loads(text)
        except json.JSONDecodeError as exc:
            raise _json_error(name, text, exc) from None
        values = value if isinstance(value, list) else [value]
        out = []
        for i, v in enumerate(values):
            try:
                out.append(object_from_json(v))
            except ValueError as exc:
                raise ObjectsError(f"{name}: object {i + 1}: {exc}") from None
        return out
    return _parse_blocks(text, name)


def _json_error(name: str, text: str, exc: json.JSONDecodeError) -> FoonSyntaxError:
    """The syntax error for ``exc``: its line, or the last line if the text ends too soon.

    ``json`` counts a line after the last line end, so an error at the end of
    ``'{\\n'`` is on a line 2 that holds nothing; the error then names the
    last line that holds something and says the text ended.
    """
    lines = text.splitlines()
    if exc.pos < len(text.rstrip()):
        n = exc.lineno
        return FoonSyntaxError(name, n, lines[n - 1] if n <= len(lines) else "",
                               f"not valid JSON: {exc.msg}")
    n = max(i for i, line in enumerate(lines, start=1) if line.strip())
    return FoonSyntaxError(name, n, lines[n - 1],
                           f"not valid JSON: {exc.msg} (the file ends before the JSON does)")


def read_objects(source: os.PathLike | str) -> list[KitchenItem]:
    """Read the objects of a goal or kitchen file (or inline text).

    ``source`` is a path; a string that names no file is parsed as the
    objects themselves (inline JSON or FOON text).

    Raises
    ------
    FoonSyntaxError, ObjectsError
        See :func:`parse_objects`.
    """
    text, name = _text_of(source)
    return parse_objects(text, name)


def read_goals(source: os.PathLike | str) -> tuple[list[KitchenItem], bool]:
    """The goals of a goal file and whether the file holds a list of them.

    A JSON list (or several FOON object blocks) is a list of goals, to
    be answered each in turn; a single object is one goal.
    """
    text, name = _text_of(source)
    objects = parse_objects(text, name)
    stripped = text.lstrip()
    if stripped.startswith("{"):
        return objects, False
    if stripped.startswith("["):
        return objects, True
    return objects, len(objects) != 1


def _text_of(source: os.PathLike | str) -> tuple[str, str]:
    path = Path(source)
    try:
        is_file = path.is_file()
    except OSError:  # an inline text too long for a file name
        is_file = False
    if is_file:
        raw = path.read_bytes()
        try:
            return raw.decode("utf-8-sig"), str(path)
        except UnicodeDecodeError as exc:
            n = raw.count(b"\n", 0, exc.start) + 1
            line = raw.splitlines()[n - 1].decode("utf-8", errors="replace")
            raise FoonSyntaxError(str(path), n, line,
                                  f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset "
                                  f"{exc.start}); save the file as UTF-8") from None
    if isinstance(source, str) and (source.lstrip().startswith(("{", "[", "O"))
                                    or "\n" in source):
        return source, "<inline>"
    raise ObjectsError(f"no such file: {source}")


def _parse_blocks(text: str, name: str) -> list[Node]:
    objects: list[Node] = []
    current: list | None = None  # [label, states, ingredients]

    def close() -> None:
        if current is not None:
            objects.append(Node(current[0], tuple(current[1]), tuple(current[2])))

    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.rstrip(" \t\r")
        if not line or line.startswith("#") or line.startswith("//"):
            if line.startswith("//"):
                close()
                current = None
            continue
        fields = [f.strip(" ") for f in line.split("\t")]
        kind = fields[0][:1]
        if kind not in ("O", "S") or not (fields[0][1:] == "" or fields[0][1:].isdigit()):
            if kind == "M":
                raise FoonSyntaxError(name, n, line, "an object file holds O and S lines only, "
                                                     "not motions")
            raise FoonSyntaxError(name, n, line, "expected an object line (O) or a state line (S)")
        if len(fields) < 2 or not fields[1]:
            raise FoonSyntaxError(name, n, line, f"a {kind} line needs a label after its tab")
        if kind == "O":
            close()
            current = [fields[1], [], []]
            continue
        if current is None:
            raise FoonSyntaxError(name, n, line, "a state line (S) must follow an object line (O)")
        related = None
        for extra in fields[2:]:
            if not extra:
                continue
            if extra.startswith("{") and extra.endswith("}"):
                current[2].extend(p.strip() for p in extra[1:-1].split(",") if p.strip())
            elif extra.startswith("[") and extra.endswith("]"):
                related = extra[1:-1].strip() or None
            else:
                raise FoonSyntaxError(name, n, line, "expected {ingredients} or [related object] "
                                                     f"after the state label, not '{extra}'")
        current[1].append(State(fields[1], related))
    close()
    if not objects:
        raise ObjectsError(f"{name}: no objects found")
    return objects
