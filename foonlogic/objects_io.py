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

Every object is checked before it is used, and a file that breaks a rule
is one :class:`ObjectsError` (or :class:`~foonlogic.errors.FoonSyntaxError`
for text that is not JSON) naming the file, the item and the key:
``kitchen.json: item 2: states: expected a list of states, not the number
5``.  The rules: only the keys of the object's form (a misspelt ``"stats"``
is an error, not an object without states); ``label`` a non-empty string of
at most :data:`MAX_LABEL_LENGTH` characters without control characters,
bidirectional-text controls or lone surrogates (the same for every state,
ingredient and container); ``states`` and ``ingredients`` lists (a single
string is one state or one ingredient) of at most :data:`MAX_STATES`
entries; no numbers, no key given twice; a file of at most
:data:`MAX_FILE_BYTES` bytes.  Nothing the reader meets raises anything
else: numbers of any length, JSON nested to any depth and the escape of a
lone surrogate (``"\\ud800"``) are errors like the others.  Messages quote at
most :data:`~foonlogic.errors.QUOTE_LIMIT` characters of what they show.
This module holds the objects and their rules; the text under them (files,
labels, JSON, FOON-text blocks) is read by :mod:`foonlogic.objects_text`.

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

import difflib
import os
from dataclasses import dataclass
from typing import Any

from .errors import FoonSyntaxError
from .model import Node, State
from .objects_text import (
    MAX_FILE_BYTES,
    MAX_JSON_DEPTH,
    MAX_LABEL_LENGTH,
    MAX_STATES,
    NoSuchObjectsFile,
    ObjectsError,
    RepeatedKeys,
    check_label,
    describe,
    is_label,
    load_json,
    parse_blocks,
    quoted,
    text_of,
)

__all__ = [
    "CourseObject",
    "Unlimited",
    "KitchenItem",
    "ObjectsFile",
    "object_from_json",
    "object_to_json",
    "parse_objects",
    "parse_objects_file",
    "load_objects",
    "read_objects",
    "read_goals",
    "check_label",
    "ObjectsError",
    "NoSuchObjectsFile",
    "MAX_FILE_BYTES",
    "MAX_LABEL_LENGTH",
    "MAX_STATES",
    "MAX_JSON_DEPTH",
]

_CANONICAL_KEYS = ("label", "states", "ingredients", "unlimited")
_COURSE_KEYS = ("label", "states", "ingredients", "container", "unlimited")
_STATE_KEYS = ("label", "relative")


@dataclass(frozen=True)
class CourseObject:
    """An object in the course form of FOON course tools.

    It stands for a FOON object when the labels agree in lower case, the
    plain states (state lines without ``{...}`` or ``[...]``) are
    ``states``, the ingredients are ``ingredients`` and ``container`` is
    the related object of a ``[...]`` state (None: there is none); see
    ``kitchen_item_matches/3`` in ``kb/retrieval/matching.pl`` for levels 1 and 2.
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
        return {
            "label": self.label,
            "states": list(self.states),
            "ingredients": list(self.ingredients),
            "container": self.container,
        }

    @classmethod
    def from_json(cls, value: Any) -> CourseObject:
        """Read a course-form object (a dict with a ``container`` key).

        Raises
        ------
        ValueError
            If ``value`` breaks a rule of the form (see the module's notes).
        """
        item, _ = _checked_item(value, "object", course=True)
        if isinstance(item, Unlimited):  # the flag is the kitchen's, not the object's
            item = item.item
        assert isinstance(item, CourseObject)
        return item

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

    item: Node | CourseObject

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


KitchenItem = Node | CourseObject | Unlimited
"""What a kitchen holds and what a goal names: a node or a course-form object
(a kitchen item may be :class:`Unlimited`)."""


@dataclass(frozen=True)
class ObjectsFile:
    """The objects of a goal or kitchen file, with where they came from.

    Parameters
    ----------
    name : str
        The file's path, or ``<inline>`` for text given in its place;
        messages about an item say ``NAME: item N`` (N counting from 1).
    items : tuple
        The objects, in the file's order.
    is_list : bool
        Whether the file holds a list (a JSON list, or several FOON-text
        object blocks) rather than one object.
    label_only : frozenset of int
        The positions (from 0) of the objects given by their label alone:
        a JSON object with no ``states``, ``ingredients`` or ``container``
        key, or an object block without state lines.  A goal given so
        stands for the FOON object of that label (:mod:`foonlogic.inputs`).
    """

    name: str
    items: tuple[KitchenItem, ...]
    is_list: bool = True
    label_only: frozenset[int] = frozenset()

    def where(self, index: int) -> str:
        """``NAME: item N`` for the item at position ``index`` (from 0)."""
        return f"{self.name}: item {index + 1}"


def object_from_json(value: Any) -> KitchenItem:
    """A :class:`Node` or, for a dict with a ``container`` key, a :class:`CourseObject`.

    With ``"unlimited": true`` the object comes as an :class:`Unlimited`.

    Raises
    ------
    ValueError
        If ``value`` is neither form, or breaks a rule of its form (an
        :class:`ObjectsError`, which is a ValueError too, says which).
    """
    item, _ = _checked_item(value, "object")
    return item


def object_to_json(item: KitchenItem | str | dict) -> dict:
    """The JSON form of a kitchen item (a string is a bare label, a dict is checked).

    Raises
    ------
    ObjectsError
        For a dict that is no object (see :func:`object_from_json`).
    TypeError
        For anything else that is not a :class:`Node`, a
        :class:`CourseObject`, an :class:`Unlimited` or a label.
    """
    if isinstance(item, str):
        return Node(item).to_json()
    if isinstance(item, dict):
        return object_from_json(item).to_json()
    if isinstance(item, (Node, CourseObject, Unlimited)):
        return item.to_json()
    raise TypeError(
        f"a goal or kitchen item is a Node, a CourseObject, a dict or a label, not {item!r}"
    )


def parse_objects(text: str, name: str = "<objects>") -> list[KitchenItem]:
    """Parse objects from JSON text or FOON-text object blocks.

    Raises
    ------
    FoonSyntaxError
        For malformed JSON (with its line) or a malformed object block.
    ObjectsError
        For JSON that holds something other than objects, or objects that
        break a rule (see the module's notes).
    """
    return list(parse_objects_file(text, name).items)


def parse_objects_file(text: str, name: str = "<objects>") -> ObjectsFile:
    """Like :func:`parse_objects`, keeping the file's name and shape (:class:`ObjectsFile`)."""
    text = text.removeprefix("\ufeff")  # a byte order mark is no part of the text
    stripped = text.lstrip()
    if not stripped:
        raise FoonSyntaxError(
            name,
            1,
            "",
            "the file is empty: expected JSON objects or FOON-text object blocks (O and S lines)",
        )
    if stripped.startswith(("{", "[")):
        value = load_json(text, name)
        if isinstance(value, list):
            values, is_list = value, True
        elif isinstance(value, dict):
            values, is_list = [value], False
        else:
            raise ObjectsError(
                f"{name}: expected an object or a list of objects, not {describe(value)}"
            )
        items, label_only = [], set()
        for i, v in enumerate(values):
            item, bare = _checked_item(v, f"{name}: item {i + 1}")
            items.append(item)
            if bare:
                label_only.add(i)
        return ObjectsFile(name, tuple(items), is_list, frozenset(label_only))
    objects, label_only = parse_blocks(text, name)
    return ObjectsFile(name, tuple(objects), len(objects) != 1, frozenset(label_only))


def _key_error(key: str, known: tuple[str, ...], where: str, what: str) -> ObjectsError:
    near = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
    hint = f' (did you mean "{near[0]}"?)' if near else ""
    return ObjectsError(
        f"{where}: unknown key {quoted(key)}{hint}; {what} has the keys {', '.join(known)}"
    )


def _labels(values: list, where: str, what: str) -> list[str]:
    """``values`` if each is a label; else the error of the first that is not."""
    for i, x in enumerate(values):
        if not is_label(x):
            check_label(x, f"{where}: {what} {i + 1}")
    return values


def _checked_item(value: Any, where: str, course: bool | None = None) -> tuple[KitchenItem, bool]:
    """The object ``value`` stands for, and whether it gave its label alone.

    ``course`` None: the course form when ``value`` has a ``container`` key.
    Messages are made only when something is wrong (a kitchen may hold
    100,000 objects).
    """
    if not isinstance(value, dict):
        raise ObjectsError(
            f"{where}: expected an object such as "
            f'{{"label": "bowl", "states": ["empty"]}}, not {describe(value)}'
        )
    if course is None:
        course = "container" in value
    known = _COURSE_KEYS if course else _CANONICAL_KEYS
    for key in value:
        if key not in known:
            check_label(key, f"{where}: a key")
            raise _key_error(key, known, where, "a course-form object" if course else "an object")
    if isinstance(value, RepeatedKeys):
        raise ObjectsError(f"{where}: {value.repeated}: the key is given twice")
    if "label" not in value:
        raise ObjectsError(f"{where}: label: missing (every object has a label)")
    label = value["label"]
    if not is_label(label):
        check_label(label, f"{where}: label")
    states = _entries(value.get("states"), where, "states", "state")
    ingredients = _labels(
        _entries(value.get("ingredients"), where, "ingredients", "ingredient"),
        f"{where}: ingredients",
        "ingredient",
    )
    bare = "states" not in value and "ingredients" not in value and "container" not in value
    unlimited = value.get("unlimited", False)
    if not isinstance(unlimited, bool):
        raise ObjectsError(f"{where}: unlimited: expected true or false, not {describe(unlimited)}")
    item: KitchenItem
    if course:
        plain = _labels(states, f"{where}: states", "state")
        container = value.get("container")
        if container is not None and not is_label(container):
            check_label(container, f"{where}: container")
        item = CourseObject(label, tuple(plain), tuple(ingredients), container)
    else:
        item = Node(
            label, tuple(_state(x, where, i) for i, x in enumerate(states)), tuple(ingredients)
        )
    return (Unlimited(item) if unlimited else item), bare


def _entries(value: Any, where: str, key: str, what: str) -> list:
    """The entries of a ``states`` or ``ingredients`` value: null/absent none, a string one."""
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    if not isinstance(value, list):
        raise ObjectsError(
            f"{where}: {key}: expected a list of {what}s (or one {what} as a "
            f"string), not {describe(value)}"
        )
    if len(value) > MAX_STATES:
        raise ObjectsError(
            f"{where}: {key}: {len(value):,} {what}s are more than the "
            f"{MAX_STATES:,} an object may have"
        )
    return value


def _state(value: Any, item: str, index: int) -> State:
    """The state ``value``, the ``index``-th (from 0) of the object at ``item``."""
    if isinstance(value, str):
        if not is_label(value):
            check_label(value, f"{item}: states: state {index + 1}")
        return State(value)
    where = f"{item}: states: state {index + 1}"
    if isinstance(value, dict):
        for key in value:
            if key not in _STATE_KEYS:
                check_label(key, f"{where}: a key")
                raise _key_error(key, _STATE_KEYS, where, "a state")
        if isinstance(value, RepeatedKeys):
            raise ObjectsError(f"{where}: {value.repeated}: the key is given twice")
        if "label" not in value:
            raise ObjectsError(
                f'{where}: label: missing (a state object is {{"label": "in", "relative": "bowl"}})'
            )
        label = (
            check_label(value["label"], f"{where}: label")
            if not is_label(value["label"])
            else value["label"]
        )
        rel = value.get("relative")
        if rel is not None and not is_label(rel):
            check_label(rel, f"{where}: relative")
        return State(label, rel)
    raise ObjectsError(
        f"{where}: expected a string or an object "
        f'{{"label": "in", "relative": "bowl"}}, not {describe(value)}'
    )


def load_objects(source: os.PathLike | str) -> ObjectsFile:
    """Read a goal or kitchen file (or inline text) with its name and shape.

    ``source`` is a path; a string that names no file is parsed as the
    objects themselves when it is inline JSON (``{...}``, ``[...]``) or
    FOON text (it starts with an ``O`` line, or holds a line end); its
    name is then ``<inline>``.

    Raises
    ------
    FoonSyntaxError, ObjectsError
        See :func:`parse_objects`; an ObjectsError too for a path that is
        no file, or a file larger than :data:`MAX_FILE_BYTES`.
    """
    text, name = text_of(source)
    return parse_objects_file(text, name)


def read_objects(source: os.PathLike | str) -> list[KitchenItem]:
    """Read the objects of a goal or kitchen file (or inline text).

    ``source`` is a path; a string that names no file is parsed as the
    objects themselves (inline JSON or FOON text; see :func:`load_objects`).

    Raises
    ------
    FoonSyntaxError, ObjectsError
        See :func:`parse_objects`.
    """
    return list(load_objects(source).items)


def read_goals(source: os.PathLike | str) -> tuple[list[KitchenItem], bool]:
    """The goals of a goal file and whether the file holds a list of them.

    A JSON list (or several FOON object blocks) is a list of goals, to
    be answered each in turn; a single object is one goal.

    Raises
    ------
    ObjectsError
        Also for an empty list: a goal file names at least one goal.
    """
    goals = load_objects(source)
    if not goals.items:
        raise ObjectsError(f"{goals.name}: holds no goal (an empty list); give at least one")
    return list(goals.items), goals.is_list
